#!/usr/bin/env python3
"""Packing fraction and largest overlap of a bed dump (id x y z radius).

usage: bed_quality.py DUMP WIDTH GAP

Packing fraction: grain volume with centres in the bulk (10-90 % of the width
and gap, 15-70 % of the bed height: away from walls, floor and surface) over
that volume. Largest overlap: max over touching pairs of (r_i + r_j - d) / min(r).
"""
import sys

import numpy as np


def read_dump(path):
    with open(path) as f:
        lines = f.readlines()
    start = next(i for i, l in enumerate(lines) if l.startswith("ITEM: ATOMS")) + 1
    return np.loadtxt(lines[start:], ndmin=2)


def quality(data, width, gap):
    x, y, z, r = data[:, 1], data[:, 2], data[:, 3], data[:, 4]
    top = np.percentile(z + r, 99)
    lo, hi = 0.15 * top, 0.70 * top
    sel = (x > 0.1 * width) & (x < 0.9 * width) & (y > 0.1 * gap) & (y < 0.9 * gap) & (z > lo) & (z < hi)
    vol = 0.8 * width * 0.8 * gap * (hi - lo)
    phi = np.sum(4.0 / 3.0 * np.pi * r[sel] ** 3) / vol
    # overlaps on a cell grid of the largest diameter
    cell = 2.0 * r.max()
    keys = np.floor(np.c_[x, y, z] / cell).astype(int)
    grid = {}
    for i, k in enumerate(map(tuple, keys)):
        grid.setdefault(k, []).append(i)
    worst = 0.0
    pts = np.c_[x, y, z]
    for k, members in grid.items():
        near = [j for dx in (-1, 0, 1) for dy in (-1, 0, 1) for dz in (-1, 0, 1)
                for j in grid.get((k[0] + dx, k[1] + dy, k[2] + dz), [])]
        near = np.array(near)
        for i in members:
            d = np.linalg.norm(pts[near] - pts[i], axis=1)
            ov = (r[near] + r[i] - d) / np.minimum(r[near], r[i])
            ov[near == i] = 0.0
            worst = max(worst, ov.max())
    return phi, worst, top


if __name__ == "__main__":
    data = read_dump(sys.argv[1])
    phi, worst, top = quality(data, float(sys.argv[2]), float(sys.argv[3]))
    print(f"grains {len(data)} bed_top {top:.5f} m bulk_packing {phi:.4f} max_overlap_rel {worst:.3e}")
