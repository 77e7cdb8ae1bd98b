"""Plot release trajectories (trajectory.dat from inputs/in.release).

usage: python -m analysis.plot_trajectory TRAJECTORY [TRAJECTORY ...] [-o FIGURE.png] [--labels L ...]

Draws the vertical penetration z(t) and the horizontal displacement x(t) away
from the wall, as in the paper's Fig. XZfit, with the first run's provenance
header as the caption; several runs share the axes, with a legend (--labels,
default the runs' directories).
"""
import os
import argparse
import sys
import textwrap

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from analysis.readers import describe, read_trajectory  # noqa: E402


def main(argv=None):
    ap = argparse.ArgumentParser(prog="python -m analysis.plot_trajectory", description=__doc__.splitlines()[0])
    ap.add_argument("trajectory", nargs="+")
    ap.add_argument("-o", "--output", default=None)
    ap.add_argument("--labels", nargs="+", default=None, help="one a trajectory")
    args = ap.parse_args(argv)
    if args.labels and len(args.labels) != len(args.trajectory):
        ap.error(f"--labels: give one a trajectory ({len(args.trajectory)})")
    labels = args.labels or [os.path.basename(os.path.dirname(os.path.abspath(p))) for p in args.trajectory]
    fig, axes = plt.subplots(1, 2, figsize=(9, 3.6), constrained_layout=True)
    runs = [read_trajectory(path) for path in args.trajectory]
    for tr, label in zip(runs, labels):
        axes[0].plot(tr["time"], 1e3 * tr["penetration"], label=label)
        axes[1].plot(tr["time"], 1e3 * tr["horizontal"], label=label)
    axes[0].set_xlabel("t (s)")
    axes[0].set_ylabel("vertical penetration z (mm)")
    axes[1].set_xlabel("t (s)")
    axes[1].set_ylabel("horizontal displacement x (mm)")
    if len(args.trajectory) > 1:
        axes[1].legend(fontsize=7, loc="upper left")
    prov = describe(runs[0].meta)
    fig.suptitle("\n".join(textwrap.wrap(prov, 150)), fontsize=6)
    out = args.output or args.trajectory[0].rsplit(".", 1)[0] + ".png"
    fig.savefig(out, dpi=120, metadata={"Description": prov})
    print(f"figure: {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
