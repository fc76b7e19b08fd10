#!/usr/bin/env bash
# Fetches textured assets that nobody here made and that are not in ../shared, for issue 16's "the same holds
# on textured assets that are not in ../shared" (bench/assets_heldout.tsv lists them):
#   - npm @webxr-input-profiles/assets 1.0.20 (MIT, Amazon): the glTF models of 40 VR controllers and 2 hands,
#     several primitives and materials each, embedded PNG or JPEG textures;
#   - Debian's assimp-testmodels (its copyright file names each model's licence): the textured spider OBJ and
#     the glTF ClearCoatTest and 2CylinderEngine (several materials, some untextured).
# Usage: scripts/fetch-heldout-assets.sh [DIR]   (DIR defaults to ../heldout-assets beside the repository)
# Then: build/release/bench/quality --manifest bench/assets_heldout.tsv --shared DIR --out /tmp/heldout \
#         --methods plain,textured,meshopt-uv --ratios 0.1
# Nothing is copied into the repository; an entry whose file is absent is skipped by bench/quality.
set -euo pipefail
repo="$(cd "$(dirname "$0")/.." && pwd)"
dir="${1:-$repo/../heldout-assets}"
mkdir -p "$dir"
dir="$(cd "$dir" && pwd)"
pkg=webxr-input-profiles-assets-1.0.20.tgz
if [ ! -d "$dir/webxr/package/dist/profiles" ]; then
  command -v npm >/dev/null || { echo "fetch-heldout-assets: npm is needed for @webxr-input-profiles/assets" >&2; exit 1; }
  mkdir -p "$dir/webxr"
  (cd "$dir/webxr" && npm pack --silent @webxr-input-profiles/assets@1.0.20 >/dev/null && tar xzf "$pkg" && rm -f "$pkg")
fi
if [ ! -d /usr/share/assimp/models ]; then
  SUDO=""
  if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends assimp-testmodels >/dev/null
fi
ln -sfn /usr/share/assimp/models "$dir/assimp"
echo "fetch-heldout-assets: $(find -L "$dir" -name '*.glb' -o -name '*.gltf' -o -name '*.obj' | wc -l) model files in $dir"
