#!/usr/bin/env python3
"""Batch sweeps of pour + release runs over mu, E, e and seeds.

usage:
  sweep.py run DEF.toml [--out DIR] [--parallel N] [--dry-run] [--only I]
  sweep.py slurm DEF.toml [--out DIR]      # write a Slurm job-array script

A definition (TOML) names the scale preset, the seeds, the ranks per run, how
many runs go at once, the bed policy and the parameter lists ([vary]); the
product of the [vary] lists and the seeds gives the runs.

Execution: a batch of separate `mpirun -np RANKS lmp` processes, PARALLEL at
a time, rather than LAMMPS's -partition mode: runs of a sweep take very
different times (a low-friction intruder sinks to the floor, a high-friction
one stops early), and with separate processes a finished run frees its cores
for the next one, a failed run fails alone, and an interrupted sweep resumes
run by run.

Resume: a run works in DIR/NAME/RUN.partial and is renamed to DIR/NAME/RUN
only once its outputs are complete and valid, so rerunning the command skips
finished runs and never overwrites a good result. A partial run goes on from
where it was cut off: its bed, if poured, is kept, and its release resumes
from the newer of its restart files (in.release writes one every restart_dt,
0.01 s; -var resume), the earlier log kept as log.release.cut-K; a pour cut
off goes on the same way from the newer of its restart files that LAMMPS reads
through (in.pour writes one every restart_every steps), its log kept as
log.pour.cut-K; a partial run with none of these is redone. Killing a sweep
loses at most restart_dt of each release in flight and restart_every steps of
each pour. A finished run whose outputs no longer read
as valid (corrupted) is moved aside to RUN.bad-N and redone. With --only I
(one task of a job array) only run I's files are touched.

Bed policy: "per_run" (default) pours a bed for every seed and parameter set
(friction changes the packing); "per_seed" pours one bed per seed with the
default parameters and the release switches them and relaxes the bed first
(cheaper; in.release's relax).

Manifest: DIR/NAME/manifest.json, rewritten after every run: for each run its
parameters, seed, status, wall time (of all its attempts, a cut one counted up to
its files' last change: RUN/attempts), paths, LAMMPS version and git commit, and
for a failed run the error line of its log. Tasks of a job array (--only) take
turns (a lock file) and each changes only its own run's record. Exit status 0 only if all runs
succeeded.
"""
import argparse
import fcntl
import itertools
import json
import os
import shutil
import subprocess
import sys
import time
import tomllib

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
sys.path.insert(0, os.path.join(ROOT, "analysis"))
import readers  # noqa: E402

# parameters a sweep may vary, with the range a value must lie in
PARAMETERS = {
    "mu": (0.0, 10.0), "E": (1e3, 1e13), "e": (0.01, 1.0), "nu": (-1.0, 0.5),
    "rho": (1e-3, 1e5), "N": (1, 1e8), "width": (0.08, 10.0), "gap": (0.053, 1.0),
}
SCALES = ("tiny", "quick", "small", "paper")
POLICIES = ("per_run", "per_seed")


class DefinitionError(ValueError):
    pass


