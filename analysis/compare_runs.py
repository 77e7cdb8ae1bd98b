"""Two releases of the same bed side by side: a run against its reference.

usage: python -m analysis.compare_runs RUN_TRAJECTORY REFERENCE_TRAJECTORY [--until T] [--samples FILE --names RUN REF]

Prints, over the time both cover (up to T s with --until): the NRMSE of the run's z(t) and x(t) against
the reference's (the paper's measure, analysis.published.nrmse: RMSE over the
common range divided by the reference curve's largest value), the difference
of the depth and of the largest lateral displacement at the common end time,
and how each run ended (claims.record_of). With --samples (lines "unix_time
name pid cpu_seconds sim_time", as a sampler writes them while both run side
by side on one machine) it also prints each run's CPU seconds per simulated
second over the common range of simulated time and their ratio, as the CPU spent
over the range (span) and as a least-squares slope through the samples."""
import argparse
import sys

import numpy as np

from analysis import claims, published, readers


def compare(run, ref, until=None):
    t_end = min(run["time"][-1], ref["time"][-1], until if until is not None else np.inf)
    out = {"t_end": float(t_end)}
    for col, key in (("penetration", "z"), ("horizontal", "x")):
        m = ref["time"] <= t_end
        r = run["time"] <= t_end
        out[f"nrmse_{key}"] = published.nrmse(run["time"][r], run[col][r], ref["time"][m], ref[col][m])
    at = lambda tr, col: float(np.interp(t_end, tr["time"], tr[col]))
    out["d_depth"] = at(run, "penetration") - at(ref, "penetration")
    xmax = lambda tr: float(np.max(tr["horizontal"][tr["time"] <= t_end]))
    out["d_xmax"] = xmax(run) - xmax(ref)
    out["depth_ref"] = at(ref, "penetration")
    out["xmax_ref"] = xmax(ref)
    return out


def cpu_per_sim_second(samples, names):
    """CPU seconds per simulated second of each named run over the range of
    simulated time that all of them have passed, two ways: "span", the CPU
    seconds spent from the range's start to its end (interpolated between
    samples) over its length, what the runs cost there; and "slope", a
    least-squares line through the samples, which weights the later ones."""
    rows = {}
    with open(samples) as f:
        for line in f:
            if line.startswith("#") or not line.strip():
                continue
            w = line.split()
            if len(w) == 5 and w[1] in names:
                rows.setdefault(w[1], []).append((float(w[3]), float(w[4])))
    if set(rows) != set(names):
        raise ValueError(f"{samples}: no samples of {sorted(set(names) - set(rows))}")
    lo = max(min(s for _, s in r) for r in rows.values())
    hi = min(max(s for _, s in r) for r in rows.values())
    out = {}
    for n, r in rows.items():
        a = np.array([p for p in r if p[1] <= hi])
        if len(a) < 2 or hi <= lo:
            raise ValueError(f"{samples}: fewer than two samples of {n} between {lo} and {hi} s")
        if np.any(np.diff(a, axis=0) < 0):
            # a resumed run's processes count from 0 again, from an earlier time
            raise ValueError(f"{samples}: the samples of {n} go back in CPU or simulated time "
                             f"(a resumed run?): compare its lifetimes apart")
        cpu = lambda t: float(np.interp(t, a[:, 1], a[:, 0]))
        out[n] = {"span": (cpu(hi) - cpu(lo)) / (hi - lo),
                  "slope": float(np.polyfit(a[:, 1], a[:, 0], 1)[0])}
    return out, lo, hi


def main(argv=None):
    ap = argparse.ArgumentParser(prog="python -m analysis.compare_runs", description=__doc__.splitlines()[0])
    ap.add_argument("run")
    ap.add_argument("reference")
    ap.add_argument("--until", type=float, default=None, help="compare up to this time (s) only")
    ap.add_argument("--samples")
    ap.add_argument("--names", nargs=2, metavar=("RUN", "REF"))
    a = ap.parse_args(argv)
    try:
        run, ref = readers.read_trajectory(a.run), readers.read_trajectory(a.reference)
        c = compare(run, ref, a.until)
        print(f"common time: 0 to {c['t_end']:.4f} s")
        print(f"NRMSE z(t): {c['nrmse_z']:.4f}   NRMSE x(t): {c['nrmse_x']:.4f}")
        print(f"depth at {c['t_end']:.4f} s: reference {1e3 * c['depth_ref']:.3f} mm, "
              f"run - reference {1e3 * c['d_depth']:+.3f} mm")
        print(f"largest lateral displacement: reference {1e3 * c['xmax_ref']:.3f} mm, "
              f"run - reference {1e3 * c['d_xmax']:+.3f} mm")
        for name, tr in (("run", run), ("reference", ref)):
            print(f"{name} ended: {claims.record_of(tr)['ended']} (at {tr['time'][-1]:.4f} s)")
        if a.samples:
            if not a.names:
                raise ValueError("--samples needs --names RUN REF")
            cps, lo, hi = cpu_per_sim_second(a.samples, a.names)
            for way, over in (("span", f"{lo:.4f} to {hi:.4f} s"), ("slope", f"up to {hi:.4f} s")):
                r, f = cps[a.names[0]][way], cps[a.names[1]][way]
                print(f"CPU s per simulated s ({way}), {over}: {a.names[0]} {r:.0f}, "
                      f"{a.names[1]} {f:.0f}; ratio reference/run {f / r:.2f}")
    except (OSError, ValueError, KeyError) as e:
        print(f"compare_runs: {e}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
