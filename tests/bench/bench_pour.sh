#!/usr/bin/env bash
# Benchmark: the same bed (N, cell, contact model, timestep, stop criterion)
# prepared with fix pour/uniform (inputs/in.pour: the defaults, and a dense
# setting: a quarter of the volume fraction, at 2.5 m/s) and with stock fix
# pour from a region above the final bed (in.pour_stock), one after the
# other in one invocation; prints wall times,
# their ratios, bulk packing fraction and largest overlap of every bed.
# usage: tests/bench/bench_pour.sh [N] [WIDTH] [E]   (defaults 3000 0.08 5e6)
set -euo pipefail
here=$(cd "$(dirname "$0")/../.." && pwd)
. "$here/build/env.sh"
N=${1:-3000} W=${2:-0.08} E=${3:-5e6}
out=${BENCH_OUT:-$here/build/bench-pour-$N}
common=(-var N "$N" -var width "$W" -var E "$E" -var seed 1 -var height 0.30 -log none)
# stock region: 10 cm tall, from 2 cm above the expected final bed (packing 0.6)
zbed=$("$HELESHAW_PYTHON" -c "import math; r3=(3.25e-3**4-1e-3**4)/(4*2.25e-3); print($N*4/3*math.pi*r3/($W*0.053*0.6)+0.02)")
quality() { "$HELESHAW_PYTHON" "$here/tests/bench/bed_quality.py" "$1" "$W" 0.053; }
dump_bed() {
  printf 'read_restart %s/bed.restart\nwrite_dump all custom %s/bed.dump id x y z radius modify sort id\n' "$1" "$1" > "$1/dump.in"
  lmp -in "$1/dump.in" -log none -screen none
}
cd "$here/inputs"
declare -A wall
for variant in default dense; do
  d="$out/uniform-$variant"; mkdir -p "$d"
  extra=(); [ "$variant" = dense ] && extra=(-var pour_volfrac 0.05 -var pour_vz 2.5)
  lmp -in in.pour "${common[@]}" "${extra[@]}" -var out "$d" > "$d/screen" 2>&1
  dump_bed "$d"
  wall[$variant]=$(grep -o "walltime [0-9.]*" "$d/bed.summary" | awk '{print $2}')
done
mkdir -p "$out/stock"
lmp -in "$here/tests/bench/in.pour_stock" "${common[@]}" -var out "$out/stock" -var region_lo "$zbed" > "$out/stock/screen" 2>&1
ts=$(grep -o "walltime [0-9.]*" "$out/stock/stock.summary" | awk '{print $2}')
echo "N $N width $W E $E (one invocation, $(date -u +%Y-%m-%dT%H:%MZ), commit $(git -C "$here" rev-parse --short HEAD))"
for variant in default dense; do
  echo "pour/uniform $variant: wall ${wall[$variant]} s; $(quality "$out/uniform-$variant/bed.dump")"
done
echo "stock fix pour:       wall $ts s; $(quality "$out/stock/bed.dump")"
for variant in default dense; do
  echo "wall-time ratio stock / pour/uniform $variant: $("$HELESHAW_PYTHON" -c "print(f'{$ts/${wall[$variant]}:.2f}')")"
done
