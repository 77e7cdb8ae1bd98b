"""Render a sweep's results into a report folder.

usage: python -m analysis.report SWEEP_DIR [-o REPORT_DIR] [--published DIR]
       python -m analysis.report --runs KEY=VALUE:RUN_DIR [KEY=VALUE:RUN_DIR ...] -o REPORT_DIR

SWEEP_DIR is OUT/NAME of python -m sweeps.sweep run (it holds manifest.json).
--runs takes releases run by hand instead (each RUN_DIR holds trajectory.dat;
KEY is the varied parameter, VALUE its value; scale and LAMMPS version come
from the trajectories' headers). The report holds, as PNG and PDF with a
caption file giving the provenance:
  curves.*   seed-averaged z(t) and x(t) with 95 % bands for each value of the
             varied parameter (the paper's Fig. fric layout)
  finals.*   final depth and largest lateral displacement against the
             parameter, mean +- standard error (Fig. young / Fig. rest layout)
  overlay.*  with --published: the simulation against each digitised curve
             (Fig. XZfit), normalised RMSE in nrmse.txt
finals.txt, each release's final state (how it ended, depth, largest lateral
displacement, rotation, end time), and claims.txt, the paper's findings
checked on these results.
"""
import argparse
import glob
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from analysis import averaging, claims, published, readers  # noqa: E402


def load_sweep(sweep_dir):
    path = os.path.join(sweep_dir, "manifest.json")
    try:
        with open(path) as f:
            m = json.load(f)
    except (OSError, ValueError) as e:
        raise ValueError(f"{path}: cannot read the manifest: {e}") from None
    # the releases (a per_seed sweep's beds are jobs of the manifest too)
    done = [r for r in m["runs"] if r["status"] == "done" and r.get("kind", "release") == "release"]
    if not done:
        raise ValueError(f"{path}: no finished runs")
    keys = sorted({k for r in done for k in r["params"]})
    if len(keys) != 1:
        raise ValueError(f"{path}: the report draws one varied parameter, this sweep varies {keys}")
    key = keys[0]
    by_value = {}
    for r in done:
        by_value.setdefault(r["params"][key], []).append(readers.read_trajectory(r["trajectory"]))
    return m, key, dict(sorted(by_value.items()))


def load_runs(specs):
    """(manifest, key, by_value) like load_sweep, from KEY=VALUE:RUN_DIR specs"""
    keys, by_value = set(), {}
    for spec in specs:
        try:
            kv, path = spec.split(":", 1)
            key, value = kv.split("=", 1)
            value = float(value)
        except ValueError:
            raise ValueError(f"--runs {spec!r}: expected KEY=VALUE:RUN_DIR, e.g. mu=0.5:results/x/mu0.5") from None
        keys.add(key)
        traj = path if os.path.isfile(path) else os.path.join(path, "trajectory.dat")
        by_value.setdefault(value, []).append(readers.read_trajectory(traj))
    if len(keys) != 1:
        raise ValueError(f"--runs: the report draws one varied parameter, these runs give {sorted(keys)}")
    first = next(iter(by_value.values()))[0].meta
    manifest = {"name": "runs", "scale": first.get("scale", "?"), "lammps": first.get("lammps"),
                "bed_policy": "given"}
    return manifest, keys.pop(), dict(sorted(by_value.items()))


def finals_table(key, by_value, records):
    rows = [f"{key:>8} {'seed':>4} {'ended':>6} {'t_end (s)':>9} {'depth (mm)':>10} {'xmax (mm)':>9} "
            f"{'angle (rad)':>11} {'floor':>5}"]
    for v, trs in by_value.items():
        for tr, r in zip(trs, records[v]):
            rows.append(f"{v:>8g} {int(tr.meta.get('seed', 0)):>4} {r['ended']:>6} {tr['time'][-1]:>9.4f} "
                        f"{1e3 * r['depth']:>10.2f} {1e3 * r['xmax']:>9.2f} {r['angle']:>11.4f} "
                        f"{'yes' if r['floor'] else 'no':>5}")
    return "\n".join(rows) + "\n"


def per_seed_records(trajs):
    return [claims.record_of(tr) for tr in trajs]


def caption(manifest, key, by_value):
    commits = sorted({tr.meta.get("commit", "?") for trs in by_value.values() for tr in trs})
    seeds = sorted({int(tr.meta.get("seed", 0)) for trs in by_value.values() for tr in trs})
    return (f"sweep {manifest['name']} ({key} = {', '.join(f'{v:g}' for v in by_value)}), "
            f"scale {manifest['scale']}, seeds {seeds}, LAMMPS {manifest.get('lammps')}, "
            f"commit {', '.join(commits)}, bed policy {manifest['bed_policy']}")


def save(fig, out, name, text):
    for ext in ("png", "pdf"):
        fig.savefig(os.path.join(out, f"{name}.{ext}"), dpi=130, metadata={"Subject": text} if ext == "pdf"
                    else {"Description": text})
    with open(os.path.join(out, f"{name}.caption.txt"), "w") as f:
        f.write(text + "\n")
    plt.close(fig)


