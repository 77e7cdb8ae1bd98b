"""The job runner the sweeps and the fidelity ladder share.

A front-end (sweeps.sweep, sweeps.fidelity) turns its definition into a list
of jobs and a Runner runs them; the runner alone holds the scheduling, the
manifest, its lock, the resume rules, the lookup of `lmp`, the provenance and
the Slurm script.

Jobs. A job is a directory under the runner's (OUT/NAME/ID, the ID being that
path: `mu0.5_seed1`, `beds/seed1`, `runs/reference`) and one or two deck runs
in it: a bed job pours (in.pour); a release job releases (in.release) on
another job's bed (`bed`, the ID of a bed job) or pours its own bed first in
its own directory. Each job is one `mpirun -np RANKS lmp` process chain (one
`lmp` without mpirun at one rank), PARALLEL at a time, rather than LAMMPS's
-partition mode: jobs take very different times (a low-friction intruder
sinks to the floor, a high-friction one stops early), and with separate
processes a finished job frees its cores for the next one, a failed job fails
alone, and an interrupted batch resumes job by job.

Order: release jobs in the order given (put the longest first); the first
whose bed exists starts, unless one listed before it waits for a bed nobody
pours yet, which then starts first (a long run listed first gets its bed
first). Beds no waiting release needs are not poured.

Resume: a job works in ID.partial and is renamed to ID only once its outputs
read as valid, so rerunning skips finished jobs and never overwrites a good
result. A partial job goes on from where it was cut off: a release from the
newer of its complete restart files (in.release writes one every restart_dt;
-var resume), the cut log kept as log.release.cut-K; a pour from the newer of
its restart files that LAMMPS reads through (in.pour's restart_every), its
log kept as log.pour.cut-K; a release job whose own bed was poured before the
cut keeps it. A partial job with none of these is redone. A finished job
whose outputs no longer read as valid is moved aside to ID.bad-K and redone.
A job still running under an earlier invocation (the pid in ID.partial/owner
is alive) is waited for, not started again. A job that failed with its log's
ERROR line on the same clean commit is not retried (the runs are
deterministic: it would fail again) unless `retry` is set.

Manifest: OUT/NAME/manifest.json, rewritten after every change: the batch's
name, definition, git commit and the front-end's fields, and `runs`, one
record a job (`Record`): id, kind, status, wall time (of all its attempts, a
cut one counted up to its files' last change: ID/attempts), path, command,
git commit and LAMMPS version (of its trajectory's header, once done), the
front-end's fields (params, seed, ...) and, for a failed job, the error line
of its log. Tasks of a job array (`only`) take turns through a lock file and
each changes only its own jobs' records.
"""
import dataclasses
import fcntl
import json
import os
import shutil
import subprocess
import sys
import time
from dataclasses import dataclass, field

from analysis import readers

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
LAMMPS_VERSION = "20250204"


class DefinitionError(ValueError):
    pass


@dataclass
class Job:
    """One job: `pour` (in.pour variables) makes a bed in the job's directory;
    `release` (in.release variables) releases on it, or on job `bed`'s."""
    id: str
    pour: dict | None = None
    release: dict | None = None
    bed: str | None = None
    fields: dict = field(default_factory=dict)    # recorded as they are (params, seed, ...)

    @property
    def kind(self):
        return "bed" if self.release is None else "release"


@dataclass
class Record:
    """A job's entry in the manifest."""
    id: str
    kind: str
    status: str    # pending, running, done, failed
    path: str
    wall_time_s: float | None = None
    git_commit: str | None = None
    lammps: str | None = None
    command: str | None = None
    trajectory: str | None = None
    error: str | None = None
    fields: dict = field(default_factory=dict)

    def to_json(self):
        d = {k: v for k, v in dataclasses.asdict(self).items()
             if k != "fields" and not (v is None and k in ("command", "trajectory", "error"))}
        return {**d, **self.fields}

    @classmethod
    def from_json(cls, d):
        names = {f.name for f in dataclasses.fields(cls)} - {"fields"}
        return cls(**{k: d.get(k) for k in names},
                   fields={k: v for k, v in d.items() if k not in names})


# -- what lies on disk ------------------------------------------------------------

