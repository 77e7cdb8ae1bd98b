"""Analysis on constructed data with known answers, and on files the decks write."""
import json
import os

import numpy as np
import pytest

from analysis import averaging, bed_motion, bed_overlaps, claims, published, readers, rest_rule, scene_choice, study_cost

HERE = os.path.dirname(__file__)


# --- normalised RMSE -------------------------------------------------------

def test_nrmse_identical_curves_is_zero():
    t = np.linspace(0, 1, 50)
    assert published.nrmse(t, t ** 2, t, t ** 2) == pytest.approx(0.0, abs=1e-15)


def test_nrmse_constant_offset_is_offset_over_max():
    t = np.linspace(0, 1, 50)
    ref = 0.1 * np.sin(3 * t)
    assert published.nrmse(t, ref + 0.004, t, ref) == pytest.approx(0.004 / np.max(np.abs(ref)), rel=1e-12)


def test_nrmse_other_sampling_and_partial_overlap():
    # simulation finely sampled over [0, 0.6], reference coarse over [0, 1]: only t <= 0.6 counts
    ts = np.linspace(0, 0.6, 601)
    tr = np.linspace(0, 1, 11)
    ref = 2.0 * tr
    sim = 2.0 * ts + 0.01
    assert published.nrmse(ts, sim, tr, ref) == pytest.approx(0.01 / 2.0, rel=1e-9)


def test_nrmse_without_overlap_fails():
    with pytest.raises(ValueError, match="overlap"):
        published.nrmse([0, 1], [0, 1], [2, 3], [1, 1])


# --- published CSV ----------------------------------------------------------

def write(tmp_path, name, text):
    p = tmp_path / name
    p.write_text(text)
    return str(p)


GOOD = """# figure: XZfit
# curve: experiment vertical
# quantity: penetration
# units: ms mm
# source: constructed for this test
time,value
0,0
100,5
200,12
"""


def test_load_curve_converts_units(tmp_path):
    c = published.load_curve(write(tmp_path, "c.csv", GOOD))
    assert c.meta["figure"] == "XZfit"
    np.testing.assert_allclose(c.t, [0, 0.1, 0.2])
    np.testing.assert_allclose(c.y, [0, 0.005, 0.012])


@pytest.mark.parametrize("bad,msg", [
    (GOOD.replace("# source: constructed for this test\n", ""), "lacks source"),
    (GOOD.replace("ms mm", "hours mm"), "units must be"),
    (GOOD.replace("time,value", "t,z"), "time,value"),
    (GOOD.replace("200,12", "200,twelve"), "bad row"),
])
def test_load_curve_rejects_malformed(tmp_path, bad, msg):
    with pytest.raises(ValueError, match=msg):
        published.load_curve(write(tmp_path, "bad.csv", bad))


# --- averaging ----------------------------------------------------------------

def test_seed_average_known_mean_and_band():
    t = np.linspace(0, 1, 11)
    curves = [(t, t + d) for d in (-0.1, 0.0, 0.1)]
    avg = averaging.seed_average(curves, grid=t)
    np.testing.assert_allclose(avg["mean"], t, atol=1e-15)
    np.testing.assert_allclose(avg["sem"], 0.1 / np.sqrt(3), rtol=1e-12)    # std 0.1, n 3
    np.testing.assert_allclose(avg["hi"] - avg["mean"], 4.303 * 0.1 / np.sqrt(3), rtol=1e-12)


def test_seed_average_holds_a_run_that_stopped_early():
    a = (np.array([0.0, 1.0, 2.0]), np.array([0.0, 1.0, 2.0]))
    b = (np.array([0.0, 1.0]), np.array([0.0, 1.0]))    # at rest from t = 1
    avg = averaging.seed_average([a, b], grid=np.array([0.0, 1.0, 2.0]))
    np.testing.assert_allclose(avg["mean"], [0.0, 1.0, 1.5])


# --- claims -----------------------------------------------------------------

def runs(depth, xmax, floor, n=10, noise=0.0005, seed=0):
    rng = np.random.default_rng(seed)
    return [{"depth": depth + noise * rng.standard_normal(), "xmax": xmax + noise * rng.standard_normal(),
             "floor": floor} for _ in range(n)]


PAPERLIKE = {
    "mu": {0.05: runs(0.09, 0.020, True), 0.10: runs(0.088, 0.021, True), 0.25: runs(0.07, 0.024, False, seed=1),
           0.50: runs(0.055, 0.025, False, seed=2), 0.90: runs(0.04, 0.026, False, seed=3)},
    "E": {v: runs(0.055 - 0.001 * np.log10(v / 5e9), 0.025, False, seed=int(i)) for i, v in
          enumerate([5e8, 1e9, 2.5e9, 5e9, 1e10, 5e10])},
    "e": {0.05: runs(0.062, 0.025, False, seed=9), **{v: runs(0.055, 0.025, False, seed=10 + i)
                                                      for i, v in enumerate([0.1, 0.3, 0.5, 0.7, 0.9])}},
}


def test_claims_hold_on_paperlike_results():
    rows = claims.check_all(PAPERLIKE)
    assert [r[2] for r in rows] == ["holds"] * 10, claims.format_table(rows)


def cut_off(records, k):
    """the first k records as runs cut mid-plunge: not at rest, off the floor,
    and (as a plunge cut early is) shallower than the rest"""
    return [dict(r, ended="cut", floor=False, depth=0.5 * r["depth"]) if i < k else r
            for i, r in enumerate(records)]


def test_a_cut_off_run_makes_its_claims_undecided_never_holds():
    # one run of each value cut off: every claim that reads a final state is undecided and says why
    results = {s: {v: cut_off(rs, 1) for v, rs in sweep.items()} for s, sweep in PAPERLIKE.items()}
    rows = claims.check_all(results)
    assert [r[2] for r in rows] == ["undecided"] * 10, claims.format_table(rows)
    assert all("cut off" in r[1] for r in rows), claims.format_table(rows)
    # all mu >= 0.25 cut mid-plunge (depth alone would say 'floor not reached, depth falling'): undecided
    mu = dict(PAPERLIKE["mu"])
    for v in (0.25, 0.5, 0.9):
        mu[v] = cut_off(mu[v], len(mu[v]))
    verdicts = {r[0]: r[2] for r in claims.check_all({"mu": mu})}
    assert set(verdicts.values()) == {"undecided"}, verdicts


