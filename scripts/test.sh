#!/usr/bin/env bash
# Sets up what is missing and runs every test (on lavapipe, with the Khronos
# validation layer and synchronization validation on).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
export WATERLINE_VALIDATE=1
cargo test --no-fail-fast "$@"
