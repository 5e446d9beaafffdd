#!/usr/bin/env bash
# bench-array.sbatch — `courtesy bench`, sharded over a plain Slurm array job (for labs without
# Downward Lab; with it, see experiments/lab/table2.py). Array task K of N runs
#
#     $COURTESY bench $BENCH_ARGS --shard K/N --out $OUT/shard-K --threads $SLURM_CPUS_PER_TASK
#
# (shard K holds the sequences whose seed minus --seed is K-1 modulo N), and one merge afterwards
# writes the report an unsharded run would have written.
#
# Usage (from the directory the logs should go to; OUT on a filesystem every node sees):
#
#     export COURTESY=$PWD/target/release/courtesy       # default: `courtesy` on PATH
#     export OUT=$PWD/bench-table2                       # default: $SLURM_SUBMIT_DIR/bench-array
#     export BENCH_ARGS="--table2 --sequences 200 --estimator learned"
#     sbatch --array=1-20 experiments/slurm/bench-array.sbatch
#     #   ... or with --wait, to block until every task has ended (exit status: the worst task's)
#     #   squeue --me shows progress; each task logs to courtesy-bench-<job>_<task>.out
#     courtesy bench $BENCH_ARGS --merge $OUT/shard-* --out $OUT/merged
#
# The merge runs nothing and takes seconds, so it can run on the login node; it refuses a
# missing, doubled or unfinished shard and names it. A failed or timed-out task resumes where it
# stopped: resubmit just that task, with SHARDS set, since the array's size is then not N:
#
#     SHARDS=20 sbatch --array=7 experiments/slurm/bench-array.sbatch
#
# Environment (sbatch passes the submitting shell's environment by default, --export=ALL):
#   COURTESY    the courtesy binary (an absolute path is safest: the task's PATH is the
#               submitter's, but its working directory is the submission directory)
#   OUT         base directory; task K writes $OUT/shard-K
#   BENCH_ARGS  the setting flags, split at spaces, the same for every task and for the merge;
#               not --shard, --out or --threads, which this script sets
#   SHARDS      N, when the array is not exactly 1-N (default: SLURM_ARRAY_TASK_COUNT)
# Do not pass BENCH_ARGS as `--export=BENCH_ARGS=...`: --export splits its list at commas, so
# "--robots cook,server" would be cut. Export it in the shell instead (or --export=ALL,BENCH_ARGS
# with the name only, which copies the shell's value).
#
# The #SBATCH values below are defaults; options on the sbatch command line override them
# (e.g. --time=2:00:00 --cpus-per-task=8 --partition=...). Size --time for one shard: the
# sequences of the setting divided by N, times a sequence's time at --cpus-per-task threads.
#
#SBATCH --job-name=courtesy-bench
#SBATCH --time=12:00:00
#SBATCH --mem=4G
#SBATCH --cpus-per-task=4
#SBATCH --output=%x-%A_%a.out

set -euo pipefail

die() {
  echo "bench-array: $*" >&2
  exit 2
}

[[ -n ${SLURM_ARRAY_TASK_ID:-} ]] ||
  die "not an array task: submit with sbatch --array=1-N (usage: top of experiments/slurm/bench-array.sbatch)"

courtesy=${COURTESY:-courtesy}
out=${OUT:-${SLURM_SUBMIT_DIR:-$PWD}/bench-array}
k=$SLURM_ARRAY_TASK_ID
if [[ -n ${SHARDS:-} ]]; then
  n=$SHARDS
else
  # SLURM_ARRAY_TASK_COUNT counts the tasks, not the largest index: an array of 0-3, 1-8:2 or a
  # resubmitted single task would give shards that do not fit together. Only 1-N is N shards.
  n=${SLURM_ARRAY_TASK_COUNT:?Slurm did not set SLURM_ARRAY_TASK_COUNT; set SHARDS=N}
  [[ ${SLURM_ARRAY_TASK_MIN:-1} == 1 && ${SLURM_ARRAY_TASK_MAX:-$n} == "$n" ]] ||
    die "array ${SLURM_ARRAY_TASK_MIN:-?}-${SLURM_ARRAY_TASK_MAX:-?} of $n tasks is not 1-$n: submit --array=1-N, or set SHARDS=N"
fi
[[ $k =~ ^[0-9]+$ && $n =~ ^[0-9]+$ ]] || die "shard '$k' of '$n' is not a number"
((k >= 1 && k <= n)) || die "array task $k is not a shard of 1..$n (shards are numbered from 1)"

threads=${SLURM_CPUS_PER_TASK:-1}
command -v "$courtesy" >/dev/null 2>&1 ||
  die "no courtesy binary '$courtesy' (set COURTESY to its absolute path)"

# Split at whitespace on purpose: BENCH_ARGS is a flat list of flags, and an array keeps each
# word one argument. The "+" form expands an empty list to nothing even under `set -u` in the
# bash 4.2 of older cluster distributions.
read -r -a bench_args <<<"${BENCH_ARGS:-}"

mkdir -p "$out"
echo "bench-array: job ${SLURM_ARRAY_JOB_ID:-?} task $k: shard $k/$n on $(hostname) with $threads threads," \
  "started $(date -Is)"
set -x
exec "$courtesy" bench ${bench_args[@]+"${bench_args[@]}"} \
  --shard "$k/$n" --out "$out/shard-$k" --threads "$threads"
