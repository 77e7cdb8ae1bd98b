#!/usr/bin/env bash
# Benchmark: the cost of a release step, the project's way against the stock
# way the paper did it, one after the other in one invocation, from one bed:
#   shell body + exclusions (the project: inputs/in.release defaults)
#   shell body, no exclusions
#   full-lattice body + exclusions
#   full-lattice body, no exclusions (a stock run of the paper's body)
# Prints per-step wall time, memory per rank, their ratios to the stock way,
# and the share of the step spent in compute intruder/wall (its own timer,
# invoked as the deck does, every dt_out, and every step).
# usage: tests/bench/bench_release.sh BED_DIR [SECONDS] [RANKS]
#   BED_DIR: a bed from inputs/in.pour; SECONDS of release (default 5e-4)
set -euo pipefail
. "$(dirname "$0")/common.sh"
bed=$(cd "$1" && pwd) t=${2:-5e-4} ranks=${3:-1}
out=${BENCH_OUT:-$here/build/bench-release}
mkdir -p "$out"
run() { if [ "$ranks" -gt 1 ]; then mpirun -np "$ranks" lmp "$@"; else lmp "$@"; fi; }
cd "$here/inputs"
# the largest memory per rank (MB) of a log's last run
memory() { grep "^Per MPI rank memory" "$1" | tail -1 | awk '{print $(NF-1)}'; }
share() { # seconds in compute intruder/wall over the release run's loop time
  local s; s=$(grep -o "intruder_wall_s [0-9.e+-]*" "$2" | awk '{print $2}')
  grep "^Loop time" "$1" | tail -1 | awk -v s="$s" '{printf "%.3g %%", 100*s/$4}'
}
declare -A step mem
for v in shell:yes shell:no full:yes full:no; do
  body=${v%:*} excl=${v#*:} d="$out/$body-exclude-$excl"
  prep "$d"
  run -in in.release -var bed "$d" -var body "$body" -var exclude "$excl" -var maxtime "$t" \
      -log "$d/log.release" > "$d/screen" 2>&1
  step[$v]=$(per_step "$d/log.release")
  mem[$v]=$(memory "$d/log.release")
done
# the compute's share when invoked every step (fix print every step)
d="$out/shell-every-step"; prep "$d"
dt=$(grep "^timestep rule" "$out/shell-exclude-yes/log.release" | head -1 | grep -o "chosen [0-9.e+-]*" | awk "{print \$2}")
run -in in.release -var bed "$d" -var maxtime "$t" -var dt_out "$dt" -log "$d/log.release" > "$d/screen" 2>&1

echo "release step cost ($(date -u +%Y-%m-%dT%H:%MZ), commit $(git -C "$here" rev-parse --short HEAD), $ranks rank(s), bed $bed, $t s)"
printf "%-28s %14s %14s %12s %12s\n" variant "s/step" "MB/rank(max)" "time ratio" "mem ratio"
for v in full:no full:yes shell:no shell:yes; do
  printf "%-28s %14s %14s %12s %12s\n" "${v%:*} body, exclude ${v#*:}" "${step[$v]}" "${mem[$v]}" \
    "$("$HELESHAW_PYTHON" -c "print(f'{${step[full:no]}/${step[$v]}:.2f}')")" \
    "$("$HELESHAW_PYTHON" -c "print(f'{${mem[full:no]}/${mem[$v]}:.2f}')")"
done
echo "(ratios: stock way, full body without exclusions, over each variant)"
echo "compute intruder/wall share of the loop time: every dt_out (the deck) $(share "$out/shell-exclude-yes/log.release" "$out/shell-exclude-yes/release.summary"), every step $(share "$d/log.release" "$d/release.summary")"
if [ -f "$bed/bed.summary" ] && grep -q pour_uniform_s "$bed/bed.summary"; then
  "$HELESHAW_PYTHON" - "$bed/bed.summary" <<'EOF'
import sys
w = sys.argv[1] and open(sys.argv[1]).read().split()
s, total = float(w[w.index("pour_uniform_s") + 1]), float(w[w.index("walltime") + 1])
print(f"fix pour/uniform share of the pour that made the bed: {100 * s / total:.3g} % ({s:.3g} s of {total:.1f} s)")
EOF
fi
