"""Plot one release trajectory (trajectory.dat from inputs/in.release).

usage: python -m analysis.plot_trajectory TRAJECTORY [-o FIGURE.png]

Draws the vertical penetration z(t) and the horizontal displacement x(t) away
from the wall, as in the paper's Fig. XZfit, with the run's provenance header
as the caption.
"""
import argparse
import sys
import textwrap

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from analysis.readers import read_trajectory  # noqa: E402


def main(argv=None):
    ap = argparse.ArgumentParser(prog="python -m analysis.plot_trajectory", description=__doc__.splitlines()[0])
    ap.add_argument("trajectory")
    ap.add_argument("-o", "--output", default=None)
    args = ap.parse_args(argv)
    tr = read_trajectory(args.trajectory)
    t = tr["time"]
    fig, axes = plt.subplots(1, 2, figsize=(9, 3.6), constrained_layout=True)
    axes[0].plot(t, 1e3 * tr["penetration"])
    axes[0].set_xlabel("t (s)")
    axes[0].set_ylabel("vertical penetration z (mm)")
    axes[1].plot(t, 1e3 * tr["horizontal"])
    axes[1].set_xlabel("t (s)")
    axes[1].set_ylabel("horizontal displacement x (mm)")
    prov = " ".join(f"{k} {v:g}" if isinstance(v, float) else f"{k} {v}" for k, v in tr.meta.items())
    fig.suptitle("\n".join(textwrap.wrap(prov, 150)), fontsize=6)
    out = args.output or args.trajectory.rsplit(".", 1)[0] + ".png"
    fig.savefig(out, dpi=120, metadata={"Description": prov})
    print(f"figure: {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
