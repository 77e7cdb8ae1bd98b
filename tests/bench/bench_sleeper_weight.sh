#!/usr/bin/env bash
# Benchmark: what a sleeping grain costs against an awake one, the weight
# in.release gives it for balance (balance_sleeper). Two runs side by side on
# two cores, one rank each, of in.release -var relax_only yes -var sleep yes:
# the bed is relaxed to the release's mu, E and e (the same in both: a control
# of the machine), then rests SECONDS more with fix sleep, in one run with
# thresholds under which its grains fall asleep (SLEEP, default
# "-var sleep_time 1e-3 -var sleep_force 10 -var sleep_steady 10"), in the other with the fix
# present and no grain ever slow (sleep_speed 1e-12 m/s).
# Prints both runs' loop time per step of the relaxation and of the rest, the
# fraction f of the grains asleep at the rest's end, and the weight w of a
# sleeper (an awake grain counting 1), from t_sleep / t_awake = 1 - f (1 - w),
# the rest's times taken relative to the relaxation's (the machine's control).
# The grains fall asleep over the rest's first sleep_time, so f over the rest
# is a little below f at its end and w an upper bound (by about sleep_time /
# SECONDS of 1 - w). A sleeper among sleepers: one next to awake grains
# still has those contacts computed and costs more.
# usage: tests/bench/bench_sleeper_weight.sh BED_DIR [SECONDS] [-var NAME VALUE ...]
#   SECONDS: the rest (default 0.03); the -var pairs go to both runs (E, mu, ...)
set -euo pipefail
. "$(dirname "$0")/common.sh"
bed=$(cd "${1:?give a BED_DIR from in.pour}" && pwd) t=${2:-0.03}
shift $(( $# >= 2 ? 2 : $# ))
out=${BENCH_OUT:-$here/build/bench-sleeper-weight}
cd "$here/inputs"
sleep_args=${SLEEP:--var sleep_time 1e-3 -var sleep_force 10 -var sleep_steady 10}
for v in asleep awake; do
  d="$out/$v"; rm -rf "$d"; mkdir -p "$d"
  if [ $v = asleep ]; then s=($sleep_args); else s=(-var sleep_speed 1e-12); fi
  lmp -in in.release -var bed "$bed" -var out "$d" -var relax_only yes -var sleep yes \
      -var sleep_settle "$t" "$@" "${s[@]}" -log "$d/log.release" > "$d/screen" 2>&1 &
done
wait
declare -A relax rest
for v in asleep awake; do
  log="$out/$v/log.release"
  grep -q "^relaxed bed: " "$log" || { echo "bench_sleeper_weight: the $v run failed, see $out/$v/screen" >&2; exit 1; }
  # the relaxation (the control), then the rest: the log's last run
  relax[$v]=$(relax_step "$log") rest[$v]=$(per_step "$log")
  [ -n "${relax[$v]}" ] || { echo "bench_sleeper_weight: no relaxation in the $v run" \
    "(the control): give a mu, E or e other than the bed's" >&2; exit 1; }
done
read -r n total < <(awk '/^relaxed bed: / {print $3, $5}' "$out/asleep/log.release")
[ "$(awk '/^relaxed bed: / {print $3}' "$out/awake/log.release")" = 0 ] ||
  { echo "bench_sleeper_weight: grains fell asleep in the awake run" >&2; exit 1; }
echo "sleeper weight ($(date -u +%Y-%m-%dT%H:%MZ), commit $(git -C "$here" rev-parse --short HEAD), bed $bed, rest $t s, 1 rank each, side by side)"
echo "  sleep args: $sleep_args; common: $*"
printf "  %-8s %22s %20s\n" run "relaxation (s/step)" "rest (s/step)"
for v in awake asleep; do printf "  %-8s %22s %20s\n" $v "${relax[$v]}" "${rest[$v]}"; done
echo "  relaxation ratio (the machine's control, 1 expected): $(py "${relax[asleep]}/${relax[awake]}")"
echo "  asleep at the rest's end: $n of $total grains (f = $(py "$n/$total"))"
# the rest's ratio divided by the relaxation's: two processes side by side on
# this machine can run at speeds that differ by several per cent
r="(${rest[asleep]}/${rest[awake]})/(${relax[asleep]}/${relax[awake]})"
echo "  rest ratio (asleep / awake), over the relaxation's: $(py "$r")"
echo "  weight of a sleeper (awake 1): $(py "1 - (1 - $r) / ($n/$total)")"
# w comes from a difference of two times over f: it needs an even machine and
# most of the bed asleep (a small bed's steps are too short to time well)
"$HELESHAW_PYTHON" -c "import sys; sys.exit(abs(${relax[asleep]}/${relax[awake]} - 1) > 0.05 or $n/$total < 0.5)" ||
  echo "  WARNING: the control differs by more than 5 % or fewer than half the grains sleep: w is not measured; use a larger bed, nothing else running"
