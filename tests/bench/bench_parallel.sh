#!/usr/bin/env bash
# Benchmark: parallel efficiency of a release, and sweep throughput, from one
# bed, one after the other in one invocation:
#   1 rank; 2 ranks split along x (the decks' default "* 1 1"); 2 ranks split
#   along z ("1 1 2"); 2 ranks along x with the cut moved to balance the work
#   (in.release's balance yes: balance shift x, a shell sphere weighing
#   balance_shell of a grain);
#   two 1-rank releases side by side (a sweep with parallel = 2, ranks = 1).
# Prints per-step wall time, the speed-up over 1 rank, and the throughput of
# two 1-rank runs against one 2-rank run (releases per hour).
# usage: tests/bench/bench_parallel.sh BED_DIR [SECONDS]   (default 1e-3 s)
#        ROUNDS=N (default 1): run every variant N times, report each one's best
set -euo pipefail
. "$(dirname "$0")/common.sh"
bed=$(cd "$1" && pwd) t=${2:-1e-3}
out=${BENCH_OUT:-$here/build/bench-parallel}
mkdir -p "$out"
cd "$here/inputs"
rounds=${ROUNDS:-1}
# every round runs each variant once, in the same order; a variant's figure is
# its best round (the machine's speed drifts between runs: rounds alternate so
# that a slow spell does not fall on one variant only)
declare -A step all
best_of() { step[$1]=$("$HELESHAW_PYTHON" -c "print(min(${step[$1]:-$2}, $2))"); all[$1]="${all[$1]:-} $(py "$2")"; }
release() {   # name ranks procs balance
  prep "$out/$1"
  mpirun -np "$2" lmp -in in.release -var bed "$out/$1" -var maxtime "$t" -var procs "$3" \
    -var balance "$4" -log "$out/$1/log.release" > /dev/null 2>&1
  best_of "$1" "$(per_step "$out/$1/log.release")"
}
for round in $(seq "$rounds"); do
  release np1 1 "* 1 1" no
  release x 2 "* 1 1" no
  release z 2 "1 1 2" no
  release xbal 2 "* 1 1" yes
  prep "$out/pair-a"; prep "$out/pair-b"
  lmp -in in.release -var bed "$out/pair-a" -var maxtime "$t" -log "$out/pair-a/log.release" > /dev/null 2>&1 &
  lmp -in in.release -var bed "$out/pair-b" -var maxtime "$t" -log "$out/pair-b/log.release" > /dev/null 2>&1
  wait
  best_of pa "$(per_step "$out/pair-a/log.release")"
  best_of pb "$(per_step "$out/pair-b/log.release")"
done

echo "release parallel efficiency ($(date -u +%Y-%m-%dT%H:%MZ), commit $(git -C "$here" rev-parse --short HEAD), bed $bed, $t s, best of $rounds rounds)"
for v in np1 x z xbal pa pb; do echo "  $v, every round (s/step):${all[$v]}"; done
echo "1 rank:                          $(py "${step[np1]}") s/step"
echo "2 ranks, 2x1x1:                  $(py "${step[x]}") s/step, speed-up $(py "${step[np1]}/${step[x]}")"
echo "2 ranks, 1x1x2:                  $(py "${step[z]}") s/step, speed-up $(py "${step[np1]}/${step[z]}")"
echo "2 ranks, 2x1x1 balanced:         $(py "${step[xbal]}") s/step, speed-up $(py "${step[np1]}/${step[xbal]}")"
echo "two 1-rank runs side by side:    $(py "${step[pa]}") and $(py "${step[pb]}") s/step"
best=$("$HELESHAW_PYTHON" -c "print(min(${step[x]}, ${step[xbal]}, ${step[z]}))")
echo "sweep throughput, two 1-rank runs over one 2-rank run (best grid): $(py "(1/${step[pa]} + 1/${step[pb]}) * $best")"