def load_definition(path):
    try:
        with open(path, "rb") as f:
            d = tomllib.load(f)
    except (OSError, tomllib.TOMLDecodeError) as e:
        raise DefinitionError(f"{path}: {e}") from None
    name = d.get("name") or os.path.splitext(os.path.basename(path))[0]
    scale = d.get("scale", "quick")
    if scale not in SCALES:
        raise DefinitionError(f"{path}: scale must be one of {', '.join(SCALES)}, got {scale!r}")
    seeds = d.get("seeds")
    if not isinstance(seeds, list) or not seeds or not all(isinstance(s, int) and s > 0 for s in seeds):
        raise DefinitionError(f"{path}: seeds must be a non-empty list of positive integers")
    vary = d.get("vary")
    if not isinstance(vary, dict) or not vary:
        raise DefinitionError(f"{path}: [vary] must list at least one parameter")
    for key, values in vary.items():
        if key not in PARAMETERS:
            raise DefinitionError(f"{path}: unknown parameter {key!r} in [vary]; "
                                  f"allowed: {', '.join(PARAMETERS)}")
        if not isinstance(values, list) or not values:
            raise DefinitionError(f"{path}: [vary] {key} must be a non-empty list")
        lo, hi = PARAMETERS[key]
        for v in values:
            if not isinstance(v, (int, float)) or isinstance(v, bool) or not lo <= v <= hi:
                raise DefinitionError(f"{path}: [vary] {key} = {v!r} is not a number in [{lo:g}, {hi:g}]")
    tables = {}
    for t in ("fixed", "pour", "release"):
        tables[t] = d.get(t, {})
        if not isinstance(tables[t], dict):
            raise DefinitionError(f"{path}: [{t}] must be a table")
        for key, v in tables[t].items():
            if not isinstance(v, (int, float, str)) or isinstance(v, bool):
                raise DefinitionError(f"{path}: [{t}] {key} must be a number or string")
    ranks, parallel = d.get("ranks", 1), d.get("parallel", 1)
    for k, v in (("ranks", ranks), ("parallel", parallel)):
        if not isinstance(v, int) or v < 1:
            raise DefinitionError(f"{path}: {k} must be a positive integer, got {v!r}")
    policy = d.get("bed_policy", "per_run")
    if policy not in POLICIES:
        raise DefinitionError(f"{path}: bed_policy must be one of {', '.join(POLICIES)}, got {policy!r}")
    return {"name": name, "scale": scale, "seeds": seeds, "vary": vary, **tables,
            "ranks": ranks, "parallel": parallel, "bed_policy": policy, "path": os.path.abspath(path)}


def fmt(v):
    return f"{v:g}" if isinstance(v, float) else str(v)


def expand(defn):
    keys = list(defn["vary"])
    runs = []
    for combo in itertools.product(*(defn["vary"][k] for k in keys)):
        params = dict(zip(keys, combo))
        for seed in defn["seeds"]:
            rid = "_".join(f"{k}{fmt(v)}" for k, v in params.items()) + f"_seed{seed}"
            runs.append({"id": rid, "params": params, "seed": seed})
    return runs


def lmp_vars(d):
    out = []
    for k, v in d.items():
        out += ["-var", k, fmt(v)]
    return out


def git_commit():
    try:
        c = subprocess.run(["git", "-C", ROOT, "rev-parse", "--short=12", "HEAD"],
                           capture_output=True, text=True, check=True).stdout.strip()
        dirty = subprocess.run(["git", "-C", ROOT, "status", "--porcelain", "--untracked-files=no"],
                               capture_output=True, text=True).stdout.strip()
        return c + ("-dirty" if dirty else "")
    except (OSError, subprocess.CalledProcessError):
        return "unknown"


def run_valid(path):
    """A finished run: trajectory and summaries read as valid."""
    try:
        tr = readers.read_trajectory(os.path.join(path, "trajectory.dat"))
        rel = readers.read_summary(os.path.join(path, "release.summary"))
        if rel["kind"] != "RELEASE" or len(tr.data) < 2:
            return False
        return True
    except (OSError, ValueError, KeyError, StopIteration):
        return False


def bed_valid(path):
    try:
        bed = readers.read_summary(os.path.join(path, "bed.summary"))
        return bed["kind"] == "BED" and os.path.getsize(os.path.join(path, "bed.restart")) > 0
    except (OSError, ValueError, KeyError):
        return False


def resume_point(work):
    """The newer of a release's restart files in work (release.restart.a or .b)
    that is complete, or None. Complete: its .rigid, which fix rigid writes once
    the restart file is closed, is not older than it (a file cut off while being
    written is newer than its .rigid)."""
    best = None
    for s in ("a", "b"):
        f = os.path.join(work, f"release.restart.{s}")
        try:
            t = os.path.getmtime(f)
            if os.path.getmtime(f + ".rigid") >= t and (best is None or t > best[0]):
                best = (t, f)
        except OSError:
            pass
    return best[1] if best else None


def restart_readable(lmp, path):
    """LAMMPS reads the restart file at path through: a file cut off while being
    written stops read_restart ("Incomplete or corrupted LAMMPS restart file")."""
    try:
        return subprocess.run([lmp, "-log", "none", "-screen", "none"], input=f'read_restart "{path}"\n',
                              text=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                              timeout=600).returncode == 0
    except (OSError, subprocess.TimeoutExpired):
        return False


