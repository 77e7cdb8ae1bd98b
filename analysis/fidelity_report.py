"""The fidelity ladder's report: error of each setting against the reference, and its cost.

usage:
  python -m analysis.fidelity_report LADDER.toml DIR [-o OUT] [--collect DEST]

DIR holds the ladder's outputs (python -m sweeps.fidelity run: DIR/beds/NAME,
DIR/runs/NAME), or the raw data committed from them (--collect: trajectory,
summaries and bed parameters of every job, nothing else), so the report can be
regenerated without rerunning anything.

For every run: the normalised RMSE (the paper's measure, analysis.published.nrmse:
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

Writes, to OUT (default DIR), fidelity.csv (analysis.error_vs_cost's columns),
fidelity.md (the table), fidelity.png (error against cost, log-log), the same
against each of `other_references` that ran as long as the reference
(fidelity_vs_NAME.csv and .png; full-length runs only),
fidelity_curves.png (the curves) and fidelity_rolloff.png (when
each run's x passes 20 % of the reference's, against its E, with the least-squares
line; fidelity.md states its slope and what a delay costs in x: the NRMSE of
the yardstick's own x(t) delayed, per ms).
"""
import argparse
import os
import re
import shutil
import sys
from dataclasses import dataclass, field
from typing import NamedTuple

import matplotlib
import numpy as np

from analysis import averaging, error_vs_cost, readers
from analysis.published import nrmse
# the ladder's definition is the driver's (sweeps.fidelity): its checks too
from sweeps.fidelity import DefinitionError, ensembles, load, other_references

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


@dataclass
class Curves:
    """One release's penetration z(t), horizontal displacement x(t) and header."""
    t: np.ndarray
    z: np.ndarray
    x: np.ndarray
    meta: dict = field(default_factory=dict)

    def column(self, k):
        return self.z if k == "z" else self.x


class Errors(NamedTuple):
    """NRMSE of z(t) and of x(t)."""
    z: float
    x: float


NO_ERRORS = Errors(float("nan"), float("nan"))


class Cost(NamedTuple):
    """CPU seconds of a run's release (relaxation included) and of its bed's pour."""
    release: float
    pour: float

    @property
    def total(self):
        return self.release + self.pour


@dataclass
class Row:
    """A run's line of the table."""
    run: str
    setting: str
    axis: str
    against: str
    E: object
    dt: object
    t_end: float
    cost: Cost
    speedup: float
    error: Errors
    vs_preset: Errors
    vs_others: list


class Fit(NamedTuple):
    """A setting within the target of a yardstick."""
    speedup: float
    run: str
    error: Errors


def curves(run_dir):
    tr = readers.read_trajectory(os.path.join(run_dir, "trajectory.dat"))
    return Curves(tr["time"], tr["penetration"], tr["horizontal"], tr.meta)


def job_logs(job_dir, name):
    """The job's log NAME and the logs of its runs cut off before a resume
    (NAME.cut-K); for each, the log itself or else its excerpt (.excerpt)."""
    if not os.path.isdir(job_dir):
        return []
    found = [f for f in sorted(os.listdir(job_dir)) if re.fullmatch(re.escape(name) + r"(\.cut-\d+)?(\.excerpt)?", f)]
    return [os.path.join(job_dir, f) for f in found
            if not (f.endswith(".excerpt") and f[:-len(".excerpt")] in found)]


def cpu_seconds(job_dir):
    """CPU seconds of every run loop in the job's log (readers.read_cpu_seconds),
    and in the logs of its runs cut off before a resume: what the job costs on
    a free core, whatever else the machine ran."""
    for name in LOGS:
        paths = job_logs(job_dir, name)
        if paths:
            return sum(readers.read_cpu_seconds(p) for p in paths)
    raise ValueError(f"{job_dir}: no log")


def compare(run, ref):
    """nrmse of z and x of run against ref: RMSE over the time both cover,
    over the largest |value| of the whole ref curve (a run shorter than its
    reference, e.g. 0.05 s of an 0.15 s one, is measured on the scale of the
    whole motion, not of its first, nearly still, part)."""
    return Errors(nrmse(run.t, run.z, ref.t, ref.z), nrmse(run.t, run.x, ref.t, ref.x))


