#!/usr/bin/env bash
# scripts/cpu_samples.sh against a real lmp run: a small Lennard-Jones melt
# that runs a few seconds with "-var out DIR" and writes a trajectory.dat
# row (time, then a value) every 100 steps. The sampler must find the run,
# count its one process, give CPU seconds that grow and the trajectory's
# last time, and stop by itself once the run has ended.
# usage: cpu_samples_test.sh LMP SCRIPTS_DIR WORK_DIR
set -euo pipefail
lmp=$1 scripts=$2 work=$3
run="$work/melt"
rm -rf "$work"; mkdir -p "$run"
cat > "$work/in.melt" <<'DECK'
units lj
atom_style atomic
lattice fcc 0.8442
region box block 0 8 0 8 0 8
create_box 1 box
create_atoms 1 box
mass 1 1.0
velocity all create 3.0 87287
pair_style lj/cut 2.5
pair_coeff 1 1 1.0 1.0 2.5
fix nve all nve
variable t equal time
fix traj all print 100 "${t} 1" file ${out}/trajectory.dat screen no title "# time value"
run 6000
DECK
cd "$work"
"$lmp" -in in.melt -var out "$run" -log none -screen none &
pid=$!
# the sampler stops at once if no lmp process writes to the run: start it
# once the run is there (its trajectory file), not while the launch is still
# on its way to exec lmp (a race a loaded machine loses)
for _ in $(seq 300); do [ -s "$run/trajectory.dat" ] && break; sleep 0.1; done
"$scripts/cpu_samples.sh" -i 1 -o "$work/samples.txt" "$run" "$work/absent" &
sampler=$!
wait $pid
# the sampler stops within a second of the run's end; 30 s is far past that
for _ in $(seq 30); do kill -0 $sampler 2>/dev/null || break; sleep 1; done
kill -0 $sampler 2>/dev/null && { echo "FAIL: the sampler did not stop after the run"; kill $sampler; exit 1; }
cat "$work/samples.txt"
# at least two samples, each "unix_time melt 1 cpu_s [sim_time]" (no time
# before the trajectory's first row), CPU seconds and times not decreasing,
# both above zero at the end
awk '(NF != 4 && NF != 5) || $2 != "melt" || $3 != 1 {bad = 1}
     $4 < cpu || (NF == 5 && $5 < t) || (NF == 4 && t > 0) {bad = 1}
     {cpu = $4; if (NF == 5) t = $5; n++}
     END {exit !(n >= 2 && cpu > 0 && t > 0 && !bad)}' "$work/samples.txt" ||
  { echo "FAIL: bad samples"; exit 1; }
grep -q absent "$work/samples.txt" && { echo "FAIL: a run with no process was sampled"; exit 1; }
echo "samples: $(wc -l < "$work/samples.txt") lines, last CPU $(tail -1 "$work/samples.txt" | awk '{print $4}') s"
