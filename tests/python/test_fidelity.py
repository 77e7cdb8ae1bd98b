"""The fidelity ladder's driver (through the shared runner) and report on
constructed ladders with known answers."""
import json
import os
import subprocess
import sys
import time

import numpy as np
import pytest

from analysis import error_vs_cost, fidelity_report
from sweeps import fidelity, runner, sweep

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))

COLUMNS = ("time xcm ycm zcm horizontal penetration vx vy vz angle omega gap fwall_x fwall_y fwall_z "
           "fgrain_x fgrain_y fgrain_z ntouch rest")

LADDER = """
name = "t"
scale = "tiny"
[beds.b1]
seed = 1
[beds.b2]
seed = 2
[runs.reference]
bed = "b1"
axis = "reference"
E = 5e8
[runs.preset]
bed = "b1"
axis = "E"
[runs.preset-seed2]
bed = "b2"
axis = "scatter"
[runs.short]
bed = "b1"
axis = "body"
against = "preset"
maxtime = 0.05
"""


def write_run(d, t, z, x, loop=100.0, cpu=50.0):
    os.makedirs(d, exist_ok=True)
    with open(os.path.join(d, "trajectory.dat"), "w") as f:
        f.write("# trajectory\n# lammps 20250204 commit abc scale tiny seed 1 E 5e7 dt 1e-6\n# units\n")
        f.write("# " + COLUMNS + "\n")
        for ti, zi, xi in zip(t, z, x):
            row = np.zeros(20)
            row[0], row[4], row[5] = ti, xi, zi
            f.write(" ".join(f"{v:.10e}" for v in row) + "\n")
    with open(os.path.join(d, "release.summary"), "w") as f:
        f.write(f"RELEASE time {t[-1]:.4f} s depth {z[-1]} m walltime 999 s seed 1\n")
    with open(os.path.join(d, "log.release"), "w") as f:
        # two loops: a relaxation and the release
        f.write("LAMMPS (4 Feb 2025)\nLoop time of 10 on 1 procs for 10 steps with 5 atoms\n\n"
                "100.0% CPU use with 1 MPI tasks x no OpenMP threads\nthermo lines\n"
                f"Loop time of {loop} on 1 procs for 100 steps with 5 atoms\n\n"
                f"{cpu}% CPU use with 1 MPI tasks x no OpenMP threads\n")


def write_bed(d, loop=200.0):
    os.makedirs(d, exist_ok=True)
    with open(os.path.join(d, "bed.summary"), "w") as f:
        f.write("BED grains 10 height 0.05 m walltime 300 s seed 1\n")
    with open(os.path.join(d, "log.pour"), "w") as f:
        f.write(f"Loop time of {loop} on 2 procs for 100 steps with 5 atoms\n\n"
                "50% CPU use with 2 MPI tasks x no OpenMP threads\n")
    open(os.path.join(d, "bed.restart"), "w").write("x")


def ladder_cli(toml, out, *args, **kw):
    """python -m sweeps.fidelity run TOML --out OUT ARGS, from the repository root."""
    return subprocess.run([sys.executable, "-m", "sweeps.fidelity", "run", str(toml), "--out", str(out), *args],
                          capture_output=True, text=True, cwd=ROOT, **kw)


@pytest.fixture
def ladder(tmp_path):
    """The ladder "t" done, its outputs in out/t (--out out): (toml, out/t, t, z, x of the reference)."""
    toml = tmp_path / "ladder.toml"
    toml.write_text(LADDER)
    t = np.linspace(0.0, 0.15, 151)
    zr, xr = 2.0 * t ** 2, np.maximum(t - 0.05, 0.0) * 0.2
    out = tmp_path / "out" / "t"
    write_bed(out / "beds" / "b1")
    write_bed(out / "beds" / "b2")
    write_run(out / "runs" / "reference", t, zr, xr)
    write_run(out / "runs" / "preset", t, zr + 0.001, xr)             # z off by 1 mm
    write_run(out / "runs" / "preset-seed2", t, zr + 0.003, xr + 0.002)
    ts = t[t <= 0.05 + 1e-12]
    write_run(out / "runs" / "short", ts, 2.0 * ts ** 2 + 0.0005, np.zeros_like(ts), loop=40.0, cpu=100.0)
    return toml, out, t, zr, xr


