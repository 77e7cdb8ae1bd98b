"""How far a bed's grains moved between two LAMMPS dumps, band by band.

usage: python -m analysis.bed_motion BEFORE AFTER [--x X0,X1,...] [--z Z0,Z1,...]

BEFORE and AFTER are `write_dump ... custom id x z ...` files of the same
grains (inputs/grains_dump.in writes one from a restart file: the bed before
a release, the release at rest). The grains are matched by id and binned by
their position in BEFORE, in the x bands X0-X1, X1-X2, ... and the z bands
Z0-Z1, ...: for each band the count, the mean displacement in x and in z, the
median and the largest distance moved (m in the files, mm printed). It says
which part of a bed a release moved, and so what holding a part still
(in.release's freeze_beyond, freeze_below) leaves out."""
import argparse
import sys

import numpy as np

from analysis.readers import read_dump


def bands(x, z, x_edges, z_edges):
    """(x0, x1, z0, z1, mask) for each band of the x and z edges: mask picks the
    points (x, z) inside it."""
    for x0, x1 in zip(x_edges[:-1], x_edges[1:]):
        for z0, z1 in zip(z_edges[:-1], z_edges[1:]):
            yield x0, x1, z0, z1, (x >= x0) & (x < x1) & (z >= z0) & (z < z1)


def band_motion(before, after, x_edges, z_edges):
    """Rows (x0, x1, z0, z1, count, mean dx, mean dz, median |d|, max |d|) for
    each band with grains, binned by their BEFORE position; the ids must agree."""
    if before["id"].shape != after["id"].shape or np.any(before["id"] != after["id"]):
        raise ValueError("the two dumps hold different atoms (ids differ)")
    dx = after["x"] - before["x"]
    dz = after["z"] - before["z"]
    dist = np.hypot(dx, dz)
    rows = []
    for x0, x1, z0, z1, m in bands(before["x"], before["z"], x_edges, z_edges):
        n = int(m.sum())
        if n:
            rows.append((x0, x1, z0, z1, n, dx[m].mean(), dz[m].mean(),
                         float(np.median(dist[m])), dist[m].max()))
    return rows


def parse_edges(text):
    edges = [float(v) for v in text.split(",")]
    if len(edges) < 2 or any(b <= a for a, b in zip(edges, edges[1:])):
        raise argparse.ArgumentTypeError(f"{text!r}: give two or more increasing values, comma-separated")
    return edges


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("before")
    ap.add_argument("after")
    ap.add_argument("--x", type=parse_edges, default=None, help="x band edges (m); default: 5 bands over the grains")
    ap.add_argument("--z", type=parse_edges, default=None, help="z band edges (m); default: 3 bands over the grains")
    args = ap.parse_args(argv)
    try:
        before, after = read_dump(args.before), read_dump(args.after)
        x_edges = args.x or list(np.linspace(before["x"].min(), np.nextafter(before["x"].max(), np.inf), 6))
        z_edges = args.z or list(np.linspace(before["z"].min(), np.nextafter(before["z"].max(), np.inf), 4))
        rows = band_motion(before, after, x_edges, z_edges)
    except (OSError, ValueError) as err:
        print(f"ERROR: {err}", file=sys.stderr)
        return 1
    print(f"# grains moved from {args.before} to {args.after}, binned by their first position")
    print("#  x0 (m)  x1 (m)  z0 (m)  z1 (m)  grains  mean dx (mm)  mean dz (mm)  median |d| (mm)  max |d| (mm)")
    for x0, x1, z0, z1, n, mdx, mdz, med, mx in rows:
        print(f"  {x0:7.3f} {x1:7.3f} {z0:7.3f} {z1:7.3f} {n:7d} {1e3 * mdx:+13.4f} {1e3 * mdz:+13.4f}"
              f" {1e3 * med:16.4f} {1e3 * mx:13.4f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
