#!/usr/bin/env bash
# pair granular/hertz/mindlin equals pair granular on 2 ranks: in.pair_equal
# with each style, per-atom dumps identical to the last digit, and the run
# ends with at least 100 contacts.
# usage: pair_equal.sh LMP MPIEXEC OUT_DIR
set -euo pipefail
lmp=$1 mpiexec=$2 out=$3
mkdir -p "$out"
cd "$(dirname "$0")"
for s in granular granular/hertz/mindlin; do
  tag=${s//\//_}
  "$mpiexec" -n 2 "$lmp" -in in.pair_equal -var style "$s" -var out "$out/$tag.dump" \
    -log "$out/log.$tag" > /dev/null
done
grep -q "2 by 1 by 1 MPI processor grid" "$out/log.granular_hertz_mindlin" || { echo "FAIL: not on 2 ranks"; exit 1; }
contacts=$(grep "^CONTACTS" "$out/log.granular" | awk '{printf "%d", $2}')
[ "$contacts" -ge 100 ] || { echo "FAIL: only $contacts contacts at the end"; exit 1; }
if cmp "$out/granular.dump" "$out/granular_hertz_mindlin.dump"; then
  echo "identical: $(($(wc -l < "$out/granular.dump") - 9)) atoms, positions, velocities, forces, torques; $contacts contacts"
else
  echo "FAIL: the dumps differ"; exit 1
fi