def test_record_of_a_trajectory_reads_rest_and_the_floor_force(tmp_path):
    head = ("# lammps 20250204 commit x scale tiny seed 1 mu 0.5\n"
            "# time xcm ycm zcm horizontal penetration vx vy vz angle omega gap fwall_x fwall_y fwall_z "
            "fgrain_x fgrain_y fgrain_z ntouch rest ffloor_z\n")
    def traj(rows):
        p = tmp_path / "t.dat"
        p.write_text(head + "".join(" ".join(str(v) for v in r) + "\n" for r in rows))
        return readers.read_trajectory(str(p))
    row = lambda t, depth, rest, ff: [t, 0, 0, 0, 0.001 * t, depth, 0, 0, 0, 0.1, 0, 0, 0, 0, 0, 0, 0, 0, 5, rest, ff]
    plunge = claims.record_of(traj([row(0.0, 0.0, 0, 0.0), row(0.1, 0.05, 0, 0.0)]))
    assert plunge["ended"] == "cut" and plunge["floor"] is False
    landed = claims.record_of(traj([row(0.0, 0.0, 0, 0.0), row(0.1, 0.05, 0, 0.3)]))
    assert landed["ended"] == "floor" and landed["floor"] is True
    # bottom (zcm - R) within the header's floor_gap of the floor: on the floor, no floor force needed
    head_gap = head.replace("mu 0.5\n", "mu 0.5 R 0.0375 floor_gap 0.0065\n")
    p = tmp_path / "g.dat"
    low = [0.1, 0, 0, 0.0375 + 0.005, 0, 0.3, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 5, 0, 0.0]
    p.write_text(head_gap + " ".join(str(v) for v in row(0.0, 0.0, 0, 0.0)) + "\n" + " ".join(str(v) for v in low) + "\n")
    assert claims.record_of(readers.read_trajectory(str(p)))["ended"] == "floor"
    stopped = claims.record_of(traj([row(0.0, 0.0, 0, 0.0), row(0.1, 0.04, 1, 0.0)]))
    assert stopped["ended"] == "rest" and stopped["floor"] is False
    assert stopped["depth"] == 0.04 and abs(stopped["xmax"] - 1e-4) < 1e-12 and stopped["angle"] == 0.1


def test_claims_fail_when_violated():
    mu = {0.05: runs(0.05, 0.02, False), 0.10: runs(0.05, 0.02, False), 0.25: runs(0.04, 0.02, True, seed=1),
          0.50: runs(0.05, 0.03, True, seed=2), 0.90: runs(0.06, 0.05, True, seed=3)}
    e = {0.05: runs(0.040, 0.02, False), 0.1: runs(0.055, 0.02, False, seed=4), 0.9: runs(0.080, 0.02, False, seed=5)}
    verdicts = {r[0]: r[2] for r in claims.check_all({"mu": mu, "e": e})}
    assert verdicts["floor reached for mu <= 0.1, not for mu >= 0.25"] == "fails"
    assert verdicts["final depth decreases as mu grows (mu >= 0.25)"] == "fails"
    assert verdicts["relatively larger penetration at e = 0.05 than at the other e"] == "fails"
    assert verdicts["weak effect of e (e > 0.05) on the final depth (< 15% over the sweep)"] == "fails"


def test_high_friction_on_the_floor_refutes_the_floor_claim_alone():
    # mu 0.5 and 0.9 both landed on the floor, no low-mu runs yet: the claim's
    # second half already fails; with both off the floor it stays undecided
    landed = {0.5: runs(0.39, 0.05, True, seed=1), 0.9: runs(0.39, 0.05, True, seed=2)}
    rows = {r[0]: r for r in claims.check_all({"mu": landed})}
    row = rows["floor reached for mu <= 0.1, not for mu >= 0.25"]
    assert row[2] == "fails" and "mu 0.5: 100% of 10 on the floor" in row[1] and "no runs with mu <= 0.1" in row[1]
    stopped = {0.5: runs(0.20, 0.05, False, seed=1), 0.9: runs(0.15, 0.05, False, seed=2)}
    rows = {r[0]: r[2] for r in claims.check_all({"mu": stopped})}
    assert rows["floor reached for mu <= 0.1, not for mu >= 0.25"] == "undecided"


def test_one_landing_mu_refutes_the_floor_claim_whatever_the_others():
    # mu 0.25 lands in both of its runs, 0.5, 0.9 and 1.0 stop in all of theirs: pooled over
    # mu >= 0.25 that is 2 of 8 (25 %), which refutes nothing, but the paper says the motion
    # stops at every mu >= 0.25
    mu = {0.05: runs(0.38, 0.02, True, n=2), 0.25: runs(0.39, 0.07, True, n=2, seed=1),
          0.5: runs(0.25, 0.06, False, n=2, seed=2), 0.9: runs(0.13, 0.045, False, n=2, seed=3),
          1.0: runs(0.12, 0.04, False, n=2, seed=4)}
    floor_row = lambda: {r[0]: r for r in claims.check_all({"mu": mu})}["floor reached for mu <= 0.1, not for mu >= 0.25"]
    row = floor_row()
    assert row[2] == "fails" and "mu 0.25: 100% of 2 on the floor" in row[1], row
    # with 0.25 stopping too, every mu is on its side: holds
    mu[0.25] = runs(0.39, 0.07, False, n=2, seed=1)
    assert floor_row()[2] == "holds"
    # one of two runs at 0.25 on the floor (50 %): that mu decides nothing
    mu[0.25] = runs(0.39, 0.07, True, n=1, seed=1) + runs(0.30, 0.07, False, n=1, seed=5)
    assert floor_row()[2] == "undecided"


def test_claims_undecided_when_seeds_cannot_tell():
    noisy = {0.25: runs(0.056, 0.025, False, n=3, noise=0.01, seed=1),
             0.50: runs(0.055, 0.025, False, n=3, noise=0.01, seed=2)}
    rows = dict((r[0], r[2]) for r in claims.check_all({"mu": noisy}))
    assert rows["final depth decreases as mu grows (mu >= 0.25)"] == "undecided"
    assert rows["floor reached for mu <= 0.1, not for mu >= 0.25"] == "undecided"


# --- readers on broken files ----------------------------------------------------

def test_trajectory_reader_rejects_broken_files(tmp_path):
    with pytest.raises(ValueError, match="provenance"):
        readers.read_trajectory(write(tmp_path, "a.dat", "# time x\n0 1\n"))
    head = "# lammps 20250204 commit abc mu 0.5\n# time penetration\n"
    with pytest.raises(ValueError, match="columns"):
        readers.read_trajectory(write(tmp_path, "b.dat", head + "0 1 2\n"))
    with pytest.raises(ValueError, match="no data rows"):
        readers.read_trajectory(write(tmp_path, "c.dat", head))
    with pytest.raises(ValueError, match="does not increase"):
        readers.read_trajectory(write(tmp_path, "d.dat", head + "0 1\n0 2\n"))


def test_trajectory_reader_gives_an_old_header_the_walls_default_friction(tmp_path):
    # a header without mu_wall comes from decks that gave the walls the grains' mu;
    # a header that names mu_wall keeps it
    cols = " ".join(readers.TRAJECTORY_COLUMNS)
    row = " ".join("0" for _ in readers.TRAJECTORY_COLUMNS)
    for name, words, want in (("old", "mu 0.5", 0.5), ("new", "mu 0.5 mu_wall 0.9", 0.9)):
        p = tmp_path / f"{name}.dat"
        p.write_text(f"# lammps 20250204 commit abc scale tiny seed 1 {words}\n# {cols}\n{row}\n")
        assert readers.read_trajectory(str(p)).meta["mu_wall"] == want


