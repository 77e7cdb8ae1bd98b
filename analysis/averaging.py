"""Seed averages of release curves on a common time grid.

Each run's curve is interpolated linearly onto the grid (np.interp) over the
range every run covers; a run that stopped early (at rest) is held at its last
value, since a resting intruder stays where it is. Mean, standard error
(sample standard deviation / sqrt(n)) and a 95 % band (mean +- t_{0.975,n-1}
times the standard error; Student's t, tabulated below for n <= 31). And the
F distribution's upper points, for a ratio of two groups' variances."""
import math

import numpy as np

# two-sided 95 % Student t quantiles for n - 1 = 1..30 degrees of freedom
_T975 = [12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306, 2.262, 2.228,
         2.201, 2.179, 2.160, 2.145, 2.131, 2.120, 2.110, 2.101, 2.093, 2.086,
         2.080, 2.074, 2.069, 2.064, 2.060, 2.056, 2.052, 2.048, 2.045, 2.042]


def t975(dof):
    if dof < 1:
        return float("nan")
    return _T975[dof - 1] if dof <= 30 else 1.960


def _beta_cf(a, b, x):
    """The continued fraction of the regularized incomplete beta function
    (modified Lentz; converges fast for x < (a + 1) / (a + b + 2))."""
    tiny = 1e-300
    c, d = 1.0, 1.0 - (a + b) * x / (a + 1.0)
    d = 1.0 / (d if abs(d) > tiny else tiny)
    h = d
    for m in range(1, 500):
        for num in (m * (b - m) * x / ((a + 2 * m - 1) * (a + 2 * m)),
                    -(a + m) * (a + b + m) * x / ((a + 2 * m) * (a + 2 * m + 1))):
            d = 1.0 + num * d
            d = 1.0 / (d if abs(d) > tiny else tiny)
            c = 1.0 + num / c
            c = c if abs(c) > tiny else tiny
            h *= d * c
        if abs(d * c - 1.0) < 1e-15:
            break
    return h


def beta_regularized(a, b, x):
    """I_x(a, b), the regularized incomplete beta function, 0 <= x <= 1."""
    if x <= 0.0:
        return 0.0
    if x >= 1.0:
        return 1.0
    lnfront = (math.lgamma(a + b) - math.lgamma(a) - math.lgamma(b)
               + a * math.log(x) + b * math.log1p(-x))
    if x < (a + 1.0) / (a + b + 2.0):
        return math.exp(lnfront) * _beta_cf(a, b, x) / a
    return 1.0 - math.exp(lnfront) * _beta_cf(b, a, 1.0 - x) / b


def f_upper(p, dof1, dof2):
    """The value the F(dof1, dof2) distribution exceeds with probability p:
    the point a ratio of two sample variances passes by chance with
    probability p when both samples come from one normal population. The CDF
    is I_x(dof1 / 2, dof2 / 2) at x = dof1 F / (dof1 F + dof2); bisection on x."""
    if dof1 < 1 or dof2 < 1 or not 0.0 < p < 1.0:
        return float("nan")
    lo, hi = 0.0, 1.0
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        if beta_regularized(0.5 * dof1, 0.5 * dof2, mid) < 1.0 - p:
            lo = mid
        else:
            hi = mid
    x = 0.5 * (lo + hi)
    return dof2 * x / (dof1 * (1.0 - x))


def seed_average(curves, grid=None, npoints=500, hold_last=True):
    """curves: list of (t, y). Returns dict(t, mean, sem, lo, hi, n)."""
    if not curves:
        raise ValueError("no curves to average")
    if grid is None:
        t_end = max(t[-1] for t, _ in curves) if hold_last else min(t[-1] for t, _ in curves)
        t_start = max(t[0] for t, _ in curves)
        grid = np.linspace(t_start, t_end, npoints)
    ys = []
    for t, y in curves:
        t, y = np.asarray(t, float), np.asarray(y, float)
        yi = np.interp(grid, t, y, right=y[-1] if hold_last else np.nan)
        ys.append(yi)
    ys = np.array(ys)
    n = ys.shape[0]
    mean = ys.mean(axis=0)
    sem = ys.std(axis=0, ddof=1) / np.sqrt(n) if n > 1 else np.full_like(mean, np.nan)
    half = t975(n - 1) * sem
    return {"t": grid, "mean": mean, "sem": sem, "lo": mean - half, "hi": mean + half, "n": n}
