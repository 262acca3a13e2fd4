#!/usr/bin/env bash
# Sets up what is missing, then on the bundled harbor scene:
#  - renders one frame with DBS, one with the typical method and one with
#    the march into out/ (the DBS frame's intermediate targets into
#    out/layers/);
#  - runs the benchmark (frame timings of floor, typical, DBS, DBP) into
#    out/bench/: bench.json, frames.csv, frames.svg/png, figure7.png.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
cargo build --release
bin=target/release/waterline
$bin render --scene assets/scenes/harbor.toml --method dbs --out out/harbor-dbs.png --layers out/layers
$bin render --scene assets/scenes/harbor.toml --method typical --out out/harbor-typical.png
$bin render --scene assets/scenes/harbor.toml --method march --out out/harbor-march.png
$bin bench --scene assets/scenes/harbor.toml --out out/bench
