#!/usr/bin/env bash
# Benchmark: the project's LAMMPS against LIGGGHTS 3.8.0 (Debian's package
# liggghts) on the same scenes, built from one data file, side by side in
# one invocation:
#   bed      a settled bed (inputs/in.pour, cached in the build directory)
#            at E = 5 GPa, dt = 5e-8 s: grains, five walls, gravity
#   release  the same bed with the intruder of inputs/intruder.in on it
#            (a rigid body of 1 mm spheres, pairs inside it excluded)
# LIGGGHTS: tests/bench/in.bed_liggghts (pair gran hertz + tangential
# history, five wall/gran primitives); LAMMPS: tests/bench/in.bed_lammps
# (the decks' contact model; walls, pair style and tuning chosen by the
# variant). Each code at each rank count for the same steps; prints the
# per-step loop time, the Pair/Neigh/Comm/Modify/Other breakdown, the ratio
# LAMMPS/LIGGGHTS (target <= 0.8), and a physics check (kinetic energy,
# largest overlaps, displacements, distance between the two codes' final
# states).
#
# usage: tests/bench/bench_liggghts.sh [options]
#   -s STEPS     steps per run (default 20000)
#   -c SCENES    "bed release" (default both)
#   -r RANKS     rank counts (default "1 2")
#   -v VARIANTS  LAMMPS variants, comma-separated (default "stock,tuned"), from:
#                  stock     the decks' settings: pair granular, three fix
#                            wall/gran, grid * 1 1, no balancing
#                  tuned     stock styles with the settings this benchmark
#                            found best (-var tuned yes: skin 0.5 mm)
#                  cell      -var walls cell (plugin fix wall/cell)
#                  fast      -var pair fast (plugin pair granular/hertz/mindlin)
#                  cellfast  both plugin styles
#                  cellfast-tuned  both, with TUNED
#                  plugin    all three plugin styles (cellfast + -var rigid
#                            fast: fix rigid/single), the decks' defaults
#                  plugin-tuned  the same with TUNED
#                  NAME=ARGS a custom variant: ARGS passed to lmp, e.g.
#                            'skin1=-var skin 1e-3' (words split as a
#                            shell does: quote a value with spaces)
#                a variant whose styles the project's lmp lacks is skipped
#   -L VARIANTS  extra LIGGGHTS runs, comma-separated NAME=ARGS (ARGS passed to
#                liggghts), e.g. 'skin05=-var skin 5e-4' to match a LAMMPS
#                variant's skin; ratios are always to the default LIGGGHTS run
#   -k REPEATS   runs of each (code, variant, ranks), interleaved; the
#                fastest counts (default 1)
#   -g GRID      LIGGGHTS processor grid at 2+ ranks (default "* 1 1", as
#                the LAMMPS decks; "* * *" is LIGGGHTS's own choice)
#   -N N -w WIDTH -e SEED   the bed (default 4000 grains, 0.08 m, seed 1;
#                poured at the deck's default E, scale quick)
# BENCH_OUT: output directory (default build/bench-liggghts); BENCH_BEDS:
# where beds and data files are cached (default build/bench-liggghts)
set -euo pipefail
. "$(dirname "$0")/common.sh"
benchdir=$here/tests/bench
steps=20000 scenes="bed release" ranks_list="1 2" variants="stock,tuned" repeats=1 lvariants=""
lgrid="* 1 1" N=4000 width=0.08 seed=1
while getopts "s:c:r:v:L:k:g:N:w:e:h" o; do
  case $o in
    s) steps=$OPTARG ;; c) scenes=$OPTARG ;; r) ranks_list=$OPTARG ;; v) variants=$OPTARG ;; L) lvariants=$OPTARG ;;
    k) repeats=$OPTARG ;; g) lgrid=$OPTARG ;; N) N=$OPTARG ;; w) width=$OPTARG ;; e) seed=$OPTARG ;;
    *) sed -n '2,/^set -euo/p' "$0" | sed '$d'; exit 2 ;;
  esac
