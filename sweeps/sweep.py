"""Batch sweeps of pour + release runs over mu, E, e and seeds.

usage (from the repository root, or anywhere after `. build/env.sh`):
  python -m sweeps.sweep run DEF.toml [--out DIR] [--parallel N] [--dry-run] [--only I] [--retry]
  python -m sweeps.sweep slurm DEF.toml [--out DIR]      # write a Slurm job-array script

A definition (TOML) names the scale preset, the seeds, the ranks per run, how
many runs go at once, the bed policy and the parameter lists ([vary]); the
product of the [vary] lists and the seeds gives the runs, DIR/NAME/RUN
(DIR: --out, default results/; NAME: the definition's name).

Scenes ([[scene]], optional): parameters that change together, such as a cell
width and the grain count that keeps the bed's depth; each scene is a table
of them, and every scene takes the whole product of [vary] and seeds. A
scene's values go to its pours and releases alike.

Bed policy: "per_run" (default) pours a bed for every seed and parameter set
(friction changes the packing), in the run's own directory; "per_seed" pours
one bed per seed (and scene) with the default parameters
(DIR/NAME/beds/seedS, or beds/SCENE_seedS) and the release switches them and
relaxes the bed first (cheaper; in.release's relax).

The runs go through sweeps.runner: its scheduling, resume, manifest
(DIR/NAME/manifest.json) and Slurm script. Exit status 0 only if all runs
succeeded.
"""
import itertools
import os
import sys
import tomllib

from sweeps.runner import DefinitionError, Job, Runner, main as runner_main
from analysis.study_cost import deck_values

# parameters a sweep may vary, with the range a value must lie in
PARAMETERS = {
    "mu": (0.0, 10.0), "E": (1e3, 1e13), "e": (0.01, 1.0), "nu": (-1.0, 0.5),
    "rho": (1e-3, 1e5), "N": (1, 1e8), "width": (0.08, 10.0), "gap": (0.053, 1.0),
}
SCALES = tuple(name for name in deck_values() if name)    # inputs/scale.in's presets
POLICIES = ("per_run", "per_seed")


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
        if not isinstance(values, list) or not values:
            raise DefinitionError(f"{path}: [vary] {key} must be a non-empty list")
        for v in values:
            check_parameter(path, "[vary]", key, v)
    scenes = d.get("scene")
    if scenes is None:
        scenes = [{}]    # one scene: the preset's
    elif not isinstance(scenes, list) or not scenes or not all(isinstance(c, dict) and c for c in scenes):
        raise DefinitionError(f"{path}: [[scene]] must be tables of parameters, at least one each")
    for c in scenes:
        for key, v in c.items():
            check_parameter(path, "[[scene]]", key, v)
            if key in vary:
                raise DefinitionError(f"{path}: {key} is in both [[scene]] and [vary]: give it in one")
    if len({scene_tag(c) for c in scenes}) < len(scenes):
        raise DefinitionError(f"{path}: two [[scene]] tables are the same")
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
    return {"name": name, "scale": scale, "seeds": seeds, "vary": vary, "scenes": scenes, **tables,
            "ranks": ranks, "parallel": parallel, "bed_policy": policy, "path": os.path.abspath(path)}


def check_parameter(path, where, key, v):
    if key not in PARAMETERS:
        raise DefinitionError(f"{path}: unknown parameter {key!r} in {where}; allowed: {', '.join(PARAMETERS)}")
    lo, hi = PARAMETERS[key]
    if not isinstance(v, (int, float)) or isinstance(v, bool) or not lo <= v <= hi:
        raise DefinitionError(f"{path}: {where} {key} = {v!r} is not a number in [{lo:g}, {hi:g}]")


def fmt(v):
    return f"{v:g}" if isinstance(v, float) else str(v)


def scene_tag(params):
    return "_".join(f"{k}{fmt(v)}" for k, v in params.items())


def expand(defn):
    keys = list(defn["vary"])
    runs = []
    for scene in defn.get("scenes", [{}]):
        for combo in itertools.product(*(defn["vary"][k] for k in keys)):
            params = {**scene, **dict(zip(keys, combo))}
            for seed in defn["seeds"]:
                runs.append({"id": f"{scene_tag(params)}_seed{seed}", "params": params,
                             "scene": scene, "seed": seed})
    return runs


def bed_id(scene, seed):
    return f"beds/{scene_tag(scene) + '_' if scene else ''}seed{seed}"


def jobs(defn):
    """The runs as the runner's jobs, in the order of expand; with bed policy
    per_seed, a bed job a seed before them."""
    out = []
    shared = defn["bed_policy"] == "per_seed"
    if shared:
        out = [Job(id=bed_id(c, s), pour={"scale": defn["scale"], "seed": s, **defn["fixed"], **defn["pour"], **c},
                   fields={"seed": s, **({"scene": c} if c else {})})
               for c in defn.get("scenes", [{}]) for s in defn["seeds"]]
    for run in expand(defn):
        params, seed = run["params"], run["seed"]
        pour = None if shared else {"scale": defn["scale"], "seed": seed, **defn["fixed"], **defn["pour"], **params}
        out.append(Job(id=run["id"], pour=pour, bed=bed_id(run["scene"], seed) if shared else None,
                       release={"scale": defn["scale"], **defn["fixed"], **defn["release"], **params},
                       fields={"params": params, "seed": seed}))
    return out


def runner(defn, out, parallel=None, retry=False, lmp=None, mpirun=None):
    return Runner(defn["name"], out, jobs(defn), defn["path"], "sweeps.sweep",
                  header={"scale": defn["scale"], "bed_policy": defn["bed_policy"]},
                  ranks=defn["ranks"], parallel=parallel or defn["parallel"], retry=retry, lmp=lmp, mpirun=mpirun)


def main(argv=None):
    return runner_main(argv, "sweeps.sweep", __doc__,
                       lambda path, a: runner(load_definition(path), a.out, a.parallel, a.retry))


if __name__ == "__main__":
    sys.exit(main())
