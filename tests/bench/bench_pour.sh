#!/usr/bin/env bash
# Benchmark: the same bed (N, cell, contact model, timestep, stop criterion)
# prepared with fix pour/uniform (default: inputs/in.pour's defaults, volfrac
# 0.06 at 4 m/s, the last batch at 2 m/s; nolast: the same with the last batch
# at 4 m/s; f075: volfrac 0.075 at 2.5 m/s; fast: 0.1 at 2.5 m/s; dense: 0.04
# at 4 m/s; thick: 0.2 at 1 m/s) and with stock fix pour from a
# region above the final bed (in.pour_stock), one after
# the other in one invocation, for each seed; prints wall times, their ratios,
# bulk packing fraction (bed_quality.py: scatters by ~0.001 from seed to seed at
# N = 8000) and largest overlap of every bed, and the means over the seeds.
# usage: tests/bench/bench_pour.sh [N] [WIDTH] [E]   (defaults 3000 0.08 5e6)
#        SEEDS="1 2 3" (default "1") VARIANTS: names from the settings table
#        below (default "default fast dense thick")
set -euo pipefail
here=$(cd "$(dirname "$0")/../.." && pwd)
. "$here/build/env.sh"
N=${1:-3000} W=${2:-0.08} E=${3:-5e6}
seeds=(${SEEDS:-1}) variants=(${VARIANTS:-default fast dense thick})
# each variant's in.pour settings (default: the deck's own)
# (the last batch as fast as the others, except in default: vel_last)
declare -A settings=([default]="" [nolast]="-var pour_vz_last 4.0"
  [f075]="-var pour_volfrac 0.075 -var pour_vz 2.5 -var pour_vz_last 2.5"
  [fast]="-var pour_volfrac 0.1 -var pour_vz 2.5 -var pour_vz_last 2.5"
  [dense]="-var pour_volfrac 0.04 -var pour_vz 4.0 -var pour_vz_last 4.0"
  [thick]="-var pour_volfrac 0.2 -var pour_vz 1.0 -var pour_vz_last 1.0 -var pour_thickness 0.065")
for v in "${variants[@]}"; do
  [[ -v settings[$v] ]] || { echo "bench_pour.sh: unknown variant '$v' (VARIANTS: ${!settings[*]})" >&2; exit 2; }
done
out=${BENCH_OUT:-$here/build/bench-pour-$N}
# stock region: 10 cm tall, from 2 cm above the expected final bed (packing 0.6)
zbed=$("$HELESHAW_PYTHON" -c "import math; r3=(3.25e-3**4-1e-3**4)/(4*2.25e-3); print($N*4/3*math.pi*r3/($W*0.053*0.6)+0.02)")
quality() { "$HELESHAW_PYTHON" "$here/tests/bench/bed_quality.py" "$1" "$W" 0.053; }
dump_bed() {
  printf 'read_restart %s/bed.restart\nwrite_dump all custom %s/bed.dump id x y z radius modify sort id\n' "$1" "$1" > "$1/dump.in"
  lmp -in "$1/dump.in" -log none -screen none
}
walltime() { grep -o "walltime [0-9.]*" "$1" | awk '{print $2}'; }
cd "$here/inputs"
rows=()
for seed in "${seeds[@]}"; do
  common=(-var N "$N" -var width "$W" -var E "$E" -var seed "$seed" -var height 0.30 -log none)
  d="$out/s$seed/stock"; mkdir -p "$d"
  lmp -in "$here/tests/bench/in.pour_stock" "${common[@]}" -var out "$d" -var region_lo "$zbed" > "$d/screen" 2>&1
  ts=$(walltime "$d/stock.summary")
  rows+=("stock $seed $ts $ts $(quality "$d/bed.dump")")
  for variant in "${variants[@]}"; do
    d="$out/s$seed/$variant"; mkdir -p "$d"
    read -ra extra <<< "${settings[$variant]}"
    lmp -in in.pour "${common[@]}" "${extra[@]}" -var out "$d" > "$d/screen" 2>&1
    dump_bed "$d"
    rows+=("$variant $seed $(walltime "$d/bed.summary") $ts $(quality "$d/bed.dump")")
  done
done
echo "N $N width $W E $E seeds ${seeds[*]} (one invocation, $(date -u +%Y-%m-%dT%H:%MZ), commit $(git -C "$here" rev-parse --short HEAD))"
printf '%s\n' "${rows[@]}" | "$HELESHAW_PYTHON" -c '
import sys, statistics as st
rows = {}
print("bed      seed   wall s stock/this  packing overlap/r")
for line in sys.stdin:
    f = line.split()
    name, seed, wall, stock = f[0], f[1], float(f[2]), float(f[3])
    phi, ovl = float(f[f.index("bulk_packing") + 1]), float(f[f.index("max_overlap_rel") + 1])
    rows.setdefault(name, []).append((stock / wall, phi, wall))
    print(f"{name:8s} {seed:>4s} {wall:8.1f} {stock / wall:10.2f} {phi:8.4f} {ovl:9.2e}")
for name, r in rows.items():
    ratio, phi = [x[0] for x in r], [x[1] for x in r]
    sd = st.stdev(phi) if len(phi) > 1 else 0.0
    print(f"mean {name:8s} ratio {st.mean(ratio):.2f}  packing {st.mean(phi):.4f} +- {sd:.4f}  (wall {sum(x[2] for x in r):.0f} s over {len(r)} seeds)")
'