done
out=${BENCH_OUT:-$here/build/bench-liggghts}
mkdir -p "$out"

# the settings the tuning runs found best at 1 and 2 ranks (README, Benchmarks)
TUNED=(-var tuned yes)   # in.bed_lammps: skin 0.5 mm

# --- LIGGGHTS from Debian's packages
if ! command -v liggghts > /dev/null; then
  sudo=""
  if [ "$(id -u)" != 0 ]; then
    if command -v sudo > /dev/null; then sudo=sudo; else
      echo "bench_liggghts: not root and no sudo: install Debian's package liggghts, then run again" >&2
      exit 1
    fi
  fi
  $sudo apt-get update -q
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -q liggghts
fi
ligver=$(dpkg-query -W -f '${Version}' liggghts 2> /dev/null || echo unknown)

mpi() { # mpi DIR RANKS cmd... : one rank without mpirun; DIR/time gets the
  # process's wall, user and sys seconds (all ranks: mpirun waits for them)
  local d=$1 n=$2; shift 2
  if [ "$n" -gt 1 ]; then set -- mpirun --oversubscribe -np "$n" "$@"; fi
  /usr/bin/time -f "%e %U %S" -o "$d/time" "$@"
}

# --- the bed and the data files (cached)
bed=${BENCH_BEDS:-$here/build/bench-liggghts}/bed-N$N-w$width-s$seed
if [ ! -f "$bed/bed.restart" ]; then
  mkdir -p "$bed"
  echo "bench_liggghts: pouring the bed ($N grains, $width m wide, seed $seed) into $bed"
  (cd "$here/inputs" && lmp -in in.pour -var N "$N" -var width "$width" -var seed "$seed" \
     -var out "$bed" -log "$bed/log.pour" > "$bed/screen.pour" 2>&1) ||
    { echo "bench_liggghts: the pour failed, see $bed/log.pour" >&2; exit 1; }
fi
if [ ! -f "$bed/release.data" ] || [ "$bed/bed.restart" -nt "$bed/release.data" ]; then
  (cd "$bed" && lmp -in "$benchdir/in.mkdata_lammps" -var bed "$bed" -var inputs "$here/inputs" \
     -log "$bed/log.mkdata" > "$bed/screen.mkdata" 2>&1) ||
    { echo "bench_liggghts: making the data files failed, see $bed/log.mkdata" >&2; exit 1; }
fi

# LIGGGHTS's fix rigid infile: ID mass xcm ycm zcm ixx iyy izz ixy ixz iyz
# (LAMMPS 4Feb2025 adds velocities, angular momenta and image flags)
awk 'NF > 11 {NF = 11} {print}' "$bed/release.data.inertia" > "$bed/release.data.inertia.liggghts"

# --- the LAMMPS variants
have_styles=$(lmp -h 2>&1 || true)
has_style() { grep -q -- "$1" <<< "$have_styles"; }
declare -A vargs
vnames=()
IFS=, read -ra vlist <<< "$variants"
for v in "${vlist[@]}"; do
  case $v in
    *=*) vargs[${v%%=*}]=${v#*=}; vnames+=("${v%%=*}"); continue ;;
    stock) a=() ;;
    tuned) a=("${TUNED[@]}") ;;
    cell) a=(-var walls cell) ;;
    fast) a=(-var pair fast) ;;
    cellfast) a=(-var walls cell -var pair fast) ;;
    cellfast-tuned) a=(-var walls cell -var pair fast "${TUNED[@]}") ;;
    plugin) a=(-var walls cell -var pair fast -var rigid fast) ;;
    plugin-tuned) a=(-var walls cell -var pair fast -var rigid fast "${TUNED[@]}") ;;
    *) echo "bench_liggghts: unknown variant $v" >&2; exit 2 ;;
  esac
  if [[ " ${a[*]} " == *" walls cell "* ]] && ! has_style "wall/cell"; then
    echo "bench_liggghts: variant $v skipped: the project's lmp has no fix wall/cell"; continue
  fi
  if [[ " ${a[*]} " == *" pair fast "* ]] && ! has_style "granular/hertz/mindlin"; then
    echo "bench_liggghts: variant $v skipped: the project's lmp has no pair granular/hertz/mindlin"; continue
  fi
  if [[ " ${a[*]} " == *" rigid fast "* ]] && ! has_style "rigid/single"; then
    echo "bench_liggghts: variant $v skipped: the project's lmp has no fix rigid/single"; continue
  fi
  vargs[$v]=$(printf '%q ' "${a[@]}")
  vnames+=("$v")
