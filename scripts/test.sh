#!/usr/bin/env bash
# Builds tilelab and runs the whole test suite (GL tests headless on Mesa llvmpipe).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
BUILD=${BUILD:-build}
cmake -S . -B "$BUILD" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo ${CMAKE_ARGS:-}
cmake --build "$BUILD" -j"$(nproc)"
# llvmpipe: force software GL so tests are deterministic on any machine.
export LIBGL_ALWAYS_SOFTWARE=1 GALLIUM_DRIVER=llvmpipe
ctest --test-dir "$BUILD" --output-on-failure -j"$(nproc)" --timeout 600
