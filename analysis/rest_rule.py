"""When a release would have ended under the drift rule, and what that changes.

usage: python -m analysis.rest_rule TRAJECTORY [...] [--drift M] [--time S] [-o FILE]

compute intruder/wall decides "at rest" by speed (below vrest for trest) or by
drift (no point of the intruder farther than dmax from where it was at the
window's start, for trest: `rest drift dmax trest`). in.release evaluates the
compute on every trajectory row, so replaying the drift rule on a finished
trajectory's rows gives the time the release would have ended, exactly as the
compute decides it (the rule's steps below are the compute's, on the same rows).

For each trajectory: the time it ended, the time the drift rule ends it, the
share of the release's steps saved, and the final depth, largest lateral
displacement and angle at that time minus those at the run's end. The default
dmax is in.release's, rest_speed x rest_time = 1e-3 m/s x 0.05 s.
"""
import argparse
import sys

import numpy as np

from analysis import readers


def drift_rest_row(traj, dmax, trest, radius):
    """Index of the first row at which the drift rule says at rest, or None."""
    t = traj["time"]
    x = np.column_stack([traj["xcm"], traj["ycm"], traj["zcm"]])
    angle = traj["angle"]
    start = 0
    for i in range(1, len(t)):
        drift = np.linalg.norm(x[i] - x[start]) + radius * abs(angle[i] - angle[start])
        if drift > dmax:
            start = i
        elif t[i] - t[start] >= trest * (1.0 - 1e-9):
            return i
    return None


def replay(path, dmax, trest):
    traj = readers.read_trajectory(path)
    radius = traj.meta.get("R")
    if not isinstance(radius, float):
        raise ValueError(f"{path}: no intruder radius R in the provenance line")
    t = traj["time"]
    i = drift_rest_row(traj, dmax, trest, radius)
    row = {"path": path, "end": t[-1], "rest_at_end": traj["rest"][-1] == 1.0}
    if i is None:
        row["drift_end"] = None
        return row
    lateral = traj["horizontal"]
    row.update(drift_end=t[i], saved=1.0 - t[i] / t[-1],
               ddepth=traj["penetration"][i] - traj["penetration"][-1],
               dlateral=np.max(lateral[:i + 1]) - np.max(lateral),
               dangle=traj["angle"][i] - traj["angle"][-1])
    return row


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("trajectories", nargs="+")
    ap.add_argument("--drift", type=float, default=1.0e-3 * 0.05, help="dmax (m)")
    ap.add_argument("--time", type=float, default=0.05, help="trest (s)")
    ap.add_argument("-o", "--output")
    args = ap.parse_args(argv)
    if args.drift <= 0 or args.time <= 0:
        sys.exit(f"rest_rule: --drift {args.drift} and --time {args.time}: give both > 0 (m, s)")
    lines = [f"# drift rule: dmax {args.drift:g} m, trest {args.time:g} s, replayed on the rows",
             "# run  ended_s  at_rest  drift_end_s  steps_saved  d_depth_mm  d_lateral_max_mm  d_angle_rad"]
    for path in args.trajectories:
        r = replay(path, args.drift, args.time)
        if r["drift_end"] is None:
            lines.append(f"{path}  {r['end']:.3f}  {int(r['rest_at_end'])}  never  -  -  -  -")
            continue
        lines.append(f"{path}  {r['end']:.3f}  {int(r['rest_at_end'])}  {r['drift_end']:.3f}  "
                     f"{100 * r['saved']:.0f}%  {1e3 * r['ddepth']:+.3f}  {1e3 * r['dlateral']:+.3f}  "
                     f"{r['dangle']:+.4f}")
    text = "\n".join(lines) + "\n"
    if args.output:
        with open(args.output, "w") as f:
            f.write(text)
    sys.stdout.write(text)


if __name__ == "__main__":
    main()
