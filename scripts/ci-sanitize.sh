#!/usr/bin/env bash
# CI's robustness stage: the whole ctest suite (binning, scenes and glTF errors, the GL suites on
# llvmpipe, the app tests, the CLI / headless / sweep end-to-end scripts) under AddressSanitizer +
# UndefinedBehaviorSanitizer, then a short libFuzzer run of the glTF loader and the settings JSON
# (scripts/fuzz.sh). Any ASan or UBSan report, or a leak in our code, fails the stage.
#
# Time budget (2 cores, no GPU): -O1 -g1 instead of -O2 -g (faster to build, line numbers kept,
# asserts on), no benchmarks and no windowed app (everything ctest runs is built).
#
# Leaks: Mesa is not instrumented and unloads its driver at exit; what the driver's globals
# still pointed at then looks leaked, with a stack LeakSanitizer cannot symbolize. So
#   - the gtest binaries run with leak detection on and check after their last test, while the
#     GL context lives (tests/gl/GlTestEnv.h, LeakCheckAfterLastTest);
#   - the three script tests that run tilelab-headless (a whole process: context torn down
#     before the exit-time check) run with detect_leaks=0; ASan and UBSan errors still fail them.
set -euo pipefail
cd "$(dirname "$0")/.."
JOBS=$(( $(nproc) < 2 ? $(nproc) : 2 ))
cmake -S . -B build-asan -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -g1" "-DCMAKE_C_FLAGS_RELWITHDEBINFO=-O1 -g1" \
  -DTILELAB_SANITIZE=ON -DTILELAB_WINDOWED=OFF -DTILELAB_BENCHMARKS=OFF -DTILELAB_FUZZ=OFF >/dev/null
cmake --build build-asan -j"$JOBS"
export LIBGL_ALWAYS_SOFTWARE=1 GALLIUM_DRIVER=llvmpipe
export ASAN_OPTIONS=abort_on_error=1:halt_on_error=1:detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
SCRIPT_TESTS='^(cli_errors|headless_forward_atrium|sweep_end_to_end)$'
ctest --test-dir build-asan --output-on-failure -j"$JOBS" --timeout 600 -E "$SCRIPT_TESTS"
ASAN_OPTIONS=$ASAN_OPTIONS:detect_leaks=0 ctest --test-dir build-asan --output-on-failure -j"$JOBS" --timeout 600 -R "$SCRIPT_TESTS"
scripts/fuzz.sh "${FUZZ_SECONDS:-20}"
