#!/usr/bin/env bash
# Benchmark: the cell walls as stock fix wall/gran against fix wall/cell, on
# a settled bed, one after the other in one invocation (tests/bench/in.walls):
#   pour set:    in.pour's three stock fixes                 vs  wall/cell
#   release set: in.release's four stock fixes with contacts vs  wall/cell contacts
# each REPS times, alternating (stock, cell, stock, cell, ...), the same steps.
# Prints per-step time (wall clock, and CPU time: the machine is shared, and
# time slicing stretches the wall clock but not the CPU time), the Modify
# share of LAMMPS's timing breakdown (all fixes: the walls, nve/sphere,
# gravity, pair granular's history fix), Modify's CPU time per atom-step,
# and the ratios stock / cell; each figure is the best of the REPS runs.
# usage: tests/bench/bench_walls.sh BED_DIR [STEPS] [REPS] [RANKS]
#   BED_DIR: a settled bed from inputs/in.pour; STEPS per run (default 20000)
set -euo pipefail
. "$(dirname "$0")/common.sh"
bed=$(cd "$1" && pwd) steps=${2:-20000} reps=${3:-3} ranks=${4:-1}
out=${BENCH_OUT:-$here/build/bench-walls}
mkdir -p "$out"
run() { if [ "$ranks" -gt 1 ]; then mpirun -np "$ranks" lmp "$@"; else lmp "$@"; fi; }
cd "$here/inputs"
for set in pour release; do
  for rep in $(seq "$reps"); do
    for walls in stock cell; do
      run -in "$here/tests/bench/in.walls" -var bed "$bed" -var steps "$steps" -var walls "$walls" \
          -var set "$set" -log "$out/$set-$walls-$rep.log" > "$out/$set-$walls-$rep.screen" 2>&1
      echo "  $set walls $walls run $rep: $(per_step "$out/$set-$walls-$rep.log") s/step"
    done
  done
done
echo "cell walls, stock fix wall/gran against fix wall/cell ($(date -u +%Y-%m-%dT%H:%MZ), commit $(git -C "$here" rev-parse --short HEAD), $ranks rank(s), bed $bed, $steps steps a run, best of $reps, load average $(cut -d' ' -f1-3 /proc/loadavg))"
"$HELESHAW_PYTHON" - "$out" "$reps" <<'EOF'
import re, sys
out, reps = sys.argv[1], int(sys.argv[2])

def parse(path):
    text = open(path).read()
    loop = re.findall(r"^Loop time of (\S+) on \d+ procs for (\d+) steps with (\d+) atoms\s+(\S+)% CPU", text, re.M)[-1]
    wall, steps, atoms, cpu = float(loop[0]), int(loop[1]), int(loop[2]), float(loop[3])
    mod = re.findall(r"^Modify\s*\|\s*\S+\s*\|\s*(\S+)\s*\|\s*\S+\s*\|\s*\S+\s*\|\s*(\S+)\s*\|\s*(\S+)", text, re.M)[-1]
    mwall, mcpu, mshare = float(mod[0]), float(mod[1]), float(mod[2])
    return dict(step=wall / steps, cpu_step=wall * cpu / 100 / steps, share=mshare,
                mod_ns=1e9 * mwall * mcpu / 100 / (atoms * steps), atoms=atoms)

best = {}
for s in ("pour", "release"):
    for w in ("stock", "cell"):
        runs = [parse(f"{out}/{s}-{w}-{r}.log") for r in range(1, reps + 1)]
        best[s, w] = dict(step=min(r["step"] for r in runs), cpu_step=min(r["cpu_step"] for r in runs),
                          share=min(r["share"] for r in runs), mod_ns=min(r["mod_ns"] for r in runs),
                          atoms=runs[0]["atoms"])
print(f"{best['pour', 'cell']['atoms']} atoms")
print(f"{'set':8} {'walls':6} {'wall s/step':>12} {'CPU s/step':>12} {'Modify %':>9} {'Modify CPU ns/atom-step':>24}")
for s in ("pour", "release"):
    for w in ("stock", "cell"):
        b = best[s, w]
        print(f"{s:8} {w:6} {b['step']:12.4g} {b['cpu_step']:12.4g} {b['share']:9.2f} {b['mod_ns']:24.3g}")
    st, ce = best[s, "stock"], best[s, "cell"]
    print(f"{s}: ratio stock/cell: wall step {st['step'] / ce['step']:.3g}, CPU step {st['cpu_step'] / ce['cpu_step']:.3g}, "
          f"Modify CPU {st['mod_ns'] / ce['mod_ns']:.3g}; saved {st['mod_ns'] - ce['mod_ns']:.3g} ns/atom-step "
          f"({100 * (st['cpu_step'] - ce['cpu_step']) / st['cpu_step']:.3g} % of the stock step)")
EOF