def test_report_numbers(ladder, tmp_path):
    toml, out, t, zr, xr = ladder
    import tomllib
    d = tomllib.loads(toml.read_text())
    csv, md, png, curves = fidelity_report.report(d, str(out), str(tmp_path / "rep"))
    rows = {r["setting"]: r for r in error_vs_cost.read_table(csv)}
    # CPU seconds: release 10 x 1.0 + 100 x 0.5 = 60, pour 200 x 2 ranks x 0.5 = 200
    assert rows["reference"]["wall_s"] == pytest.approx(260.0)
    # z shifted by 1 mm: NRMSE = 0.001 / max z of the reference; x the same: 0
    assert rows["preset"]["nrmse_z"] == pytest.approx(0.001 / zr.max(), rel=1e-5)  # the CSV holds 6 digits
    assert rows["preset"]["nrmse_x"] == pytest.approx(0.0, abs=1e-9)
    # against the preset over its own 0.05 s, normalised by the whole preset curve's max
    assert rows["short"]["nrmse_z"] == pytest.approx(0.0005 / (zr.max() + 0.001), rel=1e-5)  # the CSV holds 6 digits
    assert rows["short"]["nrmse_x"] == pytest.approx(0.0, abs=1e-9)
    assert rows["short"]["wall_s"] == pytest.approx(10.0 + 40.0 + 200.0)
    # scatter: the preset and seed 2 differ by 2 mm in z everywhere: std = sqrt(2) mm
    assert rows["preset"]["scatter_z"] == pytest.approx(np.sqrt(2) * 1e-3 / (zr.max() + 0.002), rel=1e-3)
    # scatter rows are left out of the cost plot's table
    assert "preset-seed2" not in rows
    text = open(md).read()
    assert "| preset | preset | E | reference |" in text and "Seed-to-seed scatter" in text
    # provenance: every run's commit and LAMMPS version, from its trajectory's header
    assert "Where the runs come from (their trajectory headers): commit abc (lammps 20250204): " \
        "reference, preset, preset-seed2, short.\n" in text
    assert os.path.getsize(png) > 0 and os.path.getsize(curves) > 0


def test_report_against_other_references(ladder, tmp_path):
    toml, out, t, zr, xr = ladder
    import tomllib
    d = tomllib.loads('other_references = "preset"\n' + toml.read_text())
    md = fidelity_report.report(d, str(out), str(tmp_path / "rep"))[1]
    lines = open(md).read().splitlines()
    assert lines[0].endswith("| z vs preset | x vs preset | z vs preset | x vs preset |")
    assert lines[1].count("---") == 17
    ref = next(line for line in lines if line.startswith("| reference |")).split("|")
    # the reference against the preset: z off by 1 mm, over the preset's max z
    assert float(ref[-3]) == pytest.approx(0.001 / (zr.max() + 0.001), abs=1e-4)  # the table holds 4 digits
    assert float(ref[-2]) == pytest.approx(0.0, abs=1e-9)
    assert next(line for line in lines if line.startswith("| preset |")).endswith("| - | - |")
    # the error-against-cost table and plot against it: the preset at 0, the reference
    # as above, the 0.05 s run left out (shorter than the preset)
    rows = {r["setting"]: r for r in error_vs_cost.read_table(str(tmp_path / "rep" / "fidelity_vs_preset.csv"))}
    assert rows["preset"]["nrmse_z"] == 0.0 and "short" not in rows and "preset-seed2" not in rows
    assert rows["reference"]["nrmse_z"] == pytest.approx(0.001 / (zr.max() + 0.001), rel=1e-4)
    assert os.path.getsize(tmp_path / "rep" / "fidelity_vs_preset.png") > 0
    # two of them: two pairs of columns, in the order given
    d["other_references"] = ["preset", "reference"]
    lines = open(fidelity_report.report(d, str(out), str(tmp_path / "rep3"))[1]).read().splitlines()
    assert lines[0].endswith("| z vs preset | x vs preset | z vs reference | x vs reference |")
    assert lines[1].count("---") == 19
    ref = next(line for line in lines if line.startswith("| reference |")).split("|")
    assert ref[-3:-1] == [" - ", " - "]    # the reference against itself: none
    assert float(ref[-5]) == pytest.approx(0.001 / (zr.max() + 0.001), abs=1e-4)
    d["other_references"] = ["preset", "nosuchrun"]
    with pytest.raises(ValueError, match="other_references: 'nosuchrun' is not a run"):
        fidelity_report.report(d, str(out), str(tmp_path / "rep2"))


