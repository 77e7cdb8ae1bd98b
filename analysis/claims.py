"""The paper's findings checked on sweep results.

Input: for each sweep ('mu', 'E', 'e') a dict value -> list of per-seed
records, as `record_of` makes them from a trajectory: {'depth': final
penetration (m), 'xmax': largest horizontal displacement (m), 'angle': final
rotation (rad), 'floor': True if the floor pushes on the intruder at the end,
'ended': 'rest' (the compute's at-rest flag), 'floor' (lying on the floor,
not yet at rest) or 'cut' (neither: maxtime or an interruption ended it)}.

A final value counts only for a run that ended at rest or on the floor: a
run cut off mid-plunge has no final depth yet, so every claim that needs
one of its records is 'undecided' and says how many runs were cut. Each
claim gives (claim, measured numbers, verdict) with verdict 'holds', 'fails'
or 'undecided' (the seeds cannot tell). Differences count as real when
larger than 2 standard errors of the difference (about 95 %)."""
import numpy as np


def record_of(tr):
    """The final state of one release (a readers.Trajectory). 'floor': the
    floor's contact force on the intruder (column ffloor_z, the compute's
    floor force) or its bottom within the header's floor_gap of the floor (two
    largest grain radii, rhi, if the header has none); a trajectory with
    neither the column nor R and rhi has floor None and, unless at rest,
    counts as cut."""
    rest = bool(tr["rest"][-1] > 0.5)
    floor = bool(tr["ffloor_z"][-1] > 0.0) if "ffloor_z" in tr.columns else None
    # in.release also ends a release whose bottom is within floor_gap of the
    # floor (one layer of grains beneath: the paper's "hits the bottom");
    # trajectories without it in their header get the deck's default, 2 rhi
    gap, radius = tr.meta.get("floor_gap"), tr.meta.get("R")
    if gap is None and tr.meta.get("rhi") is not None:
        gap = 2 * float(tr.meta["rhi"])
    if gap is not None and radius is not None and "zcm" in tr.columns:
        floor = bool(floor) or bool(tr["zcm"][-1] - float(radius) < float(gap))
    ended = "rest" if rest else ("floor" if floor else "cut")
    return {"depth": float(tr["penetration"][-1]), "xmax": float(np.max(tr["horizontal"])),
            "angle": float(tr["angle"][-1]), "floor": floor, "ended": ended}


def cut_runs(records):
    """How many runs ended neither at rest nor on the floor."""
    return sum(1 for r in records if r.get("ended", "rest") == "cut")


def _undecided_by_cut(claim, groups):
    """The 'undecided' row for a claim whose records include cut runs, else None."""
    n = sum(cut_runs(rs) for rs in groups)
    if n == 0:
        return None
    total = sum(len(rs) for rs in groups)
    return (claim, f"{n} of {total} runs cut off (neither at rest nor on the floor): no final state", "undecided")


def _stats(records, key):
    v = np.array([r[key] for r in records], float)
    sem = v.std(ddof=1) / np.sqrt(len(v)) if len(v) > 1 else np.nan
    return v.mean(), sem


def _diff(a, b, key):
    """(mean_a - mean_b, its standard error)"""
    ma, sa = _stats(a, key)
    mb, sb = _stats(b, key)
    return ma - mb, np.hypot(sa, sb)


def _frac_floor(records):
    return np.mean([bool(r["floor"]) for r in records])


def _relative_range(sweep, key):
    """(range of the means over their mean, its noise: 2 SE of a difference, relative)"""
    stats = [_stats(sweep[v], key) for v in sorted(sweep)]
    m = np.array([a for a, _ in stats])
    s = np.array([b for _, b in stats])
    return (m.max() - m.min()) / m.mean(), 2 * np.sqrt(2) * s.max() / m.mean(), m


