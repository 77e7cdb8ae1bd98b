"""The sweep runner end to end with the real LAMMPS at the tiny scale: a
complete manifest, resume after a kill, a corrupted output redone, and bad
definitions refused before anything runs."""
import glob
import json
import os
import signal
import subprocess
import sys
import time

import pytest

from analysis import readers
from sweeps.runner import pour_resume_point

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
# the sweep's command line, run from the repository root
SWEEP = [sys.executable, "-m", "sweeps.sweep"]
LMP = os.environ.get("HELESHAW_LMP", os.path.join(ROOT, "build", "bin", "lmp"))
needs_lmp = pytest.mark.skipif(not os.path.exists(LMP), reason="no built lmp")

TINY = """name = "tiny"
scale = "tiny"
seeds = [1, 2]
ranks = 1
parallel = 2
[vary]
mu = [0.1, 0.5]
[release]
maxtime = 0.004
"""


# one run of the tiny sweep: mu0.5_seed1
ONE_RUN = TINY.replace("seeds = [1, 2]", "seeds = [1]").replace("mu = [0.1, 0.5]", "mu = [0.5]")


def kill_once_there(defn, out, path, after=0.0):
    """Start the sweep, kill it (its whole process group) once path exists and
    `after` s more have passed; returns whether path appeared within 10 minutes."""
    proc = subprocess.Popen(SWEEP + ["run", defn, "--out", out], cwd=ROOT,
                            stdout=subprocess.DEVNULL, start_new_session=True)
    deadline = time.time() + 600
    while time.time() < deadline and not os.path.exists(path):
        time.sleep(0.02)
    time.sleep(after)
    os.killpg(proc.pid, signal.SIGKILL)
    proc.wait()
    return os.path.exists(path)


def sweep(defn, out, *args, **kw):
    return subprocess.run(SWEEP + ["run", defn, "--out", out, *args], cwd=ROOT,
                          capture_output=True, text=True, **kw)


def manifest(out):
    with open(os.path.join(out, "tiny", "manifest.json")) as f:
        return json.load(f)


@pytest.fixture
def definition(tmp_path):
    p = tmp_path / "tiny.toml"
    p.write_text(TINY)
    return str(p)


@needs_lmp
def test_tiny_sweep_end_to_end_then_resume_and_redo(definition, tmp_path):
    out = str(tmp_path / "out")
    # start, kill once the first run is in, then rerun
    proc = subprocess.Popen(SWEEP + ["run", definition, "--out", out, "--parallel", "1"], cwd=ROOT,
                            stdout=subprocess.PIPE, text=True, start_new_session=True)
    deadline = time.time() + 600
    while time.time() < deadline:
        line = proc.stdout.readline()
        if " done," in line and line.split()[1] == "1":
            break
    os.killpg(proc.pid, signal.SIGKILL)
    proc.wait()
    first = manifest(out)
    done_before = {r["id"] for r in first["runs"] if r["status"] == "done"}
    assert len(done_before) == 1
    stamp = {i: os.path.getmtime(os.path.join(out, "tiny", i, "trajectory.dat")) for i in done_before}

    r = sweep(definition, out)
    assert r.returncode == 0, r.stdout + r.stderr
    m = manifest(out)
    assert [x["status"] for x in m["runs"]] == ["done"] * 4
    assert sorted(x["id"] for x in m["runs"]) == sorted(
        ["mu0.1_seed1", "mu0.1_seed2", "mu0.5_seed1", "mu0.5_seed2"])
    for x in m["runs"]:
        assert x["lammps"] == "20250204" and x["git_commit"] and x["wall_time_s"] > 0
        assert os.path.exists(x["trajectory"])
    # the run finished before the kill was not redone, and nothing is left half-done
    for i, t in stamp.items():
        assert os.path.getmtime(os.path.join(out, "tiny", i, "trajectory.dat")) == t
    assert not [d for d in os.listdir(os.path.join(out, "tiny")) if d.endswith(".partial")]

    # a corrupted output is found and its run redone; the good ones are left alone
    bad = os.path.join(out, "tiny", "mu0.5_seed2", "trajectory.dat")
    with open(bad, "w") as f:
        f.write("# garbage\n1 2 3\n")
    keep = os.path.getmtime(os.path.join(out, "tiny", "mu0.1_seed1", "trajectory.dat"))
    r = sweep(definition, out)
    assert r.returncode == 0, r.stdout + r.stderr
    assert "mu0.5_seed2 done" in r.stdout
    assert os.path.getmtime(os.path.join(out, "tiny", "mu0.1_seed1", "trajectory.dat")) == keep
    assert os.path.isdir(os.path.join(out, "tiny", "mu0.5_seed2.bad-1"))
    assert [x["status"] for x in manifest(out)["runs"]] == ["done"] * 4

    # and the report renders from the real sweep
    rep = subprocess.run([sys.executable, "-m", "analysis.report", os.path.join(out, "tiny")], cwd=ROOT,
                         capture_output=True, text=True)
    assert rep.returncode == 0, rep.stderr
    for name in ("curves.png", "finals.pdf", "claims.txt"):
        assert os.path.getsize(os.path.join(out, "tiny", "report", name)) > 0


