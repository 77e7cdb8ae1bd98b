#!/usr/bin/env python3
"""The fidelity ladder's report: error of each setting against the reference, and its cost.

usage:
  fidelity_report.py LADDER.toml DIR [-o OUTDIR] [--collect DEST]

DIR holds the ladder's outputs (sweeps/fidelity.py run: DIR/beds/NAME,
DIR/runs/NAME), or the raw data committed from them (--collect: trajectory,
summaries and bed parameters of every job, nothing else), so the report can be
regenerated without rerunning anything.

For every run: the normalised RMSE (the paper's measure, analysis/published.py:
RMSE over the common time range divided by the largest |value| of the curve
it is compared with) of penetration z(t) and horizontal displacement x(t) against the run
named by its `against` (default: the reference), over the time both cover;
and, for scale, against the run "preset" (the setting changed, all else
equal); and against every run the ladder lists in `other_references` (two
extra columns of the table for each); and its cost: CPU seconds of the
release's run loops (relaxation included) plus those of the pour of its bed
(from the logs: loop time x CPU use), i.e. the wall time of a 1-rank run on a
free core, however busy the machine was.

A run that stopped (DIR/runs/NAME.partial with a trajectory but no summary,
e.g. fix dem/guard) is shown up to where it stopped, with the error, and left
out of the cost plot.

The seed-to-seed scatter: the runs of axis "scatter" and the run "preset" are
one setting on different beds; at every time the sample standard deviation
of their curves, RMS over time, over the largest |value| of their mean. It is
the scatter of one run; a mean over n seeds scatters sqrt(n) times less.
Runs of axis "scatter" and "check" (a rung repeated on another bed) are in the
table but not in the error-against-cost plot: their error is not a setting's.

Means over beds: the ladder's [ensembles] (one setting on several beds),
each mean against the reference ensemble's mean, with the standard error of
that difference for scale (a single run's x(t) scatters by up to 0.05 from
round-off alone at this scale, so single-run errors below that are chance).

The target (issue 5): for the reference and each of `other_references`, the
settings within 0.03 of it on both curves, with how many times less CPU time
they cost, and whether one does so at 20x or more.

Writes OUTDIR/fidelity.csv (analysis/error_vs_cost.py's columns),
OUTDIR/fidelity.md (the table), OUTDIR/fidelity.png (error against cost,
log-log), the same against each of `other_references` that ran as long as
the reference (OUTDIR/fidelity_vs_NAME.csv and .png; full-length runs only)
OUTDIR/fidelity_curves.png (the curves) and OUTDIR/fidelity_rolloff.png (when
each run's x passes 20 % of the reference's, against its E, with the least-squares
line; fidelity.md states its slope and what a delay costs in x: the NRMSE of
the yardstick's own x(t) delayed, per ms).
"""
import argparse
import re
import os
import shutil
import sys
import tomllib

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import averaging  # noqa: E402
import error_vs_cost  # noqa: E402
import readers  # noqa: E402
from published import nrmse  # noqa: E402
# the ladder's definition is the driver's (sweeps/fidelity.py): its checks too
sys.path.insert(0, os.path.join(os.path.dirname(HERE), "sweeps"))
from fidelity import ensembles, other_references  # noqa: E402

import matplotlib  # noqa: E402

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

# issue 5's target: a preset within this NRMSE of the reference on both curves
# (below the paper's own simulation-experiment error), at this many times less run time
TARGET_NRMSE, TARGET_SPEEDUP = 0.03, 20.0
# the roll-off's time: when x passes this fraction of the reference mean's
# largest x (20 %: past the first, noisy, millimetres, well before the end)
ROLL_LEVEL = 0.2
RAW = ("trajectory.dat", "release.summary", "bed.summary", "bed.params.in")
LOGS = ("log.pour", "log.release")
# the lines of a log the report and a reader need (collect keeps only these)
KEEP = re.compile(r"^(LAMMPS \(|Loop time|.*% CPU use|Total wall time|timestep rule|WARNING|ERROR|relaxing|"
                  r"intruder|BED|RELEASE)")