def floor_reached(mu):
    """The paper's "for mu <= 0.1 the intruder hits the bottom; for mu >= 0.25
    the motion stops before reaching the floor", judged at each mu on its own:
    a fraction pooled over mu >= 0.25 would let the stopped runs at 0.5 and 0.9
    hide a 0.25 whose runs all land. A mu with 80 % or more of its runs on the
    floor counts as landing, one with 20 % or less as stopping; one mu on the
    wrong side refutes the claim, every mu on its own side confirms it."""
    claim = "floor reached for mu <= 0.1, not for mu >= 0.25"
    sides = (("mu <= 0.1", True, {v: rs for v, rs in mu.items() if v <= 0.1 and rs}),
             ("mu >= 0.25", False, {v: rs for v, rs in mu.items() if v >= 0.25 and rs}))
    groups = [rs for _, _, side in sides for rs in side.values()]
    if not groups:
        return (claim, "missing mu values", "undecided")
    # a side with a cut run says nothing; one side alone can refute the claim, not confirm it
    decided = [(lands, side) for _, lands, side in sides
               if side and not any(cut_runs(rs) for rs in side.values())]
    if not decided:
        return _undecided_by_cut(claim, groups)
    parts, refuted, confirmed = [], False, len(decided) == 2
    for lands, side in decided:
        for v, rs in sorted(side.items()):
            f = _frac_floor(rs)
            parts.append(f"mu {v:g}: {f:.0%} of {len(rs)} on the floor")
            refuted |= f <= 0.2 if lands else f >= 0.8
            confirmed &= f >= 0.8 if lands else f <= 0.2
    cut = sum(cut_runs(rs) for rs in groups)
    if cut:
        parts.append(f"{cut} runs cut off (neither at rest nor on the floor)")
    parts += [f"no runs with {name}" for name, _, side in sides if not side]
    verdict = "fails" if refuted else ("holds" if confirmed else "undecided")
    return (claim, ", ".join(parts), verdict)


def depth_decreases_with_mu(mu):
    vals = sorted(v for v in mu if v >= 0.25)
    claim = "final depth decreases as mu grows (mu >= 0.25)"
    if len(vals) < 2:
        return (claim, "fewer than two mu >= 0.25", "undecided")
    cut = _undecided_by_cut(claim, [mu[v] for v in vals])
    if cut:
        return cut
    steps, verdicts = [], []
    for a, b in zip(vals, vals[1:]):
        d, s = _diff(mu[a], mu[b], "depth")    # depth(a) - depth(b) > 0 expected
        steps.append(f"depth({a})-depth({b}) = {1e3 * d:.2f} +- {1e3 * 2 * s:.2f} mm")
        verdicts.append("holds" if d > 2 * s else ("fails" if d < -2 * s else "undecided"))
    verdict = "fails" if "fails" in verdicts else ("holds" if all(v == "holds" for v in verdicts) else "undecided")
    return (claim, "; ".join(steps), verdict)


def small_horizontal_spread(mu):
    vals = sorted(v for v in mu if v >= 0.25)
    claim = "spread of horizontal repulsion across mu >= 0.25 much smaller than spread of depth"
    if len(vals) < 2:
        return (claim, "fewer than two mu >= 0.25", "undecided")
    cut = _undecided_by_cut(claim, [mu[v] for v in vals])
    if cut:
        return cut
    sub = {v: mu[v] for v in vals}
    rd, nd, _ = _relative_range(sub, "depth")
    rx, nx, _ = _relative_range(sub, "xmax")
    measured = f"relative spread: depth {rd:.2f} (+-{nd:.2f}), horizontal {rx:.2f} (+-{nx:.2f})"
    if rd - nd > 2 * (rx + nx):
        verdict = "holds"
    elif rx - nx > 0.5 * (rd + nd):
        verdict = "fails"
    else:
        verdict = "undecided"
    return (claim, measured, verdict)


def weak_effect(sweep, name, key="depth", threshold=0.15):
    """'small effect': the mean of `key` changes by less than threshold
    (relative) over the sweep."""
    what = {"depth": "final depth", "xmax": "largest lateral displacement"}[key]
    vals = sorted(sweep)
    claim = f"weak effect of {name} on the {what} (< {threshold:.0%} over the sweep)"
    if len(vals) < 2:
        return (claim, f"fewer than two {name} values", "undecided")
    cut = _undecided_by_cut(claim, list(sweep.values()))
    if cut:
        return cut
    rel, noise, m = _relative_range(sweep, key)
    measured = (f"{what} from {1e3 * m.min():.2f} to {1e3 * m.max():.2f} mm: "
                f"relative change {rel:.3f} (+-{noise:.3f})")
    if rel + noise < threshold:
        verdict = "holds"
    elif rel - noise > threshold:
        verdict = "fails"
    else:
        verdict = "undecided"
    return (claim, measured, verdict)


