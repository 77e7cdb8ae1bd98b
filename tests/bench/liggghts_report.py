"""Report of tests/bench/bench_liggghts.sh: per-step wall times, timing
breakdowns and ratios LAMMPS/LIGGGHTS from the runs' logs, and a physics
sanity check from their final dumps.

usage: liggghts_report.py RUNS_FILE
RUNS_FILE: one run a line, whitespace separated:
    scene ranks code variant repeat log dump data time
(code is liggghts or lammps; data is the data file the run read; time holds
the process's wall, user and sys seconds, all ranks together).
For each (scene, ranks, code, variant) the fastest repeat counts (the
machine is shared: the least disturbed run is the best estimate); the
physics check uses the first repeat.
"""
import sys
import re
from collections import defaultdict, OrderedDict

import numpy as np


def last_loop(path):
    """The last run's Loop time line (time, procs, steps) and the text after it,
    which both codes print in the same words."""
    text = open(path).read()
    loops = re.findall(r"^Loop time of ([0-9.eE+-]+) on (\d+) procs for (\d+) steps", text, re.M)
    if not loops:
        raise SystemExit(f"{path}: no 'Loop time' line (did the run fail? see the log)")
    t, procs, steps = loops[-1]
    last = text[text.rfind("Loop time of"):]
    m = re.search(r"^Neighbor list builds = (\d+)", last, re.M)
    builds = int(m.group(1)) if m else -1
    return dict(loop=float(t), procs=int(procs), steps=int(steps), builds=builds), last


def parse_lammps(path):
    run, last = last_loop(path)
    parts = {}
    for name in ("Pair", "Neigh", "Comm", "Output", "Modify", "Other"):
        m = re.search(rf"^{name}\s*\|([^\n]*)", last, re.M)
        if m:
            cols = [c.strip() for c in m.group(1).split("|")]
            # min | avg | max | %varavg | %CPU | %total ; Other: | avg | ...
            vals = [c for c in cols if c]
            parts[name] = float(vals[1] if name != "Other" else vals[0])
    cpu = re.search(r"^([0-9.]+)% CPU use", last, re.M)
    return dict(run, parts=parts, cpu=float(cpu.group(1)) if cpu else float("nan"))


def parse_liggghts(path):
    run, last = last_loop(path)
    parts = {}
    names = {"Pair": "Pair", "Neigh": "Neigh", "Comm": "Comm", "Outpt": "Output",
             "Modify": "Modify", "Other": "Other"}
    for lname, name in names.items():
        m = re.search(rf"^{lname}\s+time \(%\) = ([0-9.eE+-]+)", last, re.M)
        if m:
            parts[name] = float(m.group(1))
    return dict(run, parts=parts, cpu=float("nan"))


def read_dump(path):
    with open(path) as f:
        lines = f.read().splitlines()
    i = lines.index("ITEM: NUMBER OF ATOMS")
    n = int(lines[i + 1])
    j = [k for k, l in enumerate(lines) if l.startswith("ITEM: BOX BOUNDS")][0]
    box = np.array([[float(v) for v in lines[j + 1 + d].split()[:2]] for d in range(3)])
    k = [k for k, l in enumerate(lines) if l.startswith("ITEM: ATOMS")][0]
    cols = lines[k].split()[2:]
    a = np.array([[float(v) for v in l.split()] for l in lines[k + 1:k + 1 + n]])
    a = a[np.argsort(a[:, cols.index("id")])]
    return {c: a[:, q] for q, c in enumerate(cols)}, box


def read_data_positions(path):
    """ids and positions from a LAMMPS data file's Atoms section (sphere)."""
    ids, pos = [], []
    with open(path) as f:
        section = None
        for line in f:
            s = line.split("#")[0].strip()
            if not s:
                continue
            if s in ("Atoms", "Velocities"):
                section = s
                continue
            if section == "Atoms":
                w = s.split()
                if len(w) < 7:
                    break
                ids.append(int(w[0]))
                pos.append([float(w[4]), float(w[5]), float(w[6])])
            elif section == "Velocities":
                break
    o = np.argsort(ids)
    return np.array(ids)[o], np.array(pos)[o]