@needs_lmp
def test_failed_run_is_recorded_and_the_exit_status_says_so(tmp_path):
    p = tmp_path / "fail.toml"
    # a box 2 cm high cannot hold the pour zone: the pour stops with its error
    p.write_text(ONE_RUN + "[pour]\nheight = 0.02\n")
    out = str(tmp_path / "out")
    r = sweep(str(p), out)
    assert r.returncode == 1
    m = manifest(out)
    assert m["runs"][0]["status"] == "failed"
    assert "pour/uniform" in m["runs"][0]["error"]


@pytest.mark.parametrize("text,msg", [
    (TINY.replace("mu = [0.1, 0.5]", "friction = [0.1]"), "unknown parameter 'friction'"),
    (TINY.replace("mu = [0.1, 0.5]", "mu = []"), "non-empty list"),
    (TINY.replace("mu = [0.1, 0.5]", "mu = [0.1, \"high\"]"), "is not a number"),
    (TINY.replace("mu = [0.1, 0.5]", "e = [1.5]"), "is not a number in"),
    (TINY.replace("seeds = [1, 2]", "seeds = []"), "seeds must be"),
    (TINY.replace('scale = "tiny"', 'scale = "huge"'), "scale must be one of"),
    (TINY + "[[scene]]\nmu = 0.3\n", "mu is in both [[scene]] and [vary]"),
    (TINY + "[[scene]]\nwidth = 0.01\n", "[[scene]] width = 0.01 is not a number in"),
    (TINY + "[[scene]]\ncell = 2\n", "unknown parameter 'cell' in [[scene]]"),
    (TINY + "[[scene]]\nwidth = 0.1\n[[scene]]\nwidth = 0.1\n", "two [[scene]] tables are the same"),
])
def test_bad_definitions_are_refused_before_anything_runs(tmp_path, text, msg):
    p = tmp_path / "bad.toml"
    p.write_text(text)
    out = tmp_path / "out"
    r = sweep(str(p), str(out))
    assert r.returncode == 2
    assert msg in r.stderr
    assert not out.exists()


def test_dry_run_lists_every_run_and_runs_nothing(definition, tmp_path):
    out = tmp_path / "out"
    r = sweep(definition, str(out), "--dry-run")
    assert r.returncode == 0
    assert "4 runs, 0 done, 4 to run" in r.stdout
    assert r.stdout.count("in.release") == 4
    assert not list((out / "tiny").glob("*.partial"))


