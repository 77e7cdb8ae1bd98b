#!/usr/bin/env bash
# The main job, from a fresh Debian 12 machine: set-up, then the quick scene
# (8000 grains in a 0.15 m wide cell): pour a bed, release the intruder into it
# until it is at rest or on the floor, and plot its trajectory and snapshots.
# Output in run-quick/ (or the directory given).
#
# The scene is the fidelity ladder's "mid" rung (doc/fidelity.md): the bed is
# poured soft (E = 5 MPa, the cheap step: a few minutes) and stiffened to
# E = 1.5e8 for the release (in.release relaxes it first, its tangential
# history scaled): the softest E that keeps x(t), the wall's repulsion, within
# the ladder's scatter. Softer, a grain pinned between the plunging intruder
# and the wall overlaps it past the guard's bound (0.92 of a shell sphere's
# radius at E = 5e7). POUR_E and RELEASE_E override them; MAXTIME (s, default
# 1.0) caps the release.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
out=$(mkdir -p "${1:-$here/run-quick}" && cd "${1:-$here/run-quick}" && pwd)
"$here/scripts/setup.sh"
. "$here/build/env.sh"
# MPI ranks per run: RANKS, default the cores up to 2 (the cell splits along x)
cores=$(nproc 2>/dev/null || echo 1)
ranks=${RANKS:-$(( cores < 2 ? cores : 2 ))}
[ "$(id -u)" = 0 ] && export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
run() { if [ "$ranks" -gt 1 ]; then mpirun -np "$ranks" lmp "$@"; else lmp "$@"; fi; }
step="-var safety 0.3 -var e_tol 0.3"   # the ladder's cheap step (doc/decks.md, timestep rule)
cd "$here/inputs"
[ -f "$out/bed.restart" ] || run -in in.pour -var scale quick -var E "${POUR_E:-5e6}" $step \
  -var out "$out" -log "$out/log.pour"
# a complete release: it ends at rest or on the floor; snapshots every 0.04 s
rm -f "$out"/snap.*.png
run -in in.release -var bed "$out" -var scale quick -var E "${RELEASE_E:-1.5e8}" $step \
  -var maxtime "${MAXTIME:-1.0}" -var snapshots yes -var dt_dump 0.04 -log "$out/log.release"
"$HELESHAW_PYTHON" -m analysis.plot_trajectory "$out/trajectory.dat" -o "$out/trajectory.png"
"$HELESHAW_PYTHON" -m analysis.plot_snapshots "$out" -o "$out/snapshots.png"
grep -h "^RELEASE" "$out/release.summary"
echo "quick scene done: $out/trajectory.dat, $out/trajectory.png, $out/snapshots.png"
