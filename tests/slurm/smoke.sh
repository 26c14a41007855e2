#!/usr/bin/env bash
# Smoke test of scripts/slurm-local.sh: start a private single-node Slurm,
# run an sbatch array of 3 tasks, wait for it, check each task's state, exit
# code and output, stop. Exits non-zero on any failure; the trap stops Slurm
# and removes the state folder even then (logs are printed first on failure).
# Needs root (or sudo). Takes about 15 s here (stop alone ~6 s), at most ~50 s.
#
# Runs in its own state folder and on its own ports, so a developer's
# scripts/slurm-local.sh instance (default folder, port 6817) is not touched.
set -euo pipefail

ROOT=$(cd "$(dirname "$0")/../.." && pwd)
SL=$ROOT/scripts/slurm-local.sh
export GOALBENCH_SLURM_DIR
GOALBENCH_SLURM_DIR=$(mktemp -d /tmp/gb-slurm-smoke.XXXXXX)
export GOALBENCH_SLURM_PORT=$((17000 + 2 * ($$ % 500)))
OUT=$GOALBENCH_SLURM_DIR/out
WAIT=30

fail() { echo "smoke: FAIL: $*" >&2; exit 1; }

cleanup() {
  local rc=$?
  if ((rc != 0)); then
    for f in "$GOALBENCH_SLURM_DIR"/log/*.log; do
      [[ -s $f ]] && { echo "---- last lines of $f" >&2; tail -n 10 "$f" >&2; }
    done
  fi
  "$SL" stop || { echo "smoke: FAIL: slurm-local.sh stop failed" >&2; rc=1; }
  rm -rf "$GOALBENCH_SLURM_DIR"
  exit "$rc"
}
trap cleanup EXIT

env_line=$("$SL" start) || fail "slurm-local.sh start failed"
[[ $env_line == "export SLURM_CONF="* ]] || fail "start printed '$env_line', not an export line"
eval "$env_line"
[[ -f $SLURM_CONF ]] || fail "SLURM_CONF=$SLURM_CONF does not exist"

mkdir -p "$OUT"
# Single quotes on purpose: the task expands $SLURM_ARRAY_TASK_ID.
# shellcheck disable=SC2016
job=$(sbatch --parsable --array=0-2 --output="$OUT/task-%A_%a.out" \
  --wrap 'echo $SLURM_ARRAY_TASK_ID; sleep 2') || fail "sbatch --array=0-2 failed"
job=${job%%;*}
[[ $job =~ ^[0-9]+$ ]] || fail "sbatch printed job id '$job'"
echo "smoke: submitted array job $job"

t0=$SECONDS
while [[ -n $(squeue -h -j "$job" -t PENDING,RUNNING,CONFIGURING,COMPLETING -o %i 2>/dev/null) ]]; do
  ((SECONDS - t0 < WAIT)) || fail "array job $job not finished after ${WAIT}s: $(squeue -h -j "$job" -o '%i %T %r' | tr '\n' ' ')"
  sleep 0.5
done
echo "smoke: array job $job finished after $((SECONDS - t0))s"

for i in 0 1 2; do
  info=$(scontrol -o show job "${job}_$i") || fail "scontrol show job ${job}_$i failed"
  state=$(grep -o 'JobState=[A-Z_]*' <<<"$info")
  code=$(grep -o ' ExitCode=[0-9:]*' <<<"$info")
  [[ $state == JobState=COMPLETED && $code == " ExitCode=0:0" ]] ||
    fail "task ${job}_$i: $state$code (want COMPLETED, 0:0)"
  f=$OUT/task-${job}_$i.out
  [[ -f $f ]] || fail "task ${job}_$i wrote no output file $f"
  [[ $(<"$f") == "$i" ]] || fail "task ${job}_$i output is '$(<"$f")', want '$i'"
  grep -q "JobId=[0-9]* .*JobState=COMPLETED .*ArrayJobId=$job ArrayTaskId=$i " "$GOALBENCH_SLURM_DIR/jobcomp.txt" ||
    fail "no COMPLETED line for ${job}_$i in jobcomp.txt"
done
echo "smoke: OK (3 tasks COMPLETED, exit 0:0, outputs 0 1 2)"