def find_lmp():
    """The project's lmp wrapper: HELESHAW_LMP, else build/bin/lmp of this
    checkout, else `lmp` on PATH (after `. build/env.sh`)."""
    own = os.path.join(ROOT, "build", "bin", "lmp")
    return os.environ.get("HELESHAW_LMP") or (own if os.path.exists(own) else "lmp")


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
    """A finished release: trajectory and summary read as valid."""
    try:
        tr = readers.read_trajectory(os.path.join(path, "trajectory.dat"))
        rel = readers.read_summary(os.path.join(path, "release.summary"))
        return rel["kind"] == "RELEASE" and len(tr.data) >= 2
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


def set_aside_cut_log(work, name, resume):
    """Before a job resumes from `resume` in work: its cut run's log NAME
    becomes NAME.cut-K (the next free K), so the resumed run's log does not
    overwrite it."""
    log = os.path.join(work, name)
    if resume and os.path.exists(log):
        k = 1
        while os.path.exists(f"{log}.cut-{k}"):
            k += 1
        os.rename(log, f"{log}.cut-{k}")


def drop_files(work, names):
    for n in names:
        try:
            os.remove(os.path.join(work, n))
        except OSError:
            pass


def drop_resume_files(done):
    """A finished job needs its periodic restart files no more (the last
    one, release.restart, stays: a larger maxtime goes on from it; so does
    bed.restart)."""
    drop_files(done, [f for s in ("a", "b")
                      for f in (f"release.restart.{s}", f"release.restart.{s}.rigid", f"pour.restart.{s}")])


def set_aside_bad(path):
    """A finished job's directory whose outputs read as invalid: kept as path.bad-K."""
    k = 1
    while os.path.exists(f"{path}.bad-{k}"):
        k += 1
    os.rename(path, f"{path}.bad-{k}")


def attempts(work):
    """Wall time (s) the closed attempts in work/attempts took, and the start
    of an attempt with no end (cut off, or still running), or None."""
    spent, start = 0.0, None
    try:
        with open(os.path.join(work, "attempts")) as f:
            for line in f:
                kind, _, v = line.partition(" ")
                if kind == "start":
                    start = float(v)
                elif kind == "end" and start is not None:
                    spent += float(v) - start
                    start = None
    except (OSError, ValueError):
        pass
    return spent, start


def start_attempt(work):
    """Note in work/attempts that a job starts now, and return the wall time
    its earlier attempts there took (s). An attempt cut off has a start line
    and no end: it ended when its files last changed (the log is flushed at
    every thermo row), and that time is written as its end before this one
    starts."""
    spent, start = attempts(work)
    with open(os.path.join(work, "attempts"), "a") as f:
        if start is not None:
            last = max((os.path.getmtime(os.path.join(work, x)) for x in os.listdir(work) if x != "attempts"),
                       default=start)
            spent += max(last - start, 0.0)
            f.write(f"end {last:.3f}\n")
        f.write(f"start {time.time():.3f}\n")
    return spent


def end_attempt(work):
    """Note the end of the open attempt in work; return all attempts' wall time (s)."""
    spent, start = attempts(work)
    now = time.time()
    with open(os.path.join(work, "attempts"), "a") as f:
        f.write(f"end {now:.3f}\n")
    return spent + (now - start if start is not None else 0.0)


def last_error(log):
    try:
        err = readers.last_error(log)
    except OSError:
        return "no log"
    return err or "no ERROR line (killed, or crashed without a message)"


def owner(work):
    """pid of the live process that works in directory `work`, or None."""
    try:
        with open(os.path.join(work, "owner")) as f:
            pid = int(f.read().split()[0])
    except (OSError, ValueError, IndexError):
        return None
    return pid if alive(pid) else None


def alive(pid):
    try:
        os.kill(pid, 0)
    except OSError:
        return False
    return not zombie(pid)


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
        if self.returncode is None and alive(self.pid):
            return None
        self.returncode = 0    # unknown: its outputs decide
        return 0


def failed_before(rec, commit):
    """The job's record says it failed with its log's ERROR line on this commit
    (a clean one): it would fail again, the runs being deterministic. A job
    killed, or failed on another or a modified commit, is tried again."""
    return (rec is not None and rec.status == "failed" and str(rec.error or "").startswith("ERROR")
            and rec.git_commit == commit and not commit.endswith("-dirty") and commit != "unknown")