def render(sweep_dir, out, published_dir=None, runs=None):
    manifest, key, by_value = load_runs(runs) if runs else load_sweep(sweep_dir)
    os.makedirs(out, exist_ok=True)
    text = caption(manifest, key, by_value)

    fig, ax = plt.subplots(1, 2, figsize=(10, 4), constrained_layout=True)
    for v, trs in by_value.items():
        for col, a in (("penetration", ax[0]), ("horizontal", ax[1])):
            avg = averaging.seed_average([(tr["time"], tr[col]) for tr in trs])
            line, = a.plot(avg["t"], 1e3 * avg["mean"], label=f"{key} = {v:g} (n = {avg['n']})")
            if avg["n"] > 1:
                a.fill_between(avg["t"], 1e3 * avg["lo"], 1e3 * avg["hi"], color=line.get_color(), alpha=0.2)
    ax[0].set_ylabel("vertical penetration z (mm)")
    ax[1].set_ylabel("horizontal displacement x (mm)")
    for a in ax:
        a.set_xlabel("t (s)")
        a.legend(fontsize=7)
    fig.suptitle(text, fontsize=6)
    save(fig, out, "curves", text)

    records = {v: per_seed_records(trs) for v, trs in by_value.items()}
    fig, ax = plt.subplots(1, 2, figsize=(10, 4), constrained_layout=True)
    xs = np.array(list(records))
    for i, (name, label) in enumerate((("depth", "final depth (mm)"), ("xmax", "max lateral displacement (mm)"))):
        m = np.array([np.mean([r[name] for r in rs]) for rs in records.values()])
        s = np.array([np.std([r[name] for r in rs], ddof=1) / np.sqrt(len(rs)) if len(rs) > 1 else 0
                      for rs in records.values()])
        ax[i].errorbar(xs, 1e3 * m, yerr=1e3 * s, marker="o", capsize=3)
        ax[i].set_xlabel(key + (" (Pa)" if key == "E" else ""))
        ax[i].set_ylabel(label)
        if key == "E":
            ax[i].set_xscale("log")
    fig.suptitle(text, fontsize=6)
    save(fig, out, "finals", text)

    with open(os.path.join(out, "finals.txt"), "w") as f:
        f.write(text + "\n" + finals_table(key, by_value, records))
    with open(os.path.join(out, "claims.txt"), "w") as f:
        f.write(claims.format_table(claims.check_all({key: records})) + "\n")

    if published_dir:
        curves = [published.load_curve(p) for p in sorted(glob.glob(os.path.join(published_dir, "*.csv")))]
        ref_value = 0.5 if key == "mu" and 0.5 in by_value else next(iter(by_value))
        trs = by_value[ref_value]
        fig, ax = plt.subplots(1, 2, figsize=(10, 4), constrained_layout=True)
        lines = []
        for c in curves:
            q = c.meta["quantity"]
            avg = averaging.seed_average([(tr["time"], tr[q]) for tr in trs])
            e = published.nrmse(avg["t"], avg["mean"], c.t, c.y)
            lines.append(f"{c.meta['figure']} {c.meta['curve']} ({q}): normalised RMSE {e:.4f}")
            a = ax[0] if q == "penetration" else ax[1]
            a.plot(c.t, 1e3 * c.y, "k.", label=c.meta["curve"])
            a.plot(avg["t"], 1e3 * avg["mean"], label=f"simulation {key} = {ref_value:g}, NRMSE {e:.3f}")
            a.set_xlabel("t (s)")
            a.set_ylabel(f"{q} (mm)")
            a.legend(fontsize=7)
        fig.suptitle(text, fontsize=6)
        save(fig, out, "overlay", text)
        with open(os.path.join(out, "nrmse.txt"), "w") as f:
            f.write("\n".join(lines) + "\n")
    return out


def main(argv=None):
    ap = argparse.ArgumentParser(prog="python -m analysis.report", description=__doc__.splitlines()[0])
    ap.add_argument("sweep_dir", nargs="?")
    ap.add_argument("--runs", nargs="+", metavar="KEY=VALUE:RUN_DIR", help="releases run by hand")
    ap.add_argument("-o", "--out", default=None)
    ap.add_argument("--published", default=None, help="directory of digitised curves (*.csv)")
    args = ap.parse_args(argv)
    if bool(args.sweep_dir) == bool(args.runs):
        ap.error("give either SWEEP_DIR or --runs")
    if args.runs and not args.out:
        ap.error("--runs needs -o REPORT_DIR")
    try:
        out = render(args.sweep_dir, args.out or os.path.join(args.sweep_dir, "report"), args.published, args.runs)
    except ValueError as e:
        print(f"report: {e}", file=sys.stderr)
        return 2
    print(f"report: {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
