#!/usr/bin/env bash
# Runs every test: native (`cargo test`), in headless Chromium (`wasm-pack test`), and the web
# app end to end in a real Chromium page (`cargo xtask e2e`).
# On a fresh machine it first installs what is missing (see .ci/install.sh).
set -euo pipefail
cd "$(dirname "$0")/.."

bash .ci/install.sh

echo "== native tests (cargo test --workspace)"
cargo test --workspace

echo "== browser tests (wasm-pack test --headless --chrome)"
for crate in crates/planner crates/core web; do
  wasm-pack test --headless --chrome "$crate"
done

echo "== the web app end to end in Chromium (cargo xtask e2e)"
cargo xtask e2e
