"""The fidelity ladder: named beds and releases, each release on a named bed.

usage (from the repository root, or anywhere after `. build/env.sh`):
  python -m sweeps.fidelity run LADDER.toml [--out DIR] [--parallel N] [--dry-run] [--only I] [--retry]
  python -m sweeps.fidelity slurm LADDER.toml [--out DIR]

LADDER.toml (sweeps/fidelity.toml) holds `name`, `scale`, `parallel`, `ranks`
(default 1), `other_references` (runs every run is also compared with),
[ensembles] (name = [runs]: one setting on several beds, compared by their
means), a [release] table of variables common to every release, [beds.NAME]
tables of in.pour variables and [runs.NAME] tables naming their `bed`, their
`axis` (reference, E, safety, bed, width, count (grains in the same cell),
body, scatter, roundoff: the same run on another commit, check: a rung
repeated on another bed, sleep: a rung with sleeping grains), an optional
`label` and `against` (the run it is compared with; default "reference") and
in.release variables.

The beds are jobs DIR/NAME/beds/BED, the runs DIR/NAME/runs/RUN (DIR: --out,
default results/; NAME: the ladder's name), run through sweeps.runner in the
file's order of runs (put the longest first): a release starts once its bed
exists, and a bed starts when the first run still waiting for it comes up.
Scheduling, resume, the manifest (DIR/NAME/manifest.json) and the Slurm script
are the runner's, as for a sweep. The report: python -m analysis.fidelity_report.
"""
import os
import sys
import tomllib

from sweeps.runner import DefinitionError, Job, Runner, main as runner_main

META = ("bed", "axis", "label", "against")
# check: a run that repeats a rung on another bed (in the table, not in the
# error-against-cost plot, since its error is not a setting's); sleep: a rung
# with sleeping grains (fix sleep), against the same rung without
AXES = ("reference", "E", "safety", "bed", "width", "count", "body", "scatter", "roundoff", "check", "sleep")


def other_references(d, where=""):
    """The ladder's `other_references`: names of runs (a list, or one name), checked."""
    others = d.get("other_references", [])
    others = [others] if isinstance(others, str) else list(others)
    for o in others:
        if o not in d["runs"]:
            raise DefinitionError(f"{where}other_references: '{o}' is not a run")
    return others


def ensembles(d, where=""):
    """The ladder's `ensembles`: name -> list of runs (one setting on several
    beds), checked; the one named "reference" is what the others are measured against."""
    ens = d.get("ensembles", {})
    if not isinstance(ens, dict):
        raise DefinitionError(f"{where}ensembles must be a table of name = [runs]")
    for name, members in ens.items():
        if not isinstance(members, list) or len(members) < 2:
            raise DefinitionError(f"{where}ensembles.{name} must list two runs or more")
        for m in members:
            if m not in d["runs"]:
                raise DefinitionError(f"{where}ensembles.{name}: {m!r} is not a run")
    if ens and "reference" not in ens:
        raise DefinitionError(f"{where}ensembles needs one named reference, to measure the others against")
    return ens


def load(path):
    try:
        with open(path, "rb") as f:
            d = tomllib.load(f)
    except (OSError, tomllib.TOMLDecodeError) as e:
        raise DefinitionError(f"{path}: {e}") from None
    for key in ("name", "scale", "beds", "runs"):
        if key not in d:
            raise DefinitionError(f"{path}: missing '{key}'")
    if "reference" not in d["runs"]:
        raise DefinitionError(f"{path}: no [runs.reference]")
    for name, r in d["runs"].items():
        if r.get("bed") not in d["beds"]:
            raise DefinitionError(f"{path}: run {name}: bed '{r.get('bed')}' is not one of [beds]")
        if r.get("axis") not in AXES:
            raise DefinitionError(f"{path}: run {name}: axis must be one of {', '.join(AXES)}")
        if r.get("against", "reference") not in d["runs"]:
            raise DefinitionError(f"{path}: run {name}: against '{r['against']}' is not a run")
    other_references(d, f"{path}: ")
    ensembles(d, f"{path}: ")
    for k in ("parallel", "ranks"):
        v = d.setdefault(k, 2 if k == "parallel" else 1)
        if not isinstance(v, int) or v < 1:
            raise DefinitionError(f"{path}: {k} must be a positive integer, got {v!r}")
    d.setdefault("release", {})
    d["path"] = os.path.abspath(path)
    return d


def jobs(d):
    """The beds and the runs as the runner's jobs: beds/BED, runs/RUN (in the file's order)."""
    beds = [Job(id=f"beds/{b}", pour={"scale": d["scale"], **v}) for b, v in d["beds"].items()]
    runs = []
    for name, r in d["runs"].items():
        own = {k: x for k, x in r.items() if k not in META}
        runs.append(Job(id=f"runs/{name}", bed=f"beds/{r['bed']}",
                        release={"scale": d["scale"], **d["release"], **own},
                        fields={"params": own, "axis": r["axis"]}))
    return beds + runs


def runner(d, out, parallel=None, retry=False, lmp=None):
    return Runner(d["name"], out, jobs(d), d["path"], "sweeps.fidelity", header={"scale": d["scale"]},
                  ranks=d["ranks"], parallel=parallel or d["parallel"], retry=retry, lmp=lmp)


def main(argv=None):
    return runner_main(argv, "sweeps.fidelity", __doc__,
                       lambda path, a: runner(load(path), a.out, a.parallel, a.retry))


if __name__ == "__main__":
    sys.exit(main())