def test_trajectory_reader_keeps_the_resumed_rows(tmp_path):
    # in.release -var resume: rows from the restart's time on are written again
    # after a "# resumed" line; the later ones replace the earlier ones
    head = "# lammps 20250204 commit abc mu 0.5\n# time penetration\n"
    text = (head + "0 0\n1e-3 1\n2e-3 2\n3e-3 3\n"
            "# resumed from out/release.restart.a at time 2.000000e-03 s: the rows below replace those above\n"
            "# time penetration\n2e-3 2\n3e-3 30\n4e-3 40\n")
    tr = readers.read_trajectory(write(tmp_path, "r.dat", text))
    assert tr["time"].tolist() == [0.0, 1e-3, 2e-3, 3e-3, 4e-3]
    assert tr["penetration"].tolist() == [0.0, 1.0, 2.0, 30.0, 40.0]
    # a row cut short by the interruption, just before the resume line, goes too
    cut = text.replace("3e-3 3\n# resumed", "3e-3 3\n4e-3\n# resumed")
    assert readers.read_trajectory(write(tmp_path, "c.dat", cut))["penetration"].tolist() == [0.0, 1.0, 2.0, 30.0, 40.0]
    with pytest.raises(ValueError, match="malformed data row at line 5"):
        readers.read_trajectory(write(tmp_path, "d.dat", head + "0 0\n1e-3 1\n2e-3\n3e-3 3\n"))
    # without the line, time going back is an error, as before
    with pytest.raises(ValueError, match="does not increase"):
        readers.read_trajectory(write(tmp_path, "s.dat", head + "0 0\n1e-3 1\n1e-3 2\n"))


def test_log_reader(tmp_path):
    p = write(tmp_path, "log", "Loop time of 12.5 on 2 procs for 1000 steps with 8000 atoms\n")
    assert readers.read_log(p) == [{"wall": 12.5, "procs": 2, "steps": 1000, "atoms": 8000, "cpu_use": None}]
    # the CPU use LAMMPS prints after a loop belongs to that loop (a paused or shared run
    # has wall time its processes did not run)
    p = write(tmp_path, "log2", "Loop time of 0 on 2 procs for 0 steps with 10 atoms\n"
              "Loop time of 100 on 2 procs for 1000 steps with 8000 atoms\n\n"
              "40.5% CPU use with 2 MPI tasks x no OpenMP threads\n")
    runs = readers.read_log(p)
    assert [r["cpu_use"] for r in runs] == [None, 0.405]
    assert study_cost.core_seconds(runs[1]) == pytest.approx(81.0)
    with pytest.raises(ValueError, match="Loop time"):
        readers.read_log(write(tmp_path, "notlog", "hello\n"))


# --- readers on real deck output (CTest passes the deck-test directory) ------

DECK = os.environ.get("HELESHAW_DECK_OUT")


@pytest.mark.skipif(not DECK, reason="run under CTest after the deck tests")
def test_readers_on_deck_output():
    tr = readers.read_trajectory(os.path.join(DECK, "trajectory.dat"))
    assert tr.columns == readers.TRAJECTORY_COLUMNS
    assert tr.meta["lammps"] == "20250204" and tr.meta["mu"] == 0.5
    assert np.all(np.diff(tr["time"]) > 0)
    bed = readers.read_summary(os.path.join(DECK, "bed.summary"))
    assert bed["kind"] == "BED" and bed["grains"] > 0
    runs_ = readers.read_log(os.path.join(DECK, "log.release"))
    assert runs_[-1]["atoms"] > bed["grains"]


@pytest.mark.skipif(not DECK, reason="run under CTest after the deck tests")
def test_study_cost_timestep_rule_is_the_decks():
    # the deck prints its rule's step with 4 digits; the quick preset: E 50 MPa, e_tol 0.15
    line = next(l for l in open(os.path.join(DECK, "log.pour")) if l.startswith("timestep rule:"))
    printed = float(line.split("chosen ")[1].split()[0])
    assert study_cost.timestep_rule(5e7, 0.1, e_tol=0.15) == pytest.approx(printed, rel=1e-3)


def test_study_cost_arithmetic(tmp_path):
    # 2 procs x 10 s over 1000 steps x 20000 atoms = 1e-6 core-s per atom-step
    release = write(tmp_path, "log.release", "Loop time of 1 on 2 procs for 10 steps with 100 atoms\n"
                    "Loop time of 10 on 2 procs for 1000 steps with 20000 atoms\n")
    assert study_cost.per_atom_step(readers.read_log(release)[-1:]) == pytest.approx(1e-6)
    rows = study_cost.study(1e-6, 0.0, 1.0, 8000, 0.15, 1.0, [("p", None, 0.02)])
    dt = study_cost.timestep_rule(5e9, 0.1, 0.02)
    assert rows[0]["dt"] == dt
    # one release: 1 s / dt steps x (1e5 + 12480) atoms x 1e-6 core-s, in hours
    assert rows[0]["release_h"] == pytest.approx(1.0 / dt * 112480 * 1e-6 / 3600)
    # the restitution bound binds at e = 0.1 and sets dt = e_tol e t_hertz / 0.3
    assert study_cost.timestep_rule(5e9, 0.1, 1e9) > 3 * dt


# --- figures --------------------------------------------------------------------

def assert_fills(png, share=0.8):
    """The figure's content (non-white pixels) spans at least `share` of the
    image's width and of its height: no panels squeezed into a corner under
    a legend. 0.8 leaves the margins matplotlib keeps around axes and labels."""
    import matplotlib.image as mpimg
    img = mpimg.imread(png)[:, :, :3]
    ink = img.sum(axis=2) < 2.9
    rows, cols = np.where(ink)
    h, w = ink.shape
    assert (rows.max() - rows.min()) / h >= share, f"{png}: content spans {(rows.max() - rows.min()) / h:.2f} of the height"
    assert (cols.max() - cols.min()) / w >= share, f"{png}: content spans {(cols.max() - cols.min()) / w:.2f} of the width"


def test_fidelity_curves_fill_their_figure_with_many_runs(tmp_path):
    from analysis import fidelity_report
    t = np.linspace(0, 0.15, 151)
    done = {f"run{k}": fidelity_report.Curves(t, 0.4 * t * (1 + 0.01 * k), 0.1 * np.maximum(t - 0.05, 0) * (1 + 0.02 * k))
            for k in range(30)}
    done["reference"] = fidelity_report.Curves(t, 0.4 * t, 0.1 * np.maximum(t - 0.05, 0))
    runs = {n: {"label": f"setting {n}, bed 1, relaxed 0.02 s"} for n in done}
    ens = {"reference": ["reference", "run0"], "cheap": ["run1", "run2", "run3"]}
    png = fidelity_report.curves_figure(runs, done, ens, str(tmp_path / "curves.png"))
    assert_fills(png)


# --- the report, on a constructed sweep -------------------------------------------

def fake_run(tmp_path, mu, seed, depth):
    d = tmp_path / f"mu{mu}_seed{seed}"
    d.mkdir()
    t = np.linspace(0, 0.3, 61)
    pen = depth * (1 - np.exp(-t / 0.05))
    hor = 0.2 * depth * (1 - np.exp(-t / 0.03))
    cols = {c: np.zeros_like(t) for c in readers.TRAJECTORY_COLUMNS}
    cols.update(time=t, penetration=pen, horizontal=hor, zcm=0.1 - pen)
    data = np.column_stack([cols[c] for c in readers.TRAJECTORY_COLUMNS])
    head = (f"# trajectory\n# lammps 20250204 commit abc123 scale tiny seed {seed} mu {mu} R 0.0375 rhi 0.00325\n"
            f"# {' '.join(readers.TRAJECTORY_COLUMNS)}\n")
    p = d / "trajectory.dat"
    p.write_text(head + "\n".join(" ".join(f"{v:.6e}" for v in row) for row in data) + "\n")
    return {"id": d.name, "params": {"mu": mu}, "seed": seed, "status": "done", "trajectory": str(p)}


