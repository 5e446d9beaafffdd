#!/usr/bin/env bash
# Installs what the build and tests need on a fresh machine of this kind, skipping what is there.
# The recipe is ../shared/toolchain.md: Debian's chromium + chromedriver, wasm-pack, and
# wasm-bindgen-cli at exactly the version Cargo.lock pins (otherwise wasm-pack tries to download).
set -euo pipefail
cd "$(dirname "$0")/.."

rustup target add wasm32-unknown-unknown >/dev/null

if ! command -v chromium >/dev/null || ! command -v chromedriver >/dev/null; then
  echo "install: chromium + chromium-driver (Debian)"
  apt-get update -qq
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq chromium chromium-driver >/dev/null
fi

# wasm-pack and cargo-fuzz only drive cargo and the browser, so they are built without
# optimisation: wasm-pack then builds in 126 s instead of 234 s (measured on this machine).
if ! command -v wasm-pack >/dev/null; then
  echo "install: wasm-pack"
  cargo install wasm-pack --locked --debug --quiet
fi

# The lock file is the single source of truth for the wasm-bindgen version.
want=$(grep -A1 '^name = "wasm-bindgen"$' Cargo.lock | sed -n 's/^version = "\(.*\)"/\1/p' | head -n1)
want=${want:-0.2.130}
have=$(wasm-bindgen --version 2>/dev/null | awk '{print $2}' || true)
if [ "$have" != "$want" ]; then
  echo "install: wasm-bindgen-cli $want (have: ${have:-none})"
  # Not --locked: its lock file names a crate version this registry mirror lacks.
  cargo install wasm-bindgen-cli --version "$want" --force --quiet
fi

# cargo-fuzz, for the fuzzing smoke run (scripts/fuzz.sh); it builds with the stable toolchain.
if ! command -v cargo-fuzz >/dev/null; then
  echo "install: cargo-fuzz"
  cargo install cargo-fuzz --locked --version 0.13.2 --debug --quiet
fi

# The trainer's Python environment (models/train/requirements.txt: torch brings ~3 GB; about
# 90 s from PyPI), for the training smoke run. COURTESY_TRAIN_VENV points at an existing one.
venv=${COURTESY_TRAIN_VENV:-.venv-train}
if ! "$venv/bin/python" -c "import torch, onnx, onnxscript, onnxruntime, safetensors" 2>/dev/null; then
  if ! python3 -c "import ensurepip" 2>/dev/null; then
    echo "install: python3-venv (Debian)"
    apt-get update -qq
    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq python3-venv >/dev/null
  fi
  echo "install: the trainer's Python packages into $venv (models/train/requirements.txt)"
  python3 -m venv "$venv"
  "$venv/bin/pip" install --quiet --disable-pip-version-check -r models/train/requirements.txt
fi

# The real engines the sharding tests run against (tests/engines/): a one-node Slurm cluster
# (Debian's slurm-wlm and munge, started on localhost by the test itself) and Downward Lab
# (PyPI's lab, in its own environment; COURTESY_LAB_VENV points at an existing one).
if ! command -v slurmctld >/dev/null || ! command -v slurmd >/dev/null || ! command -v munged >/dev/null; then
  echo "install: slurm-wlm + munge (Debian)"
  apt-get update -qq
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq slurm-wlm munge >/dev/null
fi
labvenv=${COURTESY_LAB_VENV:-.venv-lab}
if ! "$labvenv/bin/python" -c "import lab" 2>/dev/null; then
  echo "install: Downward Lab (PyPI lab 8.10) into $labvenv"
  python3 -m venv "$labvenv"
  "$labvenv/bin/pip" install --quiet --disable-pip-version-check lab==8.10
fi