done

declare -A largs
lnames=(-)
largs[-]=""
IFS=, read -ra llist <<< "$lvariants"
for v in "${llist[@]}"; do
  [[ $v == *=* ]] || { echo "bench_liggghts: -L wants NAME=ARGS, got $v" >&2; exit 2; }
  largs[${v%%=*}]=${v#*=}; lnames+=("${v%%=*}")
done

# --- the runs, interleaved: for each repeat, scene and rank count, LIGGGHTS
# then every LAMMPS variant
runs=$out/runs.txt
echo "# scene ranks code variant repeat log dump data time" > "$runs"
for k in $(seq 1 "$repeats"); do
  for scene in $scenes; do
    data=$bed/$scene.data
    for n in $ranks_list; do
      for lv in "${lnames[@]}"; do
        d=$out/$scene/np$n/liggghts$([ "$lv" = - ] || echo "-$lv")-$k; mkdir -p "$d"
        grid="1 1 1"; [ "$n" -gt 1 ] && grid=$lgrid
        eval "a=(${largs[$lv]})"
        mpi "$d" "$n" liggghts -in "$benchdir/in.bed_liggghts" -var data "$data" -var steps "$steps" \
          -var scene "$scene" -var out "$d" -var procs "$grid" "${a[@]}" -log "$d/log" > "$d/screen" 2>&1 ||
          { echo "bench_liggghts: LIGGGHTS ($lv) failed, see $d/log" >&2; exit 1; }
        echo "$scene $n liggghts $lv $k $d/log $d/final.dump $data $d/time" >> "$runs"
      done
      for v in "${vnames[@]}"; do
        d=$out/$scene/np$n/lammps-$v-$k; mkdir -p "$d"
        eval "a=(${vargs[$v]})"
        mpi "$d" "$n" lmp -in "$benchdir/in.bed_lammps" -var data "$data" -var steps "$steps" \
          -var scene "$scene" -var out "$d" "${a[@]}" -log "$d/log" > "$d/screen" 2>&1 ||
          { echo "bench_liggghts: LAMMPS ($v) failed, see $d/log" >&2; exit 1; }
        echo "$scene $n lammps $v $k $d/log $d/final.dump $data $d/time" >> "$runs"
      done
    done
  done
done

echo "LAMMPS against LIGGGHTS ($(date -u +%Y-%m-%dT%H:%MZ), commit $(git -C "$here" rev-parse --short HEAD), LIGGGHTS $ligver, $(lmp -h 2>&1 | grep -m1 -o 'Large-scale.*LAMMPS ([^)]*)' || echo 'LAMMPS'))"
echo "bed $bed: $(grep -o 'MKDATA.*' "$bed/log.mkdata" | tail -1); $steps steps of 5e-8 s at E = 5 GPa"
echo "LIGGGHTS grid at 2+ ranks: $lgrid; load average before the report: $(cut -d' ' -f1-3 /proc/loadavg)"
for v in "${vnames[@]}"; do echo "variant $v: ${vargs[$v]:-(defaults)}"; done
for v in "${lnames[@]:1}"; do echo "LIGGGHTS variant $v: ${largs[$v]}"; done
"$HELESHAW_PYTHON" "$benchdir/liggghts_report.py" "$runs"