def test_collect_keeps_what_the_report_needs(ladder, tmp_path):
    toml, out, *_ = ladder
    import tomllib
    d = tomllib.loads(toml.read_text())
    dest = tmp_path / "raw"
    fidelity_report.collect(d, str(out), str(dest))
    assert (dest / "runs" / "preset" / "log.release.excerpt").exists()
    assert not (dest / "runs" / "preset" / "log.release").exists()
    assert not (dest / "beds" / "b1" / "bed.restart").exists()    # no restart files in the repo
    a = open(fidelity_report.report(d, str(out), str(tmp_path / "r1"))[0]).read()
    b = open(fidelity_report.report(d, str(dest), str(tmp_path / "r2"))[0]).read()
    assert a == b


def test_report_needs_a_reference(ladder, tmp_path):
    toml, out, *_ = ladder
    import shutil
    import tomllib
    shutil.rmtree(out / "runs" / "reference")
    with pytest.raises(ValueError, match="no reference run"):
        fidelity_report.report(tomllib.loads(toml.read_text()), str(out), str(tmp_path / "rep"))


@pytest.mark.parametrize("edit, message", [
    (lambda s: s.replace("[runs.reference]\nbed = \"b1\"\naxis = \"reference\"\n", ""), "no \\[runs.reference\\]"),
    (lambda s: s.replace('bed = "b2"', 'bed = "b9"'), "bed 'b9' is not one of"),
    (lambda s: s.replace('axis = "scatter"', 'axis = "colour"'), "axis must be one of"),
    (lambda s: s.replace('against = "preset"', 'against = "nothing"'), "against 'nothing' is not a run"),
    (lambda s: s + '[ensembles]\nreference = ["reference", "nothing"]\n', "ensembles.reference: 'nothing' is not a run"),
    (lambda s: s + '[ensembles]\nreference = ["reference"]\n', "ensembles.reference must list two runs or more"),
    (lambda s: s + '[ensembles]\nother = ["reference", "preset"]\n', "ensembles needs one named reference"),
])
def test_bad_ladder_is_refused(tmp_path, edit, message):
    p = tmp_path / "bad.toml"
    p.write_text(edit(LADDER))
    with pytest.raises(ValueError, match=message):
        fidelity.load(str(p))


def test_dry_run_lists_pending_jobs_with_their_variables(ladder, tmp_path):
    toml, out, *_ = ladder
    os.remove(out / "runs" / "preset" / "trajectory.dat")    # preset no longer valid: pending
    r = ladder_cli(toml, out.parent, "--dry-run")
    assert r.returncode == 0, r.stderr
    head, *lines = r.stdout.splitlines()
    assert head.startswith("t: 4 runs, 3 done, 1 to run;")
    assert [l.split(":")[0].strip() for l in lines] == ["runs/preset"]
    assert "'-var' 'scale' 'tiny'" in lines[0] and f"'-var' 'bed' '{out}/beds/b1'" in lines[0]
    assert not (out / "runs" / "preset").with_suffix(".partial").exists()    # nothing changed


