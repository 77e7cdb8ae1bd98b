#!/usr/bin/env bash
# Benchmark: parallel efficiency of a release, and sweep throughput, from one
# bed, one after the other in one invocation:
#   1 rank; 2 ranks split along x (the decks' default "* 1 1"); 2 ranks split
#   along z ("1 1 2"); 2 ranks along x with the cut moved to balance the atoms
#   (balance shift x, in.release's balance yes);
#   two 1-rank releases side by side (a sweep with parallel = 2, ranks = 1).
# Prints per-step wall time, the speed-up over 1 rank, and the throughput of
# two 1-rank runs against one 2-rank run (releases per hour).
# usage: tests/bench/bench_parallel.sh BED_DIR [SECONDS]   (default 1e-3 s)
set -euo pipefail
. "$(dirname "$0")/common.sh"
bed=$(cd "$1" && pwd) t=${2:-1e-3}
out=${BENCH_OUT:-$here/build/bench-parallel}
mkdir -p "$out"
cd "$here/inputs"
declare -A step
prep "$out/np1"
lmp -in in.release -var bed "$out/np1" -var maxtime "$t" -log "$out/np1/log.release" > /dev/null 2>&1
step[np1]=$(per_step "$out/np1/log.release")
for v in "x:* 1 1:no" "z:1 1 2:no" "xbal:* 1 1:yes"; do
  name=${v%%:*} rest=${v#*:} procs=${rest%:*} bal=${rest#*:}
  prep "$out/np2-$name"
  mpirun -np 2 lmp -in in.release -var bed "$out/np2-$name" -var maxtime "$t" -var procs "$procs" \
    -var balance "$bal" -log "$out/np2-$name/log.release" > /dev/null 2>&1
  step[$name]=$(per_step "$out/np2-$name/log.release")
done
prep "$out/pair-a"; prep "$out/pair-b"
lmp -in in.release -var bed "$out/pair-a" -var maxtime "$t" -log "$out/pair-a/log.release" > /dev/null 2>&1 &
lmp -in in.release -var bed "$out/pair-b" -var maxtime "$t" -log "$out/pair-b/log.release" > /dev/null 2>&1
wait
step[pa]=$(per_step "$out/pair-a/log.release") step[pb]=$(per_step "$out/pair-b/log.release")

echo "release parallel efficiency ($(date -u +%Y-%m-%dT%H:%MZ), commit $(git -C "$here" rev-parse --short HEAD), bed $bed, $t s)"
echo "1 rank:                          $(py "${step[np1]}") s/step"
echo "2 ranks, 2x1x1:                  $(py "${step[x]}") s/step, speed-up $(py "${step[np1]}/${step[x]}")"
echo "2 ranks, 1x1x2:                  $(py "${step[z]}") s/step, speed-up $(py "${step[np1]}/${step[z]}")"
echo "2 ranks, 2x1x1 balanced:         $(py "${step[xbal]}") s/step, speed-up $(py "${step[np1]}/${step[xbal]}")"
echo "two 1-rank runs side by side:    $(py "${step[pa]}") and $(py "${step[pb]}") s/step"
best=$("$HELESHAW_PYTHON" -c "print(min(${step[x]}, ${step[xbal]}, ${step[z]}))")
echo "sweep throughput, two 1-rank runs over one 2-rank run (best grid): $(py "(1/${step[pa]} + 1/${step[pb]}) * $best")"
