#!/usr/bin/env bash
# The prepared run for a machine with an NVIDIA GPU (run it first whenever
# one is available). It builds, prints the device and its clocks (read
# only: nothing is set), then runs the benchmark on harbor twice, on the
# NVIDIA driver and on lavapipe, into out/gpu-bench/{nvidia,lavapipe}/.
#
# Frames are submitted back to back (the renderer keeps two in flight, with
# no fence wait per frame), so that the clocks stay up, and the water pass
# is drawn WATER_REPEATS times per frame, so that its time resolves
# microseconds on a fast GPU (the water column is per draw; the frame
# times and ratios are of frames with that many water draws, so they are
# not comparable with the lavapipe run's, which draws the water once).
#
# A data-centre GPU (H100, A100, L40...) has few graphics units beside its
# compute: its figures are labelled as such and are not a gaming GPU's.
# Under 8 minutes: FRAMES and WARMUP below are sized for that.
#
# On a machine without network, build here and pass the binary:
#   BIN=target/release/waterline bash scripts/gpu-bench.sh
# (it then installs nothing and builds nothing).
set -euo pipefail
cd "$(dirname "$0")/.."
FRAMES=${FRAMES:-200}
WARMUP=${WARMUP:-20}
WATER_REPEATS=${WATER_REPEATS:-16}
LAVAPIPE_FRAMES=${LAVAPIPE_FRAMES:-30}
out=out/gpu-bench
mkdir -p "$out"

if [ -n "${BIN:-}" ]; then
  bin=$BIN
else
  bash scripts/setup.sh
  cargo build --release
  bin=target/release/waterline
fi

echo "== device"
if command -v nvidia-smi >/dev/null 2>&1; then
  nvidia-smi --query-gpu=name,driver_version,clocks.gr,clocks.max.gr,clocks.mem,clocks.max.mem,power.draw,pstate \
    --format=csv | tee "$out/clocks.csv"
  name=$(nvidia-smi --query-gpu=name --format=csv,noheader | head -1)
  case "$name" in
    *H100*|*H200*|*A100*|*" A30"*|*" A10"*|*L40*|*" L4"|*" L4 "*|*V100*|*" T4"|*" T4 "*|*B100*|*B200*|*GH200*)
      echo "note: $name is a data-centre GPU: few graphics units; these are not a gaming GPU's figures" \
        | tee "$out/LABEL" ;;
  esac
else
  echo "no nvidia-smi: no NVIDIA GPU here (the lavapipe run still goes ahead)"
fi
$bin info | tee "$out/info.txt"

# Every Vulkan device the loader sees; the NVIDIA one by name.
if $bin info --device nvidia >/dev/null 2>&1; then
  echo "== bench on the NVIDIA driver"
  # A failed or slow NVIDIA run is reported, and the lavapipe run still goes.
  if timeout 300 $bin bench --scene assets/scenes/harbor.toml --methods typical,dbs,dbp,march \
    --frames "$FRAMES" --warmup "$WARMUP" --water-repeats "$WATER_REPEATS" --device nvidia \
    --out "$out/nvidia" | tee "$out/nvidia.txt"; then
    if [ -f "$out/LABEL" ]; then cp "$out/LABEL" "$out/nvidia/LABEL"; fi
  else
    echo "the NVIDIA run failed or ran past 300 s (see above)" | tee -a "$out/nvidia.txt"
  fi
else
  echo "no NVIDIA Vulkan device: skipping that run"
fi

echo "== bench on lavapipe"
timeout 300 $bin bench --scene assets/scenes/harbor.toml --methods typical,dbs,dbp,march \
  --frames "$LAVAPIPE_FRAMES" --warmup 5 --device llvmpipe --out "$out/lavapipe" | tee "$out/lavapipe.txt"
echo "wrote $out/"
