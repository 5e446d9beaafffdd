#!/usr/bin/env bash
# The Downward Lab experiment of Table II (experiments/lab/table2.py) end to end, on a small
# grid with lab's local environment:
#
#   bash tests/engines/lab.sh path/to/courtesy [path/to/python-with-lab]
#
# (the Python defaults to the repository's .venv-lab/bin/python if there is one, else `python3`;
# it must import `lab`: `python3 -m venv .venv-lab && .venv-lab/bin/pip install lab==8.10`).
# In a fresh `mktemp -d`: rows `cook,server` and `cook`, the learned estimator, 2 sequences
# per row in 2 shards (one sequence each), 2 tasks per robot; every step (build, start,
# parse, fetch, report, summary). Then it checks the fetched `<exp>-eval/properties`: every
# run is there, with coverage 1, error "success", no unexplained errors and the per-policy
# total costs as numbers; per row the shards' `sequences` add up to the 2 asked for. Then it
# merges each row's shard directories with `courtesy bench ... --merge DIR... --out DIR` and
# checks that the merged `restaurant.json`'s mean total cost of each policy times its
# sequences equals lab's sum of the shards' total costs (to 1e-6, relative).
#
# Each command runs under `timeout` (the experiment 20 min, a merge 5 min), and lab limits each
# run to 300 s of CPU (a kernel limit, so it also ends a run that outlives a timed-out
# experiment). It takes about 10 s with a debug build. The last line is the verdict; the exit
# status is 0 only on PASS. The temporary directory is removed on PASS and kept (and named) on
# FAIL.
set -uo pipefail