class Means(NamedTuple):
    """Mean curves on a common grid and the standard error of the mean at each time."""
    t: np.ndarray
    z: np.ndarray
    x: np.ndarray
    se_z: np.ndarray
    se_x: np.ndarray
    n: int

    def mean(self, k):
        return self.z if k == "z" else self.x

    def se(self, k):
        return self.se_z if k == "z" else self.se_x


def means(group):
    """The curves' seed averages (analysis.averaging) on 400 times from 0 to
    the shortest one's end."""
    grid = np.linspace(0.0, min(c.t[-1] for c in group), 400)
    az = averaging.seed_average([(c.t, c.z) for c in group], grid=grid)
    ax = averaging.seed_average([(c.t, c.x) for c in group], grid=grid)
    return Means(grid, az["mean"], ax["mean"], az["sem"], ax["sem"], az["n"])


def scatter(group):
    """RMS over time of the across-seed sample std, over the max |mean|; z and x."""
    m = means(group)
    sd = {k: m.se(k) * np.sqrt(m.n) for k in "zx"}
    return Errors(*(float(np.sqrt(np.mean(sd[k] ** 2)) / np.max(np.abs(m.mean(k)))) for k in "zx"))


def stop_reason(job_dir):
    for name in ("log.release", "log.release.excerpt"):
        try:
            err = readers.last_error(os.path.join(job_dir, name))
        except OSError:
            continue
        if err:
            return err.split(" (/")[0].replace("ERROR: ", "")[:100] + " ..."
    return "no error line"


def ensemble_means(members, done):
    """Mean curves of the runs on a common time grid (up to the shortest) and
    the standard error of the mean at each time (Means)."""
    return means([done[m] for m in members])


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
        return ROLL_LEVEL * float(np.max(ensemble_means(members, done).x))
    return ROLL_LEVEL * float(np.max(done["reference"].x))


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
    seeds, labelled = sorted({bed_seed(done[n].meta) for n in done}), set()
    for n, c in done.items():
        meta = c.meta
        if n in stopped or c.t[-1] < done["reference"].t[-1] - 0.005 or \
                runs[n]["axis"] not in ("reference", "E", "bed", "safety", "scatter", "check", "roundoff"):
            continue
        ms = passing_time(c.t, c.x, level) * 1e3
        if not np.isfinite(ms):
            continue
        times[n] = ms
        seed = bed_seed(meta)
        ax.plot(float(meta.get("E", np.nan)), ms, "o", color=f"C{seeds.index(seed) % 10}",
                ms=8 if n in ("reference", "paperbed") else 5,
                label=None if seed in labelled else f"bed seed {seed}")
        labelled.add(seed)
    fit = rolloff_trend(stiffness(done), times)
    if fit:
        e = np.array([float(done[n].meta["E"]) for n in times])
        g = np.geomspace(e.min(), e.max(), 20)
        ax.plot(g, fit.slope * np.log10(g) + fit.intercept, "k--", lw=1,
                label=f"{fit.slope:.1f} +- {fit.slope_se:.1f} ms per decade of E")
    ax.set_xscale("log")
    ax.set_xlabel("E of the release (Pa)")
    ax.set_ylabel(f"roll-off: x passes {level * 1e3:.1f} mm (ms)")
    ax.legend(fontsize=8)
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return times, fit


def stiffness(done):
    """E of each run's release, from its trajectory's header (nan if none)."""
    return {n: float(c.meta.get("E", np.nan)) for n, c in done.items()}


class Trend(NamedTuple):
    """Least-squares line of roll-off time (ms) against log10 E."""
    slope: float
    slope_se: float
    intercept: float