def test_scenes_change_parameters_together_and_have_beds_of_their_own(tmp_path):
    # two cells, each with the grain count that keeps the bed's depth: every
    # scene takes every mu, and with per_seed each scene pours its own bed
    p = tmp_path / "tiny.toml"
    p.write_text(TINY.replace("seeds = [1, 2]", "seeds = [1]").replace("ranks = 1", "ranks = 1\nbed_policy = \"per_seed\"")
                 + "[[scene]]\nwidth = 0.09\nN = 600\n[[scene]]\nwidth = 0.12\nN = 800\n")
    r = sweep(str(p), str(tmp_path / "out"), "--dry-run")
    assert r.returncode == 0, r.stderr
    assert "4 runs, 0 done, 4 to run, 2 beds to pour" in r.stdout
    lines = {line.split(":")[0].strip(): line for line in r.stdout.splitlines() if line.startswith("  ")}
    assert set(lines) == {"beds/width0.09_N600_seed1", "beds/width0.12_N800_seed1",
                          "width0.09_N600_mu0.1_seed1", "width0.09_N600_mu0.5_seed1",
                          "width0.12_N800_mu0.1_seed1", "width0.12_N800_mu0.5_seed1"}
    assert "'width' '0.12' '-var' 'N' '800'" in lines["beds/width0.12_N800_seed1"]
    release = lines["width0.12_N800_mu0.5_seed1"]
    assert "'width' '0.12'" in release and "'mu' '0.5'" in release
    assert "beds/width0.12_N800_seed1'" in release


def test_slurm_script(definition, tmp_path):
    r = subprocess.run(SWEEP + ["slurm", definition, "--out", str(tmp_path)], cwd=ROOT,
                       capture_output=True, text=True)
    assert r.returncode == 0
    text = (tmp_path / "tiny" / "slurm_array.sh").read_text()
    assert "#SBATCH --array=0-3" in text and "--only \"$SLURM_ARRAY_TASK_ID\"" in text
    assert f"-m sweeps.sweep run {definition} --out {tmp_path} " in text


@needs_lmp
def test_per_seed_bed_policy_shares_one_bed_and_relaxes_it(tmp_path):
    p = tmp_path / "shared.toml"
    p.write_text(TINY.replace("seeds = [1, 2]", "seeds = [1]").replace("ranks = 1", "ranks = 1\nbed_policy = \"per_seed\"")
                 + "relax_time = 0.005\n")
    out = str(tmp_path / "out")
    r = sweep(str(p), out)
    assert r.returncode == 0, r.stdout + r.stderr
    beds = os.listdir(os.path.join(out, "tiny", "beds"))
    assert beds == ["seed1"]
    for mu in ("0.1", "0.5"):
        log = open(os.path.join(out, "tiny", f"mu{mu}_seed1", "log.release")).read()
        # the shared bed was poured with the default mu = 0.5: only mu = 0.1 relaxes it
        assert ("relaxing the bed with mu 0.1" in log) == (mu == "0.1"), mu
        assert ("at most 0.005 s" in log) == (mu == "0.1"), mu


