"""Realizations of one release against realizations of another: is the difference real?

usage: python -m analysis.realizations --until T --runs TRAJ... --against TRAJ... [--every DT]

Each trajectory is one realization of a release (the same bed and parameters,
another rank count, decomposition or seed: round-off or the seed moves the
result). For each group, at the time T every trajectory reached (the largest
row time not after T that all share): the depth (penetration) and the
rotation (angle) there and the largest lateral displacement (horizontal) up
to it, their mean and standard deviation. Then the difference of the means, runs minus against, with the
bound of two standard errors of the difference, 2 sqrt(s1^2/n1 + s2^2/n2)
(about 95 %, analysis.claims's rule): within the bound the groups cannot be
told apart. The against group needs two trajectories at least; a single run
takes the against group's standard deviation as its own (one realization of
the same round-off), so that its bound is 2 s2 sqrt(1 + 1/n2). With --every DT, the
same difference and bound at DT, 2 DT, ... up to that time as well: when a
difference grows past its bound (a bias that builds up in one phase of the
release).

With two runs or more, their scatter as well: the ratio of the two groups'
variances, s1^2 / s2^2, against the points F(n1 - 1, n2 - 1) passes by chance
with 5 % probability (analysis.averaging.f_upper; normal scatter assumed):
above it the runs scatter wider than the against group, below the reciprocal
point narrower, else the two scatters cannot be told apart. The means' bound
above assumes nothing about the two being equal, but a single run's does."""
import argparse
import math
import sys

import numpy as np

from analysis import averaging, claims, readers

# record key: (label, printed unit, factor from SI)
QUANTITIES = {"depth": ("depth", "mm", 1e3), "xmax": ("lateral", "mm", 1e3), "angle": ("angle", "rad", 1.0)}


def records_at(trajectories, until):
    """{'depth', 'xmax', 'angle'} of each trajectory at the common time not after
    `until`, and that time."""
    ends = [float(tr["time"][tr["time"] <= until][-1]) if np.any(tr["time"] <= until) else -np.inf
            for tr in trajectories]
    t_end = min(ends)
    if not np.isfinite(t_end):
        raise ValueError(f"a trajectory has no row at or before {until} s")
    recs = []
    for tr in trajectories:
        m = tr["time"] <= t_end
        recs.append({"depth": float(np.interp(t_end, tr["time"], tr["penetration"])),
                     "xmax": float(np.max(tr["horizontal"][m])),
                     "angle": float(np.interp(t_end, tr["time"], tr["angle"]))})
    return recs, t_end


def compare_groups(runs, against):
    """{key: (difference of the means, its bound)} for depth, xmax and angle;
    each group a list of records_at's records, against two at least, runs one
    at least (a single run scatters as one of against would)."""
    if len(runs) < 1 or len(against) < 2:
        raise ValueError("the against group needs two realizations at least (a standard deviation), "
                         "the runs one at least")
    out = {}
    for key in QUANTITIES:
        if len(runs) == 1:
            # s2 sqrt(1 + 1/n2) = its standard error sqrt(n2 + 1)
            mean, sem = claims._stats(against, key)
            d, se = runs[0][key] - mean, sem * np.sqrt(len(against) + 1.0)
        else:
            d, se = claims._diff(runs, against, key)
        out[key] = (d, 2.0 * se)
    return out


def compare_scatter(runs, against, p=0.05):
    """{key: (s1^2 / s2^2, F(n1-1, n2-1)'s upper p point, 1 / F(n2-1, n1-1)'s)}
    for depth, xmax and angle; each group two records at least."""
    if len(runs) < 2 or len(against) < 2:
        raise ValueError("each group needs two realizations at least (a standard deviation)")
    out = {}
    for key in QUANTITIES:
        v1 = np.array([r[key] for r in runs], float)
        v2 = np.array([r[key] for r in against], float)
        var1, var2 = float(v1.var(ddof=1)), float(v2.var(ddof=1))
        # identical against runs: any scatter of the runs is wider, none is no ratio
        ratio = var1 / var2 if var2 > 0 else (math.inf if var1 > 0 else math.nan)
        out[key] = (ratio,
                    averaging.f_upper(p, len(v1) - 1, len(v2) - 1),
                    1.0 / averaging.f_upper(p, len(v2) - 1, len(v1) - 1))
    return out


