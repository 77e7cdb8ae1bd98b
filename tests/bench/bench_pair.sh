#!/usr/bin/env bash
# Benchmark: pair granular against pair granular/hertz/mindlin on one settled
# bed, the same steps, one after the other in one invocation, one rank each
# (in.bench_pair: the bed, its walls and gravity, no intruder). Prints the
# Pair time of LAMMPS's timing breakdown, per-step times, their ratios, and
# whether both runs end with the same kinetic energy to the last digit.
# usage: tests/bench/bench_pair.sh [BED_DIR] [STEPS]
#   BED_DIR: a bed from inputs/in.pour; without it one is poured first
#   (3000 grains, 0.08 m wide, scale tiny: E = 5 MPa, about 1.5 min) into
#   build/bench-pair/bed. STEPS default 20000.
set -euo pipefail
here=$(cd "$(dirname "$0")/../.." && pwd)
. "$here/build/env.sh"
out=${BENCH_OUT:-$here/build/bench-pair}
bed=${1:-$out/bed} steps=${2:-20000}
cd "$here/inputs"
if [ ! -f "$bed/bed.restart" ]; then
  mkdir -p "$bed"
  lmp -in in.pour -var scale tiny -var N 3000 -var width 0.08 -var out "$bed" -log "$bed/log.pour" > "$bed/screen" 2>&1
fi
bed=$(cd "$bed" && pwd)
# field of the "Pair |" line: average over ranks (s); loop time per step (s)
pair_s() { grep "^Pair " "$1" | tail -1 | awk -F'|' '{print $3+0}'; }
loop_s() { grep "^Loop time" "$1" | tail -1 | awk '{print $4}'; }
ke_end() { grep -B1 "^Loop time" "$1" | tail -2 | head -1 | awk '{print $2}'; }
declare -A pair loop ke
for p in stock fast; do
  log="$out/log.$p"
  lmp -in ../tests/bench/in.bench_pair -var bed "$bed" -var styles "$([ "$p" = fast ] && echo plugin || echo stock)" -var steps "$steps" -log "$log" > "$out/screen.$p" 2>&1
  pair[$p]=$(pair_s "$log") loop[$p]=$(loop_s "$log")
  ke[$p]=$(ke_end "$log")
done
atoms=$(grep -o "with [0-9]* atoms" "$out/log.fast" | tail -1 | awk '{print $2}')
echo "pair style cost ($(date -u +%Y-%m-%dT%H:%MZ), commit $(git -C "$here" rev-parse --short HEAD), 1 rank, bed $bed, $atoms atoms, $steps steps)"
printf "%-28s %10s %14s %10s %14s\n" "pair style" "Pair s" "Pair us/step" "loop s" "loop us/step"
for p in stock fast; do
  name=granular; [ $p = fast ] && name=granular/hertz/mindlin
  printf "%-28s %10.3f %14.1f %10.3f %14.1f\n" "$name" "${pair[$p]}" \
    "$("$HELESHAW_PYTHON" -c "print(${pair[$p]}/$steps*1e6)")" "${loop[$p]}" \
    "$("$HELESHAW_PYTHON" -c "print(${loop[$p]}/$steps*1e6)")"
done
echo "ratio stock/fast: Pair $("$HELESHAW_PYTHON" -c "print(f'{${pair[stock]}/${pair[fast]}:.2f}')"), whole step $("$HELESHAW_PYTHON" -c "print(f'{${loop[stock]}/${loop[fast]}:.2f}')")"
if [ "${ke[stock]}" = "${ke[fast]}" ]; then echo "same kinetic energy after $steps steps: ${ke[fast]} J"
else echo "DIFFERENT kinetic energy after $steps steps: stock ${ke[stock]}, fast ${ke[fast]}"; exit 1; fi
