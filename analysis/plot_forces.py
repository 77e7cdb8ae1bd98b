"""What holds the intruder up: the vertical forces on it against its depth.

usage: python -m analysis.plot_forces TRAJECTORY [TRAJECTORY ...] [--mass M] [-o FIGURE.png]

For each release (trajectory.dat from inputs/in.release): the grains' vertical
force on the intruder (fgrain_z), the walls' (fwall_z, the plates and side
walls; the floor's, ffloor_z, apart) and their sum, against the penetration,
with the intruder's weight M g (the mass from --mass, default the header's M).
Where the sum stays below the weight the intruder accelerates downwards; it
stops above the floor only where the bed's resistance grows past its weight.
Forces are averaged over windows of 5 rows (the rows are instantaneous
values; contact forces jump from step to step). Releases that differ only in
their bed's seed share a panel, one colour a seed; each mu, mu_wall and E has
its own panel, so a seed average's releases read side by side. Prints, per
release, the mean resistance in depth bands of 25 mm.
"""
import argparse
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from analysis.readers import describe, read_trajectory  # noqa: E402

G = 9.81
PANEL_KEYS = ("mu", "mu_wall", "E")   # one panel per contact model; the seeds share it


def smooth(y, n=5):
    if len(y) < n:
        return y
    k = np.ones(n) / n
    return np.convolve(y, k, mode="same")


def bands(depth, force, width=0.025):
    out = []
    for lo in np.arange(0.0, depth.max() + width, width):
        m = (depth >= lo) & (depth < lo + width)
        if m.sum() >= 3:
            out.append((lo, lo + width, float(force[m].mean())))
    return out


def figure(paths, mass=None):
    """The figure of the releases at paths: one panel per mu, mu_wall and E, one colour a seed.

    Prints each release's mean resistance in depth bands; returns the figure and its panels."""
    trajectories = [read_trajectory(path) for path in paths]
    runs = [(path, tr, describe(tr.meta, PANEL_KEYS)) for path, tr in zip(paths, trajectories)]
    panels = list(dict.fromkeys(panel for _, _, panel in runs))
    fig, axes = plt.subplots(1, len(panels), figsize=(3.2 + 3.3 * len(panels), 4.5), sharey=True,
                             constrained_layout=True, squeeze=False)
    axes = axes[0]
    weighed = set()
    for path, tr, panel in runs:
        ax = axes[panels.index(panel)]
        weight = (mass or float(tr.meta.get("M", "nan"))) * G
        depth = tr["penetration"]
        grains = smooth(tr["fgrain_z"])
        walls = smooth(tr["fwall_z"])
        seed = describe(tr.meta, ("seed",)) or os.path.basename(os.path.dirname(os.path.abspath(path)))
        line, = ax.plot(1e3 * depth, grains + walls, lw=1.4, label=f"{seed}: grains + walls")
        ax.plot(1e3 * depth, grains, lw=0.8, ls="--", color=line.get_color(), label=f"{seed}: grains")
        if panel not in weighed:
            ax.axhline(weight, color="k", lw=0.8, label=f"weight M g = {weight:.2f} N")
            weighed.add(panel)
        ax.set_title(panel, fontsize=9)
        ax.set_xlabel("penetration z (mm)")
        print(f"{path}: {panel} {seed}; weight {weight:.3f} N; mean upward force of grains and walls by depth:")
        for lo, hi, f in bands(depth, grains + walls):
            print(f"  {1e3 * lo:5.0f}-{1e3 * hi:3.0f} mm: {f:.3f} N ({f / weight:.2f} of the weight)")
    axes[0].set_ylabel("upward force on the intruder (N)")
    for ax in axes:
        ax.legend(fontsize=7, loc="upper left")
    return fig, axes


def main(argv=None):
    ap = argparse.ArgumentParser(prog="python -m analysis.plot_forces", description=__doc__.splitlines()[0])
    ap.add_argument("trajectories", nargs="+")
    ap.add_argument("--mass", type=float, default=None, help="intruder mass (kg); default: the header's M")
    ap.add_argument("-o", "--output", default=None)
    args = ap.parse_args(argv)
    fig, _ = figure(args.trajectories, args.mass)
    out = args.output or os.path.join(os.path.dirname(os.path.abspath(args.trajectories[0])), "forces.png")
    fig.savefig(out, dpi=120)
    print(f"figure: {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