def next_job(waiting, beds, busy, bed_done):
    """The job to start next from `waiting` (release jobs, in order) and
    `beds` (ids of bed jobs not poured), or None. busy: ids of the beds being
    poured; bed_done(id): that bed exists. The first release whose bed exists
    (or that pours its own) starts, unless one listed before it waits for a
    bed that nobody pours yet, which starts first."""
    for job in waiting:
        if job.bed is None or bed_done(job.bed):
            return job
        if job.bed in beds and job.bed not in busy:
            return job.bed
    return None


def vars_of(d):
    out = []
    for k, v in d.items():
        out += ["-var", k, f"{v:g}" if isinstance(v, float) else str(v)]
    return out


def sh(word):
    return "'" + word.replace("'", "'\\''") + "'"


class Runner:
    """Runs `jobs` in OUT/NAME. header: the front-end's fields of the manifest
    (scale, bed_policy, ...). module: the front-end (`sweeps.sweep`), for the
    Slurm script's command."""

    def __init__(self, name, out, jobs, definition, module, header=None, ranks=1, parallel=1,
                 retry=False, lmp=None, mpirun=None):
        self.name, self.out = name, os.path.abspath(out)
        self.dir = os.path.join(self.out, name)
        self.jobs = {j.id: j for j in jobs}
        self.definition, self.module, self.header = definition, module, header or {}
        self.ranks, self.parallel, self.retry = ranks, parallel, retry
        self.lmp = lmp or find_lmp()
        self.mpirun = mpirun or os.environ.get("MPIRUN", "mpirun")
        self.commit = git_commit()
        self.manifest_path = os.path.join(self.dir, "manifest.json")
        self.records = {}
        self.mine = set(self.jobs)    # the jobs this process may touch (all, or a task's)

    def releases(self):
        return [j for j in self.jobs.values() if j.kind == "release"]

    def path(self, job_id):
        return os.path.join(self.dir, job_id)

    def valid(self, job_id, where=None):
        p = where or self.path(job_id)
        return bed_valid(p) if self.jobs[job_id].kind == "bed" else run_valid(p)

    # -- a job's commands -----------------------------------------------------------
    def command(self, deck, variables, log):
        cmd = [self.lmp, "-in", deck, "-log", log, "-screen", "none"] + vars_of(variables)
        if self.ranks > 1:
            cmd = [self.mpirun, "-np", str(self.ranks)] + cmd
        return cmd

    def pour_from(self, job, work):
        """The restart file a cut pour of job goes on from, or None (looks only)."""
        if job.pour is None or bed_valid(work) or not has_pour_restart(work):
            return None
        return pour_resume_point(work, self.lmp)

    def script(self, job, pour_from=None):
        """The job as a shell command line: its pour (unless its bed is there),
        then its release. pour_from: the restart file its cut pour goes on from."""
        work = self.path(job.id) + ".partial"
        steps = []
        if job.pour is not None and not bed_valid(work):
            v = {**job.pour, "out": work}
            if pour_from:
                v["resume"] = pour_from
            steps.append(self.command("in.pour", v, os.path.join(work, "log.pour")))
        if job.release is not None:
            bed = self.path(job.bed) if job.bed else work
            v = {**job.release, "bed": bed, "out": work}
            resume = resume_point(work)
            if resume:    # a release cut off: on from its restart file
                v["resume"] = resume
            steps.append(self.command("in.release", v, os.path.join(work, "log.release")))
        return " && ".join(" ".join(map(sh, s)) for s in steps)

    # -- the manifest ---------------------------------------------------------------
    def read_manifest(self):
        try:
            with open(self.manifest_path) as f:
                doc = json.load(f)
            return {r["id"]: Record.from_json(r) for r in doc.get("runs", [])}
        except (OSError, ValueError, TypeError, KeyError, AttributeError):
            return {}

    def write_manifest(self):
        """Rewrite the manifest under its lock, the records of jobs this
        process does not own (another task's) as they are on disk."""
        os.makedirs(self.dir, exist_ok=True)
        with open(self.manifest_path + ".lock", "w") as lock:
            fcntl.flock(lock, fcntl.LOCK_EX)
            records = dict(self.records)
            for i, r in self.read_manifest().items():
                if i in self.jobs and i not in self.mine:
                    records[i] = r
            doc = {"name": self.name, "definition": self.definition, **self.header,
                   "ranks": self.ranks, "git_commit": self.commit, "lammps": LAMMPS_VERSION,
                   "updated": time.strftime("%Y-%m-%dT%H:%M:%S"),
                   "runs": [records[i].to_json() for i in self.jobs if i in records]}
            tmp = f"{self.manifest_path}.tmp{os.getpid()}"
            with open(tmp, "w") as f:
                json.dump(doc, f, indent=1)
            os.replace(tmp, self.manifest_path)

    def record(self, job_id, status, wall=None, error=None, command=None, old=None):
        """Set job_id's record. A job done keeps no earlier error; its commit
        and LAMMPS version are its trajectory's."""
        job, path = self.jobs[job_id], self.path(job_id)
        rec = Record(id=job_id, kind=job.kind, status=status, path=path, fields=dict(job.fields),
                     wall_time_s=wall, git_commit=self.commit, error=error,
                     command=command or (old.command if old else None))
        if status == "done" and job.kind == "release":
            tr = readers.read_trajectory(os.path.join(path, "trajectory.dat"))
            rec.git_commit = tr.meta.get("commit", self.commit)
            rec.lammps = tr.meta.get("lammps")
            rec.trajectory = os.path.join(path, "trajectory.dat")
        elif status == "done":
            rec.lammps = LAMMPS_VERSION
        self.records[job_id] = rec

    def log(self, text):
        print(f"[{self.name}] {text}", flush=True)

    # -- what is left to do ---------------------------------------------------------
    def scope(self, only):
        """The jobs `only` (an index into the release jobs) stands for: that
        release and its bed; all jobs without it."""
        if only is None:
            return set(self.jobs)
        job = self.releases()[only]
        return {job.id} | ({job.bed} if job.bed else set())

    def status(self):
        """Each job's state on disk, changing nothing: done, owned (running
        under another invocation), failed (before, on this commit: not
        retried), or todo."""
        old = self.read_manifest()
        out = {}
        for i in self.jobs:
            if os.path.isdir(self.path(i)) and self.valid(i):
                out[i] = "done"
            elif owner(self.path(i) + ".partial"):
                out[i] = "owned"
            elif not self.retry and failed_before(old.get(i), self.commit):
                out[i] = "failed"
            else:
                out[i] = "todo"
        return out, old

    def prepare(self, only=None):
        """Records of every job; this process's partial jobs that cannot go on,
        and its corrupted finished ones, cleared for a redo. Returns (release
        jobs to run, bed ids to pour, jobs adopted, jobs not retried)."""
        os.makedirs(self.dir, exist_ok=True)
        self.mine = self.scope(only)
        state, old = self.status()
        for i, job in self.jobs.items():
            s, path, work = state[i], self.path(i), self.path(i) + ".partial"
            if i in self.mine and s != "owned":
                # a partial job with nothing to go on from is redone from scratch
                if job.kind == "bed":
                    keep = has_pour_restart(work)
                else:
                    keep = resume_point(work) or (job.pour is not None
                                                  and (bed_valid(work) or has_pour_restart(work)))
                if not keep:
                    shutil.rmtree(work, ignore_errors=True)
            if s == "done":
                o = old.get(i)
                self.record(i, "done", wall=o.wall_time_s if o else None, old=o)
            elif i not in self.mine:
                self.record(i, "pending", old=old.get(i))
            elif s == "failed":
                self.records[i] = old[i]
            else:
                if s == "todo" and os.path.isdir(path):    # finished once, now corrupted: kept aside, redone
                    set_aside_bad(path)
                self.record(i, "running" if s == "owned" else "pending", old=old.get(i))
        waiting = [j for j in self.releases() if j.id in self.mine and state[j.id] == "todo"]
        needed = {j.bed for j in waiting if j.bed}
        beds = [i for i in self.jobs if i in needed and state[i] == "todo"]
        adopted = [i for i in self.jobs if i in self.mine and state[i] == "owned"]
        refused = [i for i in self.jobs if i in self.mine and state[i] == "failed"]
        self.write_manifest()
        return waiting, beds, adopted, refused

    # -- run ------------------------------------------------------------------------
    def dry_run(self, only=None):
        """Show what a run would do, changing nothing."""
        state, _ = self.status()
        mine = self.scope(only)
        rel = [j for j in self.releases() if j.id in mine]
        todo = [j for j in rel if state[j.id] == "todo"]
        beds = [i for i in self.jobs if i in {j.bed for j in todo if j.bed} and state[i] == "todo"]
        print(f"{self.name}: {len(rel)} runs, {sum(state[j.id] == 'done' for j in rel)} done, "
              f"{len(todo)} to run" + (f", {len(beds)} beds to pour" if beds else "")
              + f"; {self.parallel} at a time, {self.ranks} rank(s) each")
        said = {"owned": "running under another invocation", "failed": "failed on this commit before: not retried"}
        for i in [i for i in self.jobs if i in mine and state[i] in said]:
            print(f"  {i}: {said[state[i]]}")
        for i in beds + [j.id for j in todo]:
            job = self.jobs[i]
            print(f"  {i}: {self.script(job, self.pour_from(job, self.path(i) + '.partial'))}")
        return 0

    def start(self, job):
        """Start job (its .partial kept if it goes on from there); returns its process."""
        work = self.path(job.id) + ".partial"
        os.makedirs(work, exist_ok=True)
        pour_from = None
        if job.pour is not None and not bed_valid(work):
            pour_from = self.pour_from(job, work)
            if pour_from:
                set_aside_cut_log(work, "log.pour", pour_from)
                self.log(f"{job.id}: resuming the pour from {pour_from}")
            else:    # unreadable restart files: the pour starts over
                drop_files(work, ["pour.restart.a", "pour.restart.b"])
        resume = resume_point(work) if job.release is not None else None
        if resume:
            set_aside_cut_log(work, "log.release", resume)
            self.log(f"{job.id}: resuming from {resume}")
        earlier = start_attempt(work)
        script = self.script(job, pour_from)
        proc = subprocess.Popen(["bash", "-c", script], cwd=os.path.join(ROOT, "inputs"),
                                env=dict(os.environ, HELESHAW_COMMIT=self.commit),
                                stdout=subprocess.DEVNULL, stderr=open(os.path.join(work, "stderr"), "w"))
        with open(os.path.join(work, "owner"), "w") as f:
            f.write(f"{proc.pid}\n")
        self.record(job.id, "running", command=script)
        self.write_manifest()
        self.log(f"start {job.id}")
        return proc, time.time() - earlier

    def finish(self, job_id, returncode):
        """A job's process ended: its outputs valid, the job is done (renamed
        from .partial), else failed with its log's error. Returns done or not."""
        final = self.path(job_id)
        work = final + ".partial"
        if not os.path.isdir(work) and self.valid(job_id):    # an adopted job its own runner finished
            self.record(job_id, "done", old=self.records.get(job_id))
            return True
        wall = end_attempt(work)
        drop_files(work, ["owner"])
        if returncode == 0 and self.valid(job_id, work):
            if os.path.exists(final):
                set_aside_bad(final)
            os.rename(work, final)
            drop_resume_files(final)
            self.record(job_id, "done", wall=wall, command=self.records[job_id].command)
            return True
        log = os.path.join(work, "log.release")
        if not os.path.exists(log):
            log = os.path.join(work, "log.pour")
        self.record(job_id, "failed", wall=wall, error=last_error(log), command=self.records[job_id].command)
        return False

    def execute(self, only=None):
        waiting, beds, adopted, refused = self.prepare(only)
        for i in refused:
            self.log(f"{i} failed on this commit before ({self.records[i].error}): "
                     "not retried (--retry runs it again)")
        running = {}    # process -> (job id, start of its attempts or None: adopted)
        for i in adopted:
            pid = owner(self.path(i) + ".partial")
            running[Adopted(pid)] = (i, None)
            self.log(f"{i} still running (pid {pid}): waiting for it")
        ndone, nfailed, t0, durations = 0, len(refused), time.time(), []
        while waiting or running:
            busy = {i for i, _ in running.values() if self.jobs[i].kind == "bed"}
            while len(running) < self.parallel:
                nxt = next_job(waiting, beds, busy, lambda b: bed_valid(self.path(b)))
                if nxt is None:
                    break
                if isinstance(nxt, str):    # a bed
                    beds.remove(nxt)
                    busy.add(nxt)
                    job = self.jobs[nxt]
                else:
                    waiting.remove(nxt)
                    job = nxt
                proc, started = self.start(job)
                running[proc] = (job.id, started)
            if not running:    # releases left whose beds failed or run elsewhere
                for j in waiting:
                    self.record(j.id, "failed", error=f"its bed {j.bed} is not there")
                    nfailed += 1
                self.write_manifest()
                break
            time.sleep(0.5)
            for proc in [p for p in running if p.poll() is not None]:
                i, started = running.pop(proc)
                t = time.time()
                ok = self.finish(i, proc.returncode)
                if ok:
                    ndone += 1
                    if started is not None:
                        durations.append(t - started)
                else:
                    nfailed += 1
                    if self.jobs[i].kind == "bed":    # its releases cannot run
                        for j in [j for j in waiting if j.bed == i]:
                            waiting.remove(j)
                            self.record(j.id, "failed", error=f"its bed {i} failed")
                            nfailed += 1
                self.write_manifest()
                left = len(waiting) + len(beds) + len(running)
                eta = (sum(durations) / len(durations)) * left / self.parallel if durations else float("nan")
                self.log(f"{ndone} done, {len(running)} running, {nfailed} failed, "
                         f"{len(waiting) + len(beds)} queued; about {eta / 60:.1f} min left "
                         f"({time.time() - t0:.0f} s so far): {i} {self.records[i].status}")
        bad = [r for i, r in self.records.items() if i in self.mine and r.status != "done"
               and (r.kind == "release" or r.status == "failed")]
        for r in bad:
            print(f"  not done: {r.id}: {r.error or r.status}")
        return 0 if not bad else 1

    def slurm(self):
        """Write DIR/slurm_array.sh: a job array, one task a release job (its
        bed poured by the task if not there), through the same command,
        outputs and resume rules."""
        os.makedirs(self.dir, exist_ok=True)
        script = os.path.join(self.dir, "slurm_array.sh")
        n = len(self.releases())
        with open(script, "w") as f:
            f.write(f"""#!/bin/bash
# Slurm job array for {self.name} ({n} runs), from {self.definition}.
# Each task runs one run through the same command, outputs and resume rules:
#   sbatch {script}
#SBATCH --job-name={self.name}
#SBATCH --array=0-{n - 1}
#SBATCH --ntasks={self.ranks}
#SBATCH --output={self.dir}/slurm-%A_%a.out
set -euo pipefail
. {ROOT}/build/env.sh
export MPIRUN="srun"
exec "$HELESHAW_PYTHON" -m {self.module} run {self.definition} --out {self.out} --only "$SLURM_ARRAY_TASK_ID"
""")
        os.chmod(script, 0o755)
        print(f"wrote {script}: sbatch it to run the {n} runs as a job array")
        return 0


