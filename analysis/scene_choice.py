"""Which cheaper scene stands in for the paper-sized one (paper-regime issue, item 3).

usage: python -m analysis.scene_choice --reference LABEL RUN[:BED] [RUN[:BED] ...]
                                       --scene LABEL RUN[:BED] [...] [--scene ...] [-o FILE]

Each scene is a label and its releases, one per seed (RUN: a release folder with
trajectory.dat; BED: the folder of the bed it was released from). For each scene:
the final depth and largest lateral displacement (claims.record_of, so only runs at
rest or on the floor have final values), their mean over seeds, and the measured
cost of one seed, the CPU seconds of every LAMMPS log in RUN and BED (log.* files
and their excerpts: readers.read_cpu_seconds), or of RUN's sampler file
(samples.txt) where a run cut off and resumed left a log without its last loop.

A scene agrees with the reference when both differences of the means are within
2 standard errors of a difference (about 95 %, the rule analysis.claims uses),
the standard errors from the seed-to-seed scatter pooled over every scene with
two or more finished seeds (the scenes differ in geometry, not in how much the
seeds scatter: an assumption the pooled table shows). The choice is the cheapest
scene that agrees; with no scatter measured (one seed everywhere), or a run that
is neither at rest nor on the floor, it is undecided. Few seeds make the test
weak: the bound it used is printed next to each difference. A scene with one
finished seed can differ but not agree (it is undecided where it lies within
the bound): the bound is widest there, so "within it" says least, and the
choice replaces the scene every sweep runs.
"""
import argparse
import glob
import os
import sys

import numpy as np

from analysis import claims, readers

KEYS = (("depth", "final depth"), ("xmax", "largest lateral displacement"))


def sampled_cpu_s(path):
    """CPU seconds in a sampler file (lines: unix_time run nproc cpu_s sim_time, cpu_s
    the processes' own total so far): the sum of each process lifetime's last sample, a
    drop of cpu_s starting a new lifetime (a resumed run)."""
    total, last = 0.0, 0.0
    with open(path) as f:
        for line in f:
            w = line.split()
            if len(w) < 4:
                continue
            cpu = float(w[3])
            if cpu < last:
                total += last
            last = cpu
    return total + last


def run_cost_s(run_dir, bed_dir=None):
    """CPU seconds of a release folder and its bed's: their LAMMPS logs (log.*), or for
    the release its sampler file (samples.txt) where that holds more (a log cut off
    mid-run has no 'Loop time' line for the part it ran)."""
    total = 0.0
    for d in (run_dir, bed_dir):
        if d:
            logs = sum(readers.read_cpu_seconds(p) for p in sorted(glob.glob(os.path.join(d, "log.*"))))
            samples = os.path.join(d, "samples.txt")
            total += max(logs, sampled_cpu_s(samples)) if d == run_dir and os.path.exists(samples) else logs
    return total


def pooled_scatter(scenes, key):
    """(seed-to-seed standard deviation of `key` pooled over the scenes with two or
    more finished seeds, its degrees of freedom); (nan, 0) without any."""
    ss, dof = 0.0, 0
    for s in scenes:
        v = np.array([r[key] for r in s["records"]], float)
        if len(v) >= 2:
            ss += float(np.sum((v - v.mean()) ** 2))
            dof += len(v) - 1
    return (np.sqrt(ss / dof), dof) if dof else (np.nan, 0)


def compare(reference, candidates):
    """Rows (one per candidate) and the choice. A scene: dict(label, records, cost_s),
    records as claims.record_of gives them."""
    scenes = [reference] + list(candidates)
    cut = {s["label"]: claims.cut_runs(s["records"]) for s in scenes}
    finished = [dict(s, records=[r for r in s["records"] if r["ended"] != "cut"]) for s in scenes]
    scatter = {k: pooled_scatter(finished, k) for k, _ in KEYS}
    ref = finished[0]
    rows = []
    for s in finished[1:]:
        row = {"label": s["label"], "seeds": len(s["records"]), "cut": cut[s["label"]],
               "cost_s": s["cost_s"], "diffs": {}}
        verdicts = []
        for key, _ in KEYS:
            sd, dof = scatter[key]
            if not s["records"] or not ref["records"]:
                row["diffs"][key] = (np.nan, np.nan)
                verdicts.append("undecided")
                continue
            d = np.mean([r[key] for r in s["records"]]) - np.mean([r[key] for r in ref["records"]])
            bound = 2 * sd * np.sqrt(1.0 / len(s["records"]) + 1.0 / len(ref["records"]))
            row["diffs"][key] = (d, bound)
            if not dof:
                verdicts.append("undecided")
            else:
                verdicts.append("agrees" if abs(d) <= bound else "differs")
        row["verdict"], row["reason"] = "undecided", None
        if cut[s["label"]] or cut[ref["label"]]:
            row["reason"] = f"{row['cut']} runs cut" if row["cut"] else "the reference has runs cut"
        elif "differs" in verdicts:
            row["verdict"] = "differs"
        elif "undecided" in verdicts:
            row["reason"] = "no seed scatter measured"
        elif row["seeds"] < 2:
            row["reason"] = "one seed: within the bound, not yet agreeing"
        else:
            row["verdict"] = "agrees"
        rows.append(row)
    # the cheapest agreeing scene, unless a cheaper one is still undecided
    choice = ref["label"]
    for row in sorted(rows, key=lambda r: r["cost_s"]):
        if row["cost_s"] >= reference["cost_s"]:
            break
        if row["verdict"] == "undecided":
            choice = None
            break
        if row["verdict"] == "agrees":
            choice = row["label"]
            break
    return rows, scatter, choice


