#!/usr/bin/env bash
# GPU benchmark driver for a lent NVIDIA machine (headless EGL, no X, no GLFW).
# Usage: scripts/gpu-bench.sh BIN_DIR OUT_DIR [SPONZA_GLTF] [FRAMES]
# Runs every renderer over scenes x light counts at 1920x1080 and writes one CSV per run
# (per-frame GPU timer-query times) plus the GPU/driver line. docs/RESULTS.md is made
# from these CSVs with scripts/summarize-bench.py.
set -u
BIN="$1/tilelab-headless"; OUT="$2"; SPONZA="${3:-}"; FRAMES="${4:-60}"
export TILELAB_SHADER_DIR="$(cd "$(dirname "$0")/.." && pwd)/shaders"
mkdir -p "$OUT"
nvidia-smi --query-gpu=name,driver_version --format=csv,noheader > "$OUT/gpu.txt" 2>/dev/null || true
RENDERERS="${RENDERERS:-forward tiled-cpu tiled-gpu tiled-gpu-atomic}"
LIGHTS="${LIGHTS:-256 1024 4096}"
SCENES="${SCENES:-atrium sponza landscape}"
for scene in $SCENES; do
  sarg="$scene"; extra=""
  if [ "$scene" = sponza ]; then [ -n "$SPONZA" ] || continue; sarg="$SPONZA"; extra="--light-radius 2.4"; fi
  for r in $RENDERERS; do
    for n in $LIGHTS; do
      layouts=compact; [ "$r" = tiled-cpu ] && layouts="${LAYOUTS:-compact texture3d}"
      for layout in $layouts; do
        tag="$scene-$r-$layout-$n"
        "$BIN" --headless --scene "$sarg" $extra --renderer "$r" --cpu-layout "$layout" --lights "$n" \
               --width 1920 --height 1080 --tile-size ${TILE:-16} --tile-depth ${DEPTH:-256} --frames "$FRAMES" \
               --timings "$OUT/$tag.csv" ${EXTRA_ARGS:-} 2>>"$OUT/stderr.txt" || echo "FAILED $tag" >> "$OUT/stderr.txt"
      done
    done
  done
done
"$BIN" --headless --scene "${SPONZA:-atrium}" --lights 1024 --light-radius 2.4 --width 1920 --height 1080 --frames 3 \
       --renderer tiled-cpu --screenshot "$OUT/sponza-tiled-cpu.png" 2>>"$OUT/stderr.txt" || true
