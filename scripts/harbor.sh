#!/usr/bin/env bash
# Sets up what is missing, then renders the bundled harbor scene with DBS and
# with the typical method into out/, with the intermediate targets of the DBS
# frame in out/layers/ and the two side by side in out/harbor-figure7.png.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
cargo build --release
bin=target/release/waterline
$bin render --scene assets/scenes/harbor.toml --method dbs --out out/harbor-dbs.png --layers out/layers
$bin render --scene assets/scenes/harbor.toml --method typical --out out/harbor-typical.png
