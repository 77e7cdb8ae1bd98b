#!/usr/bin/env python3
"""Run the fidelity ladder: named beds and releases, each release on a named bed.

usage:
  fidelity.py run LADDER.toml [--out DIR] [--parallel N] [--dry-run] [--retry]

LADDER.toml (sweeps/fidelity.toml) holds `scale`, `parallel`, `other_references`
(runs every run is also compared with), [ensembles] (name = [runs]: one
setting on several beds, compared by their means), a [release] table
of variables common to every release, [beds.NAME] tables of in.pour variables
and [runs.NAME] tables naming their `bed`, their `axis` (reference, E, safety,
bed, width, count (grains in the same cell), body, scatter, roundoff: the same
run on another commit, check: a rung repeated on another bed), an
optional `label` and `against` (the run it is compared with; default
"reference") and in.release variables.

Each job is one 1-rank `lmp` process, PARALLEL at a time, in the file's order
of runs (put the longest first): a release starts once its bed exists, and a
bed starts when the first run still waiting for it comes up in that order. Resume as in sweep.py: a job works in
DIR/beds/NAME.partial or DIR/runs/NAME.partial and is renamed once its outputs
read as valid; rerunning skips finished jobs, resumes a partial release from
its newer restart file (the cut run's log kept as log.release.cut-K), a
partial bed from the newer of its pour restart files that LAMMPS reads through
(log.pour.cut-K), and redoes other partial jobs. Failed
jobs are reported with their log's error line and do not stop the others; a
job that failed with an ERROR line on the same commit is not retried (it
would fail again: the runs are deterministic) unless --retry is given.
DIR/manifest.json records every job's variables, status, wall time, LAMMPS
version and git commit. A job still running under an earlier invocation
(the pid in its .partial/owner is alive) is waited for, not restarted.
"""
import argparse
import json
import os
import shutil
import subprocess
import sys
import time
import tomllib

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
sys.path.insert(0, HERE)
from sweep import (bed_valid, cut_pour_point, drop_resume_files, git_commit, last_error,  # noqa: E402
                   lmp_vars, resume_point, run_valid, set_aside_cut_log)

META = ("bed", "axis", "label", "against")
# check: a run that repeats a rung on another bed (in the table, not in the
# error-against-cost plot, since its error is not a setting's)
AXES = ("reference", "E", "safety", "bed", "width", "count", "body", "scatter", "roundoff", "check")


def other_references(d, where=""):
    """The ladder's `other_references`: names of runs (a list, or one name), checked."""
    others = d.get("other_references", [])
    others = [others] if isinstance(others, str) else list(others)
    for o in others:
        if o not in d["runs"]:
            raise ValueError(f"{where}other_references: '{o}' is not a run")
    return others


def ensembles(d, where=""):
    """The ladder's `ensembles`: name -> list of runs (one setting on several
    beds), checked; the one named "reference" is what the others are measured against."""
    ens = d.get("ensembles", {})
    if not isinstance(ens, dict):
        raise ValueError(f"{where}ensembles must be a table of name = [runs]")
    for name, members in ens.items():
        if not isinstance(members, list) or len(members) < 2:
            raise ValueError(f"{where}ensembles.{name} must list two runs or more")
        for m in members:
            if m not in d["runs"]:
                raise ValueError(f"{where}ensembles.{name}: {m!r} is not a run")
    if ens and "reference" not in ens:
        raise ValueError(f"{where}ensembles needs one named reference, to measure the others against")
    return ens


def load(path):
    with open(path, "rb") as f:
        d = tomllib.load(f)
    for key in ("name", "scale", "beds", "runs"):
        if key not in d:
            raise ValueError(f"{path}: missing '{key}'")
    if "reference" not in d["runs"]:
        raise ValueError(f"{path}: no [runs.reference]")
    for name, r in d["runs"].items():
        if r.get("bed") not in d["beds"]:
            raise ValueError(f"{path}: run {name}: bed '{r.get('bed')}' is not one of [beds]")
        if r.get("axis") not in AXES:
            raise ValueError(f"{path}: run {name}: axis must be one of {', '.join(AXES)}")
        if r.get("against", "reference") not in d["runs"]:
            raise ValueError(f"{path}: run {name}: against '{r['against']}' is not a run")
    other_references(d, f"{path}: ")
    ensembles(d, f"{path}: ")
    d.setdefault("parallel", 2)
    d.setdefault("release", {})
    d["path"] = os.path.abspath(path)
    return d


def owner(work):
    """pid of the live lmp that works in directory `work`, or None."""
    try:
        with open(os.path.join(work, "owner")) as f:
            pid = int(f.read().split()[0])
        os.kill(pid, 0)
        if zombie(pid):
            return None
        return pid
    except (OSError, ValueError, IndexError):
        return None