def rolloff_trend(E, times):
    """Least-squares line of roll-off time (ms) against log10 E (E: run -> its
    E) over the timed runs (Trend), or None with fewer than three runs or
    stiffnesses."""
    e = np.array([E.get(n, np.nan) for n in times])
    ms = np.array(list(times.values()))
    ok = np.isfinite(e) & (e > 0)
    if ok.sum() < 3 or len(set(e[ok])) < 2:
        return None
    (a, b), cov = np.polyfit(np.log10(e[ok]), ms[ok], 1, cov=True)
    return Trend(float(a), float(np.sqrt(cov[0, 0])), float(b))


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
    m0 = ensemble_means(have["reference"], done)
    out = ["\nMeans over beds (`ensembles`): each setting's mean curves against the reference "
           f"setting's ({', '.join(have['reference'])}), NRMSE of the means +- the standard error "
           "of their difference; x passes "
           f"{100 * ROLL_LEVEL:.0f} % of the reference mean's largest x: when (mean +- standard error over the "
           "runs), and how much later than in the reference runs.\n\n"
           "| ensemble | runs | CPU s per run | reference / it | NRMSE z | NRMSE x | roll-off (ms) | later (ms) |\n"
           "| --- | --- | --- | --- | --- | --- | --- | --- |\n"]
    c0 = np.mean([cost[m].total for m in have["reference"]])
    level = roll_level(ens, done, stopped)

    def roll(ms):
        """When x passes level: mean over the runs and its standard error (ms)."""
        ts = np.array([passing_time(done[m].t, done[m].x, level) for m in ms]) * 1e3
        return ts.mean(), ts.std(ddof=1) / np.sqrt(len(ts))
    r0_mean, r0_se = roll(have["reference"])
    fits = []    # (ensemble, speedup) within the target
    for n, ms in have.items():
        if len(ms) < 2:
            continue
        m = ensemble_means(ms, done)
        c = np.mean([cost[x].total for x in ms])
        cols, errs = [], []
        for k in "zx":
            if n == "reference":    # its own mean's standard error
                cols.append(f"- (+- {np.sqrt(np.mean(m0.se(k) ** 2)) / np.max(np.abs(m0.mean(k))):.4f})")
                continue
            e = nrmse(m.t, m.mean(k), m0.t, m0.mean(k))
            errs.append(e)
            both = np.sqrt(np.interp(m0.t, m.t, m.se(k)) ** 2 + m0.se(k) ** 2)
            cols.append(f"{e:.4f} +- {np.sqrt(np.mean(both ** 2)) / np.max(np.abs(m0.mean(k))):.4f}")
        r_mean, r_se = roll(ms)
        later = "-" if n == "reference" else f"{r_mean - r0_mean:.1f} +- {np.hypot(r_se, r0_se):.1f}"
        out.append(f"| {n} | {', '.join(ms)} | {c:.0f} | {c0 / c:.1f} | {cols[0]} | {cols[1]} | "
                   f"{r_mean:.1f} +- {r_se:.1f} | {later} |\n")
        if errs and max(errs) <= TARGET_NRMSE:
            fits.append((n, c0 / c))
    met = any(speedup >= TARGET_SPEEDUP for _, speedup in fits)
    out.append(f"\nTarget on the means (within {TARGET_NRMSE} of the reference's on both curves at "
               f"{TARGET_SPEEDUP:g}x less CPU time per run): {'met' if met else 'not met'}; within {TARGET_NRMSE}: "
               f"{', '.join(f'`{n}` {speedup:.1f}x' for n, speedup in fits) or 'none'}.\n")
    return "".join(out)


def candidates(runs, done, stopped, y):
    """The settings measured against yardstick y: run as long as it, not
    stopped, not a repeat on another bed (axes scatter and check), not y."""
    return [n for n in done if n != y and n not in stopped and runs[n]["axis"] not in ("scatter", "check")
            and done[n].t[-1] >= done[y].t[-1] - 0.005]


