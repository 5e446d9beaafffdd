#!/usr/bin/env bash
# Runs every test: native (`cargo test`) and in headless Chromium (`wasm-pack test`).
# On a fresh machine it first installs what is missing (see .ci/install.sh).
set -euo pipefail
cd "$(dirname "$0")/.."

bash .ci/install.sh

echo "== native tests (cargo test --workspace)"
cargo test --workspace

echo "== browser tests (wasm-pack test --headless --chrome)"
for crate in crates/planner crates/core; do
  wasm-pack test --headless --chrome "$crate"
done