def test_report_renders_every_figure_with_provenance(tmp_path):
    from analysis import report
    runs = [fake_run(tmp_path, mu, s, 0.05 + 0.01 * (0.9 - mu) + 0.001 * s) for mu in (0.25, 0.5, 0.9) for s in (1, 2, 3)]
    (tmp_path / "manifest.json").write_text(json.dumps(
        {"name": "fric", "scale": "tiny", "bed_policy": "per_run", "lammps": "20250204", "runs": runs}))
    pub = tmp_path / "pub"
    pub.mkdir()
    # the published curve is the mu = 0.5 mean plus 1 mm: NRMSE = 1 mm / its max
    t = np.linspace(0, 0.3, 31)
    mean_depth = np.mean([0.05 + 0.01 * 0.4 + 0.001 * s for s in (1, 2, 3)])
    ref = mean_depth * (1 - np.exp(-t / 0.05)) + 0.001
    (pub / "z.csv").write_text(GOOD.split("time,value")[0].replace("ms mm", "s m") + "time,value\n"
                               + "\n".join(f"{a},{b}" for a, b in zip(t, ref)) + "\n")
    out = report.render(str(tmp_path), str(tmp_path / "report"), str(pub))
    for name in ("curves", "finals", "overlay"):
        for ext in ("png", "pdf", "caption.txt"):
            f = os.path.join(out, f"{name}.{ext}")
            assert os.path.getsize(f) > 0, f
        assert_fills(os.path.join(out, f"{name}.png"))
    assert "commit abc123" in open(os.path.join(out, "curves.caption.txt")).read()
    # two panels side by side: 10 x 4 inches at 130 dpi, ink in both halves
    import matplotlib.image as mpimg
    img = mpimg.imread(os.path.join(out, "curves.png"))
    assert img.shape[:2] == (520, 1300)
    ink = img[:, :, :3].sum(axis=2) < 2.5
    assert ink[:, :650].sum() > 1000 and ink[:, 650:].sum() > 1000
    claims_text = open(os.path.join(out, "claims.txt")).read()
    assert "final depth decreases as mu grows" in claims_text
    nrmse_line = open(os.path.join(out, "nrmse.txt")).read()
    value = float(nrmse_line.split("normalised RMSE")[1])
    # linear interpolation of the exponential on the 61-point grid adds < 1e-5 m
    assert value == pytest.approx(0.001 / ref.max(), rel=0.02)


def test_report_of_runs_by_hand_gives_their_finals(tmp_path):
    from analysis import report
    runs = [fake_run(tmp_path, mu, 1, 0.05 + 0.01 * (0.9 - mu)) for mu in (0.5, 0.9)]
    specs = [f"mu={r['params']['mu']}:{os.path.dirname(r['trajectory'])}" for r in runs]
    out = report.render(None, str(tmp_path / "report"), None, specs)
    lines = open(os.path.join(out, "finals.txt")).read().splitlines()
    # caption, header, one row per run; the fake runs end neither at rest nor on the floor
    assert len(lines) == 4 and "scale tiny" in lines[0]
    row = lines[2].split()
    assert row[:3] == ["0.5", "1", "cut"]
    # depth (1 - e^-6) of 54 mm at t = 0.3 s, to the table's 0.01 mm
    assert float(row[4]) == pytest.approx(1e3 * 0.054 * (1 - np.exp(-6)), abs=0.006)
    assert "undecided" in open(os.path.join(out, "claims.txt")).read()
    with pytest.raises(ValueError, match="KEY=VALUE:RUN_DIR"):
        report.load_runs(["mu0.5"])


def test_error_vs_cost_plot(tmp_path):
    from analysis import error_vs_cost
    p = tmp_path / "ladder.csv"
    p.write_text("setting,wall_s,nrmse_z,nrmse_x,scatter_z,scatter_x\n"
                 "reference,3600,0,0,0.012,0.020\nE/10,1100,0.008,0.015,0.012,0.020\n"
                 "E/100,350,0.02,0.03,0.012,0.02\n")
    rows = error_vs_cost.read_table(str(p))
    assert [r["setting"] for r in rows] == ["reference", "E/10", "E/100"]
    out = error_vs_cost.plot(rows, str(tmp_path / "ladder.png"))
    assert os.path.getsize(out) > 0
    assert_fills(out)
    (tmp_path / "bad.csv").write_text("setting,wall\nx,1\n")
    with pytest.raises(ValueError, match="header must be"):
        error_vs_cost.read_table(str(tmp_path / "bad.csv"))


# --- compare_runs ----------------------------------------------------------------

def trajectory_of(path, t, z, x):
    """A trajectory file with penetration z(t) and horizontal x(t), the rest 0, read back."""
    head = ("# lammps 20250204 commit x scale tiny seed 1 mu 0.5\n"
            "# time xcm ycm zcm horizontal penetration vx vy vz angle omega gap fwall_x fwall_y fwall_z "
            "fgrain_x fgrain_y fgrain_z ntouch rest ffloor_z\n")
    path.write_text(head + "".join(" ".join(str(v) for v in [ti, 0, 0, 0, xi, zi] + [0] * 12 + [0, 0, 0]) + "\n"
                                   for ti, zi, xi in zip(t, z, x)))
    return readers.read_trajectory(str(path))


def test_compare_runs_against_a_reference(tmp_path):
    from analysis import compare_runs

    def traj(name, t, z, x):
        return trajectory_of(tmp_path / name, t, z, x)
    t = np.linspace(0, 0.1, 101)
    ref = traj("ref.dat", t, 0.5 * t, 0.1 * t)
    same = compare_runs.compare(traj("same.dat", t, 0.5 * t, 0.1 * t), ref)
    assert same["nrmse_z"] == 0.0 and same["nrmse_x"] == 0.0 and same["d_depth"] == 0.0
    # z off by 1 mm everywhere: RMSE 1 mm over the reference's largest depth, 50 mm; a run
    # that stopped at 0.05 s is compared over 0 to 0.05 s only (largest depth there 25 mm)
    off = compare_runs.compare(traj("off.dat", t[:51], 0.5 * t[:51] + 0.001, 0.1 * t[:51]), ref)
    assert abs(off["t_end"] - 0.05) < 1e-12
    assert abs(off["nrmse_z"] - 0.001 / 0.025) < 1e-9
    assert abs(off["d_depth"] - 0.001) < 1e-12
    samples = tmp_path / "samples.txt"
    # run A costs 100 CPU s per simulated s, run B 300; B got further
    samples.write_text("# unix_time name pid cpu_s sim_s\n" + "".join(
        f"{k} a 1 {100 * s:.3f} {s}\n{k} b 2 {300 * s:.3f} {s * 1.5}\n" for k, s in enumerate([0.01, 0.02, 0.03])))
    cps, lo, hi = compare_runs.cpu_per_sim_second(str(samples), ["a", "b"])
    assert abs(lo - 0.015) < 1e-12 and abs(hi - 0.03) < 1e-12
    for way in ("span", "slope"):
        assert abs(cps["a"][way] - 100) < 1e-6 and abs(cps["b"][way] - 200) < 1e-6
    # a run that pays 400 CPU s per simulated s up to 0.02 s and 100 after, sampled
    # three times to 0.02 s and once at 0.04 s: over 0-0.04 s it spends 8 + 2 = 10 CPU s,
    # 250 per simulated s (span), as a run at 250 throughout does; the least-squares line
    # through the four samples has the slope 0.215 / 0.000875 = 245.71 (worked by hand)
    samples.write_text("".join(f"{k} c 1 {400 * s:.3f} {s}\n{k} d 1 {250 * s:.3f} {s}\n"
                               for k, s in enumerate([0.0, 0.01, 0.02]))
                       + "3 c 1 10.000 0.04\n3 d 1 10.000 0.04\n")
    cps, lo, hi = compare_runs.cpu_per_sim_second(str(samples), ["c", "d"])
    assert abs(cps["c"]["span"] - 250) < 1e-6 and abs(cps["d"]["span"] - 250) < 1e-6
    assert abs(cps["c"]["slope"] - 245.714) < 1e-3 and abs(cps["d"]["slope"] - 250) < 1e-6
    # a resumed run (its CPU counted from 0 again) is refused, not fitted
    samples.write_text("0 e 1 1.0 0.01\n1 e 1 2.0 0.02\n2 e 1 0.5 0.03\n0 f 1 1.0 0.01\n1 f 1 3.0 0.03\n")
    with pytest.raises(ValueError, match="go back"):
        compare_runs.cpu_per_sim_second(str(samples), ["e", "f"])