def target(runs, done, cost, stopped, yardsticks):
    """Issue 5's target against each yardstick: the settings within TARGET_NRMSE
    of it on both curves, cheapest first, with how many times less CPU time
    they take; markdown (candidates: `candidates`)."""
    out = [f"\nTarget: within {TARGET_NRMSE} on both curves at {TARGET_SPEEDUP:g}x less CPU time (pour and release).\n"]
    for y in yardsticks:
        ycost = cost[y].total
        fits = []
        for n in candidates(runs, done, stopped, y):
            e = compare(done[n], done[y])
            if e.z <= TARGET_NRMSE and e.x <= TARGET_NRMSE:
                fits.append(Fit(ycost / cost[n].total, n, e))
        fits.sort(key=lambda f: (f.speedup, f.run), reverse=True)
        met = [f for f in fits if f.speedup >= TARGET_SPEEDUP]
        within = ", ".join(f"`{f.run}` {f.speedup:.1f}x (z {f.error.z:.4f}, x {f.error.x:.4f})" for f in fits) or "none"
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
    cost = {n: Cost(release=cpu_seconds(where[n]), pour=cpu_seconds(os.path.join(src, "beds", runs[n]["bed"])))
            for n in done}
    group = [done[n] for n in done if n == "preset" or runs[n]["axis"] == "scatter"]
    sc = scatter(group) if len(group) >= 2 else NO_ERRORS
    # other references (the ladder's `other_references`): every run against each too
    others = other_references(d)
    rows, table = [], []
    ref_total = cost["reference"].total
    for n in done:
        against = runs[n].get("against", "reference")
        if n == "reference" or against not in done:
            e = Errors(0.0, 0.0) if n == "reference" else NO_ERRORS
        else:
            e = compare(done[n], done[against])
        meta = done[n].meta
        total = cost[n].total
        rows.append({"setting": n, "wall_s": total, "nrmse_z": e.z, "nrmse_x": e.x,
                     "scatter_z": sc.z, "scatter_x": sc.x})
        # and against the preset (one change from it, the rest equal)
        p = compare(done[n], done["preset"]) if "preset" in done and n not in ("preset", "reference") else NO_ERRORS
        label = runs[n].get("label", n)
        if n in stopped:
            label += f" (stopped at {done[n].t[-1]:.3f} s: {stop_reason(where[n])})"
        table.append(Row(run=n, setting=label, axis=runs[n]["axis"], against=against if n != "reference" else "-",
                         E=meta.get("E", "?"), dt=meta.get("dt", "?"), t_end=done[n].t[-1], cost=cost[n],
                         speedup=ref_total / total, error=e, vs_preset=p,
                         vs_others=[compare(done[n], done[o]) if o in done and n != o else NO_ERRORS
                                    for o in others]))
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
            cost_cols = (f"{r.cost.release:.0f} | {r.cost.total:.0f} | {r.speedup:.1f}" if r.run not in stopped
                         else "- | - | -")
            f.write(f"| {r.run} | {r.setting} | {r.axis} | {r.against} | {r.E:.3g} | {r.dt:.4g} | {r.t_end:.3f} | "
                    f"{r.cost.pour:.0f} | {cost_cols} | {num4(r.error.z)} | {num4(r.error.x)} | "
                    f"{num4(r.vs_preset.z)} | {num4(r.vs_preset.x)} |"
                    + "".join(f" {num4(e.z)} | {num4(e.x)} |" for e in r.vs_others) + "\n")
        f.write(f"\nSeed-to-seed scatter of one run ({len(group)} beds of the preset): "
                f"z {sc.z:.4f}, x {sc.x:.4f}.\n")
        f.write(target(runs, done, cost, stopped, ["reference"] + [o for o in others if o in done]))
        f.write(ensemble_table(ensembles(d), done, cost, stopped))
        level = roll_level(ensembles(d), done, stopped)
        times, fit = rolloff_plot(runs, done, stopped, level, os.path.join(outdir, "fidelity_rolloff.png"))
        f.write(f"\nRoll-off time of each run (x passes {level * 1e3:.2f} mm; `fidelity_rolloff.png`), ms: "
                + ", ".join(f"{n} {v:.1f}" for n, v in sorted(times.items(), key=lambda kv: (kv[1], kv[0]))) + ".\n")
        by_commit = {}
        for n in done:
            meta = done[n].meta
            by_commit.setdefault((str(meta.get("commit", "?")), str(meta.get("lammps", "?"))), []).append(n)
        f.write("\nWhere the runs come from (their trajectory headers): "
                + "; ".join(f"commit {c} (lammps {v}): {', '.join(ns)}" for (c, v), ns in by_commit.items()) + ".\n")
        per_ms = {y: shift_cost(done[y].t, done[y].x) for y in ["reference"] + [o for o in others if o in done]}
        f.write("\nWhat a late roll-off costs in x: NRMSE per ms of delay of the curve, "
                + ", ".join(f"{v:.4f} against `{y}` ({TARGET_NRMSE / v:.1f} ms for {TARGET_NRMSE})"
                            for y, v in per_ms.items()) + ".")
        if fit:
            f.write(f" The roll-off comes {-fit.slope:.1f} +- {fit.slope_se:.1f} ms sooner per decade of E (least "
                    f"squares over the {len(times)} runs timed), so x within {TARGET_NRMSE} of `reference` needs E "
                    f"within {TARGET_NRMSE / per_ms['reference'] / max(-fit.slope, 1e-9):.2f} decades of its E.")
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
                e = Errors(0.0, 0.0) if n == o else compare(done[n], done[o])
                f.write(",".join([n] + [f"{v:.6g}" for v in (cost[n].total, *e, *sc)]) + "\n")
        error_vs_cost.plot(error_vs_cost.read_table(path), path[:-len(".csv")] + ".png", speedup=TARGET_SPEEDUP)
    curves_png = curves_figure(runs, done, ensembles(d), os.path.join(outdir, "fidelity_curves.png"))
    return csv, md, png, curves_png


