"""Published (digitised) curves and the paper's error measure.

CSV format of a digitised curve (one curve a file; WebPlotDigitizer's
"export CSV" gives the two data columns, add the header by hand):

    # figure: XZfit
    # curve: experiment vertical
    # quantity: penetration          (penetration | horizontal, as in trajectory.dat)
    # units: s m                     (time unit, value unit: s|ms, m|mm|cm)
    # source: Diaz-Melian et al., PRL 2020, Fig. 2a, digitised by NAME on DATE
    time,value
    0.000,0.0
    ...

Normalised RMSE (the paper's measure): the simulated curve is interpolated
onto the published curve's times within the range both cover; RMSE of the
difference divided by the maximum of the published curve."""
import csv

import numpy as np

_SCALE = {"s": 1.0, "ms": 1e-3, "m": 1.0, "mm": 1e-3, "cm": 1e-2}
REQUIRED = ("figure", "curve", "quantity", "units", "source")


class PublishedCurve:
    def __init__(self, meta, t, y):
        self.meta, self.t, self.y = meta, t, y


def load_curve(path):
    meta, rows = {}, []
    with open(path, newline="") as f:
        lines = f.readlines()
    body = []
    for line in lines:
        if line.startswith("#"):
            key, _, val = line[1:].partition(":")
            meta[key.strip()] = val.split("(")[0].strip() if key.strip() == "units" else val.strip()
        elif line.strip():
            body.append(line)
    missing = [k for k in REQUIRED if k not in meta]
    if missing:
        raise ValueError(f"{path}: header lacks {', '.join(missing)}")
    units = meta["units"].split()
    if len(units) != 2 or any(u not in _SCALE for u in units):
        raise ValueError(f"{path}: units must be 'TIME VALUE' from {sorted(_SCALE)}, got {meta['units']!r}")
    reader = csv.reader(body)
    head = next(reader)
    if [h.strip() for h in head] != ["time", "value"]:
        raise ValueError(f"{path}: first data line must be 'time,value'")
    for r in reader:
        try:
            rows.append((float(r[0]), float(r[1])))
        except (ValueError, IndexError):
            raise ValueError(f"{path}: bad row {r!r}") from None
    if len(rows) < 2:
        raise ValueError(f"{path}: fewer than two points")
    a = np.array(sorted(rows))
    return PublishedCurve(meta, a[:, 0] * _SCALE[units[0]], a[:, 1] * _SCALE[units[1]])


def nrmse(t_sim, y_sim, t_ref, y_ref):
    """RMSE over the overlapping time range / max of the reference curve."""
    t_sim, y_sim = np.asarray(t_sim, float), np.asarray(y_sim, float)
    t_ref, y_ref = np.asarray(t_ref, float), np.asarray(y_ref, float)
    lo, hi = max(t_sim[0], t_ref[0]), min(t_sim[-1], t_ref[-1])
    sel = (t_ref >= lo) & (t_ref <= hi)
    if sel.sum() < 2:
        raise ValueError("the curves overlap in fewer than two reference points")
    diff = np.interp(t_ref[sel], t_sim, y_sim) - y_ref[sel]
    peak = np.max(np.abs(y_ref))
    if peak == 0:
        raise ValueError("the reference curve is zero everywhere: no normalisation")
    return float(np.sqrt(np.mean(diff ** 2)) / peak)
