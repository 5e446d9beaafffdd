#!/usr/bin/env bash
# Runs every test: native (`cargo test`), in headless Chromium (`wasm-pack test`), the trainer's
# smoke run, the web app end to end in a real Chromium page (`cargo xtask e2e`), sharded runs on
# a real Slurm cluster and in Downward Lab (`tests/engines/`), and a minute of fuzzing per target
# (`scripts/fuzz.sh`).
# On a fresh machine it first installs what is missing (see .ci/install.sh).
set -euo pipefail
cd "$(dirname "$0")/.."

bash .ci/install.sh

# Each phase's banner, with how long the one before it took (so a slow phase is seen in the log).
phase_start=$SECONDS
phase_name=""
phase() {
  if [ -n "$phase_name" ]; then echo "== ($phase_name: $((SECONDS - phase_start)) s)"; fi
  phase_name=$1
  phase_start=$SECONDS
  echo "== $1"
}
trap 'if [ -n "$phase_name" ]; then echo "== ($phase_name: $((SECONDS - phase_start)) s)"; fi' EXIT

phase "native tests (cargo test --workspace)"
cargo test --workspace

# The runner gives each test binary 20 s in all by default; the page's tests step the planner on
# the page's thread, which a slow or loaded machine needs longer for.
export WASM_BINDGEN_TEST_TIMEOUT="${WASM_BINDGEN_TEST_TIMEOUT:-300}"
# One build for the three crates' browser tests (planner, core with the learned-model parity
# test, the web app's components): built together, they share one set of features, so tract
# is compiled for wasm once.
phase "browser tests (wasm-pack test --headless --chrome)"
wasm-pack test --headless --chrome web --package courtesy-planner --package courtesy-core --package courtesy-web

phase "the trainer's smoke run (models/train/smoke.sh)"
bash models/train/smoke.sh target/debug/courtesy

# The CLI that `cargo test` built answers the page's scenarios (`cargo run` would build it
# again with other features).
phase "the web app end to end in Chromium (cargo xtask e2e)"
cargo xtask e2e --cli target/debug/courtesy
# The load-timing comparison of docs/web.md on the site just built: one fresh load, three steps.
cargo xtask loads dist --rounds 1 --steps 3

# Sharded runs on the engines labs use: a Slurm array job on a one-node cluster started here,
# and a Downward Lab experiment with lab's local environment; each checks the merged report.
phase "the real engines: a Slurm array job and a Downward Lab experiment (tests/engines)"
bash tests/engines/slurm.sh target/debug/courtesy
bash tests/engines/lab.sh target/debug/courtesy "${COURTESY_LAB_VENV:-.venv-lab}/bin/python"

phase "fuzzing, 60 s per target (scripts/fuzz.sh)"
FUZZ_SEED=1 bash scripts/fuzz.sh 60