def depth_decreases_slightly_with_E(E):
    """The slope of the per-seed final depths against log10(E), least
    squares, with its standard error."""
    claim = "final depth decreases slightly as E grows"
    if len(E) < 2:
        return (claim, "fewer than two E values", "undecided")
    cut = _undecided_by_cut(claim, list(E.values()))
    if cut:
        return cut
    x = np.array([np.log10(v) for v, rs in E.items() for _ in rs])
    y = np.array([r["depth"] for rs in E.values() for r in rs])
    if len(x) < 3:
        return (claim, "fewer than three runs", "undecided")
    A = np.vstack([x, np.ones_like(x)]).T
    (slope, _), res, _, _ = np.linalg.lstsq(A, y, rcond=None)
    dof = len(x) - 2
    sigma2 = float(res[0]) / dof if dof > 0 and len(res) else np.nan
    se = np.sqrt(sigma2 / np.sum((x - x.mean()) ** 2))
    measured = f"slope {1e3 * slope:.3f} +- {1e3 * 2 * se:.3f} mm per decade of E"
    verdict = "holds" if slope < -2 * se else ("fails" if slope > 2 * se else "undecided")
    return (claim, measured, verdict)


def E_weaker_than_mu(E, mu, factor=3.0):
    """E's effect on the depth much smaller than mu's: the relative range of
    the mean depth over the E sweep, with its noise, below 1/factor of that
    over the mu sweep, less its noise."""
    claim = f"effect of E on the final depth much smaller than that of mu (< 1/{factor:g} of it)"
    if len(E) < 2 or len(mu) < 2:
        return (claim, "needs two E values and two mu values", "undecided")
    cut = _undecided_by_cut(claim, list(E.values()) + list(mu.values()))
    if cut:
        return cut
    rE, nE, _ = _relative_range(E, "depth")
    rmu, nmu, _ = _relative_range(mu, "depth")
    measured = f"relative range of the depth: over E {rE:.3f} (+-{nE:.3f}), over mu {rmu:.3f} (+-{nmu:.3f})"
    if rE + nE < (rmu - nmu) / factor:
        verdict = "holds"
    elif rE - nE > (rmu + nmu) / factor:
        verdict = "fails"
    else:
        verdict = "undecided"
    return (claim, measured, verdict)


def larger_depth_at_lowest_e(e):
    vals = sorted(e)
    claim = "relatively larger penetration at e = 0.05 than at the other e"
    if len(vals) < 2 or vals[0] != 0.05:
        return (claim, "needs e = 0.05 and another value", "undecided")
    others = [r for v in vals[1:] for r in e[v]]
    cut = _undecided_by_cut(claim, [e[0.05], others])
    if cut:
        return cut
    d, s = _diff(e[0.05], others, "depth")
    measured = f"depth(0.05) - depth(others) = {1e3 * d:.2f} +- {1e3 * 2 * s:.2f} mm"
    verdict = "holds" if d > 2 * s else ("fails" if d < -2 * s else "undecided")
    return (claim, measured, verdict)


def check_all(results):
    rows = []
    if "mu" in results:
        rows += [floor_reached(results["mu"]), depth_decreases_with_mu(results["mu"]),
                 small_horizontal_spread(results["mu"])]
    if "E" in results:
        rows += [weak_effect(results["E"], "E"), weak_effect(results["E"], "E", key="xmax"),
                 depth_decreases_slightly_with_E(results["E"])]
        if "mu" in results:
            rows.append(E_weaker_than_mu(results["E"], results["mu"]))
    if "e" in results:
        above = {v: r for v, r in results["e"].items() if v != 0.05}
        rows += [weak_effect(above, "e (e > 0.05)"), weak_effect(results["e"], "e", key="xmax"),
                 larger_depth_at_lowest_e(results["e"])]
    return rows


def format_table(rows):
    w = max(len(r[0]) for r in rows)
    lines = [f"{'claim':<{w}}  verdict    measured"]
    lines += [f"{c:<{w}}  {v:<9}  {m}" for c, m, v in rows]
    return "\n".join(lines)