def main(argv, prog, doc, build):
    """The command line both front-ends share. build(definition path, args)
    returns the Runner, or raises DefinitionError."""
    import argparse
    ap = argparse.ArgumentParser(prog=f"python -m {prog}", description=doc.splitlines()[0])
    ap.add_argument("action", choices=("run", "slurm"),
                    help="run: run the jobs not done; slurm: write a Slurm job-array script")
    ap.add_argument("definition", help="the definition (TOML)")
    ap.add_argument("--out", default=os.path.join(ROOT, "results"),
                    help="outputs go to OUT/NAME (default: results/ of this checkout)")
    ap.add_argument("--parallel", type=int, default=None, help="jobs at once (default: the definition's)")
    ap.add_argument("--dry-run", action="store_true", help="show the jobs left and their commands, run nothing")
    ap.add_argument("--only", type=int, default=None, help="run only run number I (0-based; job arrays)")
    ap.add_argument("--retry", action="store_true", help="run again jobs that failed on this commit")
    args = ap.parse_args(argv)
    name = prog.rsplit(".", 1)[-1]
    try:
        runner = build(args.definition, args)
    except DefinitionError as e:
        print(f"{name}: bad definition: {e}", file=sys.stderr)
        return 2
    if args.only is not None and not 0 <= args.only < len(runner.releases()):
        print(f"{name}: --only must be in 0..{len(runner.releases()) - 1}", file=sys.stderr)
        return 2
    if args.action == "slurm":
        return runner.slurm()
    return runner.dry_run(args.only) if args.dry_run else runner.execute(args.only)