@needs_lmp
def test_a_release_cut_off_resumes_from_its_restart_file(tmp_path):
    # one run; killed once its release has written a restart file; the rerun
    # keeps the bed, goes on from that file and leaves one trajectory to the end
    p = tmp_path / "cut.toml"
    p.write_text(ONE_RUN
                 .replace("maxtime = 0.004", "maxtime = 0.03\nrestart_dt = 0.005"))
    out = str(tmp_path / "out")
    work = os.path.join(out, "tiny", "mu0.5_seed1.partial")
    # 0.5 s on into the release past the file
    t0 = time.time()
    assert kill_once_there(str(p), out, os.path.join(work, "release.restart.a.rigid"), after=0.5), \
        "no restart file before the deadline"
    cut_wall = time.time() - t0
    assert not os.path.exists(os.path.join(out, "tiny", "mu0.5_seed1")), "the run ended before the kill"
    bed_stamp = os.path.getmtime(os.path.join(work, "bed.restart"))

    r = sweep(str(p), out)
    assert r.returncode == 0, r.stdout + r.stderr
    assert "mu0.5_seed1: resuming from " in r.stdout
    final = os.path.join(out, "tiny", "mu0.5_seed1")
    assert os.path.getmtime(os.path.join(final, "bed.restart")) == bed_stamp    # not poured again
    assert not os.path.exists(os.path.join(final, "log.pour.cut-1"))
    log = open(os.path.join(final, "log.release")).read()
    assert "release: resumed from " in log
    assert os.path.exists(os.path.join(final, "log.release.cut-1"))    # the cut run's log kept
    text = open(os.path.join(final, "trajectory.dat")).read()
    assert text.count("# resumed from ") == 1
    tr = readers.read_trajectory(os.path.join(final, "trajectory.dat"))
    # one row a ms, 0 to 0.03 s, time increasing (the rows written twice are read once)
    assert len(tr.data) == 30 and abs(tr["time"][-1] - 0.03) < 2e-3
    rec = manifest(out)["runs"][0]
    assert rec["status"] == "done"
    # its wall time: both attempts. The cut one counted from its start to its
    # files' last change (the kill, within a thermo row and the 0.5 s past the file)
    lines = open(os.path.join(final, "attempts")).read().split()
    starts, ends = [float(v) for v in lines[1::4]], [float(v) for v in lines[3::4]]
    assert len(starts) == 2 and len(ends) == 2
    assert 0 < ends[0] - starts[0] <= cut_wall
    assert rec["wall_time_s"] == pytest.approx((ends[0] - starts[0]) + (ends[1] - starts[1]), abs=1.0)
    # done: the periodic restart files go, the last one stays
    assert not [f for f in os.listdir(final) if f.startswith(("release.restart.a", "release.restart.b"))]
    assert os.path.exists(os.path.join(final, "release.restart"))


@needs_lmp
def test_a_pour_cut_off_goes_on_from_its_newest_readable_restart_file(tmp_path):
    # one run; killed while its bed is being poured (restart files every 2000
    # steps of the tiny pour's ~96,000); the rerun goes on from the newer file
    # rather than pouring anew, keeps the cut log, and ends with the whole bed
    p = tmp_path / "cutpour.toml"
    p.write_text(ONE_RUN + "[pour]\nrestart_every = 2000\n")
    out = str(tmp_path / "out")
    work = os.path.join(out, "tiny", "mu0.5_seed1.partial")
    assert kill_once_there(str(p), out, os.path.join(work, "pour.restart.b")), "no pour restart file before the deadline"
    assert not os.path.exists(os.path.join(work, "bed.restart")), "the pour ended before the kill"
    cut_log = open(os.path.join(work, "log.pour")).read()
    shown = sweep(str(p), out, "--dry-run")    # says it will go on, and changes nothing
    assert f"'-var' 'resume' '{work}/pour.restart." in shown.stdout, shown.stdout
    assert open(os.path.join(work, "log.pour")).read() == cut_log

    r = sweep(str(p), out)
    assert r.returncode == 0, r.stdout + r.stderr
    assert "mu0.5_seed1: resuming the pour from " in r.stdout
    final = os.path.join(out, "tiny", "mu0.5_seed1")
    assert open(os.path.join(final, "log.pour.cut-1")).read() == cut_log    # the cut pour's log kept
    log = open(os.path.join(final, "log.pour")).read()
    assert "Reading restart file" in log
    # the resumed pour's first thermo row is at a restart file's step, not at 0
    rows = [l.split() for l in log.splitlines()]
    first = next(int(w[0]) for w in rows if len(w) == 7 and w[0].isdigit())
    assert first > 0 and first % 2000 == 0, first
    assert readers.read_summary(os.path.join(final, "bed.summary"))["grains"] == 600    # tiny: all in
    assert manifest(out)["runs"][0]["status"] == "done"
    assert not [f for f in os.listdir(final) if f.startswith("pour.restart.")]