def curves(run_dir):
    tr = readers.read_trajectory(os.path.join(run_dir, "trajectory.dat"))
    return tr["time"], tr["penetration"], tr["horizontal"], tr.meta


def walltime(path):
    return float(readers.read_summary(path)["walltime"])


def job_logs(job_dir, name):
    """The job's log NAME and the logs of its runs cut off before a resume
    (NAME.cut-K); for each, the log itself or else its excerpt (.excerpt)."""
    if not os.path.isdir(job_dir):
        return []
    found = [f for f in sorted(os.listdir(job_dir)) if re.fullmatch(re.escape(name) + r"(\.cut-\d+)?(\.excerpt)?", f)]
    return [os.path.join(job_dir, f) for f in found
            if not (f.endswith(".excerpt") and f[:-len(".excerpt")] in found)]


def cpu_seconds(job_dir):
    """CPU seconds of every run loop in the job's log (loop time x CPU use x
    ranks), and in the logs of its runs cut off before a resume: what the job
    costs on a free core, whatever else the machine ran."""
    for name in LOGS:
        paths = job_logs(job_dir, name)
        if not paths:
            continue
        total = 0.0
        for path in paths:
            loop = None
            with open(path, errors="replace") as f:
                for line in f:
                    m = re.match(r"Loop time of ([0-9.eE+-]+) on (\d+) procs", line)
                    if m:
                        loop = float(m.group(1)) * int(m.group(2))
                        continue
                    m = re.match(r"\s*([0-9.]+)% CPU use", line)
                    if m and loop is not None:
                        total += loop * float(m.group(1)) / 100.0
                        loop = None
        return total
    raise ValueError(f"{job_dir}: no log")


def compare(run, ref):
    """nrmse of z and x of run against ref: RMSE over the time both cover,
    over the largest |value| of the whole ref curve (a run shorter than its
    reference, e.g. 0.05 s of an 0.15 s one, is measured on the scale of the
    whole motion, not of its first, nearly still, part)."""
    t, z, x, _ = run
    tr, zr, xr, _ = ref
    return [nrmse(t, z, tr, zr), nrmse(t, x, tr, xr)]


def scatter(group):
    """RMS over time of the across-seed sample std, over the max |mean|; z and x."""
    hi = min(c[0][-1] for c in group)
    grid = np.linspace(0.0, hi, 400)
    out = []
    for k in (1, 2):
        ys = np.array([np.interp(grid, c[0], c[k]) for c in group])
        sd = ys.std(axis=0, ddof=1)
        out.append(float(np.sqrt(np.mean(sd ** 2)) / np.max(np.abs(ys.mean(axis=0)))))
    return out


def stop_reason(job_dir):
    for name in ("log.release", "log.release.excerpt"):
        try:
            with open(os.path.join(job_dir, name), errors="replace") as f:
                errs = [line.strip() for line in f if line.startswith("ERROR")]
            if errs:
                return errs[-1].split(" (/")[0].replace("ERROR: ", "")[:100] + " ..."
        except OSError:
            pass
    return "no error line"


def ensemble_means(members, done):
    """Mean curves of the runs on a common time grid (up to the shortest), the
    standard error of the mean at each time, z and x: (grid, [mean_z, mean_x], [se_z, se_x])."""
    hi = min(done[m][0][-1] for m in members)
    grid = np.linspace(0.0, hi, 400)
    means, ses = [], []
    for k in (1, 2):
        ys = np.array([np.interp(grid, done[m][0], done[m][k]) for m in members])
        means.append(ys.mean(axis=0))
        ses.append(ys.std(axis=0, ddof=1) / np.sqrt(len(members)))
    return grid, means, ses


def passing_time(t, x, level):
    """The first time x(t) reaches level (linear between rows), or nan."""
    k = np.flatnonzero(x >= level)
    if not len(k):
        return float("nan")
    k = k[0]
    if k == 0:
        return float(t[0])
    return float(t[k - 1] + (level - x[k - 1]) * (t[k] - t[k - 1]) / (x[k] - x[k - 1]))


