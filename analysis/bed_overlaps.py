"""The grain-grain contact overlaps of a bed in a LAMMPS dump, band by band.

usage: python -m analysis.bed_overlaps DUMP [--x X0,X1,...] [--z Z0,Z1,...]

DUMP is a `write_dump ... custom id x y z radius` file (inputs/grains_dump.in).
Every pair of grains closer than the sum of their radii is a contact; its
overlap is r_i + r_j - d. The pairs are binned by their midpoint in the x
bands X0-X1, ... and z bands Z0-Z1, ...: each band's contacts, the median and
the 90th percentile of their overlaps (m in the file, micrometres printed).
Walls are not counted. It says how far a grain has to give way to change its
contacts' forces: under a Hertz contact the force goes as overlap^(3/2)."""
import argparse
import sys

import numpy as np

from analysis.bed_motion import bands, parse_edges
from analysis.readers import read_dump


def contact_pairs(pos, rad):
    """(i, j, overlap) of every pair i < j of spheres (centres pos, an (n, 3) array,
    radii rad) that overlap, found through cells of the largest diameter: a
    contact's two spheres lie in neighbouring cells."""
    size = 2 * rad.max()
    cells = {}
    for i, key in enumerate(map(tuple, np.floor(pos / size).astype(int))):
        cells.setdefault(key, []).append(i)
    found_i, found_j, found = [], [], []
    for (cx, cy, cz), members in cells.items():
        own = np.array(members)
        near = np.array([j for dx in (-1, 0, 1) for dy in (-1, 0, 1) for dz in (-1, 0, 1)
                         for j in cells.get((cx + dx, cy + dy, cz + dz), ())])
        dist = np.linalg.norm(pos[own, None, :] - pos[None, near, :], axis=2)
        over = rad[own, None] + rad[None, near] - dist
        # each pair once: the lower index holds it
        a, b = np.nonzero((over > 0) & (own[:, None] < near[None, :]))
        found_i.append(own[a]); found_j.append(near[b]); found.append(over[a, b])
    return np.concatenate(found_i), np.concatenate(found_j), np.concatenate(found)


def contacts(dump, x_range=(-np.inf, np.inf)):
    """(overlaps, midpoints) of the grain pairs that overlap, among the grains
    whose x lies in x_range; midpoints as an (n, 3) array."""
    for need in ("y", "radius"):
        if need not in dump:
            raise ValueError(f"the dump has no column {need!r}: write it with inputs/grains_dump.in")
    keep = (dump["x"] >= x_range[0]) & (dump["x"] < x_range[1])
    pos = np.stack([dump["x"][keep], dump["y"][keep], dump["z"][keep]], axis=1)
    rad = dump["radius"][keep]
    if len(rad) < 2:
        return np.empty(0), np.empty((0, 3))
    i, j, over = contact_pairs(pos, rad)
    return over, 0.5 * (pos[i] + pos[j])


def band_overlaps(dump, x_edges, z_edges):
    """Rows (x0, x1, z0, z1, contacts, median overlap, 90th percentile) of the bands
    with contacts."""
    over, mid = contacts(dump, (x_edges[0] - 2 * dump["radius"].max(), x_edges[-1] + 2 * dump["radius"].max()))
    rows = []
    for x0, x1, z0, z1, m in bands(mid[:, 0], mid[:, 2], x_edges, z_edges):
        if m.any():
            rows.append((x0, x1, z0, z1, int(m.sum()), float(np.median(over[m])),
                         float(np.quantile(over[m], 0.9))))
    return rows


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("dump")
    ap.add_argument("--x", type=parse_edges, default=None, help="x band edges (m); default: one band over the grains")
    ap.add_argument("--z", type=parse_edges, default=None, help="z band edges (m); default: 3 bands over the grains")
    args = ap.parse_args(argv)
    try:
        dump = read_dump(args.dump)
        x_edges = args.x or [dump["x"].min(), np.nextafter(dump["x"].max(), np.inf)]
        z_edges = args.z or list(np.linspace(dump["z"].min(), np.nextafter(dump["z"].max(), np.inf), 4))
        rows = band_overlaps(dump, x_edges, z_edges)
    except (OSError, ValueError) as err:
        print(f"ERROR: {err}", file=sys.stderr)
        return 1
    print(f"# grain-grain overlaps in {args.dump}, binned by the contact's midpoint")
    print("#  x0 (m)  x1 (m)  z0 (m)  z1 (m)  contacts  median (um)  90 % (um)")
    for x0, x1, z0, z1, n, med, q90 in rows:
        print(f"  {x0:7.3f} {x1:7.3f} {z0:7.3f} {z1:7.3f} {n:9d} {1e6 * med:12.4f} {1e6 * q90:10.4f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