def pour_resume_point(work, lmp):
    """The newer of a pour's periodic restart files in work (pour.restart.a or
    .b, in.pour's restart_every) that LAMMPS reads through, else the older one
    if it does, or None. A pour has no .rigid file to date its restart files, so
    each is read by LAMMPS itself (about a second)."""
    files = [os.path.join(work, f"pour.restart.{s}") for s in ("a", "b")]
    files = sorted((f for f in files if os.path.exists(f)), key=os.path.getmtime, reverse=True)
    return next((f for f in files if restart_readable(lmp, f)), None)


def has_pour_restart(work):
    return any(os.path.exists(os.path.join(work, f"pour.restart.{s}")) for s in ("a", "b"))


def start_attempt(work):
    """Note in work/attempts that a run starts now, and return the wall time
    its earlier attempts there took (s). An attempt cut off has a start line
    and no end: it ended when its files last changed (the log is flushed at
    every thermo row), and that time is written as its end before this one
    starts."""
    path = os.path.join(work, "attempts")
    spent, start = 0.0, None
    try:
        with open(path) as f:
            for line in f:
                kind, _, v = line.partition(" ")
                if kind == "start":
                    start = float(v)
                elif kind == "end" and start is not None:
                    spent += float(v) - start
                    start = None
    except (OSError, ValueError):
        pass
    with open(path, "a") as f:
        if start is not None:    # the last attempt was cut off
            last = max((os.path.getmtime(os.path.join(work, x)) for x in os.listdir(work) if x != "attempts"),
                       default=start)
            spent += max(last - start, 0.0)
            f.write(f"end {last:.3f}\n")
        f.write(f"start {time.time():.3f}\n")
    return spent


def cut_pour_point(work, lmp):
    """A pour cut off in work: the restart file it goes on from
    (pour_resume_point), its cut log set aside as log.pour.cut-K; or None."""
    pour_from = pour_resume_point(work, lmp) if os.path.isdir(work) else None
    if pour_from:
        set_aside_cut_log(work, "log.pour", pour_from)
    return pour_from


def drop_pour_resume_files(work):
    for s in ("a", "b"):
        try:
            os.remove(os.path.join(work, f"pour.restart.{s}"))
        except OSError:
            pass


def set_aside_cut_log(work, name="log.release", resume=None):
    """Before a run resumes in work: its cut run's log NAME becomes NAME.cut-K
    (the next free K), so the resumed run's log does not overwrite it. resume:
    the restart file it goes on from (default: a release's, resume_point).
    Returns that file, or None (nothing to resume)."""
    if resume is None:
        resume = resume_point(work)
    log = os.path.join(work, name)
    if resume and os.path.exists(log):
        k = 1
        while os.path.exists(f"{log}.cut-{k}"):
            k += 1
        os.rename(log, f"{log}.cut-{k}")
    return resume


def drop_resume_files(done):
    """A finished run needs its periodic restart files no more (the last
    one, release.restart, stays: a larger maxtime goes on from it; so does
    bed.restart)."""
    for s in ("a", "b"):
        for f in (f"release.restart.{s}", f"release.restart.{s}.rigid", f"pour.restart.{s}"):
            try:
                os.remove(os.path.join(done, f))
            except OSError:
                pass


def last_error(log):
    try:
        with open(log, errors="replace") as f:
            errs = [l.strip() for l in f if l.startswith("ERROR")]
        return errs[-1] if errs else "no ERROR line (killed, or crashed without a message)"
    except OSError:
        return "no log"


