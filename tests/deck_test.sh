#!/usr/bin/env bash
# Run a deck through the project's lmp wrapper and check what it must leave.
# usage: deck_test.sh LMP INPUTS_DIR OUT_DIR pour|release|relax [-var ...]
# (relax: in.release -var relax_only yes, the bed relaxed and written anew)
# BED_FROM=DIR: release into a copy of the bed in DIR (OUT_DIR gets the copy),
# so several releases can share one bed and run at the same time. MIN_ROWS:
# the trajectory rows a release must write (default 5). LAUNCH: a command the
# run goes through (e.g. "mpiexec -np 2"). LOG_GREP: an extended regex the
# release's log must match (its first match is printed).
set -euo pipefail
lmp=$1 inputs=$2 out=$3 what=$4
shift 4
mkdir -p "$out"
# a poured or relaxed bed's summary line: its fields, and a coordination
# (grain-grain contacts per grain) above 1 in a settled bed of more than a
# layer (every grain rests on others or on the floor, most on others) and below
# 12 (a random frictional packing has about 4-6, even of the paper's 1-3.25 mm radii)
check_bed_summary() {
  grep -E "^BED grains [0-9]+ height 0\.[0-9]+ m packing 0\.[0-9]+ coordination [0-9.]+ ke [0-9.e+-]+ J walltime" "$out/bed.summary" \
    || { echo "FAIL: bad bed.summary"; cat "$out/bed.summary"; exit 1; }
  awk '{for (i = 1; i < NF; i++) if ($i == "coordination") z = $(i+1)} END {exit !(z > 1 && z < 12)}' \
    "$out/bed.summary" || { echo "FAIL: coordination outside (1, 12)"; cat "$out/bed.summary"; exit 1; }
}
cd "$inputs"
case $what in
  pour)
    rm -f "$out/bed.restart" "$out/bed.summary"
    "$lmp" -in in.pour -var out "$out" -log "$out/log.pour" "$@" > /dev/null
    test -s "$out/bed.restart" || { echo "FAIL: no bed.restart"; exit 1; }
    check_bed_summary
    grep -q "lammps 20250204" "$out/bed.summary" || { echo "FAIL: no LAMMPS version in summary"; exit 1; }
    ;;
  relax)
    cp "$BED_FROM"/bed.restart "$BED_FROM"/bed.params.in "$out"/
    "$lmp" -in in.release -var bed "$out" -var out "$out" -var relax_only yes -log "$out/log.relax" "$@" > /dev/null
    grep -q "^# bed parameters, written by in.release -var relax_only yes" "$out/bed.params.in" \
      || { echo "FAIL: the relaxed bed's parameters not written"; exit 1; }
    check_bed_summary
    ;;
  release)
    [ -n "${BED_FROM:-}" ] && cp "$BED_FROM"/bed.restart "$BED_FROM"/bed.params.in "$out"/
    rm -f "$out/trajectory.dat" "$out/release.summary"
    ${LAUNCH:-} "$lmp" -in in.release -var bed "$out" -log "$out/log.release" "$@" > /dev/null
    test -s "$out/trajectory.dat" || { echo "FAIL: no trajectory.dat"; exit 1; }
    grep -q "^# lammps 20250204 commit [0-9a-f]" "$out/trajectory.dat" || { echo "FAIL: no provenance header"; exit 1; }
    rows=$(grep -vc "^#" "$out/trajectory.dat")
    [ "$rows" -ge "${MIN_ROWS:-5}" ] || { echo "FAIL: only $rows trajectory rows"; exit 1; }
    # 21 columns in every row
    awk '!/^#/ && NF != 21 {bad=1} END {exit bad}' "$out/trajectory.dat" || { echo "FAIL: ragged rows"; exit 1; }
    if [ -n "${LOG_GREP:-}" ]; then
      grep -E -m1 "$LOG_GREP" "$out/log.release" || { echo "FAIL: the log does not match $LOG_GREP"; exit 1; }
    fi
    cat "$out/release.summary"
    ;;
  *) echo "unknown deck $what"; exit 2 ;;
esac
echo "deck $what: ok"
