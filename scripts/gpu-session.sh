#!/usr/bin/env bash
# The GPU measurements of docs/RESULTS.md, in stages that each fit one device call.
# Usage (repository root on the GPU machine, gpurun/ = tilelab-headless + tilelab-soak + the
# libraries bundle-libs collected + sponza/): scripts/gpu-session.sh STAGE OUT_DIR
#   1: Sponza, every renderer, 256/1024/4096 lights (gpu-bench.sh) + tile-size sweep + 10k-frame soak
#   2: assets/sweeps/gpu-tiling.json (tilers x 16..1M lights x depth bounds, atrium + landscape)
#   3: assets/sweeps/gpu-renderers.json (MSAA, transparency) + assets/sweeps/scale.json
set -u
STAGE="$1"; OUT="$2"; mkdir -p "$OUT"
export LD_LIBRARY_PATH="$PWD/gpurun${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}" TILELAB_SHADER_DIR="$PWD/shaders"
BIN=gpurun/tilelab-headless
nvidia-smi --query-gpu=name,driver_version --format=csv,noheader > "$OUT/gpu.txt" 2>&1 || true
case "$STAGE" in
  1)
    RENDERERS="forward tiled-cpu tiled-gpu tiled-gpu-atomic deferred tiled-deferred" LIGHTS="256 1024 4096" SCENES=sponza \
      scripts/gpu-bench.sh gpurun "$OUT/sponza" gpurun/sponza/Sponza.gltf 30
    $BIN --headless --sweep assets/sweeps/gpu-tile-sizes.json --out "$OUT/tile-sizes.csv" 2>>"$OUT/stderr.txt"
    timeout 200 gpurun/tilelab-soak 10000 7 > "$OUT/soak.txt" 2>&1; echo "rc=$?" >> "$OUT/soak.txt"
    ;;
  2) $BIN --headless --sweep assets/sweeps/gpu-tiling.json --out "$OUT/tiling.csv" 2>>"$OUT/stderr.txt" ;;
  3)
    $BIN --headless --sweep assets/sweeps/gpu-renderers.json --out "$OUT/renderers.csv" 2>>"$OUT/stderr.txt"
    $BIN --headless --sweep assets/sweeps/scale.json --out "$OUT/scale.csv" 2>>"$OUT/stderr.txt"
    ;;
esac
echo "stage $STAGE done: $(ls "$OUT" | wc -l) files"
