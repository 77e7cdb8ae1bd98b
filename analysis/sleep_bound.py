"""What sleeping grains can save at most in a run, from the sleepers it had.

usage: python -m analysis.sleep_bound [--grains N] [--weight W] [--target X]
                                   [--column NAME] LOG...

Each LOG is a LAMMPS log (or its excerpt) of a run with fix sleep whose thermo
rows print `Time` and `f_sleep[1]` (the sleepers), as in.release's and in.pour's
do; or, with --column c_probe_slow, of a run of the decks with -var sleep_probe
V and sleep no, whose column counts the grains slower than V (speed and
|omega| r) at each row: a sleeping run that follows the run without sleeping
grains has no more asleep, so its bound holds for fix sleep at speed V whatever
its other thresholds. The grains of a row are its `Atoms` column where there is
one (a pour's, whose atoms are all grains), else N (a release's, the intruder's
atoms left out). Rows are evenly spaced in steps, and a step's work grows with its grains,
so the fraction asleep over the run is s = sum of sleepers / sum of grains over
the rows. A step costs at least what its awake grains and the pairs with an
awake grain cost without the fix (pair, integrator and walls work per grain or
per pair, and a pair is computed when either grain is awake: at least the awake
share of the pairs), plus w of a grain for each sleeper, before any work of the
fix itself. So the run costs at least 1 - s (1 - w) of the run without sleeping
grains: the largest saving is 1 / (1 - s (1 - w)), printed for w = 0 (a sleeper
that costs nothing) and for the given weight (0.115, a sleeper's cost measured
in a bed at rest by tests/bench/bench_sleeper_weight.sh, results/sleep/visits). A saving of X needs s
at least (1 - 1/X) / (1 - w), printed for the target X (5 by default)."""
import argparse
import sys

from analysis import readers


def sleepers_by_time(path, column="f_sleep[1]"):
    """[(time, sleepers, atoms)] of every thermo row with Time and `column` (the
    sleepers, or the grains that could sleep) in a LAMMPS log, each step once;
    atoms None where the rows have no Atoms column."""
    rows, last_step = [], None
    for r in readers.read_thermo(path):
        # a run's first row repeats the step the run before it ended on
        if column not in r or r["Step"] == last_step:
            continue
        rows.append((r["Time"], r[column], r.get("Atoms")))
        last_step = r["Step"]
    if not rows:
        raise ValueError(f"{path}: no thermo rows with Time and {column}")
    return rows


def fraction_asleep(rows, grains=None):
    """Sum of sleepers over sum of grains (each row's Atoms, else `grains`)."""
    if any(a is None for _, _, a in rows) and not grains:
        raise ValueError("the rows have no Atoms column: give --grains")
    total = sum(grains if a is None else a for _, _, a in rows)
    if total <= 0:
        raise ValueError("no grains in the rows")
    return sum(n for _, n, _ in rows) / total


def largest_saving(asleep, weight):
    """The run without sleeping grains over the run with, at most."""
    return 1.0 / (1.0 - asleep * (1.0 - weight))


def asleep_needed(target, weight):
    """The fraction asleep a saving of `target` needs (above 1: none does)."""
    return (1.0 - 1.0 / target) / (1.0 - weight)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("logs", nargs="+")
    ap.add_argument("--grains", type=int, help="grains in the fix's group (rows without Atoms)")
    ap.add_argument("--weight", type=float, default=0.115, help="a sleeper's cost, an awake grain 1")
    ap.add_argument("--target", type=float, default=5.0)
    ap.add_argument("--column", default="f_sleep[1]",
                    help="the thermo column of the sleepers (c_probe_slow: the slow grains of a run without)")
    args = ap.parse_args(argv)
    what = "asleep" if args.column == "f_sleep[1]" else f"{args.column} fraction"
    try:
        for path in args.logs:
            rows = sleepers_by_time(path, args.column)
            s = fraction_asleep(rows, args.grains)
            print(f"{path}: {len(rows)} rows, {rows[0][0]:.3f}-{rows[-1][0]:.3f} s, {what} {s:.3f}; "
                  f"largest saving {largest_saving(s, 0.0):.2f}x (w 0), "
                  f"{largest_saving(s, args.weight):.2f}x (w {args.weight})")
    except (OSError, ValueError) as e:
        print(f"sleep_bound: {e}", file=sys.stderr)
        return 2
    for w in (0.0, args.weight):
        need = asleep_needed(args.target, w)
        print(f"a saving of {args.target:g}x needs a fraction asleep of {need:.3f} at w {w}"
              + (" (more than every grain: out of reach)" if need > 1.0 else ""))
    return 0


if __name__ == "__main__":
    sys.exit(main())