def curves_figure(runs, done, ens, path):
    """z(t) and x(t): each ensemble as its mean and its 95 % interval (one colour, in the legend), the runs outside any ensemble as thin grey
    lines, the reference bold; the legend under the panels, so no data is
    covered whatever the number of runs."""
    fig, axs = plt.subplots(1, 2, figsize=(11, 4.6))
    members = {m for ms in ens.values() for m in ms}
    for n, c in done.items():
        if n in members:
            continue
        style = dict(lw=2.2, color="k", label=runs[n].get("label", n), zorder=3) if n == "reference" else \
            dict(lw=0.7, color="0.6", zorder=1)
        axs[0].plot(c.t, c.z * 1e3, **style)
        style.pop("label", None)
        axs[1].plot(c.t, c.x * 1e3, **style)
    if any(n not in members and n != "reference" for n in done):
        axs[0].plot([], [], lw=0.7, color="0.6", label="single runs (one setting, one bed)")
    for name, ms in ens.items():
        have = [m for m in ms if m in done]
        if not have:
            continue
        for k, a in (("z", axs[0]), ("x", axs[1])):
            avg = averaging.seed_average([(done[m].t, done[m].column(k) * 1e3) for m in have])
            line, = a.plot(avg["t"], avg["mean"], lw=1.8 if name == "reference" else 1.4, zorder=2,
                           label=f"{name}: mean of {avg['n']} beds (band: its 95 % interval)" if k == "z" else None)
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
    ap = argparse.ArgumentParser(prog="python -m analysis.fidelity_report", description=__doc__.splitlines()[0])
    ap.add_argument("definition", help="the ladder (sweeps/fidelity.toml)")
    ap.add_argument("dir", help="the ladder's outputs (OUT/NAME of python -m sweeps.fidelity run)")
    ap.add_argument("-o", "--out", default=None, help="where the report goes (default: DIR)")
    ap.add_argument("--collect", default=None, help="copy the raw data of DIR to this directory first")
    a = ap.parse_args(argv)
    try:
        d = load(a.definition)
    except DefinitionError as e:
        print(f"fidelity_report: bad definition: {e}", file=sys.stderr)
        return 2
    src = a.dir
    if a.collect:
        collect(d, a.dir, a.collect)
        src = a.collect
    try:
        for p in report(d, src, a.out or src):
            print(p)
    except ValueError as e:
        print(f"fidelity_report: {e}", file=sys.stderr)
        return 2
    with open(os.path.join(a.out or src, "fidelity.md")) as f:
        print(f.read())
    return 0


if __name__ == "__main__":
    sys.exit(main())
