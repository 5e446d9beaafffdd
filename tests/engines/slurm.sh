#!/usr/bin/env bash
# slurm.sh — real-engine test of sharded benchmarks on Slurm:
#
#     bash tests/engines/slurm.sh path/to/courtesy
#
# Starts a one-node Slurm cluster on localhost in a temporary directory
# (tests/engines/slurm-cluster.sh; needs root, slurm-wlm and munge), runs a small
# benchmark as a 4-task array job of experiments/slurm/bench-array.sbatch (one
# `courtesy bench --shard K/4` per task), merges the shards with
# `courtesy bench --merge`, runs the same setting unsharded, and checks that the
# two reports agree in everything but timings (tests/engines/compare_reports.py).
#
# Fails (non-zero) if the cluster does not start, sbatch fails, any array task
# does not complete with exit code 0, a shard file is missing, the merge fails,
# or the reports differ. Every wait is bounded. The last line is the verdict.
# The temporary directory is removed on success and kept (path printed) on failure.
# Takes about a minute on 2 cores (half of it sbatch --wait polling, see below).
#
# Environment: SLURM_TEST_TIMEOUT  seconds for the array job (default 900)
#              SLURM_CLUSTER_TIMEOUT  seconds for the node to come up (default 60)
set -euo pipefail

here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
repo=$(cd "$here/../.." && pwd)
shards=4
job_timeout=${SLURM_TEST_TIMEOUT:-900}
# Small and fast (each sequence takes about a second). No --threads here: the
# sbatch script sets it from --cpus-per-task, and clap rejects it twice.
setting=(--world restaurant --robots 'cook,server' --sequences 8 --tasks-per-robot 2 --estimator learned)
sequences=8

t0=$SECONDS
log() { echo "[slurm-test +$((SECONDS - t0))s] $*"; }

verdict=""
# Called on every failure path: records the reason for the verdict line.
fail() {
  verdict="FAIL: $*"
  exit 1
}
# Anything else that stops the script under `set -e` names its command.
trap 'verdict="FAIL: unexpected error at line $LINENO: $BASH_COMMAND"' ERR

