"""Readers for what the decks write: release trajectories, bed/release
summaries, LAMMPS log files and text dumps. Each fails with a ValueError that names the
file and what is wrong with it."""
import re

import numpy as np

TRAJECTORY_COLUMNS = (
    "time xcm ycm zcm horizontal penetration vx vy vz angle omega gap "
    "fwall_x fwall_y fwall_z fgrain_x fgrain_y fgrain_z ntouch rest ffloor_z").split()


class Trajectory:
    """One release: `meta` (parameters from the header), `columns`, `data`."""

    def __init__(self, path, meta, columns, data):
        self.path, self.meta, self.columns, self.data = path, meta, columns, data

    def __getitem__(self, name):
        try:
            return self.data[:, self.columns.index(name)]
        except ValueError:
            raise KeyError(f"{self.path}: no column {name!r}") from None


def _parse_meta(line):
    """'# lammps 20250204 commit abc mu 0.5 ...' -> {'lammps': '20250204', ...}"""
    words = line.lstrip("#").split()
    if len(words) % 2:
        raise ValueError(f"provenance line has an odd number of words: {line!r}")
    meta = {}
    for k, v in zip(words[::2], words[1::2]):
        try:
            meta[k] = float(v) if k not in ("lammps", "commit", "scale") else v
        except ValueError:
            meta[k] = v
    return meta


RESUMED = re.compile(r"^# resumed from .* at time ([0-9.eE+-]+) s")


def read_trajectory(path):
    header = []
    with open(path) as f:
        for line in f:
            if not line.startswith("#"):
                break
            header.append(line.strip())
    meta_lines = [h for h in header if h.startswith("# lammps ")]
    col_lines = [h for h in header if h.startswith("# time ")]
    if not meta_lines:
        raise ValueError(f"{path}: no provenance line ('# lammps ...'): not a trajectory file")
    if not col_lines:
        raise ValueError(f"{path}: no column line ('# time ...')")
    columns = col_lines[0].lstrip("#").split()
    # a resumed release (in.release -var resume FILE) appends a line
    # "# resumed from FILE at time T s: ..." and rows from T on: they replace
    # the rows from T on that the interrupted run had written
    # (a row cut short by the interruption, just before that line, goes too)
    rows, cut = [], None
    with open(path) as f:
        for k, line in enumerate(f, 1):
            m = RESUMED.match(line)
            if m:
                t_resume, cut = float(m.group(1)), None
                while rows and rows[-1][0] >= t_resume:
                    rows.pop()
                continue
            if cut is not None:
                raise ValueError(f"{path}: malformed data row at line {cut}")
            if line.strip() and not line.startswith("#"):
                try:
                    row = [float(w) for w in line.split()]
                except ValueError:
                    cut = k
                    continue
                if rows and len(row) != len(rows[0]):
                    cut = k
                    continue
                rows.append(row)
    if cut is not None:
        raise ValueError(f"{path}: malformed data row at line {cut}")
    data = np.array(rows, dtype=float)
    if data.size == 0:
        raise ValueError(f"{path}: no data rows")
    if data.shape[1] != len(columns):
        raise ValueError(f"{path}: rows have {data.shape[1]} columns, the header names {len(columns)}")
    if np.any(np.diff(data[:, 0]) <= 0):
        raise ValueError(f"{path}: time does not increase")
    meta = _parse_meta(meta_lines[0])
    # a header written before in.release had mu_wall names no walls' friction:
    # those decks gave the walls the grains' mu, as mu_wall's default still does
    if "mu" in meta and "mu_wall" not in meta:
        meta["mu_wall"] = meta["mu"]
    return Trajectory(path, meta, columns, data)


def describe(meta, keys=None):
    """'mu 0.9 E 1e+07 ...': a trajectory header's values, those of keys (in their order,
    the ones present) or all of them."""
    keys = meta.keys() if keys is None else [k for k in keys if k in meta]
    return " ".join(f"{k} {meta[k]:g}" if isinstance(meta[k], float) else f"{k} {meta[k]}" for k in keys)