def test_a_running_job_is_adopted_not_restarted(ladder, tmp_path):
    toml, out, *_ = ladder
    os.remove(out / "runs" / "preset" / "trajectory.dat")
    os.rename(out / "runs" / "preset", out / "runs" / "preset.partial")
    # a live process owns the partial directory
    sleeper = subprocess.Popen(["sleep", "3"])
    (out / "runs" / "preset.partial" / "owner").write_text(f"{sleeper.pid}\n")
    r = ladder_cli(toml, out.parent, timeout=60, env=dict(os.environ, HELESHAW_LMP="/bin/false"))
    sleeper.wait()
    assert "runs/preset still running" in r.stdout
    # it ended without a valid trajectory: failed, not rerun (lmp would fail anyway)
    assert "not done: runs/preset" in r.stdout and r.returncode == 1


def test_a_job_done_on_rerun_loses_its_earlier_error(tmp_path):
    # the manifest keeps every job's record across invocations; a job that
    # failed once and then succeeded must not still read as failed
    def run():
        return runner.Runner("t", tmp_path, [runner.Job(id="beds/b", pour={})], "t.toml", "sweeps.fidelity")
    lad = run()
    lad.record("beds/b", "failed", error="ERROR: the pour failed", wall=1.0)
    lad.write_manifest()
    write_bed(tmp_path / "t" / "beds" / "b")
    lad.record("beds/b", "done", wall=2.0)
    lad.write_manifest()
    again = run()    # the next invocation: reads it back and keeps it
    again.prepare()
    rec = json.load(open(tmp_path / "t" / "manifest.json"))["runs"][0]
    assert rec["status"] == "done" and rec["wall_time_s"] == 2.0 and "error" not in rec


def test_jobs_start_in_the_files_order_of_runs(tmp_path):
    # runs in the file's order: a long run listed first gets its bed poured
    # before shorter runs on existing beds take the slots (issue 5: the 5 GPa bed)
    long, quick, later = (runner.Job(id=f"runs/{n}", release={}, bed=f"beds/{b}")
                          for n, b in (("long", "new"), ("quick", "old"), ("later", "new2")))
    write_bed(tmp_path / "beds" / "old")

    def there(bed):
        return runner.bed_valid(str(tmp_path / bed))
    runs, beds = [long, quick, later], ["beds/new", "beds/new2"]
    assert runner.next_job(runs, beds, set(), there) == "beds/new"
    # "new" being poured: the next run whose bed exists
    assert runner.next_job(runs, ["beds/new2"], {"beds/new"}, there) is quick
    assert runner.next_job([long, later], ["beds/new2"], {"beds/new"}, there) == "beds/new2"
    assert runner.next_job([long, later], [], {"beds/new", "beds/new2"}, there) is None
    write_bed(tmp_path / "beds" / "new")
    assert runner.next_job([long, later], [], {"beds/new2"}, there) is long
    # a sweep's run pours its own bed: it starts at once
    own = runner.Job(id="mu0.5_seed1", pour={}, release={})
    assert runner.next_job([own, long], ["beds/new2"], set(), there) is own