def roll_level(ens, done, stopped=()):
    """x at which the roll-off is timed: ROLL_LEVEL of the largest x of the
    reference ensemble's mean (of the reference run without ensembles)."""
    members = [m for m in ens.get("reference", []) if m in done and m not in stopped]
    if len(members) >= 2:
        return ROLL_LEVEL * float(np.max(ensemble_means(members, done)[1][1]))
    return ROLL_LEVEL * float(np.max(done["reference"][2]))


def bed_seed(meta):
    """The bed seed of a trajectory's header, as written (1, not 1.0)."""
    v = meta.get("seed", "?")
    return f"{v:g}" if isinstance(v, float) else str(v)


def rolloff_plot(runs, done, stopped, level, path):
    """Roll-off time (x passes level) of every full-length run that changes
    only numerics (not the body, width or count axes) against its E, one
    colour per bed seed, with its least-squares line: the E trend next to the
    bed-to-bed and round-off scatter. Returns ({run: ms}, the line's fit)."""
    times = {}
    fig, ax = plt.subplots(figsize=(6.4, 4.2), constrained_layout=True)
    seeds, labelled = sorted({bed_seed(done[n][3]) for n in done}), set()
    for n, (t, _, x, meta) in done.items():
        if n in stopped or t[-1] < done["reference"][0][-1] - 0.005 or \
                runs[n]["axis"] not in ("reference", "E", "bed", "safety", "scatter", "check", "roundoff"):
            continue
        ms = passing_time(t, x, level) * 1e3
        if not np.isfinite(ms):
            continue
        times[n] = ms
        seed = bed_seed(meta)
        ax.plot(float(meta.get("E", np.nan)), ms, "o", color=f"C{seeds.index(seed) % 10}",
                ms=8 if n in ("reference", "paperbed") else 5,
                label=None if seed in labelled else f"bed seed {seed}")
        labelled.add(seed)
    fit = rolloff_trend(done, times)
    if fit:
        e = np.array([float(done[n][3]["E"]) for n in times])
        g = np.geomspace(e.min(), e.max(), 20)
        ax.plot(g, fit[0] * np.log10(g) + fit[2], "k--", lw=1,
                label=f"{fit[0]:.1f} +- {fit[1]:.1f} ms per decade of E")
    ax.set_xscale("log")
    ax.set_xlabel("E of the release (Pa)")
    ax.set_ylabel(f"roll-off: x passes {level * 1e3:.1f} mm (ms)")
    ax.legend(fontsize=8)
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return times, fit


def rolloff_trend(done, times):
    """Least-squares line of roll-off time (ms) against log10 E over the timed
    runs: (slope, its standard error, intercept), or None with fewer than three
    runs or stiffnesses."""
    e = np.array([float(done[n][3].get("E", np.nan)) for n in times])
    ms = np.array(list(times.values()))
    ok = np.isfinite(e) & (e > 0)
    if ok.sum() < 3 or len(set(e[ok])) < 2:
        return None
    (a, b), cov = np.polyfit(np.log10(e[ok]), ms[ok], 1, cov=True)
    return float(a), float(np.sqrt(cov[0, 0])), float(b)


def shift_cost(t, x, ms=3.0):
    """NRMSE of x(t) against itself delayed by `ms` ms, per ms of delay: what
    a late roll-off costs on the x curve (linear for delays of a few ms)."""
    late = np.interp(t - ms * 1e-3, t, x, left=x[0])
    return nrmse(t, late, t, x) / ms