def max_overlaps(d, box):
    """Largest overlap / smaller radius: grain-grain, grain-intruder, grain-wall
    (walls: x lo/hi, y lo/hi, floor)."""
    x = np.stack([d["x"], d["y"], d["z"]], axis=1)
    r = d["radius"]
    g = d["type"] == 1
    b = d["type"] == 2
    xg, rg = x[g], r[g]
    gg = 0.0
    for s in range(0, len(xg), 400):
        dx = xg[s:s + 400, None, :] - xg[None, :, :]
        dist = np.sqrt((dx ** 2).sum(-1))
        rs = rg[s:s + 400, None] + rg[None, :]
        ov = (rs - dist) / np.minimum(rg[s:s + 400, None], rg[None, :])
        idx = np.arange(s, min(s + 400, len(xg)))
        ov[np.arange(len(idx)), idx] = -1.0
        gg = max(gg, ov.max())
    gi = 0.0
    if b.any():
        xb, rb = x[b], r[b]
        lo, hi = xb.min(0) - rb.max() - rg.max(), xb.max(0) + rb.max() + rg.max()
        near = np.all((xg > lo) & (xg < hi), axis=1)
        xn, rn = xg[near], rg[near]
        for s in range(0, len(xn), 100):
            dx = xn[s:s + 100, None, :] - xb[None, :, :]
            dist = np.sqrt((dx ** 2).sum(-1))
            ov = (rn[s:s + 100, None] + rb[None, :] - dist) / np.minimum(rn[s:s + 100, None], rb[None, :])
            if ov.size:
                gi = max(gi, ov.max())
    walls = [xg[:, 0] - box[0, 0], box[0, 1] - xg[:, 0], xg[:, 1] - box[1, 0], box[1, 1] - xg[:, 1],
             xg[:, 2] - box[2, 0]]
    gw = max(((rg - w) / rg).max() for w in walls)
    return max(gg, 0.0), max(gi, 0.0), max(gw, 0.0)


def energies(d):
    m, r = d["mass"], d["radius"]
    g = d["type"] == 1
    v2 = d["vx"] ** 2 + d["vy"] ** 2 + d["vz"] ** 2
    w2 = d["omegax"] ** 2 + d["omegay"] ** 2 + d["omegaz"] ** 2
    ke_g = 0.5 * (m[g] * v2[g]).sum()
    kr_g = 0.5 * (0.4 * m[g] * r[g] ** 2 * w2[g]).sum()
    return ke_g, kr_g