if [ $# -lt 1 ] || [ $# -gt 2 ]; then
    echo "usage: bash tests/engines/lab.sh path/to/courtesy [path/to/python-with-lab]" >&2
    exit 2
fi
repo=$(cd "$(dirname "$0")/../.." && pwd)
python=${2:-}
if [ -z "$python" ]; then
    python=python3
    [ -x "$repo/.venv-lab/bin/python" ] && python=$repo/.venv-lab/bin/python
fi
# A path made absolute (the experiment runs from the repository's root), not resolved: a
# venv's python is a symlink that must stay the venv's.
case $python in
    */*) python=$(cd "$(dirname "$python")" 2>/dev/null && pwd)/$(basename "$python") ;;
esac
start=$SECONDS
tmp=$(mktemp -d -t courtesy-lab.XXXXXX)

fail() {
    echo "lab.sh: FAIL: $* ($((SECONDS - start)) s; files kept in $tmp)"
    exit 1
}

courtesy=$(realpath -e "$1" 2>/dev/null) || fail "no courtesy binary at $1"
[ -x "$courtesy" ] || fail "$courtesy is not executable"
command -v "$python" >/dev/null || fail "no Python at $python"
"$python" -c 'import lab' 2>/dev/null || fail "$python cannot import lab (pip install lab)"

echo "[lab-test] courtesy: $courtesy"
echo "[lab-test] python:   $python ($("$python" -c 'import lab; print("lab", lab.__version__)'))"
echo "[lab-test] tmp:      $tmp"
help=$(timeout 60 "$courtesy" bench --help) || fail "\`courtesy bench --help\` failed"
for flag in --shard --properties --merge; do
    grep -q -- "$flag" <<<"$help" || fail "\`courtesy bench\` has no $flag"
done

export COURTESY=$courtesy
export COURTESY_LAB_DIR=$tmp/exp
export COURTESY_LAB_ENV=local
export COURTESY_LAB_ROWS="cook,server cook"
export COURTESY_LAB_ESTIMATORS=learned
export COURTESY_LAB_SHARDS=2
export COURTESY_LAB_SEQUENCES=2
export COURTESY_LAB_TASKS_PER_ROBOT=2
export COURTESY_LAB_SEED=0
export COURTESY_LAB_TIME_LIMIT=300
export COURTESY_LAB_MEMORY_LIMIT=4096
unset COURTESY_LAB_BENCH_ARGS

echo "[lab-test] experiment: rows \"$COURTESY_LAB_ROWS\", estimator $COURTESY_LAB_ESTIMATORS," \
    "$COURTESY_LAB_SEQUENCES sequences in $COURTESY_LAB_SHARDS shards," \
    "$COURTESY_LAB_TASKS_PER_ROBOT tasks per robot"
echo "\$ $python experiments/lab/table2.py --all   (log: $tmp/lab.log)"
(cd "$repo" && timeout 1200 "$python" experiments/lab/table2.py --all </dev/null >"$tmp/lab.log" 2>&1)
status=$?
sed -n '/^Table II, sums over shards/,/^Wrote /p' "$tmp/lab.log"
experiment_error=""
if [ $status -ne 0 ]; then
    echo "-- warnings and errors in $tmp/lab.log:"
    grep -v -E '^[0-9-]+ [0-9:,]+ INFO ' "$tmp/lab.log" |
        grep -v -E '^(Table II|estimator|learned|oracle|Wrote)' | tail -n 25
    experiment_error="the experiment exited with $status"
    [ $status -eq 124 ] && experiment_error="the experiment ran out of its 20 minutes"
    [ -f "$tmp/exp-eval/properties" ] || fail "$experiment_error, and fetched nothing"
fi

echo "[lab-test] checks of $tmp/exp-eval/properties and the merged shards"
"$python" - "$courtesy" "$tmp" <<'PY' || fail "see the lines above"
import glob
import json
import math
import os
import subprocess
import sys

courtesy, tmp = sys.argv[1:]
env = os.environ
rows = env["COURTESY_LAB_ROWS"].split()
estimators = env["COURTESY_LAB_ESTIMATORS"].split(",")
shards = int(env["COURTESY_LAB_SHARDS"])
sequences = int(env["COURTESY_LAB_SEQUENCES"])
policies = ["myopic", "selfish", "courteous"]
exp = os.path.join(tmp, "exp")
problems = []
good = set()  # the runs that passed every check


def check(ok, message):
    print(("  ok   " if ok else "  FAIL ") + message)
    if not ok:
        problems.append(message)
    return ok


def require(ok, message):
    """A check that prints only when it fails."""
    return ok or check(ok, message)


def number(value):
    return isinstance(value, int | float) and not isinstance(value, bool) and math.isfinite(value)


def rel(path):
    return os.path.relpath(path, tmp) if path.startswith(tmp) else path


with open(os.path.join(tmp, "exp-eval", "properties")) as f:
    props = json.load(f)

label = {row: row.replace(",", "+") for row in rows}
expected = {
    f"{e}-{label[row]}-shard-{k}-of-{shards}": (e, row, k)
    for e in estimators
    for row in rows
    for k in range(1, shards + 1)
}
missing, extra = sorted(set(expected) - set(props)), sorted(set(props) - set(expected))
check(
    not missing and not extra,
    f"{len(props)} runs fetched, {len(expected)} expected"
    + (f" (missing {missing}, extra {extra})" if missing or extra else ""),
)
found = glob.glob(os.path.join(exp, "runs-*", "*", "shard"))
check(len(found) == len(expected), f"{len(found)} shard directories in exp/runs-*/*/shard")

for run_id, (e, row, k) in sorted(expected.items()):
    run = props.get(run_id)
    if run is None:
        continue
    bad = []
    if run.get("coverage") != 1:
        bad.append(f"coverage {run.get('coverage')!r}")
    if run.get("error") != "success":
        bad.append(f"error {run.get('error')!r}")
    if run.get("unexplained_errors"):
        bad.append(f"unexplained errors {run['unexplained_errors']}")
    for p in policies:
        if not number(run.get(f"{p}_total_cost")):
            bad.append(f"{p}_total_cost {run.get(f'{p}_total_cost')!r}")
    if run.get("shard") != f"{k}/{shards}":
        bad.append(f"shard {run.get('shard')!r}")
    if not isinstance(run.get("sequences"), int):
        bad.append(f"sequences {run.get('sequences')!r}")
    if bad:
        check(False, f"{run_id}: " + "; ".join(bad))
        continue
    good.add(run_id)
    costs = ", ".join(f"{p} {run[p + '_total_cost']:.1f}" for p in policies)
    check(True, f"{run_id}: {run['sequences']} sequences, {costs}")

for e in estimators:
    for row in rows:
        name = f"{e} {label[row]}"
        ids = [i for i, (e2, r2, _) in expected.items() if (e2, r2) == (e, row)]
        runs = [props[i] for i in ids if i in good]
        if len(runs) != shards:
            check(False, f"{name}: {shards - len(runs)} of {shards} shards failed, no merge")
            continue
        total = sum(run["sequences"] for run in runs)
        check(total == sequences, f"{name}: the shards ran {total} sequences, {sequences} asked")

        runs.sort(key=lambda run: run["shard_index"])
        dirs = [os.path.join(exp, run["run_dir"], "shard") for run in runs]
        if not require(all(d in found for d in dirs), f"{name}: shard dirs {[rel(d) for d in dirs]}"):
            continue
        out = os.path.join(tmp, f"merged-{e}-{label[row]}")
        cmd = [courtesy, "bench", "--world", "restaurant", "--robots", row]
        cmd += ["--sequences", str(sequences), "--tasks-per-robot", env["COURTESY_LAB_TASKS_PER_ROBOT"]]
        cmd += ["--seed", env["COURTESY_LAB_SEED"], "--estimator", e, "--merge", *dirs, "--out", out]
        print("  $ " + " ".join(rel(c) for c in cmd))
        try:
            done = subprocess.run(cmd, capture_output=True, text=True, timeout=300)
        except subprocess.TimeoutExpired:
            check(False, f"{name}: the merge ran out of its 5 minutes")
            continue
        if not require(done.returncode == 0, f"{name}: the merge exited with {done.returncode}"):
            print(done.stdout[-2000:], done.stderr[-2000:])
            continue
        path = os.path.join(out, "restaurant.json")
        if not require(os.path.isfile(path), f"{name}: the merge wrote no {rel(path)}"):
            continue
        with open(path) as f:
            configs = json.load(f).get("configs", [])
        config = [c for c in configs if c.get("robots") == row.split(",")]
        if not require(len(config) == 1, f"{name}: {len(config)} rows of {rel(path)} are {row}"):
            continue
        n = config[0].get("sequences")
        check(n == sequences, f"{name}: merged {rel(path)} has {n} sequences, {sequences} asked")
        for p in policies:
            mean = config[0].get("policies", {}).get(p, {}).get("mean_total_cost")
            if not require(number(mean) and isinstance(n, int), f"{name} {p}: mean {mean!r}"):
                continue
            merged, lab = mean * n, sum(run[f"{p}_total_cost"] for run in runs)
            diff = abs(merged - lab) / max(abs(merged), abs(lab), 1e-12)
            check(
                diff <= 1e-6,
                f"{name} {p}: merged mean x sequences {merged:.6f}, lab's sum over shards "
                f"{lab:.6f} (relative difference {diff:.1e})",
            )

if problems:
    print(f"{len(problems)} check(s) failed")
    sys.exit(1)
PY
[ -z "$experiment_error" ] || fail "$experiment_error"

runs=$(( $(wc -w <<<"$COURTESY_LAB_ROWS") * COURTESY_LAB_SHARDS ))
rm -rf "$tmp"
echo "lab.sh: PASS: $runs lab runs fetched, each complete; per row the shards' sequences and" \
    "total costs match the merged report ($((SECONDS - start)) s)"
