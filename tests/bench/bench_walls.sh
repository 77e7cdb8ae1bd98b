#!/usr/bin/env bash
# Benchmark: the cell walls as stock fix wall/gran against fix wall/cell, on
# a settled bed, one after the other in one invocation (tests/bench/in.walls):
#   pour set:    in.pour's three stock fixes   vs  wall/cell
#   release set: in.release's four stock fixes with contacts  vs  wall/cell contacts
# each twice, alternating (stock, cell, stock, cell), the same steps. Prints
# per-step wall time, the Modify share of LAMMPS's timing breakdown (all
# fixes: the walls, nve/sphere, gravity), the Modify time per atom-step, and
# the ratios stock / cell (of the better of the two runs).
# usage: tests/bench/bench_walls.sh BED_DIR [STEPS] [RANKS]
#   BED_DIR: a settled bed from inputs/in.pour; STEPS per run (default 20000)
set -euo pipefail
. "$(dirname "$0")/common.sh"
bed=$(cd "$1" && pwd) steps=${2:-20000} ranks=${3:-1}
out=${BENCH_OUT:-$here/build/bench-walls}
mkdir -p "$out"
run() { if [ "$ranks" -gt 1 ]; then mpirun -np "$ranks" lmp "$@"; else lmp "$@"; fi; }
cd "$here/inputs"
# Modify: average time (s) and % of the loop, from a log's last timing breakdown
modify() { awk -F'|' '$1 ~ /^Modify/ {t=$3; p=$6} END {gsub(/ /,"",t); gsub(/ /,"",p); print t, p}' "$1"; }
declare -A step mtime mshare
for set in pour release; do
  for rep in 1 2; do
    for walls in stock cell; do
      log="$out/$set-$walls-$rep.log"
      run -in "$here/tests/bench/in.walls" -var bed "$bed" -var steps "$steps" -var walls "$walls" \
          -var set "$set" -log "$log" > "$out/$set-$walls-$rep.screen" 2>&1
      s=$(per_step "$log")
      read -r mt ms < <(modify "$log")
      key="$set:$walls"
      # keep the faster of the two runs (the machine is shared)
      if [ -z "${step[$key]:-}" ] || "$HELESHAW_PYTHON" -c "import sys; sys.exit(0 if $s < ${step[$key]} else 1)"; then
        step[$key]=$s mtime[$key]=$mt mshare[$key]=$ms
      fi
      echo "  $set walls $walls run $rep: $s s/step, Modify $mt s ($ms %)"
    done
  done
done
natoms=$(grep "^Loop time" "$out/pour-cell-1.log" | tail -1 | awk '{print $(NF-1)}')
echo "cell walls, stock fix wall/gran against fix wall/cell ($(date -u +%Y-%m-%dT%H:%MZ), commit $(git -C "$here" rev-parse --short HEAD), $ranks rank(s), bed $bed, $natoms atoms, $steps steps a run, faster of 2 runs)"
printf "%-8s %-6s %12s %10s %10s %18s\n" set walls "s/step" "Modify s" "Modify %" "Modify ns/atom-step"
for set in pour release; do
  for walls in stock cell; do
    key="$set:$walls"
    printf "%-8s %-6s %12s %10s %10s %18s\n" "$set" "$walls" "${step[$key]}" "${mtime[$key]}" "${mshare[$key]}" \
      "$(py "1e9*${mtime[$key]}/($natoms*$steps)")"
  done
  echo "$set: step time ratio stock/cell $(py "${step[$set:stock]}/${step[$set:cell]}"), Modify time ratio $(py "${mtime[$set:stock]}/${mtime[$set:cell]}"), walls' saving $(py "1e9*(${mtime[$set:stock]}-${mtime[$set:cell]})/($natoms*$steps)") ns/atom-step"
done
