#!/usr/bin/env bash
# Builds the libFuzzer targets with clang (ASan + UBSan) and runs each for SECONDS (default 60).
# Crashes are written to build-fuzz/crashes/; each one found becomes a regression test input.
set -euo pipefail
cd "$(dirname "$0")/.."
SECONDS_EACH=${1:-60}
command -v clang++ >/dev/null || { DEBIAN_FRONTEND=noninteractive apt-get install -y -q clang >/dev/null; }
CC=clang CXX=clang++ cmake -S . -B build-fuzz -G Ninja -DTILELAB_FUZZ=ON -DTILELAB_WINDOWED=OFF -DTILELAB_TESTS=ON \
  -DTILELAB_BENCHMARKS=OFF -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
cmake --build build-fuzz --target fuzz_gltf fuzz_settings
mkdir -p build-fuzz/crashes build-fuzz/corpus-gltf build-fuzz/corpus-settings
cp tests/fuzz/corpus/gltf/* build-fuzz/corpus-gltf/
cp tests/fuzz/corpus/settings/* build-fuzz/corpus-settings/
build-fuzz/tests/fuzz/fuzz_gltf -max_total_time="$SECONDS_EACH" -rss_limit_mb=4096 -max_len=65536 \
  -artifact_prefix=build-fuzz/crashes/gltf- build-fuzz/corpus-gltf
build-fuzz/tests/fuzz/fuzz_settings -max_total_time="$SECONDS_EACH" -artifact_prefix=build-fuzz/crashes/settings- \
  build-fuzz/corpus-settings
echo "fuzzing: no crashes in ${SECONDS_EACH}s per target"