def test_report_states_the_target_against_each_yardstick(ladder, tmp_path):
    toml, out, t, zr, xr = ladder
    import tomllib
    d = tomllib.loads('other_references = "preset"\n' + toml.read_text())
    # the preset made 20x cheaper than the reference: release 10 x 1.0 + 100 x 0.01 = 11
    # CPU s and its own bed of 2 CPU s (200 x 2 ranks x 0.005), against 260 CPU s
    d["runs"]["preset"]["bed"] = "b3"
    write_bed(out / "beds" / "b3", loop=200.0 * 0.01)
    write_run(out / "runs" / "preset", t, zr + 0.001, xr, loop=100.0, cpu=1.0)
    lines = open(fidelity_report.report(d, str(out), str(tmp_path / "rep"))[1]).read().splitlines()
    start = lines.index(next(line for line in lines if line.startswith("Target:")))
    ref, pre = lines[start + 1], lines[start + 2]
    # z off by 1 mm: 0.001 / max z = 0.022 <= 0.03, x equal; 260 / 13 = 20x: met
    assert ref.startswith("- against `reference` (260 CPU s): met; within 0.03: `preset` 20.0x (z 0.0222, x 0.0000)")
    # the short run (0.05 s) and the scatter run are no candidates; seen from the
    # preset, the reference is within 0.03 but costs 20x more
    assert "short" not in ref and "seed2" not in ref
    assert pre.startswith("- against `preset` (13 CPU s): not met; within 0.03: `reference` 0.1x")
    # x off by more than 0.03: not within
    write_run(out / "runs" / "preset", t, zr, xr + 0.1 * xr.max(), loop=100.0, cpu=1.0)
    lines = open(fidelity_report.report(d, str(out), str(tmp_path / "rep2"))[1]).read().splitlines()
    assert "- against `reference` (260 CPU s): not met; within 0.03: none" in lines


def test_a_release_cut_off_resumes_and_its_cost_counts_both_parts(ladder, tmp_path):
    toml, out, t, zr, xr = ladder
    import tomllib
    d = tomllib.loads(toml.read_text())
    lad = fidelity.runner(fidelity.load(str(toml)), out.parent)
    job = lad.jobs["runs/preset"]
    work = lad.path("runs/preset") + ".partial"
    os.makedirs(work)
    assert "'resume'" not in lad.script(job)
    # a restart file and its .rigid (written after it): the release goes on from it
    for f in ("release.restart.a", "release.restart.a.rigid"):
        open(os.path.join(work, f), "w").write("x")
    assert f"'-var' 'resume' '{work}/release.restart.a'" in lad.script(job)
    # a newer .b cut off while being written (its .rigid older than it): not taken
    open(os.path.join(work, "release.restart.b.rigid"), "w").write("x")
    time.sleep(0.02)
    open(os.path.join(work, "release.restart.b"), "w").write("x")
    os.utime(os.path.join(work, "release.restart.a"), (time.time() - 10, time.time() - 10))
    os.utime(os.path.join(work, "release.restart.a.rigid"), (time.time() - 9, time.time() - 9))
    assert f"'-var' 'resume' '{work}/release.restart.a'" in lad.script(job)
    # the cost of a resumed run: its log and the cut run's (loop time x CPU use)
    d2 = out / "runs" / "reference"
    with open(d2 / "log.release.cut-1", "w") as f:
        f.write("Loop time of 30 on 1 procs for 10 steps with 5 atoms\n\n100.0% CPU use with 1 MPI tasks\n")
    assert fidelity_report.cpu_seconds(str(d2)) == pytest.approx(60.0 + 30.0)
    fidelity_report.collect(d, str(out), str(tmp_path / "raw"))
    assert (tmp_path / "raw" / "runs" / "reference" / "log.release.cut-1.excerpt").exists()
    assert fidelity_report.cpu_seconds(str(tmp_path / "raw" / "runs" / "reference")) == pytest.approx(90.0)