def format_report(reference, candidates, rows, scatter, choice):
    mm = 1e3
    out = ["scene                         seeds  cut  final depth (mm)        largest lateral (mm)    "
           "cost per seed (core-h)"]
    for s in [reference] + list(candidates):
        fin = [r for r in s["records"] if r["ended"] != "cut"]
        cols = []
        for key, _ in KEYS:
            v = np.array([r[key] for r in fin], float) * mm
            cols.append(" ".join(f"{x:.1f}" for x in v) if len(v) else "-")
        out.append(f"{s['label']:<29} {len(s['records']):>5} {claims.cut_runs(s['records']):>4}  "
                   f"{cols[0]:<23} {cols[1]:<23} {s['cost_s'] / 3600:.2f}")
    out.append("")
    for key, name in KEYS:
        sd, dof = scatter[key]
        out.append(f"seed-to-seed scatter of the {name}: "
                   + (f"{sd * mm:.2f} mm (pooled, {dof} degrees of freedom)" if dof else "not measured "
                      "(no scene has two finished seeds)"))
    out.append("")
    out.append(f"against {reference['label']} (difference of the means, 2-standard-error bound):")
    for row in rows:
        parts = []
        for key, name in KEYS:
            d, b = row["diffs"][key]
            if not np.isfinite(d):
                parts.append(f"{name} -")
            else:
                parts.append(f"{name} {d * mm:+.1f} mm" + (f" (bound {b * mm:.1f})" if np.isfinite(b) else ""))
        out.append(f"  {row['label']}: {'; '.join(parts)}; cost {row['cost_s'] / reference['cost_s']:.2f}x: "
                   f"{row['verdict']}" + (f" ({row['reason']})" if row["reason"] else ""))
    out.append("")
    out.append("choice: " + (choice if choice else "undecided (a cheaper scene is undecided: more seeds "
                             "or runs to rest)"))
    return "\n".join(out)


def load_scene(label, specs):
    records, cost = [], 0.0
    for spec in specs:
        run, _, bed = spec.partition(":")
        tr = readers.read_trajectory(os.path.join(run, "trajectory.dat"))
        records.append(claims.record_of(tr))
        cost += run_cost_s(run, bed or None)
    return {"label": label, "records": records, "cost_s": cost / len(specs)}


def main(argv=None):
    p = argparse.ArgumentParser(prog="python -m analysis.scene_choice", description=__doc__,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--reference", nargs="+", required=True, metavar="ITEM",
                   help="LABEL RUN[:BED] ...: the paper-sized scene")
    p.add_argument("--scene", nargs="+", action="append", required=True, metavar="ITEM",
                   help="LABEL RUN[:BED] ...: a candidate scene (repeat)")
    p.add_argument("-o", "--out", help="write the report here too")
    a = p.parse_args(argv)
    for item in [a.reference] + a.scene:
        if len(item) < 2:
            p.error(f"'{' '.join(item)}': give a label and at least one release folder")
    try:
        ref = load_scene(a.reference[0], a.reference[1:])
        cands = [load_scene(s[0], s[1:]) for s in a.scene]
    except (OSError, ValueError) as e:
        print(f"scene_choice: {e}", file=sys.stderr)
        return 1
    rows, scatter, choice = compare(ref, cands)
    text = format_report(ref, cands, rows, scatter, choice)
    print(text)
    if a.out:
        with open(a.out, "w") as f:
            f.write(text + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