def test_realizations_compare_means_against_two_standard_errors(tmp_path):
    from analysis import realizations

    def traj(name, t, z, x):
        return trajectory_of(tmp_path / name, t, z, x)
    t = np.linspace(0, 0.1, 101)
    # depth k t, lateral rising to its largest value at 0.05 s and falling back
    bump = lambda top: top * (1.0 - np.abs(t - 0.05) / 0.05)
    runs = [traj(f"a{k}.dat", t, k * t, bump(0.001 * k)) for k in (10, 12, 14)]
    # one of the other group stops at 0.08 s: every group is read at 0.08 s
    against = [traj("b0.dat", t[:81], 10 * t[:81], bump(0.010)), traj("b1.dat", t, 10 * t, bump(0.010))]
    recs, t_end = realizations.records_at(runs + against, until=0.09)
    assert abs(t_end - 0.08) < 1e-12
    assert [round(r["depth"], 12) for r in recs] == [0.8, 0.96, 1.12, 0.8, 0.8]
    assert [round(r["xmax"], 12) for r in recs] == [0.010, 0.012, 0.014, 0.010, 0.010]
    d = realizations.compare_groups(recs[:3], recs[3:])
    # depths 0.80, 0.96, 1.12 (sd 0.16) against 0.80, 0.80 (sd 0): difference 0.16,
    # bound 2 * 0.16 / sqrt(3) = 0.185 (worked by hand); lateral the same in thousandths
    assert abs(d["depth"][0] - 0.16) < 1e-12 and abs(d["depth"][1] - 0.32 / np.sqrt(3)) < 1e-12
    assert abs(d["xmax"][0] - 0.002) < 1e-12 and abs(d["xmax"][1] - 0.004 / np.sqrt(3)) < 1e-12
    # the trajectories' angles are all 0: no difference, no scatter
    assert d["angle"] == (0.0, 0.0)
    with pytest.raises(ValueError, match="two realizations"):
        realizations.compare_groups(recs[:3], recs[3:4])
    # a single run (b0, depth 0.80) against the three a (sd 0.16): difference -0.16,
    # bound 2 * 0.16 * sqrt(1 + 1/3) = 0.3695 (worked by hand): its own scatter is
    # taken as one of theirs
    d = realizations.compare_groups(recs[3:4], recs[:3])
    assert abs(d["depth"][0] + 0.16) < 1e-12 and abs(d["depth"][1] - 0.32 * np.sqrt(4 / 3)) < 1e-12
    assert realizations.main(["--until", "0.09", "--runs", str(tmp_path / "a10.dat"),
                              "--against", str(tmp_path / "b0.dat"), str(tmp_path / "b1.dat")]) == 0
    assert realizations.main(["--until", "0.09", "--runs", str(tmp_path / "a10.dat"),
                              "--against", str(tmp_path / "b0.dat")]) == 2


def test_f_upper_matches_the_published_table():
    # upper 5 % and 1 % points of F(d1, d2) as printed in statistical tables
    # (four significant figures): the quantile is a bisection to 1e-60 on the
    # exact CDF, so the table's rounding is the tolerance
    from analysis.averaging import f_upper
    table = {(0.05, 1, 1): 161.45, (0.05, 1, 2): 18.513, (0.05, 2, 3): 9.5521, (0.05, 3, 2): 19.164,
             (0.05, 4, 4): 6.3882, (0.05, 10, 20): 2.3479, (0.01, 3, 3): 29.457, (0.01, 5, 10): 5.6363}
    for (p, d1, d2), value in table.items():
        assert abs(f_upper(p, d1, d2) - value) < 5e-5 * value, (p, d1, d2)
    # F(1, d2) is Student's t squared: t_{0.975, 2} = 4.303 (analysis.averaging's table)
    assert abs(f_upper(0.05, 1, 2) ** 0.5 - 4.303) < 5e-4
    assert np.isnan(f_upper(0.05, 0, 2)) and np.isnan(f_upper(1.5, 1, 2))


def test_realizations_scatter_compares_the_variances_with_f():
    from analysis import realizations

    def recs(values):
        return [{"depth": v, "xmax": v, "angle": 0.0 * v} for v in values]
    wide, narrow = recs([0.0, 1.0, 2.0]), recs([0.0, 0.1, 0.2])
    # variances 1 and 0.01 (worked by hand): ratio 100 against F(2, 2)'s 5 % point 19.0
    d = realizations.compare_scatter(wide, narrow)
    ratio, upper, lower = d["depth"]
    assert abs(ratio - 100.0) < 1e-9 and abs(upper - 19.0) < 1e-9 and abs(lower - 1 / 19.0) < 1e-9
    assert realizations.scatter_verdict(*d["depth"]) == "wider"
    assert realizations.scatter_verdict(*realizations.compare_scatter(narrow, wide)["depth"]) == "narrower"
    # variances 5/3 and 1: a ratio of 1.67 on three and two degrees of freedom
    # lies between the 5 % points 1/9.55 and 19.16, well inside chance
    assert realizations.scatter_verdict(*realizations.compare_scatter(
        recs([0.0, 1.0, 2.0, 3.0]), recs([0.0, 1.0, 2.0]))["depth"]) == "not told apart"
    # angles all 0: no ratio, nothing told apart
    assert np.isnan(d["angle"][0]) and realizations.scatter_verdict(*d["angle"]) == "not told apart"
    with pytest.raises(ValueError, match="two realizations"):
        realizations.compare_scatter(wide[:1], narrow)


def test_realizations_series_follows_a_difference_as_it_builds_up(tmp_path):
    from analysis import realizations
    t = np.linspace(0, 0.1, 101)
    zero = np.zeros_like(t)
    # depths k t (k 10, 12, 14) against 10 t twice: at time s the difference
    # of the means is 2 s and the bound 2 sd / sqrt(3) with sd 2 s (worked by hand)
    names = [f"a{k}.dat" for k in (10, 12, 14)] + ["b0.dat", "b1.dat"]
    slopes = [10, 12, 14, 10, 10]
    trajectories = [trajectory_of(tmp_path / n, t, k * t, zero) for n, k in zip(names, slopes)]
    rows = realizations.series(trajectories, 3, 0.02, 0.09)
    assert [round(s, 12) for s, _ in rows] == [0.02, 0.04, 0.06, 0.08]
    for s, diffs in rows:
        assert abs(diffs["depth"][0] - 2 * s) < 1e-12
        assert abs(diffs["depth"][1] - 4 * s / np.sqrt(3)) < 1e-12
    paths = [str(tmp_path / n) for n in names]
    for every, code in (("0.02", 0), ("0", 2)):
        assert realizations.main(["--until", "0.09", "--every", every, "--runs"] + paths[:3]
                                 + ["--against"] + paths[3:]) == code