def test_report_compares_the_means_of_ensembles(ladder, tmp_path):
    toml, out, t, zr, xr = ladder
    import tomllib
    d = tomllib.loads(toml.read_text() + '[ensembles]\nreference = ["reference", "preset"]\n'
                      'pair = ["preset", "preset-seed2"]\ntwin = ["preset", "reference"]\n')
    lines = open(fidelity_report.report(d, str(out), str(tmp_path / "rep"))[1]).read().splitlines()
    row = next(line for line in lines if line.startswith("| pair |")).split("|")
    # means: reference z + 0.5 mm, x; pair z + 2 mm, x + 1 mm. Standard errors of the
    # means: 0.5 mm (two runs 1 mm apart) and 1 mm (2 mm apart) in z, 0 and 1 mm in x
    ez, sz = (float(v) for v in row[5].split("+-"))
    ex, sx = (float(v) for v in row[6].split("+-"))
    assert ez == pytest.approx(0.0015 / (zr.max() + 0.0005), abs=1e-4)    # the table holds 4 digits
    assert sz == pytest.approx(np.hypot(0.0005, 0.001) / (zr.max() + 0.0005), abs=1e-4)
    assert ex == pytest.approx(0.001 / xr.max(), abs=1e-4)
    assert sx == pytest.approx(0.001 / xr.max(), abs=1e-4)
    # cost per run: 260 CPU s each (the fixture's logs)
    assert row[3].strip() == "260" and row[4].strip() == "1.0"
    ref = next(line for line in lines if line.startswith("| reference | reference, preset |")).split("|")
    assert ref[5].strip() == f"- (+- {0.0005 / (zr.max() + 0.0005):.4f})"
    # the roll-off: x = 0.2 (t - 0.05), largest 20 mm; 20 % of it (4 mm) at 70 ms in both
    # reference runs; in the pair at 70 ms and, 2 mm ahead, 60 ms: 65 +- 5, 5 ms sooner
    assert ref[7].strip() == "70.0 +- 0.0" and ref[8].strip() == "-"
    assert row[7].strip() == "65.0 +- 5.0" and row[8].strip() == "-5.0 +- 5.0"
    assert fidelity_report.passing_time(t, xr, 1.0) != fidelity_report.passing_time(t, xr, 1.0)    # never: nan
    # the pair's mean is 0.05 off in x (1 mm of 20); the twin (the reference's runs) is
    # within, at the same cost: the target is not met
    assert "Target on the means (within 0.03 of the reference's on both curves at 20x less CPU time " \
        "per run): not met; within 0.03: `twin` 1.0x." in lines
    # and run by run, at the same 4 mm, with its plot; the 0.05 s run is too short to be timed
    each = next(line for line in lines if line.startswith("Roll-off time of each run (x passes 4.00 mm"))
    assert each.endswith("ms: preset-seed2 60.0, preset 70.0, reference 70.0.")
    assert os.path.getsize(tmp_path / "rep" / "fidelity_rolloff.png") > 0


def test_a_job_that_failed_on_this_commit_is_not_retried(ladder, tmp_path, monkeypatch, capsys):
    # the runs are deterministic: a failure with an ERROR line on the same clean
    # commit would only fail again; killed, or on another or a modified commit, it is retried
    err = "ERROR: fix dem/guard: overlap 0.9 of the smaller radius"

    def rec(status="failed", **kw):
        return runner.Record(id="runs/preset", kind="release", status=status, path="", **kw)
    assert runner.failed_before(rec(error=err, git_commit="abc"), "abc")
    assert not runner.failed_before(rec(error=err, git_commit="abc"), "def")
    assert not runner.failed_before(rec(error=err, git_commit="abc-dirty"), "abc-dirty")
    assert not runner.failed_before(rec(error=err), "abc")    # recorded without its commit
    assert not runner.failed_before(rec(git_commit="abc",
                                        error="no ERROR line (killed, or crashed without a message)"), "abc")
    assert not runner.failed_before(rec(status="done", git_commit="abc"), "abc")
    assert not runner.failed_before(None, "abc")
    toml, out, *_ = ladder
    os.remove(out / "runs" / "preset" / "trajectory.dat")    # preset pending, and failed before
    monkeypatch.setattr(runner, "git_commit", lambda: "abc")
    monkeypatch.setenv("HELESHAW_LMP", "/bin/false")
    lad = fidelity.runner(fidelity.load(str(toml)), out.parent)
    lad.record("runs/preset", "failed", error=err)
    lad.write_manifest()
    assert fidelity.runner(fidelity.load(str(toml)), out.parent).execute() == 1
    said = capsys.readouterr().out
    assert f"runs/preset failed on this commit before ({err}): not retried" in said
    assert "start runs/preset" not in said
    assert fidelity.runner(fidelity.load(str(toml)), out.parent, retry=True).execute() == 1
    assert "start runs/preset" in capsys.readouterr().out


