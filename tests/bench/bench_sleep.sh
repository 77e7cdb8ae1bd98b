#!/usr/bin/env bash
# Benchmark: a release with sleeping grains (fix sleep) against the same
# release without, side by side on two cores (one rank each, so both see the
# same machine), from one bed or from one restart file of a release.
# Prints each run's CPU seconds (loop time x CPU use, from its log), their
# ratio, the sleepers at the end, and analysis.compare_runs's NRMSE of
# z(t) and x(t) and final differences (the run with sleep against the one
# without).
# usage: tests/bench/bench_sleep.sh BED_DIR [SECONDS] [-var NAME VALUE ...]
#   BED_DIR: a bed from inputs/in.pour (or in.release -var relax_only yes);
#   SECONDS: maxtime of the release (default 0.01); the -var pairs go to both
#   runs (E, mu, safety, ...). RESUME=FILE starts both from a restart file of a
#   release of that bed (SECONDS then counts from the release's start, as
#   maxtime does). SLEEP="-var sleep_time T -var sleep_force F ..." sets the
#   sleeping run's thresholds (default: fix sleep's own defaults).
set -euo pipefail
. "$(dirname "$0")/common.sh"
bed=$(cd "$1" && pwd) t=${2:-0.01}
shift $(( $# >= 2 ? 2 : $# ))
out=${BENCH_OUT:-$here/build/bench-sleep}
mkdir -p "$out"
cd "$here/inputs"
declare -A cpu
for v in sleep nosleep; do
  d="$out/$v"; rm -rf "$d"; mkdir -p "$d"
  resume=()
  if [ -n "${RESUME:-}" ]; then
    cp "$RESUME" "$d/resume.restart"; cp "$RESUME.rigid" "$d/resume.restart.rigid"
    resume=(-var resume "$d/resume.restart")
  fi
  if [ $v = sleep ]; then s=(-var sleep yes ${SLEEP:-}); else s=(-var sleep no); fi
  lmp -in in.release -var bed "$bed" -var out "$d" -var maxtime "$t" "$@" "${s[@]}" "${resume[@]}" \
      -log "$d/log.release" > "$d/screen" 2>&1 &
done
wait
for v in sleep nosleep; do
  log="$out/$v/log.release"
  grep -q "^RELEASE" "$out/$v/screen" || { echo "bench_sleep: the $v run failed, see $out/$v/screen" >&2; exit 1; }
  # CPU seconds of every run in the log (relaxation and release)
  cpu[$v]=$(awk '/^Loop time/ {t = $4} /% CPU use/ {s += t * $1 / 100} END {printf "%.1f", s}' "$log")
done
# f_sleep[1] (sleepers) in the last thermo row under its header
asleep=$(awk '/^ +Step/ {c = 0; for (i = 1; i <= NF; i++) if ($i == "f_sleep[1]") c = i; next}
              c && /^ +[0-9]/ {n = $c} END {print n}' "$out/sleep/log.release")
echo "sleeping grains ($(date -u +%Y-%m-%dT%H:%MZ), commit $(git -C "$here" rev-parse --short HEAD), bed $bed, to t = $t s${RESUME:+ from $RESUME}, 1 rank each, side by side)"
echo "  sleep args: ${SLEEP:-the fix defaults}; common: $*"
printf "  %-8s %10s\n" run "CPU s"
printf "  %-8s %10s\n" nosleep "${cpu[nosleep]}" sleep "${cpu[sleep]}"
echo "  CPU ratio (no sleep / sleep): $(py "${cpu[nosleep]}/${cpu[sleep]}"); grains asleep at the end: $asleep"
"$HELESHAW_PYTHON" -m analysis.compare_runs "$out/sleep/trajectory.dat" "$out/nosleep/trajectory.dat"