def test_snapshots_pick_the_first_the_last_and_their_times(tmp_path):
    # a run directory as in.release -var snapshots yes leaves it: frames every
    # 1000 steps of dt 1e-5 s (0.01 s) from step 0, and snap.end.png at the
    # trajectory's last time; each frame a flat grey of its own shade
    import matplotlib.image as mpimg
    from analysis import plot_snapshots
    head = "# lammps 20250204 commit x scale tiny seed 1 mu 0.5 dt 1e-5\n# time penetration horizontal\n"
    rows = "".join(f"{t:.4f} {t:.4f} 0\n" for t in np.arange(0, 0.0551, 0.001))
    (tmp_path / "trajectory.dat").write_text(head + rows)
    for k, step in enumerate(range(0, 6000, 1000)):
        mpimg.imsave(tmp_path / f"snap.{step:06d}.png", np.full((40, 30), 0.1 * k), cmap="gray", vmin=0, vmax=1)
    mpimg.imsave(tmp_path / "snap.end.png", np.zeros((40, 30)), cmap="gray", vmin=0, vmax=1)
    chosen = plot_snapshots.frames(str(tmp_path), 4)
    assert [os.path.basename(p) for p, _ in chosen] == ["snap.000000.png", "snap.002000.png",
                                                        "snap.004000.png", "snap.end.png"]
    assert [round(t, 6) for _, t in chosen] == [0.0, 0.02, 0.04, 0.055]
    out = tmp_path / "snapshots.png"
    assert plot_snapshots.main([str(tmp_path), "-o", str(out)]) == 0
    assert out.exists()


def test_snapshots_need_two_frames(tmp_path):
    from analysis import plot_snapshots
    (tmp_path / "trajectory.dat").write_text("# lammps 20250204 commit x dt 1e-5\n# time penetration\n0 0\n")
    with pytest.raises(ValueError, match="fewer than 2 snapshots"):
        plot_snapshots.frames(str(tmp_path), 4)


def test_deck_values_are_the_decks_presets():
    # scale.in's header says: tiny 600 grains in 0.09 m at 5 MPa, quick 8000 in 0.15 m at
    # 50 MPa, paper 1e5 in 0.40 m at 5 GPa, study 1e5 in 0.40 m at 10 MPa; material.in's defaults, in.release's maxtime
    v = study_cost.deck_values()
    assert (v["tiny"]["N"], v["tiny"]["width"], v["tiny"]["E"]) == (600, 0.09, 5e6)
    assert (v["quick"]["N"], v["quick"]["width"], v["quick"]["E"]) == (8000, 0.15, 5e7)
    assert (v["paper"]["N"], v["paper"]["width"], v["paper"]["E"]) == (100000, 0.40, 5e9)
    # study: the paper's cell at the paper-sized releases' E (doc/scene.md, "The study scene")
    assert (v["study"]["N"], v["study"]["width"], v["study"]["E"], v["study"]["overlap_max"]) == (100000, 0.40, 1e7, 0.8)
    assert (v[""]["E"], v[""]["e"], v[""]["e_tol"], v[""]["safety"], v[""]["maxtime"]) == (5e9, 0.1, 0.02, 0.2, 1.0)


def test_definition_cost_counts_each_run_at_its_own_step(tmp_path):
    # two releases at the tiny scale (E 5e6, e_tol 0.15), one at E 5e8 given by the
    # definition: each costs maxtime / dt x atoms x the per-atom-step cost
    d = tmp_path / "t.toml"
    d.write_text('name = "t"\nscale = "tiny"\nseeds = [1]\n[vary]\nE = [5e6, 5e8]\n[release]\nmaxtime = 0.5\n')
    pour_h, release_h, n = study_cost.definition_cost(str(d), 1e-7, 2e-7, 0.1, 600, 0.09)
    dt = [study_cost.timestep_rule(E, 0.1, 0.15, 0.2) for E in (5e6, 5e8)]
    assert n == 2
    assert release_h == pytest.approx(sum(0.5 / t * (600 + study_cost.SHELL) * 1e-7 / 3600 for t in dt))
    # the pour's time is the measured one (same bed height here): 0.1 s at each run's step
    assert pour_h == pytest.approx(sum(0.1 / t * 600 * 2e-7 / 3600 for t in dt))


def test_trajectory_and_force_figures_fill_their_image(tmp_path):
    # the main job's figure and the forces figure, on constructed releases
    from analysis import plot_forces, plot_trajectory
    paths = []
    for k, mu in enumerate((0.5, 0.9)):
        p = fake_run(tmp_path, mu, 1, 0.05 + 0.01 * k)["trajectory"]
        paths.append(p)
    out = str(tmp_path / "trajectory.png")
    assert plot_trajectory.main(paths + ["-o", out]) == 0
    assert_fills(out)
    out = str(tmp_path / "forces.png")
    assert plot_forces.main(paths + ["-o", out]) == 0
    assert_fills(out)


def test_force_figure_puts_the_seeds_of_one_mu_in_one_panel(tmp_path):
    # two beds at mu 0.5 and one at mu 0.9: two panels, the first naming both seeds
    from analysis import plot_forces
    paths = [fake_run(tmp_path, mu, seed, 0.05)["trajectory"] for mu, seed in ((0.5, 1), (0.5, 2), (0.9, 1))]
    _, axes = plot_forces.figure(paths)
    # fake_run's header has no mu_wall: the reader gives the walls the grains' mu
    assert [ax.get_title() for ax in axes] == ["mu 0.5 mu_wall 0.5", "mu 0.9 mu_wall 0.9"]
    labels = [line.get_label() for line in axes[0].get_lines()]
    assert [lab for lab in labels if lab.endswith("grains + walls")] == ["seed 1: grains + walls",
                                                                        "seed 2: grains + walls"]
    assert sum(lab.startswith("weight") for lab in labels) == 1


# --- the scene that stands in for the paper-sized one --------------------------

def scene(label, depths, xmaxs, cost_s, ended="rest"):
    return {"label": label, "cost_s": cost_s,
            "records": [{"depth": d, "xmax": x, "ended": ended, "floor": False} for d, x in zip(depths, xmaxs)]}


def test_scene_choice_takes_the_cheapest_scene_within_the_seed_scatter():
    # seeds scatter by about 5 mm in depth and 3 mm laterally in every scene
    ref = scene("paper", [0.134, 0.140, 0.128], [0.044, 0.047, 0.041], 16000)
    half = scene("half depth", [0.136, 0.131, 0.141], [0.045, 0.042, 0.048], 5500)     # within
    narrow = scene("narrow", [0.170, 0.176, 0.165], [0.030, 0.033, 0.028], 9000)       # 36 mm deeper
    rows, scatter, choice = scene_choice.compare(ref, [narrow, half])
    assert scatter["depth"][1] == 6                       # 3 scenes x (3 seeds - 1)
    assert {r["label"]: r["verdict"] for r in rows} == {"narrow": "differs", "half depth": "agrees"}
    assert choice == "half depth"
    # the cheapest scene differs: the next cheapest that agrees
    shallow = scene("shallow", [0.180, 0.185, 0.176], [0.060, 0.062, 0.057], 3000)
    assert scene_choice.compare(ref, [shallow, half, narrow])[2] == "half depth"
    # nothing cheaper agrees: the reference itself
    assert scene_choice.compare(ref, [narrow])[2] == "paper"


