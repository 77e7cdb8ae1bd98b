#!/usr/bin/env python3
"""Plot one release trajectory (trajectory.dat from inputs/in.release).

usage: plot_trajectory.py TRAJECTORY [-o FIGURE.png]

Draws the vertical penetration z(t) and the horizontal displacement x(t) away
from the wall, as in the paper's Fig. XZfit, with the run's provenance header
as the caption.
"""
import argparse
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def read_trajectory(path):
    """Return (header lines, column names, data array); fail clearly on bad files."""
    header, names = [], None
    with open(path) as f:
        for line in f:
            if not line.startswith("#"):
                break
            header.append(line[1:].strip())
    for h in header:
        if h.startswith("time "):
            names = h.split()
    if names is None:
        raise ValueError(f"{path}: no column header line ('# time ...')")
    data = np.loadtxt(path, comments="#", ndmin=2)
    if data.size == 0:
        raise ValueError(f"{path}: no data rows")
    if data.shape[1] != len(names):
        raise ValueError(f"{path}: {data.shape[1]} columns, header names {len(names)}")
    return header, names, data


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("trajectory")
    ap.add_argument("-o", "--output", default=None)
    args = ap.parse_args(argv)
    header, names, data = read_trajectory(args.trajectory)
    col = {n: i for i, n in enumerate(names)}
    t = data[:, col["time"]]
    fig, axes = plt.subplots(1, 2, figsize=(9, 3.6), constrained_layout=True)
    axes[0].plot(t, 1e3 * data[:, col["penetration"]])
    axes[0].set_xlabel("t (s)")
    axes[0].set_ylabel("vertical penetration z (mm)")
    axes[1].plot(t, 1e3 * data[:, col["horizontal"]])
    axes[1].set_xlabel("t (s)")
    axes[1].set_ylabel("horizontal displacement x (mm)")
    prov = next((h for h in header if h.startswith("lammps")), "")
    fig.suptitle(prov, fontsize=6)
    out = args.output or args.trajectory.rsplit(".", 1)[0] + ".png"
    fig.savefig(out, dpi=120, metadata={"Description": prov})
    print(f"figure: {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