def zombie(pid):
    """An exited process not yet reaped by its parent (it still answers kill 0)."""
    try:
        with open(f"/proc/{pid}/stat") as f:
            return f.read().rsplit(")", 1)[1].split()[0] == "Z"
    except (OSError, IndexError):
        return False


class Adopted:
    """A job started by an earlier invocation, polled like a Popen."""

    def __init__(self, pid):
        self.pid, self.returncode = pid, None

    def poll(self):
        try:
            os.kill(self.pid, 0)
            if zombie(self.pid):
                raise OSError
            return None
        except OSError:
            self.returncode = 0    # unknown: its outputs decide
            return 0


def failed_before(job, commit):
    """The manifest's job failed with its log's ERROR line on this commit (a
    clean one): it would fail again, the runs being deterministic. A job
    killed, or failed on another or a modified commit, is tried again."""
    return (job.get("status") == "failed" and str(job.get("error", "")).startswith("ERROR")
            and job.get("commit") == commit and not commit.endswith("-dirty") and commit != "unknown")


class Ladder:
    def __init__(self, d, out, parallel=None, retry=False):
        self.d, self.dir = d, os.path.abspath(out)
        self.parallel = parallel or d["parallel"]
        self.retry = retry
        self.lmp = os.environ.get("LMP", "lmp")
        self.manifest = {"ladder": d["name"], "definition": d["path"], "git_commit": git_commit(), "jobs": {}}
        try:    # the jobs of earlier invocations stay on record
            with open(os.path.join(self.dir, "manifest.json")) as f:
                self.manifest["jobs"] = json.load(f)["jobs"]
        except (OSError, ValueError, KeyError):
            pass

    def bed_dir(self, name):
        return os.path.join(self.dir, "beds", name)

    def run_dir(self, name):
        return os.path.join(self.dir, "runs", name)

    def bed_command(self, name, work, pour_from=None):
        v = {"scale": self.d["scale"], **self.d["beds"][name], "out": work}
        if pour_from:    # a pour cut off: on from its restart file
            v["resume"] = pour_from
        return [self.lmp, "-in", "in.pour", "-log", os.path.join(work, "log.pour"), "-screen", "none"] + lmp_vars(v)

    def run_command(self, name, work):
        r = self.d["runs"][name]
        v = {"scale": self.d["scale"], **self.d["release"], **{k: x for k, x in r.items() if k not in META},
             "bed": self.bed_dir(r["bed"]), "out": work}
        resume = resume_point(work)
        if resume:    # a release cut off: on from its restart file
            v["resume"] = resume
        return [self.lmp, "-in", "in.release", "-log", os.path.join(work, "log.release"), "-screen", "none"] + lmp_vars(v)

    def record(self, key, **kw):
        job = self.manifest["jobs"].setdefault(key, {})
        if kw.get("status") == "done":
            job.pop("error", None)    # a rerun that succeeded: the earlier failure is history
        job.update(kw)
        tmp = os.path.join(self.dir, "manifest.json.tmp")
        with open(tmp, "w") as f:
            json.dump(self.manifest, f, indent=1)
        os.replace(tmp, os.path.join(self.dir, "manifest.json"))

    def pending(self):
        beds = [b for b in self.d["beds"] if not bed_valid(self.bed_dir(b))]
        runs = [r for r in self.d["runs"] if not run_valid(self.run_dir(r))]
        return beds, runs

    def next_job(self, runs, beds, busy_beds):
        """The job to start next, ("run", name) or ("bed", name), or None.

        Runs in the file's order: the first whose bed exists starts, unless a
        run listed before it waits for a bed that nobody is pouring yet, which
        then starts first (a long run listed first gets its bed first)."""
        for r in runs:
            bed = self.d["runs"][r]["bed"]
            if bed_valid(self.bed_dir(bed)):
                return ("run", r)
            if bed in beds and bed not in busy_beds:
                return ("bed", bed)
        return None

    def dry_run(self):
        beds, runs = self.pending()
        for b in beds:
            print("bed", b, " ".join(self.bed_command(b, self.bed_dir(b))))
        for r in runs:
            print("run", r, " ".join(self.run_command(r, self.run_dir(r))))
        return 0

    def execute(self):
        os.makedirs(os.path.join(self.dir, "beds"), exist_ok=True)
        os.makedirs(os.path.join(self.dir, "runs"), exist_ok=True)
        beds, runs = self.pending()
        needed = {self.d["runs"][r]["bed"] for r in runs}
        beds = [b for b in beds if b in needed]
        running, failed, t0 = {}, [], time.time()
        env = dict(os.environ, HELESHAW_COMMIT=git_commit())
        for kind, names in (("bed", beds), ("run", runs)):
            for name in list(names):
                job = self.manifest["jobs"].get(f"{kind}/{name}", {})
                if not self.retry and failed_before(job, env["HELESHAW_COMMIT"]):
                    names.remove(name)
                    failed.append(name)
                    print(f"[fidelity] {kind} {name} failed on this commit before ({job['error']}): "
                          "not retried (--retry runs it again)", flush=True)
        # jobs still running under an earlier invocation (their .partial holds
        # the live lmp's pid): adopted, waited for, not restarted
        for kind, names, path in (("bed", beds, self.bed_dir), ("run", runs, self.run_dir)):
            for name in list(names):
                pid = owner(path(name) + ".partial")
                if pid:
                    names.remove(name)
                    running[Adopted(pid)] = (kind, name)
                    self.manifest["jobs"].setdefault(f"{kind}/{name}", {}).setdefault("start", time.time())
                    print(f"[fidelity] {kind} {name} still running (pid {pid}): waiting for it", flush=True)
        while beds or runs or running:
            busy_beds = {k for (kind, k) in running.values() if kind == "bed"}
            while len(running) < self.parallel:
                job = self.next_job(runs, beds, busy_beds)
                if job is None:
                    break
                kind, name = job
                if kind == "run":
                    runs.remove(name)
                    final, cmd = self.run_dir(name), self.run_command
                else:
                    beds.remove(name)
                    busy_beds.add(name)
                    final, cmd = self.bed_dir(name), self.bed_command
                work = final + ".partial"
                if kind == "run":
                    resume = set_aside_cut_log(work)
                    command = cmd(name, work)
                else:
                    resume = cut_pour_point(work, self.lmp)
                    command = cmd(name, work, resume)
                if resume:
                    print(f"[fidelity] {kind} {name}: resuming from {resume}", flush=True)
                else:
                    shutil.rmtree(work, ignore_errors=True)
                    os.makedirs(work)
                proc = subprocess.Popen(command, cwd=os.path.join(ROOT, "inputs"), env=env,
                                        stdout=subprocess.DEVNULL, stderr=open(os.path.join(work, "stderr"), "w"))
                with open(os.path.join(work, "owner"), "w") as f:
                    f.write(f"{proc.pid}\n")
                running[proc] = (kind, name)
                self.record(f"{kind}/{name}", status="running", command=command, start=time.time(),
                            commit=env["HELESHAW_COMMIT"])
                print(f"[fidelity] start {kind} {name}", flush=True)
            if not running:  # runs left whose beds failed
                for r in runs:
                    failed.append(r)
                    self.record(f"run/{r}", status="failed", error="its bed failed")
                break
            time.sleep(1.0)
            for proc in [p for p in running if p.poll() is not None]:
                kind, name = running.pop(proc)
                final = self.bed_dir(name) if kind == "bed" else self.run_dir(name)
                work = final + ".partial"
                ok = proc.returncode == 0 and (bed_valid(work) if kind == "bed" else run_valid(work))
                wall = time.time() - self.manifest["jobs"][f"{kind}/{name}"]["start"]
                if ok:
                    shutil.rmtree(final, ignore_errors=True)
                    os.rename(work, final)
                    drop_resume_files(final)
                    self.record(f"{kind}/{name}", status="done", wall_s=wall)
                else:
                    err = last_error(os.path.join(work, "log.pour" if kind == "bed" else "log.release"))
                    failed.append(name)
                    self.record(f"{kind}/{name}", status="failed", wall_s=wall, error=err)
                    if kind == "bed":  # its releases cannot run
                        for r in [r for r in runs if self.d["runs"][r]["bed"] == name]:
                            runs.remove(r)
                            failed.append(r)
                            self.record(f"run/{r}", status="failed", error=f"bed {name} failed")
                print(f"[fidelity] {kind} {name} {'done' if ok else 'FAILED'} in {wall:.0f} s "
                      f"({time.time() - t0:.0f} s so far; {len(beds)} beds, {len(runs)} runs queued)", flush=True)
        for f in failed:
            print(f"  not done: {f}")
        return 1 if failed else 0


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("action", choices=("run",))
    ap.add_argument("definition")
    ap.add_argument("--out", default=os.path.join(ROOT, "results", "fidelity"))
    ap.add_argument("--parallel", type=int, default=None)
    ap.add_argument("--dry-run", action="store_true")
    ap.add_argument("--retry", action="store_true", help="run again jobs that failed on this commit")
    a = ap.parse_args(argv)
    try:
        d = load(a.definition)
    except (OSError, ValueError, tomllib.TOMLDecodeError) as e:
        print(f"fidelity: bad definition: {e}", file=sys.stderr)
        return 2
    lad = Ladder(d, a.out, a.parallel, a.retry)
    return lad.dry_run() if a.dry_run else lad.execute()


if __name__ == "__main__":
    sys.exit(main())