def test_scene_choice_takes_no_scene_on_one_seed_of_it():
    # one seed of a cheaper scene, within the bound: undecided, not chosen; one seed far
    # outside it: differs (a single run can refute agreement, not establish it)
    ref = scene("paper", [0.134, 0.140, 0.128], [0.044, 0.047, 0.041], 16000)
    half = scene("half depth", [0.136, 0.131, 0.141], [0.045, 0.042, 0.048], 5500)
    narrow = scene("narrow", [0.136], [0.046], 9000)
    rows, _, choice = scene_choice.compare(ref, [narrow, half])
    assert {r["label"]: r["verdict"] for r in rows} == {"narrow": "undecided", "half depth": "agrees"}
    assert choice == "half depth"                          # the cheaper one, with three seeds
    half = scene("half depth", [0.170, 0.176, 0.165], [0.030, 0.033, 0.028], 5500)
    rows, scatter, choice = scene_choice.compare(ref, [narrow, half])
    assert choice is None                     # half differs; the next cheapest, narrow, is undecided
    text = scene_choice.format_report(ref, [narrow, half], rows, scatter, choice)
    assert "one seed: within the bound" in text
    far = scene("narrow", [0.180], [0.046], 9000)
    assert scene_choice.compare(ref, [far, half])[0][0]["verdict"] == "differs"


def test_scene_choice_is_undecided_without_scatter_or_with_a_cut_run():
    # one seed each: no scatter measured, however close the values
    ref = scene("paper", [0.134], [0.044], 16000)
    half = scene("half depth", [0.1341], [0.0441], 5500)
    rows, scatter, choice = scene_choice.compare(ref, [half])
    assert scatter["depth"] == (pytest.approx(np.nan, nan_ok=True), 0)
    assert rows[0]["verdict"] == "undecided" and choice is None
    # a cut run has no final depth: the scene is undecided even where its finished seeds agree
    ref = scene("paper", [0.134, 0.140], [0.044, 0.047], 16000)
    half = scene("half depth", [0.136, 0.137], [0.045, 0.046], 5500)
    half["records"].append({"depth": 0.05, "xmax": 0.01, "ended": "cut", "floor": False})
    rows, _, choice = scene_choice.compare(ref, [half])
    assert rows[0]["verdict"] == "undecided" and rows[0]["cut"] == 1 and choice is None
    text = scene_choice.format_report(ref, [half], *scene_choice.compare(ref, [half]))
    assert "1 runs cut" in text and "choice: undecided" in text


def test_scene_choice_cost_reads_every_log_of_the_run_and_its_bed(tmp_path):
    run, bed = tmp_path / "run", tmp_path / "bed"
    run.mkdir(), bed.mkdir()
    loop = "Loop time of {} on 2 procs for 10 steps with 5 atoms\n50.0% CPU use with 2 MPI tasks\n"
    (run / "log.release.excerpt").write_text(loop.format(100))
    (run / "log.release.part1.excerpt").write_text(loop.format(40))
    (bed / "log.pour.excerpt").write_text(loop.format(60))
    (run / "trajectory.dat").write_text("not a log\n")
    assert scene_choice.run_cost_s(str(run), str(bed)) == pytest.approx((100 + 40 + 60) * 2 * 0.5)
    # a release cut off and resumed: its first log has no loop line; the sampler saw
    # 300 CPU s in the first process's life and 90 in the second's
    (run / "samples.txt").write_text("1 run 2 100.0 0.1\n2 run 2 300.0 0.2\n3 run 2 30.0 0.25\n"
                                     "4 run 2 90.0 0.3\n")
    assert scene_choice.sampled_cpu_s(str(run / "samples.txt")) == pytest.approx(390.0)
    assert scene_choice.run_cost_s(str(run), str(bed)) == pytest.approx(390.0 + 60.0)


# --- the drift rule replayed on trajectory rows -------------------------------

def rest_rule_trajectory(tmp_path, name, z_of_t, angle_of_t=lambda t: 0.0 * t, dt=1e-3, tend=0.3):
    """Rows every dt of a body whose centre height is z_of_t (m) and angle angle_of_t (rad)."""
    head = ("# lammps 20250204 commit x scale tiny seed 1 mu 0.5 R 0.0375\n"
            "# time xcm ycm zcm horizontal penetration vx vy vz angle omega gap fwall_x fwall_y fwall_z "
            "fgrain_x fgrain_y fgrain_z ntouch rest ffloor_z\n")
    t = np.arange(0.0, tend + 0.5 * dt, dt)
    z, a = z_of_t(t), angle_of_t(t)
    rows = [[ti, 0.1, 0.0265, zi, 0.0, 0.3 - zi, 0, 0, 0, ai, 0, 0, 0, 0, 0, 0, 0, 0, 5, 0, 0]
            for ti, zi, ai in zip(t, z, a)]
    p = tmp_path / name
    p.write_text(head + "".join(" ".join(repr(float(v)) for v in r) + "\n" for r in rows))
    return str(p)


def test_rest_rule_ends_a_vibrating_body_and_not_a_creeping_one(tmp_path):
    # settles at t = 0.1 s, then vibrates +-10 um at 200 Hz (speed amplitude 12.6 mm/s,
    # far above the speed rule's 1 mm/s): the drift rule (dmax 50 um) ends it one
    # window (0.05 s) after it settled, to a row
    settle = lambda t: np.where(t < 0.1, 0.3 - 0.5 * t, 0.25) + np.where(t >= 0.1, 1e-5 * np.sin(2 * np.pi * 200 * t), 0)
    r = rest_rule.replay(rest_rule_trajectory(tmp_path, "v.dat", settle), 5e-5, 0.05)
    assert r["drift_end"] == pytest.approx(0.15, abs=1.5e-3)
    assert abs(r["ddepth"]) <= 2e-5    # within the vibration's amplitude of the last row
    # creeping at 2 mm/s (0.1 mm per window, twice dmax): never at rest
    creep = lambda t: 0.3 - 2e-3 * t
    assert rest_rule.replay(rest_rule_trajectory(tmp_path, "c.dat", creep), 5e-5, 0.05)["drift_end"] is None
    # turning in place at 2 mrad/s: R x 0.1 mrad = 3.75 um per window, below dmax: at rest;
    # at 40 mrad/s, 75 um per window: never
    still = lambda t: 0.25 + 0.0 * t
    slow = rest_rule.replay(rest_rule_trajectory(tmp_path, "s.dat", still, lambda t: 2e-3 * t), 5e-5, 0.05)
    assert slow["drift_end"] == pytest.approx(0.05, abs=1.5e-3)
    fast = rest_rule.replay(rest_rule_trajectory(tmp_path, "f.dat", still, lambda t: 4e-2 * t), 5e-5, 0.05)
    assert fast["drift_end"] is None


