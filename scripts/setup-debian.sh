#!/usr/bin/env bash
# Installs every Debian 12 package lrc needs to build, test, fuzz, cross-build for ARM
# (scripts/cross-arm.sh) and run the demo (node and npm: the Khronos glTF validator
# that scripts/test.sh installs into the build folder for the posed-glTF tests).
# Idempotent: safe to run again; does nothing slow when everything is present.
set -euo pipefail
packages=(
  build-essential cmake ninja-build pkg-config git
  clang libclang-rt-14-dev llvm
  libeigen3-dev libmetis-dev doctest-dev nlohmann-json3-dev libtinyobjloader-dev libtinygltf-dev libstb-dev libcgal-dev
  libglm-dev glslang-tools libvulkan-dev mesa-vulkan-drivers vulkan-validationlayers vulkan-tools
  libglfw3-dev libpng-dev xvfb xauth
  g++-aarch64-linux-gnu g++-arm-linux-gnueabihf qemu-user
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
# node and npm: Debian's, unless a node with npm is already installed (NodeSource's
# nodejs bundles npm and conflicts with Debian's npm package).
command -v npm > /dev/null 2>&1 || missing+=(nodejs npm)
if ((${#missing[@]})); then
  sudo_cmd=""
  [[ $(id -u) -ne 0 ]] && sudo_cmd="sudo"
  export DEBIAN_FRONTEND=noninteractive
  $sudo_cmd apt-get update -qq
  $sudo_cmd apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