def test_a_bed_cut_off_goes_on_from_its_pour_restart_file(tmp_path):
    # with the real LAMMPS: a bed whose pour was cut off (a pour restart file
    # and the cut log in its .partial) is poured on from the file, not anew
    lmp = os.environ.get("HELESHAW_LMP", os.path.join(ROOT, "build", "bin", "lmp"))
    if not os.path.exists(lmp):
        pytest.skip("no built lmp")
    out = tmp_path / "out"
    work = out / "t" / "beds" / "b1.partial"
    work.mkdir(parents=True)
    r = subprocess.run([lmp, "-in", "in.pour", "-var", "scale", "tiny", "-var", "out", str(work),
                        "-var", "maxtime", "2e-4", "-log", "none", "-screen", "none"],
                       cwd=os.path.join(ROOT, "inputs"))
    assert r.returncode == 2    # stopped unsettled: pour.restart, as a periodic file would be
    os.rename(work / "pour.restart", work / "pour.restart.a")
    (work / "log.pour").write_text("Loop time of 3 on 1 procs for 10 steps with 5 atoms\n")
    toml = tmp_path / "l.toml"
    toml.write_text('name = "t"\nscale = "tiny"\nparallel = 1\n[beds.b1]\nseed = 1\n'
                    '[runs.reference]\nbed = "b1"\naxis = "reference"\nmaxtime = 0.002\n')
    r = ladder_cli(toml, out, timeout=600, env=dict(os.environ, HELESHAW_LMP=lmp))
    assert r.returncode == 0, r.stdout + r.stderr
    assert f"beds/b1: resuming the pour from {work}/pour.restart.a" in r.stdout
    bed = out / "t" / "beds" / "b1"
    assert (bed / "log.pour.cut-1").read_text().startswith("Loop time of 3")
    assert "Reading restart file" in (bed / "log.pour").read_text()
    assert runner.bed_valid(str(bed)) and runner.run_valid(str(out / "t" / "runs" / "reference"))
    # the manifest a sweep writes: both jobs done, with their wall time and provenance
    recs = {r["id"]: r for r in json.load(open(out / "t" / "manifest.json"))["runs"]}
    assert [recs[i]["status"] for i in ("beds/b1", "runs/reference")] == ["done", "done"]
    assert recs["beds/b1"]["wall_time_s"] > 0 and recs["runs/reference"]["lammps"] == "20250204"
    assert os.path.exists(recs["runs/reference"]["trajectory"])


def test_the_cost_of_a_late_roll_off_and_its_trend_in_E(ladder):
    toml, out, t, zr, xr = ladder
    # x = 0.2 (t - 0.05) on a 1 ms grid, delayed 3 ms: 0.6 mm low on the 98 rows from
    # 53 ms on, 0.2 and 0.4 mm on the two before; RMSE over the 151 rows, over 20 mm, per ms
    rmse = np.sqrt((98 * 0.0006 ** 2 + 0.0002 ** 2 + 0.0004 ** 2) / 151)
    assert fidelity_report.shift_cost(t, xr) == pytest.approx(rmse / 0.02 / 3.0, rel=1e-6)
    # roll-off 5 ms sooner per decade, exactly: slope -5, no error; one stiffness: no trend
    done = {n: fidelity_report.Curves(t, zr, xr, {"E": e}) for n, e in (("a", 1e7), ("b", 1e8), ("c", 1e9))}
    slope, se, icpt = fidelity_report.rolloff_trend(fidelity_report.stiffness(done), {"a": 80.0, "b": 75.0, "c": 70.0})
    assert slope == pytest.approx(-5.0) and se == pytest.approx(0.0, abs=1e-9) and icpt == pytest.approx(115.0)
    same = {n: 5e7 for n in "abc"}
    assert fidelity_report.rolloff_trend(same, {"a": 80.0, "b": 75.0, "c": 70.0}) is None


# --- one runner: the ladder and a sweep write one manifest schema -------------------