def test_sleep_bound_reads_the_sleepers_and_bounds_the_saving(tmp_path):
    from analysis import sleep_bound
    log = tmp_path / "log.release"
    # a relaxation without the fix, then the release: 0, 50, 100 of 100 grains
    # asleep (mean 0.5), a warning line inside the rows and a loop line after
    log.write_text("   Step          Time        c_intr[4]\n"
                   "         0   0              0\n"
                   "Loop time of 1.0 on 1 procs for 10 steps with 100 atoms\n"
                   "   Step          Time        c_intr[4]      f_sleep[1]     f_sleep[3]\n"
                   "        10   0.01           0.1            0              0\n"
                   "WARNING: something\n"
                   "        20   0.02           0.2            50             3\n"
                   "        30   0.03           0.3            100            7\n"
                   "Loop time of 2.0 on 1 procs for 20 steps with 100 atoms\n")
    rows = sleep_bound.sleepers_by_time(log)
    assert rows == [(0.01, 0.0, None), (0.02, 50.0, None), (0.03, 100.0, None)]
    assert abs(sleep_bound.fraction_asleep(rows, 100) - 0.5) < 1e-12
    with pytest.raises(ValueError, match="give --grains"):
        sleep_bound.fraction_asleep(rows)
    # a pour's rows count their grains: 10 of 100, then 90 of 300: 100 of 400
    pour = tmp_path / "log.pour"
    pour.write_text("   Step          Time         Atoms      f_sleep[1]\n"
                    "        10   0.01           100            10\n"
                    "        20   0.02           300            90\n")
    assert abs(sleep_bound.fraction_asleep(sleep_bound.sleepers_by_time(pour)) - 0.25) < 1e-12
    # half asleep: at most 1 / (1 - 0.5) = 2x free, 1 / (1 - 0.5 * 0.8) = 1.667x at w 0.2
    assert abs(sleep_bound.largest_saving(0.5, 0.0) - 2.0) < 1e-12
    assert abs(sleep_bound.largest_saving(0.5, 0.2) - 1.0 / 0.6) < 1e-12
    # 5x needs 0.8 asleep with free sleepers, 1.0 at w 0.2: every grain
    assert abs(sleep_bound.asleep_needed(5.0, 0.0) - 0.8) < 1e-12
    assert abs(sleep_bound.asleep_needed(5.0, 0.2) - 1.0) < 1e-12
    assert sleep_bound.main(["--grains", "100", str(log)]) == 0
    # the probe's column of a run without the fix: 40 and 60 of 100 grains slow
    probe = tmp_path / "log.probe"
    # (the step a run ends on, printed again by the next run's first row, counts once)
    probe.write_text("   Step          Time        c_intr[4]     c_probe_slow\n"
                     "        10   0.01           0.1            40\n"
                     "        20   0.02           0.2            60\n"
                     "Loop time of 2.0 on 1 procs for 10 steps with 100 atoms\n"
                     "   Step          Time        c_intr[4]     c_probe_slow\n"
                     "        20   0.02           0.2            60\n")
    rows = sleep_bound.sleepers_by_time(probe, "c_probe_slow")
    assert abs(sleep_bound.fraction_asleep(rows, 100) - 0.5) < 1e-12
    with pytest.raises(ValueError, match="no thermo rows with Time and f_sleep"):
        sleep_bound.sleepers_by_time(probe)
    assert sleep_bound.main(["--grains", "100", "--column", "c_probe_slow", str(probe)]) == 0
    empty = tmp_path / "log.none"
    empty.write_text("Loop time of 1.0 on 1 procs for 10 steps with 100 atoms\n")
    assert sleep_bound.main(["--grains", "100", str(empty)]) == 2


# --- bed motion between two dumps --------------------------------------------

def _write_dump(path, rows, columns="id x z"):
    """A dump of ROWS (the COLUMNS, then radius 1 mm for every atom)."""
    with open(path, "w") as f:
        f.write("ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n%d\n" % len(rows))
        f.write("ITEM: BOX BOUNDS mm mm mm\n0 1\n0 1\n0 1\nITEM: ATOMS %s radius\n" % columns)
        for r in rows:
            f.write(" ".join("%.17g" % v for v in r) + " 0.001\n")


def test_bed_motion_bins_by_the_first_position_and_matches_ids(tmp_path):
    # four grains, the second dump in another id order: grain 1 moves 3 mm in x,
    # grain 2 4 mm in z (both in the band x < 0.1), grains 3 and 4 stay (x >= 0.1)
    before = [(1, 0.02, 0.05), (2, 0.05, 0.05), (3, 0.15, 0.05), (4, 0.18, 0.05)]
    after = [(4, 0.18, 0.05), (3, 0.15, 0.05), (2, 0.05, 0.054), (1, 0.023, 0.05)]
    _write_dump(tmp_path / "a.dump", before)
    _write_dump(tmp_path / "b.dump", after)
    rows = bed_motion.band_motion(bed_motion.read_dump(tmp_path / "a.dump"),
                                  bed_motion.read_dump(tmp_path / "b.dump"), [0, 0.1, 0.2], [0, 0.1])
    # exact to round-off of the differences of numbers near 0.05 (1e-15 m)
    near, far = rows
    assert near[4] == 2 and far[4] == 2
    assert near[5] == pytest.approx(0.0015, abs=1e-15) and near[6] == pytest.approx(0.002, abs=1e-15)
    assert near[7] == pytest.approx(0.0035, abs=1e-15) and near[8] == pytest.approx(0.004, abs=1e-15)
    assert far[5:] == (0.0, 0.0, 0.0, 0.0)


def test_bed_motion_refuses_dumps_of_other_atoms(tmp_path):
    _write_dump(tmp_path / "a.dump", [(1, 0.0, 0.0), (2, 0.1, 0.0)])
    _write_dump(tmp_path / "b.dump", [(1, 0.0, 0.0), (3, 0.1, 0.0)])
    with pytest.raises(ValueError, match="ids differ"):
        bed_motion.band_motion(bed_motion.read_dump(tmp_path / "a.dump"),
                               bed_motion.read_dump(tmp_path / "b.dump"), [0, 1], [0, 1])
    (tmp_path / "c.dump").write_text("no dump here\n")
    assert bed_motion.main([str(tmp_path / "c.dump"), str(tmp_path / "a.dump")]) == 1


def test_bed_overlaps_finds_each_contact_once_across_cells(tmp_path):
    # radius 1 mm (cells 2 mm): A-B overlap 0.1 mm; D-E 0.05 mm across the cell
    # boundary at x = 4 mm; C touches nothing
    path = tmp_path / "g.dump"
    _write_dump(path, [(1, 0.0, 0.0, 0.01), (2, 0.0019, 0.0, 0.01), (3, 0.0, 0.0, 0.05),
                       (4, 0.0039, 0.0, 0.02), (5, 0.00585, 0.0, 0.02)], columns="id x y z")
    over, mid = bed_overlaps.contacts(bed_motion.read_dump(path))
    # overlaps exact to round-off of differences of numbers near 1e-3 (1e-18 m)
    assert sorted(over) == pytest.approx([5e-5, 1e-4], abs=1e-15)
    rows = bed_overlaps.band_overlaps(bed_motion.read_dump(path), [0, 0.1], [0, 0.015, 0.1])
    assert [(r[4], r[5]) for r in rows] == [(1, pytest.approx(1e-4, abs=1e-15)), (1, pytest.approx(5e-5, abs=1e-15))]
