#!/usr/bin/env bash
# The main job, from a fresh Debian 12 machine: set-up, then the quick scene:
# pour a bed (8000 grains, E = 5 MPa), release the intruder into it, and plot
# its trajectory. Output in run-quick/ (or the directory given).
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
cd "$here/inputs"
[ -f "$out/bed.restart" ] || run -in in.pour -var scale quick -var out "$out" -log "$out/log.pour"
# The release stops at MAXTIME (default 0.15 s): the quick bed is 90 mm deep and
# the intruder 75 mm across; at about 0.17 s it lands on grains lying on the floor,
# which overlap it past the guard bound at this soft E (README, Known limits).
run -in in.release -var bed "$out" -var scale quick -var maxtime "${MAXTIME:-0.15}" -log "$out/log.release"
"$HELESHAW_PYTHON" -m analysis.plot_trajectory "$out/trajectory.dat" -o "$out/trajectory.png"
echo "quick scene done: $out/trajectory.dat, $out/trajectory.png"