@needs_lmp
def test_a_pour_restart_file_cut_while_written_is_passed_over(tmp_path):
    # the newer file truncated (as by a kill inside write_restart): LAMMPS
    # refuses it, so the older complete one is taken; neither readable: none
    r = subprocess.run([LMP, "-in", "in.pour", "-var", "scale", "tiny", "-var", "out", str(tmp_path),
                        "-var", "maxtime", "2e-4", "-log", "none", "-screen", "none"],
                       cwd=os.path.join(ROOT, "inputs"))
    assert r.returncode == 2    # stopped unsettled, pour.restart written
    good = (tmp_path / "pour.restart").read_bytes()
    (tmp_path / "pour.restart.a").write_bytes(good)
    time.sleep(0.02)
    (tmp_path / "pour.restart.b").write_bytes(good[: len(good) - 8])
    assert os.path.getmtime(tmp_path / "pour.restart.b") > os.path.getmtime(tmp_path / "pour.restart.a")
    assert pour_resume_point(str(tmp_path), LMP) == str(tmp_path / "pour.restart.a")
    (tmp_path / "pour.restart.a").write_bytes(good[:1000])
    assert pour_resume_point(str(tmp_path), LMP) is None
    assert pour_resume_point(str(tmp_path / "nothing"), LMP) is None


@needs_lmp
def test_job_array_tasks_keep_each_others_records(tmp_path):
    # two tasks of a job array (--only 0, --only 1) in the same manifest: the one
    # that ends last must not write back the other's record as it read it at
    # its start ("pending"): both runs read as done in the end
    p = tmp_path / "array.toml"
    p.write_text(TINY.replace("seeds = [1, 2]", "seeds = [1]").replace("mu = [0.1, 0.5]", "N = [200, 1200]"))
    out = str(tmp_path / "out")
    long = subprocess.Popen(SWEEP + ["run", str(p), "--out", out, "--only", "1"], cwd=ROOT,
                            stdout=subprocess.DEVNULL, start_new_session=True)
    deadline = time.time() + 600
    while time.time() < deadline:
        try:
            if manifest(out)["runs"][1]["status"] == "running":
                break
        except (OSError, ValueError, KeyError, IndexError):
            pass
        time.sleep(0.05)
    # hold the long task (its whole process group) while the short one runs from start
    # to end, so that the two overlap however busy the machine is; the half second
    # lets it release the manifest's lock, held only while a record is written
    time.sleep(0.5)
    os.killpg(long.pid, signal.SIGSTOP)
    try:
        short = sweep(str(p), out, "--only", "0", timeout=600)
        assert short.returncode == 0, short.stdout + short.stderr
        assert long.poll() is None
        assert [r["status"] for r in manifest(out)["runs"]] == ["done", "running"]
    finally:
        os.killpg(long.pid, signal.SIGCONT)
    assert long.wait(timeout=600) == 0
    assert [r["status"] for r in manifest(out)["runs"]] == ["done", "done"]


# every definition of sweeps.sweep (fidelity.toml is the fidelity ladder's, tested with it)
SWEEP_DEFINITIONS = sorted(os.path.basename(p)[:-5] for p in glob.glob(os.path.join(ROOT, "sweeps", "*.toml"))
                           if not p.endswith("fidelity.toml"))


@pytest.mark.parametrize("name", SWEEP_DEFINITIONS)
def test_every_definition_loads_and_its_header_gives_its_cost(name):
    # the definitions users run: valid for the runner, and each says what it costs
    from sweeps import sweep as sweep_module
    path = os.path.join(ROOT, "sweeps", f"{name}.toml")
    defn = sweep_module.load_definition(path)
    assert sweep_module.jobs(defn)
    header = "".join(line for line in open(path) if line.startswith("#"))
    assert "core-hours" in header and "Cost:" in header
