"""The whole study's cost, from measured per-step costs (performance issue, item 5).

usage: python -m analysis.study_cost --release-log LOG --pour-log LOG [--pour-summary FILE]
                     [--release-time 1.0] [-o TABLE.md]
       python -m analysis.study_cost --definition sweeps/X.toml --release-log LOG --pour-log LOG
                     [--pour-summary FILE]

With --definition: the core-hours of that sweep definition's runs (sweeps.sweep's
jobs, each pour and release with the deck variables it gets), every value the
definition leaves open taken from the decks themselves (inputs/material.in,
scale.in's preset, in.release's maxtime), each release counted up to its maxtime
(an upper bound: releases end at rest or on the floor before), relaxations not
counted.

Measured: core-seconds per atom-step of a release (the last run of the release
log, the release proper) and of a pour (all runs of the pour log, over the
steps times the final atom count). Extrapolated to the paper's scale (1e5
grains in a 0.40 m cell, the 12,480-sphere shell) at the timestep that
inputs/material.in's rule gives for each fidelity preset (`timestep_rule`,
the same formulas; the tests check it against a deck's printed rule):

  steps per release = release time / dt   (default 1 s: the paper's runs)
  steps per pour    = pour time / dt, the pour time scaled from the measured
                      pour by the bed height (N / width), since batches follow
                      the rising surface at a fixed rate

The paper's three sweeps: mu (5 values) and e (6 values) at E = 5 GPa and
e = 0.1, E (6 values) at e = 0.1, 10 seeds each, one pour per run (the
`per_run` bed policy; `per_seed` needs 10 pours per sweep). A softened preset
softens the mu and e sweeps; the E sweep keeps its own E values.
Linear extrapolation in atoms is an assumption (the cost per atom-step of a
taller bed with the same contacts per grain); say so next to the table.
"""
import argparse
import math
import os
import re

from analysis.readers import read_log, read_summary

RLO, RHO, NU, VIMPACT, SAFETY = 1.0e-3, 14.0, 2.0 / 7.0, 1.0, 0.2
PAPER_GRAINS, PAPER_WIDTH, SHELL = 100000, 0.40, 12480
SWEEPS = {"fric": (5, None), "young": (6, [0.5e9, 1e9, 2.5e9, 5e9, 10e9, 50e9]),
          "rest": (6, None)}
REST_VALUES = [0.05, 0.1, 0.3, 0.5, 0.7, 0.9]
SEEDS = 10


def timestep_rule(E, e, e_tol=0.02, safety=SAFETY, rlo=RLO, rho=RHO, nu=NU, vimpact=VIMPACT):
    """dt of inputs/material.in: min(stability, restitution) bound."""
    G = E / (2 * (1 + nu))
    t_rayl = math.pi * rlo * math.sqrt(rho / G) / (0.1631 * nu + 0.8766)
    m = 4.0 / 3.0 * math.pi * rlo ** 3 * rho
    estar = E / (2 * (1 - nu ** 2))
    t_hertz = 2.87 * ((0.5 * m) ** 2 / ((0.5 * rlo) * estar ** 2 * vimpact)) ** 0.2
    return min(safety * min(t_rayl, t_hertz), e_tol * e * t_hertz / 0.3)


def core_seconds(run):
    """CPU seconds of a run loop: wall x procs x its CPU use (all of it if the log does not say)."""
    use = run.get("cpu_use")
    return run["wall"] * run["procs"] * (1.0 if use is None else use)


def per_atom_step(runs):
    """core-seconds per atom-step over the given runs."""
    core_s = sum(core_seconds(r) for r in runs)
    atom_steps = sum(r["steps"] * r["atoms"] for r in runs)
    if atom_steps == 0:
        raise ValueError("no steps in the runs")
    return core_s / atom_steps


def study(release_cost, pour_cost, pour_time, pour_grains, pour_width, release_time, presets):
    """rows of the table: one per preset (label, E or None for the paper's, e_tol)."""
    atoms = PAPER_GRAINS + SHELL
    # the pour's physical time at the paper's bed height
    pour_time_paper = pour_time * (PAPER_GRAINS / PAPER_WIDTH) / (pour_grains / pour_width)
    rows = []
    for label, E_soft, e_tol in presets:
        hours = {}
        for name, (n, values) in SWEEPS.items():
            total = 0.0
            for k in range(n):
                if name == "young":
                    E, e = values[k], 0.1
                else:
                    E = E_soft or 5e9
                    e = REST_VALUES[k] if name == "rest" else 0.1
                dt = timestep_rule(E, e, e_tol)
                release = release_time / dt * atoms * release_cost
                pour = pour_time_paper / dt * PAPER_GRAINS * pour_cost
                total += SEEDS * (release + pour)
            hours[name] = total / 3600.0
        dt0 = timestep_rule(E_soft or 5e9, 0.1, e_tol)
        one = (release_time / dt0 * atoms * release_cost) / 3600.0
        rows.append({"preset": label, "dt": dt0, "release_h": one,
                     "pour_h": pour_time_paper / dt0 * PAPER_GRAINS * pour_cost / 3600.0,
                     **hours, "total": sum(hours.values())})
    return rows


PRESETS = [("paper: E 5 GPa, restitution to 2 %", None, 0.02),
           ("E 5 GPa, stability bound only", None, 1e9),
           ("E 500 MPa, restitution to 2 %", 5e8, 0.02),
           ("E 50 MPa, restitution to 2 %", 5e7, 0.02),
           ("E 50 MPa, stability bound only", 5e7, 1e9)]


