#!/usr/bin/env python3
"""Packing fraction and largest overlap of a bed dump (id x y z radius).

usage: bed_quality.py DUMP WIDTH GAP

Packing fraction of the bulk (10-90 % of the width and gap, 15-70 % of the bed
height: away from walls, floor and surface): the share of that box's volume inside
grains, from a 0.25 mm lattice of points (1/4 of the smallest radius; halving it
moves the figure by 1e-4). `centre_packing` is the older estimate, the volume of the
grains whose centres are in the box: the grains cut by the box's faces count whole
or not at all, which made it scatter by 0.004 from bed to bed where the sampled
figure scatters by 0.001 (8000 grains, radii 1-3.25 mm).
Largest overlap: max over touching pairs of (r_i + r_j - d) / min(r).
"""
import sys

import numpy as np

from analysis.bed_overlaps import contact_pairs


def read_dump(path):
    with open(path) as f:
        lines = f.readlines()
    start = next(i for i, l in enumerate(lines) if l.startswith("ITEM: ATOMS")) + 1
    return np.loadtxt(lines[start:], ndmin=2)


def sampled_fraction(x, y, z, r, box, h=2.5e-4):
    """Share of the lattice points (spacing about h) of box [[lo, hi] x 3] inside a grain."""
    box = np.asarray(box, float)
    n = np.ceil((box[:, 1] - box[:, 0]) / h).astype(int)
    step = (box[:, 1] - box[:, 0]) / n
    inside = np.zeros(n, bool)
    for c, rc in zip(np.c_[x, y, z], r):
        # the lattice points of the grain's bounding cube, clipped to the box
        i0 = np.maximum(np.floor((c - rc - box[:, 0]) / step - 0.5).astype(int), 0)
        i1 = np.minimum(np.ceil((c + rc - box[:, 0]) / step - 0.5).astype(int) + 1, n)
        if np.any(i1 <= i0):
            continue
        g = [box[k, 0] + (np.arange(i0[k], i1[k]) + 0.5) * step[k] - c[k] for k in range(3)]
        d2 = g[0][:, None, None] ** 2 + g[1][None, :, None] ** 2 + g[2][None, None, :] ** 2
        inside[i0[0]:i1[0], i0[1]:i1[1], i0[2]:i1[2]] |= d2 <= rc * rc
    return inside.mean()


def quality(data, width, gap):
    x, y, z, r = data[:, 1], data[:, 2], data[:, 3], data[:, 4]
    top = np.percentile(z + r, 99)
    lo, hi = 0.15 * top, 0.70 * top
    box = np.array([[0.1 * width, 0.9 * width], [0.1 * gap, 0.9 * gap], [lo, hi]])
    phi = sampled_fraction(x, y, z, r, box)
    c = np.c_[x, y, z]
    sel = np.all((c > box[:, 0]) & (c < box[:, 1]), axis=1)
    phi_centres = np.sum(4.0 / 3.0 * np.pi * r[sel] ** 3) / np.prod(box[:, 1] - box[:, 0])
    # the largest overlap relative to the smaller radius of its pair
    i, j, over = contact_pairs(np.c_[x, y, z], r)
    worst = float(np.max(over / np.minimum(r[i], r[j]), initial=0.0))
    return phi, phi_centres, worst, top


if __name__ == "__main__":
    data = read_dump(sys.argv[1])
    phi, phi_centres, worst, top = quality(data, float(sys.argv[2]), float(sys.argv[3]))
    print(f"grains {len(data)} bed_top {top:.5f} m bulk_packing {phi:.4f} centre_packing {phi_centres:.4f} "
          f"max_overlap_rel {worst:.3e}")