[[ $# -eq 1 ]] || { echo "usage: bash $0 path/to/courtesy" >&2; exit 2; }
[[ -x $1 && -f $1 ]] || { echo "slurm.sh: '$1' is not an executable file" >&2; exit 2; }
# Absolute: the array tasks run in another working directory.
courtesy=$(cd "$(dirname "$1")" && pwd)/$(basename "$1")

tmp=""
# The long commands run in the background and are waited for: `wait` returns
# at once when a trapped signal arrives, while a foreground `timeout` (in its own
# process group, out of reach of the terminal's Ctrl-C) would be waited out.
bg_pid=""
run_bounded() {
  local limit=$1
  shift
  timeout "$limit" "$@" &
  bg_pid=$!
  local rc=0
  wait "$bg_pid" || rc=$?
  bg_pid=""
  return "$rc"
}
# The script's own stdout/stderr, for the EXIT trap: a signal can arrive while
# a command's output is redirected to a file (sbatch's), and the trap would
# inherit that redirection.
exec 3>&1 4>&2
cleanup() {
  local rc=$?
  trap - ERR
  exec 1>&3 2>&4
  if [[ -n $bg_pid ]]; then kill -TERM "$bg_pid" 2>/dev/null || true; fi
  if [[ -n $tmp ]]; then
    log "stopping the cluster"
    bash "$here/slurm-cluster.sh" stop "$tmp/cluster" 2>&1 || true
    if [[ $rc -eq 0 ]]; then
      rm -rf "$tmp"
    else
      log "kept $tmp for inspection (logs in $tmp/logs, reports in $tmp/out)"
    fi
  fi
  [[ -n $verdict ]] || verdict="FAIL: exit status $rc"
  echo "slurm engine test: $verdict ($((SECONDS - t0)) s)"
}
trap cleanup EXIT
# A signal must still stop the cluster: exit runs the EXIT trap.
trap 'verdict="FAIL: interrupted"; exit 130' INT
trap 'verdict="FAIL: terminated"; exit 143' TERM

for cmd in python3 sbatch scontrol scancel timeout; do
  command -v "$cmd" >/dev/null 2>&1 || fail "missing command '$cmd'"
done
# Fail clearly (not deep inside an array task) on a binary from before sharding.
# (Captured first: with pipefail, `grep -q` closing the pipe early would fail the help itself.)
help=$("$courtesy" bench --help 2>&1 || true)
if ! grep -q -- '--shard' <<<"$help"; then
  fail "$courtesy has no 'bench --shard' (rebuild it)"
fi
# Run inside a Slurm job (CI on a cluster), the outer job's SLURM_* and
# SBATCH_* variables (partition, account, job id, ...) would steer our
# sbatch toward options this cluster does not have.
while IFS= read -r var; do
  unset "$var"
done < <(compgen -e | grep -E '^(SLURM|SBATCH|SQUEUE|SINFO|SCONTROL)_' || true)

tmp=$(mktemp -d -t courtesy-slurm.XXXXXX)
cluster=$tmp/cluster
# One binary for every step: a rebuild in the meantime (cargo replaces the
# file) must not give the shards, the merge and the unsharded run different ones.
mkdir "$tmp/bin"
cp "$courtesy" "$tmp/bin/courtesy"
log "courtesy: $courtesy (copied to $tmp/bin)"
courtesy=$tmp/bin/courtesy
log "setting: ${setting[*]}"
log "working in $tmp"
# Out of the repository: a stray default `--out bench-out` must not land there.
cd "$tmp"

# --- the cluster ---------------------------------------------------------------
log "starting a one-node Slurm cluster"
# munged wants every directory above its socket executable by all; mktemp -d made ours 0700.
chmod a+x "$tmp"
# Its messages (stderr) into our stdout, in order; its stdout is only an `export` line.
{ bash "$here/slurm-cluster.sh" start "$cluster" >/dev/null; } 2>&1 || fail "the Slurm cluster did not start"
export SLURM_CONF=$cluster/slurm.conf

# --- the array job -------------------------------------------------------------
out=$tmp/out
mkdir -p "$tmp/logs" "$out"
# sbatch passes these to the tasks through the environment (--export=ALL);
# not as --export=NAME=value, which would split BENCH_ARGS at its comma.
export COURTESY=$courtesy OUT=$out BENCH_ARGS="${setting[*]}"
unset SHARDS # N is the array's size here
# --cpus-per-task=1: two tasks run at once on a 2-core node, each with 1 thread.
# --time bounds each task inside Slurm; `timeout` bounds the whole wait.
# sbatch --wait polls after 2, 8 and then every 32 s (it only polls faster
# when MinJobAge is under 64 s, and that would let task records be purged
# before we check them), so it returns up to 32 s after the last task ends.
log "sbatch --wait --array=1-$shards experiments/slurm/bench-array.sbatch (at most $job_timeout s)"
sbatch_rc=0
run_bounded "$job_timeout" sbatch --wait --parsable --array="1-$shards" \
  --job-name=courtesy-bench-test --cpus-per-task=1 --mem=1G --time=15 \
  --export=ALL --chdir="$tmp" --output="$tmp/logs/%x-%A_%a.out" \
  "$repo/experiments/slurm/bench-array.sbatch" >"$tmp/sbatch.out" 2>"$tmp/sbatch.err" || sbatch_rc=$?
jobid=$(head -n 1 "$tmp/sbatch.out" | cut -d ';' -f 1)

show_task_logs() {
  local f
  for f in "$tmp"/logs/*.out; do
    [[ -f $f ]] || continue
    echo "----- $f (last 20 lines) -----"
    tail -n 20 "$f"
  done
  if [[ -s $tmp/sbatch.err ]]; then
    echo "----- sbatch stderr -----"
    cat "$tmp/sbatch.err"
  fi
}

if [[ $sbatch_rc -eq 124 ]]; then
  show_task_logs
  if [[ -n $jobid ]]; then timeout 10 scancel "$jobid" || true; fi
  fail "array job ${jobid:-?} did not finish within $job_timeout s"
fi
if ! [[ $jobid =~ ^[0-9]+$ ]]; then
  show_task_logs
  fail "sbatch exited $sbatch_rc without submitting a job"
fi
log "array job $jobid ended; sbatch --wait exited $sbatch_rc"

# sbatch --wait exits with the worst task's status; check each task's record
# too, so that a task Slurm never ran (or ran twice) cannot pass unseen.
# `scontrol -o` prints one `Key=Value ...` line per task, last task first.
field() { grep -o " $1=[^ ]*" <<<" $2" | cut -d= -f2 || true; }
declare -A task_line=()
records=0
while IFS= read -r line; do
  task_line[$(field ArrayTaskId "$line")]=$line
  records=$((records + 1))
done < <(timeout 10 scontrol -o show job "$jobid" || true)
bad=0
for ((k = 1; k <= shards; k++)); do
  line=${task_line[$k]:-}
  state=$(field JobState "$line")
  code=$(field ExitCode "$line")
  log "  task $k: ${state:-no record}, exit code ${code:-?}, run time $(field RunTime "$line")"
  [[ $state == COMPLETED && $code == 0:0 ]] || bad=$((bad + 1))
done
if [[ $sbatch_rc -ne 0 || $bad -ne 0 || $records -ne $shards ]]; then
  show_task_logs
  fail "array job $jobid: $bad of $shards tasks did not complete with exit code 0 ($records task records; sbatch exited $sbatch_rc)"
fi

# Each task must have left its shard's results file; count its sequences.
shard_dirs=()
total=0
for ((k = 1; k <= shards; k++)); do
  dir=$out/shard-$k
  shard_dirs+=("$dir")
  files=("$dir"/*".shard-$k-of-$shards.jsonl")
  [[ -f ${files[0]} ]] || { show_task_logs; fail "task $k wrote no $dir/*.shard-$k-of-$shards.jsonl"; }
  for f in "${files[@]}"; do
    # One header line, then one line per sequence.
    n=$(($(grep -c . "$f" || true) - 1))
    total=$((total + n))
    log "  shard $k/$shards: $n sequences in ${f#"$tmp"/}"
  done
done
[[ $total -eq $sequences ]] || fail "the shards hold $total sequences, not $sequences"

# --- merge, and the unsharded run ----------------------------------------------
log "merging: courtesy bench ... --merge out/shard-{1..$shards} --out out/merged"
run_bounded 300 "$courtesy" bench "${setting[@]}" --merge "${shard_dirs[@]}" --out "$out/merged" \
  >"$tmp/logs/merge.log" 2>&1 || { tail -n 30 "$tmp/logs/merge.log"; fail "the merge failed (log above)"; }
# The merged summary's cost lines, for the record.
grep -E '^ +(myopic|selfish|courteous) +[0-9]' "$tmp/logs/merge.log" | sed 's/^/    /' || true

log "running the same setting unsharded: courtesy bench ... --threads 1 --out out/unsharded"
run_bounded 900 "$courtesy" bench "${setting[@]}" --threads 1 --out "$out/unsharded" \
  >"$tmp/logs/unsharded.log" 2>&1 || { tail -n 30 "$tmp/logs/unsharded.log"; fail "the unsharded run failed (log above)"; }

# --- compare -----------------------------------------------------------------------
log "comparing out/unsharded (A) with out/merged (B), timings ignored"
compare_rc=0
python3 "$here/compare_reports.py" "$out/unsharded" "$out/merged" || compare_rc=$?
[[ $compare_rc -eq 0 ]] || fail "the merged report differs from the unsharded run's (see above)"

verdict="PASS: $shards Slurm array tasks ($sequences sequences) merged into exactly the unsharded run's report"
