#!/usr/bin/env bash
# Builds tilelab and starts the lab on its built-in scene (atrium). Extra arguments go
# to tilelab, e.g. scripts/run.sh --scene landscape --lights 4096
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo
cmake --build build -j"$(nproc)" --target tilelab tilelab-headless
exec build/app/tilelab "$@"