def table(rows, release_cost, pour_cost, release_time):
    out = [f"Measured: release {release_cost:.3g} core-s per atom-step, pour {pour_cost:.3g}; "
           f"release time {release_time} s; paper scale {PAPER_GRAINS} grains + {SHELL} shell spheres.",
           "",
           "| preset | dt at e = 0.1 (s) | one release (core-h) | one pour (core-h) | "
           "fric (core-h) | young (core-h) | rest (core-h) | all three (core-h) |",
           "| --- | --- | --- | --- | --- | --- | --- | --- |"]
    for r in rows:
        out.append(f"| {r['preset']} | {r['dt']:.3g} | {r['release_h']:.3g} | {r['pour_h']:.3g} | "
                   f"{r['fric']:.3g} | {r['young']:.3g} | {r['rest']:.3g} | {r['total']:.3g} |")
    return "\n".join(out)


INPUTS = os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "inputs")
_INDEX = re.compile(r'^\s*"?variable\s+(\w+)\s+index\s+([-+0-9.eE]+)\b')
_PRESET = re.compile(r'"\$\{scale\} == (\w+)"')


def _number(text):
    try:
        return float(text)
    except ValueError:
        return None


def deck_values(inputs=INPUTS):
    """The decks' numeric defaults (material.in, in.release's maxtime) and each
    scale preset's values (scale.in's if/elif blocks): {"": defaults, preset: values}."""
    out = {"": {}}
    for name in ("material.in", "in.release"):
        with open(os.path.join(inputs, name)) as f:
            for line in f:
                m = _INDEX.match(line)
                if m and _number(m.group(2)) is not None and (name == "material.in" or m.group(1) == "maxtime"):
                    out[""].setdefault(m.group(1), _number(m.group(2)))
    preset = None
    with open(os.path.join(inputs, "scale.in")) as f:
        for line in f:
            m = _PRESET.search(line)
            if m:
                preset = m.group(1)
                out[preset] = {}
                continue
            if preset and line.lstrip().startswith("else"):
                preset = None
            m = _INDEX.match(line)
            if preset and m and _number(m.group(2)) is not None:
                out[preset][m.group(1)] = _number(m.group(2))
    return out


def definition_cost(path, release_cost, pour_cost, pour_time, pour_grains, pour_width, inputs=INPUTS):
    """Core-hours of a sweep definition's pours and releases: (pour_h, release_h, runs)."""
    from sweeps import sweep    # the definition's meaning is the sweep runner's
    values = deck_values(inputs)
    pour_h = release_h = 0.0
    jobs = sweep.jobs(sweep.load_definition(path))
    for job in jobs:
        for kind, deck_vars in (("pour", job.pour), ("release", job.release)):
            if deck_vars is None:
                continue
            v = {**values[""], **values[deck_vars.get("scale", "quick")],
                 **{k: x for k, x in deck_vars.items() if isinstance(x, (int, float))}}
            dt = timestep_rule(v["E"], v["e"], v["e_tol"], v["safety"], v["rlo"], v["rho"], v["nu"], v["vimpact"])
            if kind == "pour":    # the measured pour's time, scaled by the bed height (N / width)
                t = pour_time * (v["N"] / v["width"]) / (pour_grains / pour_width)
                pour_h += t / dt * v["N"] * pour_cost / 3600.0
            else:
                release_h += v["maxtime"] / dt * (v["N"] + SHELL) * release_cost / 3600.0
    return pour_h, release_h, sum(j.release is not None for j in jobs)


def main(argv=None):
    p = argparse.ArgumentParser(prog="python -m analysis.study_cost", description=__doc__,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--release-log", required=True)
    p.add_argument("--pour-log", required=True)
    p.add_argument("--pour-summary", help="bed.summary of that pour (default: next to its log)")
    p.add_argument("--release-time", type=float, default=1.0)
    p.add_argument("-o", "--out")
    p.add_argument("--definition", help="a sweep definition (TOML): print its cost in core-hours")
    a = p.parse_args(argv)
    release_cost = per_atom_step(read_log(a.release_log)[-1:])
    pour_runs = read_log(a.pour_log)
    final_atoms = pour_runs[-1]["atoms"]
    pour_cost = (sum(core_seconds(r) for r in pour_runs)
                 / (sum(r["steps"] for r in pour_runs) * final_atoms))
    summary = read_summary(a.pour_summary or os.path.join(os.path.dirname(a.pour_log), "bed.summary"))
    pour_time = sum(r["steps"] for r in pour_runs) * summary["dt"]
    if a.definition:
        pour_h, release_h, n = definition_cost(a.definition, release_cost, pour_cost, pour_time,
                                               summary["N"], summary["width"])
        print(f"{a.definition}: {n} releases, about {pour_h + release_h:.3g} core-hours "
              f"(pours {pour_h:.3g}, releases {release_h:.3g}, each up to its maxtime; "
              f"measured {release_cost:.3g} and {pour_cost:.3g} core-s per atom-step)")
        return 0
    rows = study(release_cost, pour_cost, pour_time, summary["N"], summary["width"], a.release_time, PRESETS)
    text = table(rows, release_cost, pour_cost, a.release_time)
    print(text)
    if a.out:
        with open(a.out, "w") as f:
            f.write(text + "\n")


if __name__ == "__main__":
    main()
