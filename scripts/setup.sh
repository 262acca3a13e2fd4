#!/usr/bin/env bash
# Installs what waterline needs on Debian 12 (bookworm) and is missing:
# the Vulkan loader and headers, Mesa's lavapipe (a CPU Vulkan driver), the
# Khronos validation layer, the shaderc/glslang/SPIRV-Tools libraries that
# build.rs links against, the X11 libraries the window loads and Xvfb for
# its tests. Safe to run again: it installs only what is absent.
set -euo pipefail

packages=(
  libvulkan-dev          # Vulkan loader (libvulkan.so) and headers
  mesa-vulkan-drivers    # lavapipe, the CPU Vulkan driver
  vulkan-validationlayers
  libshaderc-dev         # shaderc, linked statically by build.rs
  glslang-dev
  spirv-tools
  pkg-config
  fonts-dejavu-core      # text in the benchmark's PNG plots
  libx11-6               # the X11 libraries winit loads for `waterline view`
  libx11-xcb1
  libxcursor1
  libxrandr2
  libxi6
  libxkbcommon-x11-0
  xvfb                   # an X server without a screen, for the window's tests (xvfb-run)
  xauth                  # which xvfb-run uses
  curl                   # fetches the glTF test files (scripts/fetch-gltf-samples.sh)
  ca-certificates
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -gt 0 ]; then
  if [ "$(id -u)" -ne 0 ]; then
    echo "setup: missing packages ${missing[*]}; run this script as root (or with sudo)" >&2
    exit 1
  fi
  echo "setup: installing ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -q
  apt-get install -y -q --no-install-recommends "${missing[@]}"
fi

if ! command -v cargo >/dev/null 2>&1; then
  echo "setup: cargo not found; install a Rust toolchain (https://rustup.rs) first" >&2
  exit 1
fi
echo "setup: system packages present"
bash scripts/fetch-gltf-samples.sh