RECORD_KEYS = {"id", "kind", "status", "path", "wall_time_s", "git_commit", "lammps"}


def test_the_ladder_and_a_sweep_write_one_manifest(ladder, tmp_path):
    toml, out, *_ = ladder
    fidelity.runner(fidelity.load(str(toml)), out.parent).prepare()
    lad = json.load(open(out / "manifest.json"))
    sw_toml = tmp_path / "s.toml"
    sw_toml.write_text('name = "s"\nscale = "tiny"\nseeds = [1]\n[vary]\nmu = [0.5]\n')
    t = np.linspace(0.0, 0.15, 151)
    write_run(tmp_path / "out" / "s" / "mu0.5_seed1", t, t, t)
    sweep.runner(sweep.load_definition(str(sw_toml)), tmp_path / "out").prepare()
    sw = json.load(open(tmp_path / "out" / "s" / "manifest.json"))
    for m in (lad, sw):
        assert {"name", "definition", "git_commit", "lammps", "runs"} <= set(m)
        for r in m["runs"]:
            assert RECORD_KEYS <= set(r), r
    # every job of the ladder, beds and runs, each done; its releases' provenance from their headers
    assert [r["id"] for r in lad["runs"]] == ["beds/b1", "beds/b2", "runs/reference", "runs/preset",
                                              "runs/preset-seed2", "runs/short"]
    assert {r["status"] for r in lad["runs"]} == {"done"}
    rel = lad["runs"][2]
    assert rel["kind"] == "release" and rel["git_commit"] == "abc" and rel["lammps"] == "20250204"
    assert rel["trajectory"] == str(out / "runs" / "reference" / "trajectory.dat")
    assert [(r["id"], r["kind"], r["status"], r["params"], r["seed"]) for r in sw["runs"]] == \
        [("mu0.5_seed1", "release", "done", {"mu": 0.5}, 1)]


def test_a_corrupted_ladder_run_is_set_aside_and_its_partial_kept_to_resume(ladder):
    # the sweep's resume rules hold for the ladder: a finished run that no
    # longer reads as valid goes to NAME.bad-1; a partial run with a restart
    # file to go on from stays; one without is cleared
    toml, out, *_ = ladder
    (out / "runs" / "preset" / "trajectory.dat").write_text("# garbage\n")
    work = out / "runs" / "short.partial"
    work.mkdir()
    for f in ("release.restart.a", "release.restart.a.rigid"):
        (work / f).write_text("x")
    (out / "runs" / "preset-seed2.partial").mkdir()
    lad = fidelity.runner(fidelity.load(str(toml)), out.parent)
    waiting, beds, adopted, refused = lad.prepare()
    assert [j.id for j in waiting] == ["runs/preset"] and beds == [] and adopted == refused == []
    assert (out / "runs" / "preset.bad-1" / "trajectory.dat").exists()
    assert not (out / "runs" / "preset").exists()
    assert (work / "release.restart.a").exists()    # short is done, its partial left alone
    assert not (out / "runs" / "preset-seed2.partial").exists()    # done already: a stray partial goes


def test_the_committed_ladder_manifest_is_in_the_runners_schema():
    # results/fidelity/manifest.json: one record per job of sweeps/fidelity.toml that ran
    m = json.load(open(os.path.join(ROOT, "results", "fidelity", "manifest.json")))
    ids = set(runner.Runner("fidelity", os.path.join(ROOT, "results"), fidelity.jobs(
        fidelity.load(os.path.join(ROOT, "sweeps", "fidelity.toml"))), "", "sweeps.fidelity").jobs)
    assert m["name"] == "fidelity"
    recs = [runner.Record.from_json(r) for r in m["runs"]]
    assert {r.id for r in recs} <= ids and len(recs) > 40
    for r in recs:
        assert r.status in ("done", "failed") and r.kind == ("bed" if r.id.startswith("beds/") else "release")
        assert r.wall_time_s > 0 and r.git_commit and r.command
        assert (r.status == "failed") == (r.error is not None)
