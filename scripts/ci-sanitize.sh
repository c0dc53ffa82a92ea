#!/usr/bin/env bash
# CI's robustness stage: the GL-free core suites (binning; scenes, glTF loading and its
# broken-input cases) under AddressSanitizer + UndefinedBehaviorSanitizer, then a short libFuzzer run of
# the glTF loader and the settings JSON (scripts/fuzz.sh). The full suite under the sanitizers,
# GL included: CMAKE_ARGS=-DTILELAB_SANITIZE=ON BUILD=build-asan scripts/test.sh
set -euo pipefail
cd "$(dirname "$0")/.."
cmake -S . -B build-asan -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DTILELAB_SANITIZE=ON -DTILELAB_WINDOWED=OFF \
  -DTILELAB_BENCHMARKS=OFF >/dev/null
cmake --build build-asan -j"$(nproc)" --target binning_tests scene_tests
export ASAN_OPTIONS=abort_on_error=1:halt_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
build-asan/tests/binning/binning_tests --gtest_brief=1
build-asan/tests/scene/scene_tests --gtest_brief=1
scripts/fuzz.sh "${FUZZ_SECONDS:-20}"
