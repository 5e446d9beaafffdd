#!/usr/bin/env bash
# Builds the web app into dist/ and serves it at http://127.0.0.1:8000/ (or --port N).
# On a fresh machine it first installs what is missing (see .ci/install.sh).
set -euo pipefail
cd "$(dirname "$0")/.."

bash .ci/install.sh
cargo xtask serve "$@"