def ensemble_table(ens, done, cost, stopped=()):
    """Each ensemble's mean curves against the reference ensemble's: NRMSE of the
    means, and for scale the standard error of that difference (RMS over time of
    the two means' standard errors combined, over the reference mean's largest
    |value|); cost per run (CPU s, pour and release); and when the roll-off
    happens, in physical units: the time x passes ROLL_LEVEL of the reference
    mean's largest x, mean over the runs +- its standard error, and how much
    later than the reference's (+- the combined error). Runs that stopped (or are
    still running) are left out. Markdown."""
    if "reference" not in ens:
        return ""
    have = {n: [m for m in ms if m in done and m not in stopped] for n, ms in ens.items()}
    if len(have["reference"]) < 2:
        return ""
    g0, m0, s0 = ensemble_means(have["reference"], done)
    out = ["\nMeans over beds (`ensembles`): each setting's mean curves against the reference "
           f"setting's ({', '.join(have['reference'])}), NRMSE of the means +- the standard error "
           "of their difference; x passes "
           f"{100 * ROLL_LEVEL:.0f} % of the reference mean's largest x: when (mean +- standard error over the "
           "runs), and how much later than in the reference runs.\n\n"
           "| ensemble | runs | CPU s per run | reference / it | NRMSE z | NRMSE x | roll-off (ms) | later (ms) |\n"
           "| --- | --- | --- | --- | --- | --- | --- | --- |\n"]
    c0 = np.mean([sum(cost[m]) for m in have["reference"]])
    level = roll_level(ens, done, stopped)

    def roll(ms):
        ts = np.array([passing_time(done[m][0], done[m][2], level) for m in ms]) * 1e3
        return ts.mean(), ts.std(ddof=1) / np.sqrt(len(ts))
    r0 = roll(have["reference"])
    fits = []
    for n, ms in have.items():
        if len(ms) < 2:
            continue
        g, m, se = ensemble_means(ms, done)
        c = np.mean([sum(cost[x]) for x in ms])
        cols, errs = [], []
        for k in range(2):
            if n == "reference":    # its own mean's standard error
                cols.append(f"- (+- {np.sqrt(np.mean(s0[k] ** 2)) / np.max(np.abs(m0[k])):.4f})")
                continue
            e = nrmse(g, m[k], g0, m0[k])
            errs.append(e)
            both = np.sqrt(np.interp(g0, g, se[k]) ** 2 + s0[k] ** 2)
            cols.append(f"{e:.4f} +- {np.sqrt(np.mean(both ** 2)) / np.max(np.abs(m0[k])):.4f}")
        r = roll(ms)
        later = "-" if n == "reference" else f"{r[0] - r0[0]:.1f} +- {np.hypot(r[1], r0[1]):.1f}"
        out.append(f"| {n} | {', '.join(ms)} | {c:.0f} | {c0 / c:.1f} | {cols[0]} | {cols[1]} | "
                   f"{r[0]:.1f} +- {r[1]:.1f} | {later} |\n")
        if errs and max(errs) <= TARGET_NRMSE:
            fits.append((n, c0 / c))
    met = any(r >= TARGET_SPEEDUP for _, r in fits)
    out.append(f"\nTarget on the means (within {TARGET_NRMSE} of the reference's on both curves at "
               f"{TARGET_SPEEDUP:g}x less CPU time per run): {'met' if met else 'not met'}; within {TARGET_NRMSE}: "
               f"{', '.join(f'`{n}` {r:.1f}x' for n, r in fits) or 'none'}.\n")
    return "".join(out)


def candidates(runs, done, stopped, y):
    """The settings measured against yardstick y: run as long as it, not
    stopped, not a repeat on another bed (axes scatter and check), not y."""
    return [n for n in done if n != y and n not in stopped and runs[n]["axis"] not in ("scatter", "check")
            and done[n][0][-1] >= done[y][0][-1] - 0.005]


def target(runs, done, cost, stopped, yardsticks):
    """Issue 5's target against each yardstick: the settings within TARGET_NRMSE
    of it on both curves, cheapest first, with how many times less CPU time
    they take; markdown (candidates: `candidates`)."""
    out = [f"\nTarget: within {TARGET_NRMSE} on both curves at {TARGET_SPEEDUP:g}x less CPU time (pour and release).\n"]
    for y in yardsticks:
        ycost = sum(cost[y])
        fits = []
        for n in candidates(runs, done, stopped, y):
            ez, ex = compare(done[n], done[y])
            if ez <= TARGET_NRMSE and ex <= TARGET_NRMSE:
                fits.append((ycost / sum(cost[n]), n, ez, ex))
        fits.sort(reverse=True)
        met = [f for f in fits if f[0] >= TARGET_SPEEDUP]
        within = ", ".join(f"`{n}` {r:.1f}x (z {ez:.4f}, x {ex:.4f})" for r, n, ez, ex in fits) or "none"
        out.append(f"- against `{y}` ({ycost:.0f} CPU s): {'met' if met else 'not met'}; within {TARGET_NRMSE}: {within}\n")
    return "".join(out)


