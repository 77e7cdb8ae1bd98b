#!/usr/bin/env bash
# in.release's resume: a release cut short after a restart file (as by a crash)
# and resumed from that file gives the trajectory of the same release run
# through; the reader (analysis.readers) keeps the resumed rows. Bad values
# of resume and restart_dt are refused with a message.
# usage: release_resume_test.sh LMP INPUTS_DIR OUT_DIR BED_DIR PYTHON [-var ...]
# (the -var pairs go to every release: -var balance yes runs a balance, which
# initializes LAMMPS, before the compute that reads its state from the file)
set -uo pipefail
lmp=$1 inputs=$2 out=$3 bed=$(cd "$4" && pwd) python=$5
shift 5
here=$(cd "$(dirname "$0")" && pwd)
rm -rf "$out"
mkdir -p "$out/through" "$out/cut"
out=$(cd "$out" && pwd)
cd "$inputs"
fail() { echo "FAIL: $*"; exit 1; }
extra=("$@")
release() { "$lmp" -in in.release -var bed "$bed" -var scale tiny -log none "$@" "${extra[@]}"; }

# 1. run through to 0.03 s; 2. cut at 0.015 s (restart file .a at 0.01 s);
# 3. resume from .a to 0.03 s: rows 0.01-0.015 s are written twice
release -var out "$out/through" -var maxtime 0.03 -var restart_dt 0.01 > "$out/through.txt" 2>&1 || fail "the release through failed"
release -var out "$out/cut" -var maxtime 0.015 -var restart_dt 0.01 > "$out/cut.txt" 2>&1 || fail "the cut release failed"
test -s "$out/cut/release.restart.a" && test -s "$out/cut/release.restart.a.rigid" \
  || fail "no release.restart.a (and .rigid) written at restart_dt"
release -var out "$out/cut" -var maxtime 0.03 -var restart_dt 0.01 -var resume "$out/cut/release.restart.a" > "$out/resumed.txt" 2>&1 \
  || { tail -n 5 "$out/resumed.txt"; fail "the resumed release failed"; }
grep -q "release: resumed from $out/cut/release.restart.a at step" "$out/resumed.txt" || fail "no resume line"
grep -q "^# resumed from $out/cut/release.restart.a at time 1.0" "$out/cut/trajectory.dat" \
  || fail "no resume line in the trajectory"

PYTHONPATH="$(cd "$here/.." && pwd)${PYTHONPATH:+:$PYTHONPATH}" "$python" - "$out/through/trajectory.dat" "$out/cut/trajectory.dat" <<'PY' || exit 1
import sys
import numpy as np
from analysis import readers
a, b = readers.read_trajectory(sys.argv[1]), readers.read_trajectory(sys.argv[2])
A, B = a.data, b.data
c = {n: k for k, n in enumerate(a.columns)}
assert A.shape == B.shape, f"rows: {A.shape} run through, {B.shape} cut and resumed"
assert np.array_equal(A[:, 0], B[:, 0]), "the times differ"
t0 = 0.01 - 1e-9
before, at = A[:, 0] < t0, int(np.argmax(A[:, 0] >= t0))
# before the restart: the same computation, to the last printed digit
assert np.array_equal(A[before], B[before]), "rows before the restart differ"
# at the restart: the state read back exactly (position, velocity, angle from the
# release position; not a new release); forces are summed anew (round-off)
state = [c[k] for k in ("xcm", "ycm", "zcm", "horizontal", "penetration", "vx", "vy", "vz", "angle", "omega", "gap")]
assert np.array_equal(A[at, state], B[at, state]), f"state at the restart differs: {A[at, state] - B[at, state]}"
assert B[at, c["penetration"]] > 1e-4, "penetration restarted from zero"  # 0.49 mm of fall by then
# 5 ms on: the setup's forces, summed in another order after the file is read
# (1e-7 of them), move the body by well under 1 nm (measured: 1e-10 m); a lost
# release state, or half a step of weight missing at the resume (g dt/2, as
# LAMMPS's fix rigid does: measured with -var rigid stock, 33 nm), by far more
near = (A[:, 0] >= t0) & (A[:, 0] <= 0.015 + 1e-9)
for k in ("penetration", "horizontal", "zcm"):
    d = np.abs(A[near, c[k]] - B[near, c[k]]).max()
    assert d <= 5e-9, f"{k} differs by {d:.3g} m within 5 ms of the restart"
# to the end (20 ms on): granular contacts amplify round-off, a little faster
# than linearly; bound it by 1 % of the depth reached (measured: 1e-8 m of 4.4 mm)
for k in ("penetration", "horizontal"):
    d = np.abs(A[:, c[k]] - B[:, c[k]]).max()
    assert d <= 0.01 * np.abs(A[:, c["penetration"]]).max(), f"{k} differs by {d:.3g} m by the end"
print(f"resumed release: {len(A)} rows, row {at} (t = {A[at, 0]:.4f} s) restored exactly, "
      f"z within {np.abs(A[near, c['penetration']] - B[near, c['penetration']]).max():.2g} m for 5 ms")
PY

# bad input
release -var out "$out/cut" -var resume bogus > "$out/bad.txt" 2>&1
[ $? -ne 0 ] || fail "resume bogus was accepted"
grep -q "ERROR: resume = bogus: give no, or the path of an existing restart file of a release" "$out/bad.txt" \
  || fail "resume bogus: no clear error"
cp "$out/cut/release.restart" "$out/norigid.restart"
release -var out "$out/cut" -var resume "$out/norigid.restart" > "$out/bad2.txt" 2>&1
[ $? -ne 0 ] || fail "a restart file without its .rigid was accepted"
grep -q "no $out/norigid.restart.rigid next to it" "$out/bad2.txt" || fail "missing .rigid: no clear error"
release -var out "$out/cut" -var maxtime 0.03 -var resume "$out/cut/release.restart" > "$out/bad4.txt" 2>&1
[ $? -ne 0 ] || fail "a resume past maxtime was accepted"
grep -q "the release is at t = 0.03.* already, maxtime = 0.03 s: give a larger maxtime" "$out/bad4.txt" \
  || fail "resume past maxtime: no clear error"
release -var out "$out/cut" -var maxtime 0.002 -var restart_dt 1e-4 > "$out/bad3.txt" 2>&1
[ $? -ne 0 ] || fail "restart_dt below dt_out was accepted"
grep -q "ERROR: restart_dt = 1e-4 s: give at least dt_out" "$out/bad3.txt" || fail "restart_dt: no clear error"
echo "release resume: ok"
