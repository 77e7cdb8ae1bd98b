"""Put a release's snapshots side by side, as in the paper's Fig. snaps.

usage: python -m analysis.plot_snapshots RUN_DIR [-o FIGURE.png] [--frames N]

RUN_DIR is an in.release output directory run with -var snapshots yes: its
snap.STEP.png images (LAMMPS dump image, every dt_dump from the release's
start, step 0), snap.end.png (the last state) and trajectory.dat (the step,
for the frames' times). N frames (default 4): the first, the last and
evenly spaced ones between them.
"""
import argparse
import glob
import os
import re
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.image as mpimg  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from analysis.readers import read_trajectory  # noqa: E402

STEP = re.compile(r"snap\.(\d+)\.png$")


def frames(run_dir, n):
    """(path, time in s) of n frames: snap.STEP.png at STEP dt, snap.end.png
    at the trajectory's last time; the first and the last always."""
    tr = read_trajectory(os.path.join(run_dir, "trajectory.dat"))
    dt = float(tr.meta["dt"])
    shots = sorted((int(STEP.search(p).group(1)) * dt, p)
                   for p in glob.glob(os.path.join(run_dir, "snap.*.png")) if STEP.search(p))
    end = os.path.join(run_dir, "snap.end.png")
    if os.path.exists(end):
        shots.append((float(tr["time"][-1]), end))
    if len(shots) < 2:
        raise ValueError(f"{run_dir}: fewer than 2 snapshots (run in.release with -var snapshots yes)")
    pick = np.unique(np.round(np.linspace(0, len(shots) - 1, min(n, len(shots)))).astype(int))
    return [(shots[k][1], shots[k][0]) for k in pick]


def main(argv=None):
    ap = argparse.ArgumentParser(prog="python -m analysis.plot_snapshots", description=__doc__.splitlines()[0])
    ap.add_argument("run_dir")
    ap.add_argument("-o", "--output", default=None, help="default: RUN_DIR/snapshots.png")
    ap.add_argument("--frames", type=int, default=4)
    args = ap.parse_args(argv)
    if args.frames < 2:
        ap.error("--frames must be at least 2 (the first and the last)")
    chosen = frames(args.run_dir, args.frames)
    fig, axes = plt.subplots(1, len(chosen), figsize=(2.6 * len(chosen), 2.9), constrained_layout=True)
    for ax, (path, t) in zip(axes, chosen):
        ax.imshow(mpimg.imread(path))
        ax.set_title(f"t = {t:.3f} s", fontsize=9)
        ax.axis("off")
    out = args.output or os.path.join(args.run_dir, "snapshots.png")
    fig.savefig(out, dpi=110)
    print(f"figure: {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