def num4(v):
    return "-" if not np.isfinite(v) else f"{v:.4f}"


def collect(d, src, dest):
    for kind, names in (("beds", d["beds"]), ("runs", d["runs"])):
        for n in list(names) + [n + ".partial" for n in names]:
            s = os.path.join(src, kind, n)
            if not os.path.isdir(s) or (n.endswith(".partial") and os.path.isdir(s[:-len(".partial")])):
                continue
            t = os.path.join(dest, kind, n)
            os.makedirs(t, exist_ok=True)
            for f in RAW:
                if os.path.exists(os.path.join(s, f)):
                    shutil.copy2(os.path.join(s, f), os.path.join(t, f))
            for f in LOGS:    # and the logs of runs cut off before a resume
                for path in job_logs(s, f):
                    if path.endswith(".excerpt"):
                        continue
                    with open(path, errors="replace") as src_f, \
                            open(os.path.join(t, os.path.basename(path) + ".excerpt"), "w") as dst:
                        dst.writelines(line for line in src_f if KEEP.match(line))
    if os.path.exists(os.path.join(src, "manifest.json")):
        shutil.copy2(os.path.join(src, "manifest.json"), os.path.join(dest, "manifest.json"))


def report(d, src, outdir):
    runs, done, stopped, where = d["runs"], {}, set(), {}
    for n in runs:
        p = os.path.join(src, "runs", n)
        if not os.path.exists(os.path.join(p, "release.summary")) and os.path.isdir(p + ".partial"):
            p += ".partial"    # a run that stopped (fix dem/guard, ...): its curves up to there
        try:
            done[n] = curves(p)
            where[n] = p
            if p.endswith(".partial"):
                stopped.add(n)
        except (OSError, ValueError, KeyError):
            print(f"fidelity_report: run {n}: no valid trajectory in {p}, left out", file=sys.stderr)
    if "reference" not in done:
        raise ValueError(f"no reference run in {src}/runs")
    cost = {}    # CPU seconds: release (relaxation included), pour of its bed
    for n in done:
        bed = runs[n]["bed"]
        cost[n] = (cpu_seconds(where[n]), cpu_seconds(os.path.join(src, "beds", bed)))
    group = [done[n] for n in done if n == "preset" or runs[n]["axis"] == "scatter"]
    sc = scatter(group) if len(group) >= 2 else [float("nan")] * 2
    # other references (the ladder's `other_references`): every run against each too
    others = other_references(d)
    rows, table = [], []
    ref_total = sum(cost["reference"])
    for n in done:
        against = runs[n].get("against", "reference")
        if n == "reference" or against not in done:
            e = [0.0, 0.0] if n == "reference" else [float("nan")] * 2
        else:
            e = compare(done[n], done[against])
        meta = done[n][3]
        total = sum(cost[n])
        rows.append({"setting": n, "wall_s": total, "nrmse_z": e[0], "nrmse_x": e[1],
                     "scatter_z": sc[0], "scatter_x": sc[1]})
        # and against the preset (one change from it, the rest equal)
        p = compare(done[n], done["preset"]) if "preset" in done and n not in ("preset", "reference") \
            else [float("nan")] * 2
        table.append((n, runs[n].get("label", n) + (f" (stopped at {done[n][0][-1]:.3f} s: {stop_reason(where[n])})"
                                                     if n in stopped else ""), runs[n]["axis"], against if n != "reference" else "-",
                      meta.get("E", "?"), meta.get("dt", "?"), done[n][0][-1], cost[n][1], cost[n][0], total,
                      ref_total / total, e[0], e[1], p[0], p[1],
                      *[v for o in others
                        for v in (compare(done[n], done[o]) if o in done and n != o else [float("nan")] * 2)]))
    os.makedirs(outdir, exist_ok=True)
    csv = os.path.join(outdir, "fidelity.csv")
    with open(csv, "w") as f:
        f.write(",".join(error_vs_cost.COLUMNS) + "\n")
        for r in rows:
            if r["setting"] == "reference" or (np.isfinite(r["nrmse_z"]) and runs[r["setting"]]["axis"] not in ("scatter", "check")
                                                and r["setting"] not in stopped):
                f.write(",".join([r["setting"]] + [f"{r[k]:.6g}" for k in error_vs_cost.COLUMNS[1:]]) + "\n")
    md = os.path.join(outdir, "fidelity.md")
    with open(md, "w") as f:
        extra = "".join(f" z vs {o} | x vs {o} |" for o in others)
        f.write("| run | setting | axis | against | E (Pa) | dt (s) | t_end (s) | pour (CPU s) | release (CPU s) "
                "| total (CPU s) | reference / total | NRMSE z | NRMSE x | z vs preset | x vs preset |" + extra + "\n")
        f.write("| --- " * (15 + 2 * len(others)) + "|\n")
        for r in table:
            cost_cols = (f"{r[8]:.0f} | {r[9]:.0f} | {r[10]:.1f}" if r[0] not in stopped else "- | - | -")
            f.write(f"| {r[0]} | {r[1]} | {r[2]} | {r[3]} | {r[4]:.3g} | {r[5]:.4g} | {r[6]:.3f} | {r[7]:.0f} | "
                    f"{cost_cols} | {num4(r[11])} | {num4(r[12])} | {num4(r[13])} | {num4(r[14])} |"
                    + "".join(f" {num4(v)} |" for v in r[15:]) + "\n")
        f.write(f"\nSeed-to-seed scatter of one run ({len(group)} beds of the preset): "
                f"z {sc[0]:.4f}, x {sc[1]:.4f}.\n")
        f.write(target(runs, done, cost, stopped, ["reference"] + [o for o in others if o in done]))
        f.write(ensemble_table(ensembles(d), done, cost, stopped))
        level = roll_level(ensembles(d), done, stopped)
        times, fit = rolloff_plot(runs, done, stopped, level, os.path.join(outdir, "fidelity_rolloff.png"))
        f.write(f"\nRoll-off time of each run (x passes {level * 1e3:.2f} mm; `fidelity_rolloff.png`), ms: "
                + ", ".join(f"{n} {v:.1f}" for n, v in sorted(times.items(), key=lambda kv: (kv[1], kv[0]))) + ".\n")
        by_commit = {}
        for n in done:
            meta = done[n][3]
            by_commit.setdefault((str(meta.get("commit", "?")), str(meta.get("lammps", "?"))), []).append(n)
        f.write("\nWhere the runs come from (their trajectory headers): "
                + "; ".join(f"commit {c} (lammps {v}): {', '.join(ns)}" for (c, v), ns in by_commit.items()) + ".\n")
        per_ms = {y: shift_cost(done[y][0], done[y][2]) for y in ["reference"] + [o for o in others if o in done]}
        f.write("\nWhat a late roll-off costs in x: NRMSE per ms of delay of the curve, "
                + ", ".join(f"{v:.4f} against `{y}` ({TARGET_NRMSE / v:.1f} ms for {TARGET_NRMSE})"
                            for y, v in per_ms.items()) + ".")
        if fit:
            f.write(f" The roll-off comes {-fit[0]:.1f} +- {fit[1]:.1f} ms sooner per decade of E (least squares "
                    f"over the {len(times)} runs timed), so x within {TARGET_NRMSE} of `reference` needs E within "
                    f"{TARGET_NRMSE / per_ms['reference'] / max(-fit[0], 1e-9):.2f} decades of its E.")
        f.write("\n")
    png = error_vs_cost.plot(error_vs_cost.read_table(csv), os.path.join(outdir, "fidelity.png"),
                             speedup=TARGET_SPEEDUP)
    # and against each other reference: fidelity_vs_NAME.csv and .png
    for o in [o for o in others if o in done and o not in stopped]:
        path = os.path.join(outdir, f"fidelity_vs_{o}.csv")
        with open(path, "w") as f:
            f.write(",".join(error_vs_cost.COLUMNS) + "\n")
            measured = set(candidates(runs, done, stopped, o))
            for n in [n for n in done if n == o or n in measured]:
                e = [0.0, 0.0] if n == o else compare(done[n], done[o])
                f.write(",".join([n] + [f"{v:.6g}" for v in (sum(cost[n]), *e, *sc)]) + "\n")
        error_vs_cost.plot(error_vs_cost.read_table(path), path[:-len(".csv")] + ".png", speedup=TARGET_SPEEDUP)
    curves_png = curves_figure(runs, done, ensembles(d), os.path.join(outdir, "fidelity_curves.png"))
    return csv, md, png, curves_png


