#!/usr/bin/env bash
# tract against onnxruntime on the same batch of the same model, in turns (tract, onnxruntime,
# tract, ...), so that the machine's drift falls on both alike: prints each round's time per call
# of each and their ratio, then the median ratio (below 1: tract is faster).
#
#   bash models/train/tract-vs-onnxruntime.sh WORLD ROBOT [BATCH] [ROUNDS]
#   bash models/train/tract-vs-onnxruntime.sh restaurant cook 12 9
#
# COURTESY (default target/release/courtesy) and COURTESY_TRAIN_VENV (default .venv-train, with
# numpy and onnxruntime) name the two; both run one thread, one second per measurement.
set -euo pipefail
cd "$(dirname "$0")/../.."
world=${1:?world (restaurant or home)}
robot=${2:?robot}
batch=${3:-12}
rounds=${4:-9}
cli=${COURTESY:-target/release/courtesy}
python=${COURTESY_TRAIN_VENV:-.venv-train}/bin/python
model=models/$world/$robot.onnx
[ -x "$cli" ] || { echo "tract-vs-onnxruntime: no CLI at $cli (cargo build --release -p courtesy)" >&2; exit 1; }
[ -x "$python" ] || { echo "tract-vs-onnxruntime: no Python environment at ${python%/bin/python} (bash .ci/install.sh)" >&2; exit 1; }
[ -f "$model" ] || { echo "tract-vs-onnxruntime: no model $model" >&2; exit 1; }
ms() { grep -o '[0-9.]* ms per call' | awk '{print $1}'; }
ratios=()
echo "$model, batch $batch, $rounds rounds: tract ms, onnxruntime ms, tract / onnxruntime"
for _ in $(seq "$rounds"); do
  t=$("$cli" model --world "$world" --robot "$robot" "$model" --throughput "$batch" --seconds 1 | ms)
  o=$("$python" models/train/throughput.py "$model" --batch "$batch" --seconds 1 | ms)
  r=$(awk -v t="$t" -v o="$o" 'BEGIN { printf "%.3f", t / o }')
  ratios+=("$r")
  echo "$t $o $r"
done
printf '%s\n' "${ratios[@]}" | sort -n | awk '{ a[NR] = $1 } END { print "median tract / onnxruntime: " a[int((NR + 1) / 2)] }'