class Sweep:
    def __init__(self, defn, out, parallel=None, lmp=None, mpirun=None):
        self.d = defn
        self.dir = os.path.join(os.path.abspath(out), defn["name"])
        self.parallel = parallel or defn["parallel"]
        # the project's lmp wrapper (HELESHAW_LMP, else build/bin/lmp of this checkout)
        self.lmp = lmp or os.environ.get("HELESHAW_LMP") or os.path.join(ROOT, "build", "bin", "lmp")
        self.mpirun = mpirun or os.environ.get("MPIRUN", "mpirun")
        self.runs = expand(defn)
        self.commit = git_commit()
        self.manifest_path = os.path.join(self.dir, "manifest.json")
        self.records = {}
        self.only = None    # --only I: the one run this process may touch

    # -- commands of one run ----------------------------------------------------
    def command(self, deck, extra, log):
        cmd = [self.lmp, "-in", deck, "-log", log, "-screen", "none"] + extra
        if self.d["ranks"] > 1:
            cmd = [self.mpirun, "-np", str(self.d["ranks"])] + cmd
        return cmd

    def pour_vars(self, seed, params, out):
        return {"scale": self.d["scale"], "seed": seed, **self.d["fixed"], **self.d["pour"], **params, "out": out}

    def script(self, run, work, pour_from=None):
        """One run as a shell command line: pour (per_run policy) then release.
        pour_from: a restart file of the run's cut pour to go on from."""
        steps = []
        if self.d["bed_policy"] == "per_seed":
            bed = os.path.join(self.dir, "beds", f"seed{run['seed']}")
        elif bed_valid(work):    # poured before the run was cut off
            bed = work
        else:
            bed = work
            pour = self.pour_vars(run["seed"], run["params"], work)
            if pour_from:
                pour["resume"] = pour_from
            steps.append(" ".join(map(sh, self.command("in.pour", lmp_vars(pour), os.path.join(work, "log.pour")))))
        rel = {"scale": self.d["scale"], **self.d["fixed"], **self.d["release"], **run["params"],
               "bed": bed, "out": work}
        resume = resume_point(work)
        if resume:    # a release cut off: on from its restart file
            rel["resume"] = resume
        steps.append(" ".join(map(sh, self.command("in.release", lmp_vars(rel), os.path.join(work, "log.release")))))
        return " && ".join(steps)

    # -- the manifest --------------------------------------------------------------
    def write_manifest(self):
        """Rewrite the manifest. One task of a job array (--only) holds the
        manifest's lock while it reads it back and writes it with only its own
        run's record changed: the other tasks' records are theirs."""
        os.makedirs(self.dir, exist_ok=True)
        with open(self.manifest_path + ".lock", "w") as lock:
            fcntl.flock(lock, fcntl.LOCK_EX)
            records = dict(self.records)
            if self.only is not None:
                mine = self.runs[self.only]["id"]
                for r in self.read_manifest().get("runs", []):
                    if r.get("id") in records and r["id"] != mine:
                        records[r["id"]] = r
            doc = {"name": self.d["name"], "definition": self.d["path"], "scale": self.d["scale"],
                   "bed_policy": self.d["bed_policy"], "ranks": self.d["ranks"], "git_commit": self.commit,
                   "lammps": "20250204", "updated": time.strftime("%Y-%m-%dT%H:%M:%S"),
                   "runs": [records[r["id"]] for r in self.runs]}
            tmp = f"{self.manifest_path}.tmp{os.getpid()}"
            with open(tmp, "w") as f:
                json.dump(doc, f, indent=1)
            os.replace(tmp, self.manifest_path)

    def read_manifest(self):
        try:
            with open(self.manifest_path) as f:
                return json.load(f)
        except (OSError, ValueError):
            return {}

    def record(self, run, status, wall=None, error=None):
        path = os.path.join(self.dir, run["id"])
        rec = {"id": run["id"], "params": run["params"], "seed": run["seed"], "status": status,
               "wall_time_s": wall, "path": path, "git_commit": self.commit, "lammps": None}
        if status == "done":
            tr = readers.read_trajectory(os.path.join(path, "trajectory.dat"))
            rec["git_commit"] = tr.meta.get("commit", self.commit)
            rec["lammps"] = tr.meta.get("lammps")
            rec["trajectory"] = os.path.join(path, "trajectory.dat")
        if error:
            rec["error"] = error
        self.records[run["id"]] = rec

    # -- run the sweep -----------------------------------------------------------
    def prepare(self, only=None):
        """Status of every run; partial runs without a bed or restart file to go
        on from, and corrupted ones, cleared for a redo (only run `only`'s, if given)."""
        os.makedirs(self.dir, exist_ok=True)
        self.only = only
        try:
            old = {r["id"]: r for r in self.read_manifest().get("runs", [])}
        except (TypeError, KeyError):
            old = {}
        todo = []
        for k, run in enumerate(self.runs):
            path = os.path.join(self.dir, run["id"])
            if only is not None and k != only:    # another task's: not ours to touch
                self.record(run, "done" if run_valid(path) else "pending")
                continue
            partial = path + ".partial"
            if not (resume_point(partial) or (self.d["bed_policy"] == "per_run"
                                              and (bed_valid(partial) or has_pour_restart(partial)))):
                shutil.rmtree(partial, ignore_errors=True)
            if os.path.isdir(path) and run_valid(path):
                self.record(run, "done", wall=old.get(run["id"], {}).get("wall_time_s"))
                continue
            if os.path.isdir(path):    # finished once, now corrupted: keep it aside, redo
                k = 1
                while os.path.exists(f"{path}.bad-{k}"):
                    k += 1
                os.rename(path, f"{path}.bad-{k}")
            self.record(run, "pending")
            todo.append(run)
        beds = os.path.join(self.dir, "beds")
        if os.path.isdir(beds) and only is None:
            for b in os.listdir(beds):    # a cut pour with a restart file goes on (pour_beds)
                if b.endswith(".partial") and not has_pour_restart(os.path.join(beds, b)):
                    shutil.rmtree(os.path.join(beds, b), ignore_errors=True)
        self.write_manifest()
        return todo

    def dry_run(self):
        todo = self.prepare()
        print(f"sweep {self.d['name']}: {len(self.runs)} runs, {len(self.runs) - len(todo)} done, "
              f"{len(todo)} to run, {self.parallel} at a time, {self.d['ranks']} rank(s) each")
        for run in todo:
            work = os.path.join(self.dir, run["id"]) + ".partial"
            pour_from = pour_resume_point(work, self.lmp) \
                if self.d["bed_policy"] == "per_run" and has_pour_restart(work) and not bed_valid(work) else None
            print(f"  {run['id']}: {self.script(run, work, pour_from)}")
        return 0

    def execute(self, only=None):
        todo = self.prepare(only)
        if only is not None:
            todo = [r for r in todo if r is self.runs[only]]
        if self.d["bed_policy"] == "per_seed":
            self.pour_beds(todo)
        running, done, failed, t0 = {}, 0, 0, time.time()
        durations = []
        queue = list(todo)
        while queue or running:
            while queue and len(running) < self.parallel:
                run = queue.pop(0)
                work = os.path.join(self.dir, run["id"]) + ".partial"
                os.makedirs(work, exist_ok=True)
                pour_from = self.resume_pour(run["id"], work) \
                    if self.d["bed_policy"] == "per_run" and not bed_valid(work) else None
                resume = set_aside_cut_log(work)
                if resume:
                    print(f"[{self.d['name']}] {run['id']}: resuming from {resume}", flush=True)
                earlier = start_attempt(work)
                proc = subprocess.Popen(["bash", "-c", self.script(run, work, pour_from)],
                                        cwd=os.path.join(ROOT, "inputs"),
                                        stdout=subprocess.DEVNULL, stderr=open(os.path.join(work, "stderr"), "w"))
                running[proc] = (run, work, time.time() - earlier)
                self.record(run, "running")
                self.write_manifest()
            time.sleep(0.5)
            for proc in [p for p in running if p.poll() is not None]:
                run, work, start = running.pop(proc)
                with open(os.path.join(work, "attempts"), "a") as f:
                    f.write(f"end {time.time():.3f}\n")
                wall = time.time() - start
                final = os.path.join(self.dir, run["id"])
                if proc.returncode == 0 and run_valid(work):
                    os.rename(work, final)
                    drop_resume_files(final)
                    self.record(run, "done", wall=wall)
                    done += 1
                    durations.append(wall)
                else:
                    log = os.path.join(work, "log.release")
                    if not os.path.exists(log):
                        log = os.path.join(work, "log.pour")
                    self.record(run, "failed", wall=wall, error=last_error(log))
                    failed += 1
                self.write_manifest()
                left = len(queue) + len(running)
                eta = (sum(durations) / len(durations)) * left / self.parallel if durations else float("nan")
                print(f"[{self.d['name']}] {done} done, {len(running)} running, {failed} failed, "
                      f"{len(queue)} queued; about {eta / 60:.1f} min left "
                      f"({time.time() - t0:.0f} s so far): {run['id']} {self.records[run['id']]['status']}",
                      flush=True)
        bad = [r for r in self.records.values() if r["status"] != "done"]
        if only is not None:
            bad = [self.records[self.runs[only]["id"]]] if self.records[self.runs[only]["id"]]["status"] != "done" else []
        for r in bad:
            print(f"  not done: {r['id']}: {r.get('error', r['status'])}")
        return 0 if not bad else 1

    def resume_pour(self, what, work):
        """A pour cut off in work: the restart file to go on from, its log set
        aside as log.pour.cut-K; or None, its unreadable restart files removed
        (the pour starts over)."""
        pour_from = cut_pour_point(work, self.lmp)
        if pour_from:
            print(f"[{self.d['name']}] {what}: resuming the pour from {pour_from}", flush=True)
        else:
            drop_pour_resume_files(work)
        return pour_from

    def pour_beds(self, todo):
        """per_seed: one bed per seed, poured before the releases that share it."""
        seeds = sorted({r["seed"] for r in todo})
        for s in seeds:
            bed = os.path.join(self.dir, "beds", f"seed{s}")
            if bed_valid(bed):
                continue
            partial = bed + ".partial"
            os.makedirs(partial, exist_ok=True)
            pour = self.pour_vars(s, {}, partial)
            pour_from = self.resume_pour(f"bed for seed {s}", partial)
            if pour_from:
                pour["resume"] = pour_from
            rc = subprocess.run(self.command("in.pour", lmp_vars(pour), os.path.join(partial, "log.pour")),
                                cwd=os.path.join(ROOT, "inputs"), stdout=subprocess.DEVNULL).returncode
            if rc == 0 and bed_valid(partial):
                drop_pour_resume_files(partial)
                shutil.rmtree(bed, ignore_errors=True)
                os.rename(partial, bed)
            else:
                print(f"[{self.d['name']}] bed for seed {s} failed: {last_error(os.path.join(partial, 'log.pour'))}")

    def slurm(self):
        self.prepare()
        script = os.path.join(self.dir, "slurm_array.sh")
        n = len(self.runs)
        with open(script, "w") as f:
            f.write(f"""#!/bin/bash
# Slurm job array for sweep {self.d['name']} ({n} runs), from {self.d['path']}.
# Each task runs one run through the same command, outputs and resume rules:
#   sbatch {script}
#SBATCH --job-name={self.d['name']}
#SBATCH --array=0-{n - 1}
#SBATCH --ntasks={self.d['ranks']}
#SBATCH --output={self.dir}/slurm-%A_%a.out
set -euo pipefail
. {ROOT}/build/env.sh
export MPIRUN="srun"
exec "$HELESHAW_PYTHON" {os.path.abspath(__file__)} run {self.d['path']} --out {os.path.dirname(self.dir)} --only "$SLURM_ARRAY_TASK_ID"
""")
        os.chmod(script, 0o755)
        print(f"wrote {script}: sbatch it to run the {n} runs as a job array")
        return 0


def sh(word):
    return "'" + word.replace("'", "'\\''") + "'"


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("action", choices=("run", "slurm"))
    ap.add_argument("definition")
    ap.add_argument("--out", default=os.path.join(ROOT, "sweep-results"))
    ap.add_argument("--parallel", type=int, default=None, help="runs at once (default: the definition's)")
    ap.add_argument("--dry-run", action="store_true", help="show the runs and their commands, run nothing")
    ap.add_argument("--only", type=int, default=None, help="run only run number I (0-based; job arrays)")
    args = ap.parse_args(argv)
    try:
        defn = load_definition(args.definition)
    except DefinitionError as e:
        print(f"sweep: bad definition: {e}", file=sys.stderr)
        return 2
    sweep = Sweep(defn, args.out, parallel=args.parallel)
    if args.only is not None and not 0 <= args.only < len(sweep.runs):
        print(f"sweep: --only must be in 0..{len(sweep.runs) - 1}", file=sys.stderr)
        return 2
    if args.action == "slurm":
        return sweep.slurm()
    return sweep.dry_run() if args.dry_run else sweep.execute(args.only)


if __name__ == "__main__":
    sys.exit(main())
