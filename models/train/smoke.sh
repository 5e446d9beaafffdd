#!/usr/bin/env bash
# The trainer's smoke run, so that it cannot rot: a dozen labelled states of the home and a dozen
# candidate groups (the loss on differences within a group), one epoch, and the exported model checked the way the planner runs it (`courtesy model`: tract loads it,
# checks its metadata, and matches PyTorch's outputs on its parity fixture within 1e-4 + 1e-5 of the value).
#
#   bash models/train/smoke.sh [path/to/courtesy]     (default: target/debug/courtesy)
set -euo pipefail
cd "$(dirname "$0")/../.."
cli=${1:-target/debug/courtesy}
venv=${COURTESY_TRAIN_VENV:-.venv-train}
[ -x "$cli" ] || { echo "smoke: no CLI at $cli (cargo build -p courtesy)" >&2; exit 1; }
[ -x "$venv/bin/python" ] || { echo "smoke: no Python environment at $venv (bash .ci/install.sh)" >&2; exit 1; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
# Seeds 7000-7011, one state each: 7001 and 7011 validate, 7000 and 7010 test, the rest train.
mkdir -p "$tmp/data"
"$cli" datagen --world home --robot kitchen --states 12 --states-per-world 1 --seed 7000 \
  --out "$tmp/data/home-kitchen.safetensors"
"$cli" datagen --world home --robot kitchen --states 12 --states-per-world 1 --seed 7000 \
  --candidate-groups --out "$tmp/data/home-kitchen-groups.safetensors"
"$venv/bin/python" models/train/train.py --world home --robots kitchen --data "$tmp/data" \
  --out "$tmp/models" --epochs 1 --pair-weight 1 --baseline models/home
grep -q '"test_ranking_accuracy"' "$tmp/models/kitchen.json"
"$cli" model --world home --robot kitchen "$tmp/models/kitchen.onnx"
echo "smoke: the trainer made a model that tract runs as PyTorch does"
