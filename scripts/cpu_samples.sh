#!/usr/bin/env bash
# CPU samples of running decks: the lines that `python -m analysis.compare_runs
# --samples` and `python -m analysis.scene_choice` read. Every INTERVAL seconds
# (default 60), for each RUN_DIR that an lmp process writes to (its command line
# holds `-var out RUN_DIR`), one line
#     unix_time run nproc cpu_s sim_time_s
# run: RUN_DIR's name; nproc: its lmp processes on this machine (MPI ranks);
# cpu_s: their user + system CPU seconds so far (/proc/PID/stat); sim_time_s:
# the first column of RUN_DIR/trajectory.dat's last row (a release's time; empty
# for a pour). The CPU seconds are the processes' own, so a sample taken while
# another job shares the cores still counts this run's work only; a resumed run
# starts again from 0. Stops when none of the runs has a process left (after
# the first sample that found one), or at once if none is running.
# usage: scripts/cpu_samples.sh [-i SECONDS] [-o FILE] RUN_DIR ...
#   -o FILE: append there (default: standard output)
set -euo pipefail
interval=60 outfile=""
while getopts "i:o:" opt; do
  case $opt in
    i) interval=$OPTARG ;;
    o) outfile=$OPTARG ;;
    *) echo "usage: $0 [-i SECONDS] [-o FILE] RUN_DIR ..." >&2; exit 2 ;;
  esac
done
shift $((OPTIND - 1))
[ $# -ge 1 ] || { echo "usage: $0 [-i SECONDS] [-o FILE] RUN_DIR ..." >&2; exit 2; }
[[ $interval =~ ^[0-9]+([.][0-9]+)?$ ]] && [ "$interval" != 0 ] ||
  { echo "cpu_samples: -i must be a number of seconds > 0, got $interval" >&2; exit 2; }
tick=$(getconf CLK_TCK)
if [ -n "$outfile" ]; then exec 3>>"$outfile"; else exec 3>&1; fi
dirs=()
for d in "$@"; do dirs+=("$(realpath -m "$d")"); done

# the run directory an lmp process writes to: its "-var out" value, resolved
# against the process's working directory
out_of() {
  local pid=$1 cwd
  cwd=$(readlink "/proc/$pid/cwd" 2>/dev/null) || return 1
  tr '\0' '\n' < "/proc/$pid/cmdline" 2>/dev/null |
    awk 'prev2 == "-var" && prev == "out" {print; exit} {prev2 = prev; prev = $0}' |
    while read -r v; do (cd "$cwd" && realpath -m "$v"); done
}

while true; do
  declare -A cpu=() n=()
  for pid in $(pgrep -x lmp || true); do
    o=$(out_of "$pid") || continue
    [ -n "$o" ] || continue
    # fields 14 and 15 (utime, stime) after the command name, which may hold spaces
    t=$(sed 's/^.*) //' "/proc/$pid/stat" 2>/dev/null | awk '{print $12 + $13}') || continue
    cpu[$o]=$(( ${cpu[$o]:-0} + t )) n[$o]=$(( ${n[$o]:-0} + 1 ))
  done
  found=0
  for d in "${dirs[@]}"; do
    [ -n "${n[$d]:-}" ] || continue
    found=1
    sim=""
    [ -f "$d/trajectory.dat" ] && sim=$(awk '$1 !~ /^#/ {t = $1} END {print t}' "$d/trajectory.dat")
    echo "$(date +%s) $(basename "$d") ${n[$d]} $(awk -v c="${cpu[$d]}" -v k="$tick" 'BEGIN {printf "%.2f", c / k}') $sim" >&3
  done
  unset cpu n
  [ $found = 1 ] || exit 0
  sleep "$interval"
done
