"""The benchmark's bed measures (tests/bench/bed_quality.py) on beds whose
answers are known in closed form."""
import importlib.util
import math
import os

import numpy as np

# a benchmark script, not part of the package: loaded from its file
spec = importlib.util.spec_from_file_location(
    "bed_quality", os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "bench", "bed_quality.py"))
bed_quality = importlib.util.module_from_spec(spec)
spec.loader.exec_module(bed_quality)
quality, sampled_fraction = bed_quality.quality, bed_quality.sampled_fraction


def test_sampled_fraction_of_spheres_inside_the_box_is_their_volume():
    # 512 separate spheres of radius 1 mm (4 lattice spacings), jittered about a
    # 2.5 mm cubic lattice, all inside the box: the fraction is their volume over
    # the box's. The lattice count of one sphere at a random position is
    # unbiased, with an error of a few % (the points near its surface); over
    # 512 spheres that is ~0.1 % of the fraction (0.0003): 0.002 is ~6 sigma
    rng = np.random.default_rng(3)
    a = 1e-3
    g = np.arange(8) * 2.5 * a + 1.25 * a
    c = np.array(np.meshgrid(g, g, g, indexing="ij")).reshape(3, -1)
    c += rng.uniform(-0.2 * a, 0.2 * a, c.shape)
    phi = sampled_fraction(c[0], c[1], c[2], np.full(c.shape[1], a), [[0, 0.02]] * 3)
    assert abs(phi - 512 * 4 / 3 * math.pi * a**3 / 0.02**3) < 0.002


def test_a_sphere_cut_by_the_box_counts_by_the_part_inside():
    # a sphere centred on a face has half its volume inside: the sampled figure
    # sees that half; averaged over 40 random positions on the face the
    # lattice's error (~1 % for one sphere of 8 spacings) falls to ~0.2 %;
    # 1 % is the bound. The centre count would give 0 or the whole sphere.
    rng = np.random.default_rng(5)
    r, box = 2e-3, [[0, 0.01], [0, 0.01], [0, 0.01]]
    half = 0.5 * 4 / 3 * math.pi * r**3 / 1e-6
    phi = [sampled_fraction(np.array([x]), np.array([y]), np.array([0.0]), np.array([r]), box)
           for x, y in rng.uniform(0.003, 0.007, (40, 2))]
    assert abs(np.mean(phi) - half) < 0.01 * half


def test_quality_finds_the_overlap_and_measures_the_documented_bulk():
    # a bed of touching spheres on a cubic lattice, one pair pushed 10 % of a
    # radius into each other; the bulk is 10-90 % of width and gap, 15-70 % of
    # the bed's top (the 99th percentile of z + r)
    a, n = 1e-3, 20
    g = np.arange(n) * 2 * a + a
    c = np.array(np.meshgrid(g, g, g, indexing="ij")).reshape(3, -1).T
    c[0, 0] += 0.1 * a
    r = np.full(len(c), a)
    data = np.c_[np.arange(len(c)), c, r]
    w = 2 * a * n
    phi, phi_centres, worst, top = quality(data, w, w)
    assert abs(worst - 0.1) < 1e-9        # round-off of the distance only
    assert abs(top - w) < 1e-12           # the top layer's tops
    box = [[0.1 * w, 0.9 * w], [0.1 * w, 0.9 * w], [0.15 * w, 0.7 * w]]
    assert phi == sampled_fraction(c[:, 0], c[:, 1], c[:, 2], r, box)
    inside = np.all([(c[:, k] > box[k][0]) & (c[:, k] < box[k][1]) for k in range(3)], axis=0)
    vol = np.prod([b[1] - b[0] for b in box])
    assert abs(phi_centres - inside.sum() * 4 / 3 * math.pi * a**3 / vol) < 1e-12
