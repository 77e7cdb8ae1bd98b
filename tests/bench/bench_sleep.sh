#!/usr/bin/env bash
# Benchmark: a run with sleeping grains (fix sleep) against the same run
# without, side by side on two cores, one rank each: a release from a bed or
# from a restart file of a release, or a window of a pour from one of its
# restart files.
# Prints each run's CPU seconds (loop time x CPU use, from its log), their
# ratio, each run's Modify time (where the fix's own work is counted), the
# sleepers at the end, the relaxation's time per step in both (a control of
# the machine, where the release relaxes its bed first); for a release
# analysis.compare_runs's NRMSE of z(t) and x(t) and final differences (the
# run with sleep against the one without), for a pour the grains in and the
# bed's surface height at the window's end (the same insertion schedule gives
# the same grains in).
# usage: tests/bench/bench_sleep.sh BED_DIR [SECONDS] [-var NAME VALUE ...]
#        POUR=FILE tests/bench/bench_sleep.sh - SECONDS [-var NAME VALUE ...]
#   BED_DIR: a bed from inputs/in.pour (or in.release -var relax_only yes);
#   SECONDS: maxtime of the release (default 0.01); the -var pairs go to both
#   runs (E, mu, safety, ...). RESUME=FILE starts both from a restart file of a
#   release of that bed (SECONDS then counts from the release's start, as
#   maxtime does). POUR=FILE runs in.pour on from a restart file of a pour
#   (pour.restart.a or .b) for SECONDS more; give the pour's own variables
#   (scale, seed, E, safety, e_tol, width, N, ...) as -var pairs, as the pour
#   had them (a restart file does not hold them). SLEEP="-var sleep_time T
#   -var sleep_force F ..." sets the sleeping run's thresholds (default: fix
#   sleep's own defaults). BASE="..." replaces the other run's "-var sleep no"
#   (BASE="-var sleep yes -var sleep_scan wakers" with SLEEP="-var sleep_scan
#   auto": the touch test's two scans, which give the same run).
set -euo pipefail
. "$(dirname "$0")/common.sh"
if [ -n "${POUR:-}" ]; then
  pour=$(cd "$(dirname "$POUR")" && pwd)/$(basename "$POUR") t=${2:?give SECONDS of pour}
  # in.pour runs up to maxtime of physical time: the file's time plus SECONDS
  start=$(printf 'read_restart "%s"\nprint "RESTART $(time)"\n' "$pour" | lmp -log none | awk '/^RESTART/ {print $2}')
  [ -n "$start" ] || { echo "bench_sleep: cannot read $pour" >&2; exit 1; }
  until=$("$HELESHAW_PYTHON" -c "print(repr($start + $t))")
  # the pour does not settle within the window: in.pour says so and stops
  deck=pour ended="did not settle within maxtime|^BED" where="pour $pour, t = $start to $until s"
else
  bed=$(cd "$1" && pwd) t=${2:-0.01}
  deck=release ended="^RELEASE" where="bed $bed, to t = $t s${RESUME:+ from $RESUME}"
fi
shift $(( $# >= 2 ? 2 : $# ))
out=${BENCH_OUT:-$here/build/bench-sleep}
mkdir -p "$out"
cd "$here/inputs"
declare -A cpu
base=${BASE:--var sleep no}
for v in sleep base; do
  d="$out/$v"; rm -rf "$d"; mkdir -p "$d"
  if [ $v = sleep ]; then s=(-var sleep yes ${SLEEP:-}); else s=($base); fi
  if [ $deck = pour ]; then
    run=(-in in.pour -var out "$d" -var resume "$pour" -var maxtime "$until" -var restart_every 100000000)
  else
    resume=()
    if [ -n "${RESUME:-}" ]; then
      cp "$RESUME" "$d/resume.restart"; cp "$RESUME.rigid" "$d/resume.restart.rigid"
      resume=(-var resume "$d/resume.restart")
    fi
    run=(-in in.release -var bed "$bed" -var out "$d" -var maxtime "$t" "${resume[@]}")
  fi
  lmp "${run[@]}" "$@" "${s[@]}" -log "$d/log.$deck" > "$d/screen" 2>&1 &
done
wait
# the last value of a thermo column in a log (under its last header)
column() { awk -v name="$2" '/^ +Step/ {c = 0; for (i = 1; i <= NF; i++) if ($i == name) c = i; next}
                             c && /^ +[0-9]/ {n = $c} END {print n}' "$1"; }
for v in sleep base; do
  log="$out/$v/log.$deck"
  grep -Eq "$ended" "$out/$v/screen" || { echo "bench_sleep: the $v run failed, see $out/$v/screen" >&2; exit 1; }
  # CPU seconds of every run in the log (relaxation and release)
  cpu[$v]=$(awk '/^Loop time/ {t = $4} /% CPU use/ {s += t * $1 / 100} END {printf "%.1f", s}' "$log")
done
asleep=$(column "$out/sleep/log.$deck" "f_sleep[1]")
echo "sleeping grains ($(date -u +%Y-%m-%dT%H:%MZ), commit $(git -C "$here" rev-parse --short HEAD), $where, 1 rank each, side by side)"
echo "  sleep args: ${SLEEP:-the fix defaults}; base: $base; common: $*"
if [ $deck = pour ]; then
  printf "  %-8s %10s %8s %12s\n" run "CPU s" grains "surface (m)"
  for v in base sleep; do
    printf "  %-8s %10s %8s %12s\n" $v "${cpu[$v]}" "$(column "$out/$v/log.pour" Atoms)" "$(column "$out/$v/log.pour" "f_pour[3]")"
  done
else
  printf "  %-8s %10s\n" run "CPU s"
  printf "  %-8s %10s\n" base "${cpu[base]}" sleep "${cpu[sleep]}"
fi
# the fix's own share: Modify's row of each log's last run
modify() { grep "^Modify " "$1" | tail -1 | awk -F'|' '{printf "%.1f", $3}'; }
echo "  Modify (s, average over ranks, last run): base $(modify "$out/base/log.$deck"), sleep $(modify "$out/sleep/log.$deck")"
echo "  CPU ratio (base / sleep): $(py "${cpu[base]}/${cpu[sleep]}"); grains asleep at the end: $asleep"
# a release from a bed relaxes it first, before fix sleep is defined: the
# machine's control (two processes side by side can run at speeds several per
# cent apart)
rb=$(relax_step "$out/base/log.$deck") rs=$(relax_step "$out/sleep/log.$deck")
if [ -n "$rb" ] && [ -n "$rs" ]; then
  echo "  relaxation s/step (the control): base $rb, sleep $rs; CPU ratio over the control's: $(py "(${cpu[base]}/${cpu[sleep]})/($rb/$rs)")"
fi
[ $deck = release ] && "$HELESHAW_PYTHON" -m analysis.compare_runs "$out/sleep/trajectory.dat" "$out/base/trajectory.dat"
exit 0
