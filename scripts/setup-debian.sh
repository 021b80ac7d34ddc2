#!/usr/bin/env bash
# Installs the Debian 12 packages lrc needs, in two sets:
#   scripts/setup-debian.sh            what scripts/main-job.sh builds and runs: the
#                                      libraries, the tools, the demo (Vulkan, GLFW,
#                                      glslang, mesa's lavapipe) and its baked samples;
#   scripts/setup-debian.sh --tests    that, and what scripts/test.sh adds (test.sh runs
#                                      it itself): doctest, clang (with clang-format and
#                                      clang-tidy for scripts/lint.sh) and its sanitizer
#                                      runtimes, CGAL (lrc-bench-arap), the validation
#                                      layers and Xvfb for the demo tests, the ARM cross
#                                      compilers and qemu-user (scripts/cross-arm.sh) and
#                                      node with npm (the Khronos glTF validator that test.sh
#                                      installs into the build folder), assimp's test models
#                                      (tests/corpus/assimp_corpus.sh).
# Idempotent: safe to run again; does nothing slow when everything is present.
set -euo pipefail
packages=(
  build-essential cmake ninja-build pkg-config git
  libeigen3-dev libmetis-dev nlohmann-json3-dev libtinyobjloader-dev libtinygltf-dev libstb-dev
  libglm-dev glslang-tools libvulkan-dev mesa-vulkan-drivers libglfw3-dev libpng-dev
)
tests=0
case "${1:-}" in
  "") ;;
  --tests) tests=1 ;;
  *) echo "usage: scripts/setup-debian.sh [--tests]" >&2; exit 2 ;;
esac
if ((tests)); then
  packages+=(
    doctest-dev clang clang-format clang-tidy libclang-rt-14-dev llvm libcgal-dev
    vulkan-validationlayers vulkan-tools xvfb xauth
    g++-aarch64-linux-gnu g++-arm-linux-gnueabihf qemu-user
    assimp-testmodels
  )
fi
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
# node and npm: Debian's, unless a node with npm is already installed (NodeSource's
# nodejs bundles npm and conflicts with Debian's npm package).
((tests)) && ! command -v npm > /dev/null 2>&1 && missing+=(nodejs npm)
if ((${#missing[@]})); then
  sudo_cmd=""
  [[ $(id -u) -ne 0 ]] && sudo_cmd="sudo"
  export DEBIAN_FRONTEND=noninteractive
  $sudo_cmd apt-get update -qq
  $sudo_cmd apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
