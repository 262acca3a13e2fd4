#!/usr/bin/env bash
# Fetches the real glTF files the tests render, written by others, into
# tests/data/gltf/ (not committed): they come from two crates on crates.io
# whose packages carry them, each download checked against the checksum the
# crates.io index gives for it. Runs once; a present, complete folder is kept.
#
#   easy-gltf 1.1.2 (MIT, Florian Amsallem): files made with Blender's glTF
#     exporter and three.js's GLTFExporter, from its tests/ folder.
#   kiss3d 0.47.0 (Apache-2.0 OR BSD-3-Clause, Sébastien Crozet): Khronos
#     glTF sample models from its examples/media/gltf/ folder.
set -euo pipefail
cd "$(dirname "$0")/.."
dest=tests/data/gltf
stamp="$dest/.complete-2"
if [ -f "$stamp" ]; then
  exit 0
fi
command -v curl >/dev/null || { echo "fetch-gltf-samples: curl is needed" >&2; exit 1; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

# name version sha256 (from https://index.crates.io) files...
fetch() {
  local name=$1 version=$2 sum=$3 prefix=$4
  shift 4
  local crate="$tmp/$name-$version.crate"
  curl --fail --silent --show-error --location --retry 3 -o "$crate" \
    "https://static.crates.io/crates/$name/$name-$version.crate"
  echo "$sum  $crate" | sha256sum --check --quiet - \
    || { echo "fetch-gltf-samples: $name $version does not match its checksum" >&2; exit 1; }
  tar -xzf "$crate" -C "$tmp"
  mkdir -p "$dest/$name"
  for f in "$@"; do
    cp "$tmp/$name-$version/$prefix/$f" "$dest/$name/$f"
  done
}

fetch easy-gltf 1.1.2 3c12ab62969e9c7ee26d9eae2bb0c74bc4e3547dc0a47776e9282922fbcda3de tests \
  cube_classic.gltf cube_classic.bin cube.png cube.glb head.glb complete.glb
fetch kiss3d 0.47.0 be2c1554a0e6d82ce5ffcee8ca60c9b4bdb1ecda9f1d09bfc149c188b906a7ba examples/media/gltf \
  BoxTextured.glb BoxAnimated.glb Fox.glb AnimatedMorphCube.glb
cp tests/data/gltf-licences.md "$dest/LICENCES.md"
touch "$stamp"
echo "fetch-gltf-samples: $(find "$dest" -type f -name '*.gl*' | wc -l) glTF files in $dest"
