#!/usr/bin/env bash
# Benchmark: the cell walls as stock fix wall/gran against fix wall/cell, on
# a settled bed (tests/bench/in.walls), side by side in one LAMMPS process:
# ROUNDS rounds of CHUNK steps with the stock walls, then CHUNK steps with
# wall/cell, so that both see the same load of a shared machine. Two sets:
#   pour:    in.pour's three stock fixes                 vs  wall/cell
#   release: in.release's four stock fixes with contacts vs  wall/cell contacts
# Prints, summed over the rounds: per-step time (wall clock, and CPU time:
# time slicing on a shared machine stretches the first more), the Modify
# share of LAMMPS's timing breakdown (all fixes: the walls, nve/sphere,
# gravity, pair granular's history fix), Modify's CPU time per atom-step,
# and the ratios stock / cell.
# usage: tests/bench/bench_walls.sh BED_DIR [ROUNDS] [CHUNK] [RANKS]
#   BED_DIR: a settled bed from inputs/in.pour; defaults 10 rounds of 1000 steps
set -euo pipefail
. "$(dirname "$0")/common.sh"
bed=$(cd "$1" && pwd) rounds=${2:-10} chunk=${3:-1000} ranks=${4:-1}
out=${BENCH_OUT:-$here/build/bench-walls}
mkdir -p "$out"
run() { if [ "$ranks" -gt 1 ]; then mpirun -np "$ranks" lmp "$@"; else lmp "$@"; fi; }
cd "$here/inputs"
for set in pour release; do
  run -in "$here/tests/bench/in.walls" -var bed "$bed" -var rounds "$rounds" -var chunk "$chunk" \
      -var set "$set" -log "$out/$set.log" > "$out/$set.screen" 2>&1
done
echo "cell walls, stock fix wall/gran against fix wall/cell ($(date -u +%Y-%m-%dT%H:%MZ), commit $(git -C "$here" rev-parse --short HEAD), $ranks rank(s), bed $bed, $rounds rounds of $chunk steps each, load average $(cut -d' ' -f1-3 /proc/loadavg))"
"$HELESHAW_PYTHON" - "$out" <<'EOF'
import re, sys
out = sys.argv[1]
LOOP = re.compile(r"^Loop time of (\S+) on \d+ procs for (\d+) steps with (\d+) atoms\s+(\S+)% CPU", re.M)
MODIFY = re.compile(r"^Modify\s*\|\s*\S+\s*\|\s*(\S+)\s*\|\s*\S+\s*\|\s*\S+\s*\|\s*(\S+)\s*\|\s*(\S+)", re.M)

def sums(path):
    """per walls kind: loop wall s, loop CPU s, Modify wall s, Modify CPU s, steps, atoms"""
    acc = {w: [0.0, 0.0, 0.0, 0.0, 0, 0] for w in ("stock", "cell")}
    for seg in re.split(r"^BENCH walls ", open(path).read(), flags=re.M)[1:]:
        w = seg.split()[0]
        wall, steps, atoms, cpu = LOOP.search(seg).groups()
        mwall, mcpu, _ = MODIFY.search(seg).groups()
        a = acc[w]
        a[0] += float(wall); a[1] += float(wall) * float(cpu) / 100
        a[2] += float(mwall); a[3] += float(mwall) * float(mcpu) / 100
        a[4] += int(steps); a[5] = int(atoms)
    return acc

print(f"{'set':8} {'walls':6} {'steps':>6} {'wall s/step':>12} {'CPU s/step':>12} {'Modify %':>9} {'Modify CPU ns/atom-step':>24}")
for s in ("pour", "release"):
    acc = sums(f"{out}/{s}.log")
    r = {}
    for w in ("stock", "cell"):
        wall, cpu, mwall, mcpu, steps, atoms = acc[w]
        r[w] = dict(step=wall / steps, cpu=cpu / steps, share=100 * mwall / wall, ns=1e9 * mcpu / (atoms * steps))
        print(f"{s:8} {w:6} {steps:6d} {r[w]['step']:12.4g} {r[w]['cpu']:12.4g} {r[w]['share']:9.2f} {r[w]['ns']:24.3g}")
    st, ce = r["stock"], r["cell"]
    print(f"{s}: ratio stock/cell: wall step {st['step'] / ce['step']:.3g}, CPU step {st['cpu'] / ce['cpu']:.3g}, "
          f"Modify CPU {st['ns'] / ce['ns']:.3g}; saved {st['ns'] - ce['ns']:.3g} ns/atom-step of Modify CPU "
          f"({100 * (st['cpu'] - ce['cpu']) / st['cpu']:.3g} % of the stock step's CPU time)")
EOF