def read_summary(path):
    """A BED or RELEASE summary line -> dict of its key value pairs."""
    with open(path) as f:
        line = f.read().strip()
    kind, _, rest = line.partition(" ")
    if kind not in ("BED", "RELEASE"):
        raise ValueError(f"{path}: not a BED or RELEASE summary line")
    out = {"kind": kind}
    words = [w for w in rest.split() if w not in ("m", "J", "s", "rad")]
    for k, v in zip(words[::2], words[1::2]):
        try:
            out[k] = float(v)
        except ValueError:
            out[k] = v
    return out


_LOOP = re.compile(r"^Loop time of ([0-9.eE+-]+) on (\d+) procs for (\d+) steps with (\d+) atoms")


def read_log(path):
    """LAMMPS log -> list of runs: dict(wall, procs, steps, atoms, cpu_use), cpu_use
    the fraction of the wall time its processes ran (the "% CPU use" line after the
    loop; None without it): wall x procs x cpu_use is what the run cost on free cores."""
    runs = []
    with open(path) as f:
        for line in f:
            m = _LOOP.match(line)
            if m:
                runs.append({"wall": float(m.group(1)), "procs": int(m.group(2)),
                             "steps": int(m.group(3)), "atoms": int(m.group(4)), "cpu_use": None})
                continue
            m = _CPU.match(line)
            if m and runs and runs[-1]["cpu_use"] is None:
                runs[-1]["cpu_use"] = float(m.group(1)) / 100.0
    if not runs:
        raise ValueError(f"{path}: no 'Loop time' line: not a LAMMPS log, or no run finished")
    return runs


def read_thermo(path):
    """Thermo rows of a LAMMPS log (or its excerpt): a list of dicts, column name ->
    value, one per row of every block that starts with a `Step Time ...` header.
    A line with another number of words (a warning, a loop line) is skipped; one
    with the header's count that is not numbers ends the block."""
    rows, names = [], None
    with open(path, errors="replace") as f:
        for line in f:
            words = line.split()
            if words[:2] == ["Step", "Time"]:
                names = words
                continue
            if names is None or len(words) != len(names):
                continue
            try:
                rows.append(dict(zip(names, map(float, words))))
            except ValueError:
                names = None
    return rows


_CPU = re.compile(r"^\s*([0-9.]+)% CPU use")


def read_cpu_seconds(path):
    """CPU seconds of every run loop of a LAMMPS log: loop time x procs x the
    CPU use printed after it (a loop cut off before that line counts nothing).
    What the runs cost on free cores, however busy the machine was."""
    total, loop = 0.0, None
    with open(path, errors="replace") as f:
        for line in f:
            m = _LOOP.match(line)
            if m:
                loop = float(m.group(1)) * int(m.group(2))
                continue
            m = _CPU.match(line)
            if m and loop is not None:
                total += loop * float(m.group(1)) / 100.0
                loop = None
    return total


def last_error(path):
    """The last ERROR line of a LAMMPS log (stripped), or None."""
    with open(path, errors="replace") as f:
        errs = [line.strip() for line in f if line.startswith("ERROR")]
    return errs[-1] if errs else None


def read_dump(path):
    """A LAMMPS text dump of one snapshot -> {column: array}, sorted by id."""
    with open(path) as f:
        lines = f.readlines()
    try:
        start = next(i for i, line in enumerate(lines) if line.startswith("ITEM: ATOMS"))
    except StopIteration:
        raise ValueError(f"{path}: no 'ITEM: ATOMS' line: not a LAMMPS dump") from None
    columns = lines[start].split()[2:]
    for need in ("id", "x", "z"):
        if need not in columns:
            raise ValueError(f"{path}: no column {need!r} (the dump has {' '.join(columns)})")
    data = np.loadtxt(lines[start + 1:], ndmin=2)
    if data.shape[0] == 0:
        raise ValueError(f"{path}: no atoms")
    order = np.argsort(data[:, columns.index("id")])
    return {c: data[order, k] for k, c in enumerate(columns)}
