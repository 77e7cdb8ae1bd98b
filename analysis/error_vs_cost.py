"""Error against run time: the fidelity ladder's log-log plot.

usage: python -m analysis.error_vs_cost TABLE.csv [-o FIGURE]

TABLE.csv (written by the fidelity study, one row per setting):
    setting,wall_s,nrmse_z,nrmse_x,scatter_z,scatter_x
    reference,3600,0,0,0.012,0.020
    E/10,1100,0.008,0.015,0.012,0.020
wall_s: run time of the setting's runs on one free core (s; the fidelity
report writes CPU seconds of the run loops, robust to a busy machine); nrmse_*: normalised RMSE of its mean
z(t), x(t) against the reference; scatter_*: the seed-to-seed scatter in the
same measure, drawn as a band for scale. The reference row (nrmse 0) is
marked on the time axis only.
"""
import argparse
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

COLUMNS = ["setting", "wall_s", "nrmse_z", "nrmse_x", "scatter_z", "scatter_x"]


def read_table(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows or list(rows[0]) != COLUMNS:
        raise ValueError(f"{path}: header must be {','.join(COLUMNS)}")
    out = []
    for r in rows:
        try:
            out.append({"setting": r["setting"], **{k: float(r[k]) for k in COLUMNS[1:]}})
        except ValueError:
            raise ValueError(f"{path}: bad number in row {r}") from None
    return out


def number_points(ax, key_ax, labels, fontsize=7):
    """Mark points (text, x, y) with numbers in order of x, and list the
    numbers with their texts in key_ax: short marks do not run into each
    other where points crowd, and every name stays readable."""
    rows = []
    for k, (text, x, y) in enumerate(sorted(labels, key=lambda t: (t[1], t[2])), 1):
        ax.annotate(str(k), (x, y), xytext=(3, 3), textcoords="offset points", fontsize=fontsize)
        rows.append(f"{k:>2}  {text}")
    key_ax.axis("off")
    key_ax.text(0, 1, "\n".join(rows), va="top", ha="left", fontsize=fontsize, family="monospace",
                transform=key_ax.transAxes)


def plot(rows, out, target=0.03, speedup=None):
    """speedup: also mark the run time that many times below the reference's."""
    fig, (ax, key_ax) = plt.subplots(1, 2, figsize=(9, 5.5), gridspec_kw={"width_ratios": [3, 1]},
                                     constrained_layout=True)
    ref = [r for r in rows if r["nrmse_z"] == 0 and r["nrmse_x"] == 0]
    pts = [r for r in rows if r not in ref]
    for key, marker in (("nrmse_z", "o"), ("nrmse_x", "s")):
        ax.loglog([r["wall_s"] for r in pts], [r[key] for r in pts], marker, label=key.replace("nrmse_", "NRMSE "))
    scatter = max(max(r["scatter_z"], r["scatter_x"]) for r in rows)
    ax.axhline(scatter, color="gray", ls=":", label=f"seed scatter {scatter:.3g}")
    ax.axhline(target, color="red", ls="--", label=f"target {target}")
    for r in ref:
        ax.axvline(r["wall_s"], color="k", lw=0.8, label=f"reference: {r['setting']}")
        if speedup:
            ax.axvline(r["wall_s"] / speedup, color="red", lw=0.8, ls="--", label=f"{speedup:g}x less run time")
    ax.set_xlabel("run time on one core (s)")
    ax.set_ylabel("normalised RMSE against the reference")
    ax.legend(fontsize=7, loc="lower right")
    number_points(ax, key_ax, [(r["setting"], r["wall_s"], max(r["nrmse_z"], r["nrmse_x"])) for r in pts])
    fig.savefig(out, dpi=130)
    plt.close(fig)
    return out


def main(argv=None):
    ap = argparse.ArgumentParser(prog="python -m analysis.error_vs_cost", description=__doc__.splitlines()[0])
    ap.add_argument("table")
    ap.add_argument("-o", "--output", default=None)
    a = ap.parse_args(argv)
    try:
        rows = read_table(a.table)
    except ValueError as e:
        print(f"error_vs_cost: {e}", file=sys.stderr)
        return 2
    print(plot(rows, a.output or a.table.rsplit(".", 1)[0] + ".png"))
    return 0


if __name__ == "__main__":
    sys.exit(main())