def scatter_verdict(ratio, upper, lower):
    if ratio > upper:
        return "wider"
    if ratio < lower:
        return "narrower"
    return "not told apart"


def series(trajectories, n_runs, every, until):
    """[(t, compare_groups at t)] at every, 2 every, ... up to the time
    records_at finds for `until`; the first n_runs trajectories are the runs."""
    t_end = records_at(trajectories, until)[1]
    out = []
    for k in range(1, int(np.floor(t_end / every + 1e-9)) + 1):
        recs, t = records_at(trajectories, k * every)
        out.append((t, compare_groups(recs[:n_runs], recs[n_runs:])))
    return out


def main(argv=None):
    ap = argparse.ArgumentParser(prog="python -m analysis.realizations", description=__doc__.splitlines()[0])
    ap.add_argument("--until", type=float, required=True, help="compare at this time (s), or the last before it")
    ap.add_argument("--runs", nargs="+", required=True)
    ap.add_argument("--against", nargs="+", required=True)
    ap.add_argument("--every", type=float, default=None,
                    help="also print the differences at every this many s up to --until")
    a = ap.parse_args(argv)
    if a.every is not None and not a.every > 0:
        print(f"realizations: --every {a.every}: give a time step > 0 (s)", file=sys.stderr)
        return 2
    try:
        trajectories = [readers.read_trajectory(p) for p in a.runs + a.against]
        if a.every is not None:
            print("time (s)  " + "  ".join(f"{QUANTITIES[key][0]} runs - against, bound ({QUANTITIES[key][1]})"
                                          for key in QUANTITIES))
            for t, diffs in series(trajectories, len(a.runs), a.every, a.until):
                print(f"{t:8.4f}  " + "  ".join(f"{QUANTITIES[key][2] * d:+9.3f} {QUANTITIES[key][2] * b:8.3f}"
                                              f"{' *' if abs(d) > b else '  '}" for key, (d, b) in diffs.items()))
            print("(*: past the bound)")
        recs, t_end = records_at(trajectories, a.until)
        runs, against = recs[:len(a.runs)], recs[len(a.runs):]
        print(f"at {t_end:.4f} s (depth, angle) and up to it (largest lateral displacement):")
        for name, rs, paths in (("runs", runs, a.runs), ("against", against, a.against)):
            for r, p in zip(rs, paths):
                print(f"  {name:8s} depth {1e3 * r['depth']:8.2f} mm  lateral {1e3 * r['xmax']:7.2f} mm  "
                      f"angle {r['angle']:+.3f} rad  {p}")
            for key, (label, unit, k) in QUANTITIES.items():
                v = k * np.array([r[key] for r in rs])
                sd = v.std(ddof=1) if len(v) > 1 else float("nan")
                print(f"  {name:8s} {label:7s} mean {v.mean():8.3f}  sd {sd:6.3f} {unit}  n {len(v)}")
        for key, (d, bound) in compare_groups(runs, against).items():
            label, unit, k = QUANTITIES[key]
            verdict = "within" if abs(d) <= bound else "past"
            print(f"{label}: runs - against {k * d:+.3f} {unit}, bound {k * bound:.3f} {unit}: {verdict}")
        if len(runs) > 1:
            for key, (ratio, upper, lower) in compare_scatter(runs, against).items():
                print(f"{QUANTITIES[key][0]} scatter: variance ratio runs / against {ratio:.3g}, "
                      f"5 % points {lower:.3g} and {upper:.3g}: {scatter_verdict(ratio, upper, lower)}")
    except (OSError, ValueError, KeyError) as e:
        print(f"realizations: {e}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
