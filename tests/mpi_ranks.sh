#!/usr/bin/env bash
# Under mpirun -np 2 the landscape, the trials, the study, the global search and its certificate write what one process
# writes (HDF5 datasets bit for bit, calibration.json but its seconds); a landscape or trials job killed mid-run
# resumes to the same file; a rank that dies or fails ends the job with a message, never a hang.
# Usage: mpi_ranks.sh LIRACO MPIEXEC PYTHON
set -euo pipefail
liraco=$1
mpiexec=$2
python=$3
here=$(cd "$(dirname "$0")" && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work"
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1
mpi() { timeout 300 "$mpiexec" -np 2 --bind-to none "$liraco" "$@"; }
same() { "$python" "$here/same_hdf5.py" "$1" "$2"; }
fail() { echo "FAIL: $*"; exit 1; }

"$liraco" simulate --rig boreas --frames 3 --seed 5 --out sim > /dev/null

echo "== landscape: curves, a slice and a grid"
spec=(--curves yaw,x,z --slices roll:y --slice-steps 9 --grid yaw,x,y --grid-steps 5 --threads 1)
"$liraco" landscape sim "${spec[@]}" --out one.h5 > /dev/null 2>&1
mpi landscape sim "${spec[@]}" --out two.h5 > two.log 2>&1 || { cat two.log; fail "landscape under mpirun"; }
same one.h5 two.h5
grep -q "on 2 processes" two.log || fail "the landscape did not say it runs on 2 processes"
[ "$(grep -c '^wrote' two.log)" = 1 ] || fail "only the root prints"

echo "== trials"
trials=(--trials 3 --no-profile --no-model-spread --threads 1)
"$liraco" trials sim "${trials[@]}" --out one-trials.h5 > /dev/null 2>&1
mpi trials sim "${trials[@]}" --out two-trials.h5 > two-trials.log 2>&1 || { cat two-trials.log; fail "trials under mpirun"; }
same one-trials.h5 two-trials.h5

echo "== study (every rank simulates each world; the trials are spread)"
study=(study --scenes urban --variants 2 --frames 2 --lidar-beams 16 --trials 2 --starts 0 --max-evals 60 --no-profile --threads 1)
"$liraco" "${study[@]}" --out one-study.h5 > /dev/null 2>&1
mpi "${study[@]}" --out two-study.h5 > two-study.log 2>&1 || { cat two-study.log; fail "study under mpirun"; }
same one-study.h5 two-study.h5

echo "== the global search, its profile intervals and model variants"
global=(--global --init-xi 2,-2,0,0.5,-0.5,0.6 --grid-steps 3 --no-figures --no-curves --threads 1)
"$liraco" calibrate sim "${global[@]}" --out one-cal > /dev/null 2>&1
mpi calibrate sim "${global[@]}" --out two-cal > two-cal.log 2>&1 || { cat two-cal.log; fail "calibrate --global under mpirun"; }
diff <(grep -v '"seconds"' one-cal/calibration.json) <(grep -v '"seconds"' two-cal/calibration.json) ||
  fail "calibration.json differs"
cmp one-cal/T_radar_lidar.txt two-cal/T_radar_lidar.txt

echo "== the certificate's branch-and-bound (a batch of boxes a step, their halves spread)"
certify=(--global --init-xi 0,0,-1,0.3,-0.2,0 --lock roll,pitch,z --grid-steps 3 --no-profile --no-model-spread
         --no-figures --no-curves --threads 1 --certify --certify-gap 2% --certify-batch 4 --certify-max-boxes 400)
"$liraco" calibrate sim "${certify[@]}" --out one-cert > /dev/null 2>&1
mpi calibrate sim "${certify[@]}" --out two-cert > two-cert.log 2>&1 || { cat two-cert.log; fail "calibrate --certify under mpirun"; }
grep -q '"batch": 4' one-cert/calibration.json || fail "the certificate does not record its batch"
diff <(grep -v '"seconds"' one-cert/calibration.json) <(grep -v '"seconds"' two-cert/calibration.json) ||
  fail "the certified calibration.json differs"

# The pid of rank R of a running liraco writing OUT.
rank_pid() {
  local out=$1 rank=$2 pid
  for pid in $(pgrep -f "liraco [a-z]+ .*--out $out" || true); do
    if tr '\0' '\n' < "/proc/$pid/environ" 2>/dev/null | grep -qx "OMPI_COMM_WORLD_RANK=$rank"; then echo "$pid"; return; fi
  done
}
# Waits until OUT.partial holds more than BYTES (default 4096), then kills rank R; the job must end non-zero.
kill_rank_midway() {
  local out=$1 rank=$2 bytes=${3:-4096} pid="" waited=0
  while [ "$waited" -lt 600 ]; do
    if [ -f "$out.partial" ] && [ "$(stat -c %s "$out.partial")" -gt "$bytes" ]; then pid=$(rank_pid "$out" "$rank"); fi
    [ -n "$pid" ] && break
    sleep 0.05; waited=$((waited + 1))
  done
  [ -n "$pid" ] || fail "rank $rank of the job writing $out was not seen running"
  kill -KILL "$pid"
}

echo "== killed mid-run (the root), then resumed to the same file"
long=(--curves none --slices yaw:x --slice-steps 41 --threads 1)
"$liraco" landscape sim "${long[@]}" --out whole.h5 > /dev/null 2>&1
mpi landscape sim "${long[@]}" --out killed.h5 > killed.log 2>&1 & job=$!
kill_rank_midway killed.h5 0
if wait "$job"; then fail "a job whose root was killed ended with 0"; fi
[ ! -e killed.h5 ] || fail "a killed job left its output"
mpi landscape sim "${long[@]}" --out killed.h5 > resumed.log 2>&1 || { cat killed.log resumed.log; fail "the resumed run"; }
grep -Eq "\(([1-9][0-9]*) resumed\)" resumed.log || { cat resumed.log; fail "nothing was resumed"; }
same whole.h5 killed.h5

echo "== trials killed after the first finished trial (the root), then resumed to the same file"
eight=(--trials 8 --no-profile --no-model-spread --threads 1)  # ~0.5 s each: the kill lands with trials to go
"$liraco" trials sim "${eight[@]}" --out eight.h5 > /dev/null 2>&1
mpi trials sim "${eight[@]}" --out killed-trials.h5 > killed-trials.log 2>&1 & job=$!
kill_rank_midway killed-trials.h5 0 28  # the checkpoint's header is 28 bytes
if wait "$job"; then fail "a trials job whose root was killed ended with 0"; fi
[ ! -e killed-trials.h5 ] || fail "a killed trials job left its output"
mpi trials sim "${eight[@]}" --out killed-trials.h5 > resumed-trials.log 2>&1 || { cat resumed-trials.log; fail "the resumed trials"; }
grep -Eq "trials: [1-9][0-9]* finished trials resumed" resumed-trials.log || { cat resumed-trials.log; fail "no trial was resumed"; }
[ ! -e killed-trials.h5.partial ] || fail "the finished trials left their checkpoint"
same eight.h5 killed-trials.h5

echo "== a worker that dies ends the job"
mpi landscape sim "${long[@]}" --out dies.h5 > dies.log 2>&1 & job=$!
kill_rank_midway dies.h5 1
if wait "$job"; then fail "a job whose worker was killed ended with 0"; fi
[ ! -e dies.h5 ] || fail "a job that lost a rank wrote its output"

echo "== an error every rank meets ends the job with its message (told by the root unless it lags 3 s)"
if mpi landscape no-such-folder --out x.h5 > error.log 2>&1; then fail "a missing dataset under mpirun ended with 0"; fi
grep -Eq "liraco: error: rank [01]: no-such-folder" error.log || { cat error.log; fail "no rank's message"; }
echo "mpi_ranks: all passed"
