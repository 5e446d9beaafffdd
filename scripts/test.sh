#!/usr/bin/env bash
# Runs every test: native (`cargo test`), in headless Chromium (`wasm-pack test`), the trainer's
# smoke run, the web app end to end in a real Chromium page (`cargo xtask e2e`), and a minute of
# fuzzing per target (`scripts/fuzz.sh`).
# On a fresh machine it first installs what is missing (see .ci/install.sh).
set -euo pipefail
cd "$(dirname "$0")/.."

bash .ci/install.sh

echo "== native tests (cargo test --workspace)"
cargo test --workspace

# The runner gives each test binary 20 s in all by default; the page's tests step the planner on
# the page's thread, which a slow or loaded machine needs longer for.
export WASM_BINDGEN_TEST_TIMEOUT="${WASM_BINDGEN_TEST_TIMEOUT:-300}"
# One build for the three crates' browser tests (planner, core with the learned-model parity
# test, the web app's components): built together, they share one set of features, so tract
# is compiled for wasm once.
echo "== browser tests (wasm-pack test --headless --chrome)"
wasm-pack test --headless --chrome web --package courtesy-planner --package courtesy-core --package courtesy-web

echo "== the trainer's smoke run (models/train/smoke.sh)"
bash models/train/smoke.sh target/debug/courtesy

# The CLI that `cargo test` built answers the page's scenarios (`cargo run` would build it
# again with other features).
echo "== the web app end to end in Chromium (cargo xtask e2e)"
cargo xtask e2e --cli target/debug/courtesy

echo "== fuzzing, 60 s per target (scripts/fuzz.sh)"
FUZZ_SEED=1 bash scripts/fuzz.sh 60