def curves_figure(runs, done, ens, path):
    """z(t) and x(t): each ensemble as its mean and its 95 % interval (one colour, in the legend), the runs outside any ensemble as thin grey
    lines, the reference bold; the legend under the panels, so no data is
    covered whatever the number of runs."""
    fig, axs = plt.subplots(1, 2, figsize=(11, 4.6))
    members = {m for ms in ens.values() for m in ms}
    for n, (t, z, x, _) in done.items():
        if n in members:
            continue
        style = dict(lw=2.2, color="k", label=runs[n].get("label", n), zorder=3) if n == "reference" else \
            dict(lw=0.7, color="0.6", zorder=1)
        axs[0].plot(t, z * 1e3, **style)
        style.pop("label", None)
        axs[1].plot(t, x * 1e3, **style)
    if any(n not in members and n != "reference" for n in done):
        axs[0].plot([], [], lw=0.7, color="0.6", label="single runs (one setting, one bed)")
    for name, ms in ens.items():
        have = [m for m in ms if m in done]
        if not have:
            continue
        for k, a in ((1, axs[0]), (2, axs[1])):
            avg = averaging.seed_average([(done[m][0], done[m][k] * 1e3) for m in have])
            line, = a.plot(avg["t"], avg["mean"], lw=1.8 if name == "reference" else 1.4, zorder=2,
                           label=f"{name}: mean of {avg['n']} beds (band: its 95 % interval)" if k == 1 else None)
            a.fill_between(avg["t"], avg["lo"], avg["hi"], color=line.get_color(), alpha=0.2, lw=0)
    axs[0].set_ylabel("penetration z (mm)")
    axs[1].set_ylabel("horizontal displacement x (mm)")
    for a in axs:
        a.set_xlabel("time (s)")
    handles, labels = axs[0].get_legend_handles_labels()
    ncol = 2 if len(labels) > 3 else 1
    fig.legend(handles, labels, loc="lower center", ncol=ncol, fontsize=8, frameon=False)
    rows = -(-len(labels) // ncol)
    fig.subplots_adjust(left=0.07, right=0.98, top=0.96, bottom=0.14 + 0.045 * rows, wspace=0.25)
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("definition")
    ap.add_argument("dir")
    ap.add_argument("-o", "--outdir", default=None)
    ap.add_argument("--collect", default=None, help="copy the raw data of DIR to this directory first")
    a = ap.parse_args(argv)
    with open(a.definition, "rb") as f:
        d = tomllib.load(f)
    src = a.dir
    if a.collect:
        collect(d, a.dir, a.collect)
        src = a.collect
    try:
        for p in report(d, src, a.outdir or src):
            print(p)
    except ValueError as e:
        print(f"fidelity_report: {e}", file=sys.stderr)
        return 2
    with open(os.path.join(a.outdir or src, "fidelity.md")) as f:
        print(f.read())
    return 0


if __name__ == "__main__":
    sys.exit(main())
