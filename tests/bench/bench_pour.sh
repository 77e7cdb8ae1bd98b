#!/usr/bin/env bash
# Benchmark: the same bed prepared with fix pour/uniform (inputs/in.pour) and
# with stock fix pour from a region above the final bed (in.pour_stock), one
# after the other in one invocation; prints wall times, their ratio, bulk
# packing fraction and largest overlap of both beds.
# usage: tests/bench/bench_pour.sh [N] [WIDTH] [E]   (defaults 3000 0.08 5e6)
set -euo pipefail
here=$(cd "$(dirname "$0")/../.." && pwd)
. "$here/build/env.sh"
N=${1:-3000} W=${2:-0.08} E=${3:-5e6}
out=${BENCH_OUT:-$here/build/bench-pour-$N}
mkdir -p "$out/uniform" "$out/stock"
common=(-var N "$N" -var width "$W" -var E "$E" -var seed 1 -var height 0.30 -log none)
# stock region: 10 cm tall, from 2 cm above the expected final bed (packing 0.6)
rmean3=$("$HELESHAW_PYTHON" -c "print((3.25e-3**4-1e-3**4)/(4*2.25e-3))")
zbed=$("$HELESHAW_PYTHON" -c "import math; print($N*4/3*math.pi*$rmean3/($W*0.055*0.6)+0.02)")
cd "$here/inputs"
lmp -in in.pour "${common[@]}" -var out "$out/uniform" > "$out/uniform/screen" 2>&1
lmp -in "$here/tests/bench/in.pour_stock" "${common[@]}" -var out "$out/stock" -var region_lo "$zbed" > "$out/stock/screen" 2>&1
# the uniform bed as a dump, for the same quality measure
lmp -log none -screen none -var bed "$out/uniform" -in /dev/stdin <<IN
read_restart $out/uniform/bed.restart
write_dump all custom $out/uniform/bed.dump id x y z radius modify sort id
IN
tu=$(grep -o "walltime [0-9.]*" "$out/uniform/bed.summary" | awk '{print $2}')
ts=$(grep -o "walltime [0-9.]*" "$out/stock/stock.summary" | awk '{print $2}')
echo "N $N width $W E $E"
echo "pour/uniform: $(cat "$out/uniform/bed.summary" | cut -c1-90)"
echo "  quality:    $("$HELESHAW_PYTHON" "$here/tests/bench/bed_quality.py" "$out/uniform/bed.dump" "$W" 0.055)"
echo "stock pour:   $(cat "$out/stock/stock.summary")"
echo "  quality:    $("$HELESHAW_PYTHON" "$here/tests/bench/bed_quality.py" "$out/stock/bed.dump" "$W" 0.055)"
echo "wall-time ratio stock / pour/uniform: $("$HELESHAW_PYTHON" -c "print(f'{$ts/$tu:.2f}')")"