def main():
    runs = [l.split() for l in open(sys.argv[1]) if l.strip() and not l.startswith("#")]
    best = OrderedDict()
    first = {}
    for scene, ranks, code, variant, rep, log, dump, data, tfile in runs:
        key = (scene, int(ranks), code, variant)
        p = parse_liggghts(log) if code == "liggghts" else parse_lammps(log)
        p["dump"], p["data"] = dump, data
        w = open(tfile).read().split()[-3:]
        p["proc_cpu"] = float(w[1]) + float(w[2])
        first.setdefault(key, p)
        p["all"] = best[key]["all"] + [p["loop"] / p["steps"]] if key in best else [p["loop"] / p["steps"]]
        if key not in best or p["loop"] < best[key]["loop"]:
            best[key] = p
        best[key]["all"] = p["all"]

    scenes = list(OrderedDict.fromkeys(k[0] for k in best))
    for scene in scenes:
        print(f"\n=== scene {scene} ===")
        for ranks in sorted({k[1] for k in best if k[0] == scene}):
            keys = [k for k in best if k[0] == scene and k[1] == ranks]
            lig = best.get((scene, ranks, "liggghts", "-"))
            print(f"\n-- {ranks} rank(s): seconds per step (best of repeats; all repeats), breakdown in s of the best run")
            print(f"{'code / variant':28s} {'s/step':>10s} {'ratio':>7s} {'Pair':>7s} {'Neigh':>7s} {'Comm':>7s} "
                  f"{'Modify':>7s} {'Other':>7s} {'M+O':>7s} {'builds':>6s} {'cpu/step':>10s}  repeats")
            for k in keys:
                p = best[k]
                ps = p["loop"] / p["steps"]
                ratio = ps / (lig["loop"] / lig["steps"]) if lig else float("nan")
                pt = p["parts"]
                mo = pt.get("Modify", 0.0) + pt.get("Other", 0.0)
                name = f"{k[2]} {k[3]}" if k[3] != "-" else k[2]
                fmt = lambda v: f"{v:7.3f}" if v is not None else "      -"
                print(f"{name:28s} {ps:10.4g} {ratio:7.3f} {fmt(pt.get('Pair'))} {fmt(pt.get('Neigh'))} "
                      f"{fmt(pt.get('Comm'))} {fmt(pt.get('Modify'))} {fmt(pt.get('Other'))} {mo:7.3f} "
                      f"{p['builds']:6d} {p['proc_cpu'] / p['steps']:10.4g}  " + " ".join(f"{a:.4g}" for a in p["all"]))
            print("(ratio: LAMMPS s/step over LIGGGHTS s/step, same scene and ranks; target <= 0.8."
                  " LIGGGHTS prints no Modify time: its fixes are in Other; compare M+O. cpu/step: user+sys"
                  " seconds of the whole process, all ranks, set-up included, over the steps: a check on"
                  " a shared machine, not the target)")

        # physics sanity: first repeat of each code at the lowest rank count
        print(f"\n-- physics check, scene {scene} (final state after the run; first repeat)")
        print(f"{'code / variant':28s} {'ranks':>5s} {'KE trans (J)':>13s} {'KE rot (J)':>12s} "
              f"{'ov g-g':>9s} {'ov g-i':>9s} {'ov g-w':>9s} {'rms disp (m)':>13s} {'rms diff vs LIGGGHTS 1':>22s}")
        ref = None
        refkey = (scene, 1, "liggghts", "-") if (scene, 1, "liggghts", "-") in first else None
        if refkey:
            ref, _ = read_dump(first[refkey]["dump"])
        for k in first:
            if k[0] != scene:
                continue
            p = first[k]
            d, box = read_dump(p["dump"])
            ids0, x0 = read_data_positions(p["data"])
            x = np.stack([d["x"], d["y"], d["z"]], axis=1)
            g = d["type"] == 1
            if not np.array_equal(ids0, d["id"].astype(int)):
                raise SystemExit(f"{p['dump']}: atom ids differ from {p['data']}")
            disp = np.sqrt(((x - x0)[g] ** 2).sum(1).mean())
            diff = float("nan")
            if ref is not None:
                xr = np.stack([ref["x"], ref["y"], ref["z"]], axis=1)
                diff = np.sqrt(((x - xr)[g] ** 2).sum(1).mean())
            ke, kr = energies(d)
            gg, gi, gw = max_overlaps(d, box)
            name = f"{k[2]} {k[3]}" if k[3] != "-" else k[2]
            line = (f"{name:28s} {k[1]:5d} {ke:13.4e} {kr:12.4e} {gg:9.3e} {gi:9.3e} {gw:9.3e} "
                    f"{disp:13.4e} {diff:22.4e}")
            if (d["type"] == 2).any():
                b = d["type"] == 2
                zc = (d["mass"][b] * d["z"][b]).sum() / d["mass"][b].sum()
                zc0 = (d["mass"][b] * x0[b, 2]).sum() / d["mass"][b].sum()
                vz = (d["mass"][b] * d["vz"][b]).sum() / d["mass"][b].sum()
                line += f"  intruder dz {zc - zc0:.4e} m vz {vz:.4e} m/s"
            print(line)
        print("(ov: largest overlap / smaller radius, g grain, i intruder sphere, w wall; rms disp:"
              " grains' rms displacement over the run; rms diff: grains' rms distance to the"
              " LIGGGHTS 1-rank final positions)")


if __name__ == "__main__":
    main()
