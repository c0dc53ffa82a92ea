#!/usr/bin/env bash
# Installs everything tilelab needs to build, test and run on Debian 12 / Ubuntu 24.04.
# Idempotent; uses sudo when not root.
set -euo pipefail
SUDO=""
[ "$(id -u)" -ne 0 ] && SUDO="sudo"
PKGS=(build-essential cmake ninja-build pkg-config
      libglfw3-dev libglm-dev libimgui-dev libtinygltf-dev libstb-dev libepoxy-dev
      nlohmann-json3-dev libcli11-dev libgtest-dev libbenchmark-dev
      libegl-dev libgl-dev libegl-mesa0 libgl1-mesa-dri mesa-utils xvfb xauth
      clang libclang-rt-dev)
missing=()
for p in "${PKGS[@]}"; do dpkg -s "$p" >/dev/null 2>&1 || missing+=("$p"); done
if [ ${#missing[@]} -gt 0 ]; then
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -q
  $SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
fi
