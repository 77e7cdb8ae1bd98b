#!/usr/bin/env bash
# in.pour's resume: a pour stopped unsettled continues from a restart file given
# by its path (a dotted, absolute one, as pour.restart.a after a crash), and from
# DIR/pour.restart with resume yes; a word that is neither is refused.
# usage: deck_resume_test.sh LMP INPUTS_DIR OUT_DIR
set -uo pipefail
lmp=$1 inputs=$2 out=$3
mkdir -p "$out"
out=$(cd "$out" && pwd)
cd "$inputs"
fail() { echo "FAIL: $*"; exit 1; }
pour() { "$lmp" -in in.pour -var scale tiny -var out "$out" -log none "$@"; }
# thermo rows: step time atoms ...; the first and the last
steps() { awk '$1 ~ /^[0-9]+$/ && NF == 7 {print $1, $3}' "$1"; }

rm -f "$out"/pour.restart "$out"/crash.restart.a
# 1. a pour that runs out of time (rc 2) and leaves pour.restart
pour -var maxtime 2e-4 > "$out/first.txt" 2>&1
[ $? -eq 2 ] || fail "the short pour did not stop unsettled (rc 2)"
test -s "$out/pour.restart" || fail "no pour.restart"
read -r s1 n1 < <(steps "$out/first.txt" | tail -n 1)
mv "$out/pour.restart" "$out/crash.restart.a"

# 2. resume from the file's absolute path: the run goes on from step s1 with
# the grains it had, not from a new box
pour -var maxtime 4e-4 -var resume "$out/crash.restart.a" > "$out/second.txt" 2>&1
[ $? -eq 2 ] || { tail -n 5 "$out/second.txt"; fail "resume FILE did not run on"; }
grep -q "Reading restart file" "$out/second.txt" || fail "resume FILE did not read the file"
read -r s2 n2 < <(steps "$out/second.txt" | head -n 1)
[ "$s2" = "$s1" ] && [ "$n2" = "$n1" ] || fail "resume FILE started at step $s2 with $n2 grains, not $s1 with $n1"
read -r s3 n3 < <(steps "$out/second.txt" | tail -n 1)
[ "$s3" -gt "$s2" ] || fail "resume FILE did not advance past step $s2"

# 3. resume yes: from the pour.restart the second run left, at step s3
pour -var maxtime 6e-4 -var resume yes > "$out/third.txt" 2>&1
[ $? -eq 2 ] || fail "resume yes did not run on"
read -r s4 n4 < <(steps "$out/third.txt" | head -n 1)
[ "$s4" = "$s3" ] || fail "resume yes started at step $s4, not $s3"

# 4. a word that is not yes, no or a file
pour -var resume bogus > "$out/bad.txt" 2>&1
[ $? -ne 0 ] || fail "resume bogus was accepted"
grep -q "ERROR: resume = bogus: give no, yes, or the path of an existing restart file" "$out/bad.txt" \
  || fail "resume bogus: no clear error"
echo "resume: ok (steps $s1 -> $s3 -> $(steps "$out/third.txt" | tail -n 1 | cut -d' ' -f1), $n1 grains)"
