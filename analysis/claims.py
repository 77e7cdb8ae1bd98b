"""The paper's findings (SPEC.md) checked on sweep results.

Input: for each sweep ('mu', 'E', 'e') a dict value -> list of per-seed
records {'depth': final penetration (m), 'xmax': largest horizontal
displacement (m), 'floor': True if the intruder ended on the floor}.
Each claim gives (claim, measured numbers, verdict) with verdict 'holds',
'fails' or 'undecided' (the seeds cannot tell). Differences count as real
when larger than 2 standard errors of the difference (about 95 %)."""
import numpy as np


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


def floor_reached(mu):
    low = [r for v, rs in mu.items() if v <= 0.1 for r in rs]
    high = [r for v, rs in mu.items() if v >= 0.25 for r in rs]
    if not low or not high:
        return ("floor reached for mu <= 0.1, not for mu >= 0.25", "missing mu values", "undecided")
    fl, fh = _frac_floor(low), _frac_floor(high)
    measured = f"floor reached in {fl:.0%} of runs with mu <= 0.1, {fh:.0%} with mu >= 0.25"
    if fl >= 0.8 and fh <= 0.2:
        verdict = "holds"
    elif fl <= 0.2 or fh >= 0.8:
        verdict = "fails"
    else:
        verdict = "undecided"
    return ("floor reached for mu <= 0.1, not for mu >= 0.25", measured, verdict)


def depth_decreases_with_mu(mu):
    vals = sorted(v for v in mu if v >= 0.25)
    claim = "final depth decreases as mu grows (mu >= 0.25)"
    if len(vals) < 2:
        return (claim, "fewer than two mu >= 0.25", "undecided")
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
    d = [_stats(mu[v], "depth") for v in vals]
    x = [_stats(mu[v], "xmax") for v in vals]
    # relative spread: range of the means over their mean; its noise: 2 SE of a mean, relative
    rd = (max(m for m, _ in d) - min(m for m, _ in d)) / np.mean([m for m, _ in d])
    rx = (max(m for m, _ in x) - min(m for m, _ in x)) / np.mean([m for m, _ in x])
    nd = 2 * np.sqrt(2) * max(s for _, s in d) / np.mean([m for m, _ in d])
    nx = 2 * np.sqrt(2) * max(s for _, s in x) / np.mean([m for m, _ in x])
    measured = f"relative spread: depth {rd:.2f} (+-{nd:.2f}), horizontal {rx:.2f} (+-{nx:.2f})"
    if rd - nd > 2 * (rx + nx):
        verdict = "holds"
    elif rx - nx > 0.5 * (rd + nd):
        verdict = "fails"
    else:
        verdict = "undecided"
    return (claim, measured, verdict)


def weak_effect(sweep, name, threshold=0.15):
    """'small effect': the depth changes by less than threshold (relative) over the sweep."""
    vals = sorted(sweep)
    claim = f"weak effect of {name} on the final depth (< {threshold:.0%} over the sweep)"
    if len(vals) < 2:
        return (claim, f"fewer than two {name} values", "undecided")
    means = [_stats(sweep[v], "depth") for v in vals]
    m = np.array([a for a, _ in means])
    s = np.array([b for _, b in means])
    rel = (m.max() - m.min()) / m.mean()
    noise = 2 * np.sqrt(2) * s.max() / m.mean()
    measured = f"depth from {1e3 * m.min():.2f} to {1e3 * m.max():.2f} mm: relative change {rel:.3f} (+-{noise:.3f})"
    if rel + noise < threshold:
        verdict = "holds"
    elif rel - noise > threshold:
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
        rows.append(weak_effect(results["E"], "E"))
    if "e" in results:
        rows += [weak_effect({v: r for v, r in results["e"].items() if v != 0.05}, "e (e > 0.05)"),
                 larger_depth_at_lowest_e(results["e"])]
    return rows


def format_table(rows):
    w = max(len(r[0]) for r in rows)
    lines = [f"{'claim':<{w}}  verdict    measured"]
    lines += [f"{c:<{w}}  {v:<9}  {m}" for c, m, v in rows]
    return "\n".join(lines)
