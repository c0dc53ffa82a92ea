#!/usr/bin/env bash
# The GPU measurements of docs/RESULTS.md, in stages that each fit one device call (600 s).
# Usage (repository root on the GPU machine, gpurun/ = tilelab-headless + tilelab-soak +
# bench_binning + the libraries bundle-libs collected + sponza/): scripts/gpu-session.sh STAGE OUT_DIR
#   1: assets/sweeps/gpu-tiling.json (tilers x 16..1M lights x depth bounds), gpu-renderers.json
#      (MSAA, transparency), gpu-clustered.json (atrium + Sponza), the 10,000-frame soak
#   2: thesis-appendix2.json (full grid, landscape + Sponza), scale.json, the CPU binning
#      benchmark on the machine's cores, Sponza x every renderer, gpu-tile-sizes.json
#   3: the tilers, 1M lights (tiled-gpu, clustered, tiled-deferred), clustered slice counts, scale,
#      clustered vs 2D (a re-run after the culling changes of session 3), the CPU binning benchmark
#   4: session 5: the exact rect counts (tiled-gpu, depth bounds off) A/B against the tested counts
#      (TILELAB_RECT_COUNTS=0; since 2156b51 the default arm chooses per frame -- set =1 for "on") in one run, 1k..1M lights, both scenes; 1M atrium lights with
#      tiled-deferred / clustered / tiled-gpu, both ways; tiled-deferred with depth-bounded
#      candidates at 100k / 1M; a 1M tiled-deferred screenshot; the CPU binning benchmark
#   5: the short call of session 5: tiled-deferred at 1M (depth bounds minmax / off), tiled-gpu vs
#      atomic at 100k with the rect counts and without, clustered at 1M
#   6: session 6: 1M atrium lights at radii 0.1-0.3 m (clustered / tiled-gpu / tiled-deferred, depth
#      bounds off / bitmask), tiled-gpu at 100k landscape lights by tile size, the culling split
#      (gpu_tiling_fine_ms) at 16k-1M lights, a 1M clustered
#      screenshot, the CPU binning benchmark (the AVX-512 row sweep on the machine's cores)
#   7: stage 6 without the CPU benchmark (a short call), the screenshot at 1920x1080; both start
#      with session 9's A/B: 1M atrium lights r = 0.5 m, tiled-deferred / tiled-gpu, depth bounds
#      off / minmax (tiled-gpu off: no transparent set, a control), transparent lists by the transparent fragments' range (TILELAB_TRANSPARENT_RANGE=1)
#      or by the max bound only (=0), alternated twice
#   T: the transparent A/B and the 1M radius sweep only (< 220 s)
#   8: the CPU benchmark only (< 150 s): issue 3's cases, thread scaling to 8, band pieces on / off
#   D: session 11: the renderers at 2000 lights with tiled-cpu's GPU-refined depth bounds (< 330 s)
#   E: stage D's first round and the CPU cases (< 170 s)
#   M: session 14 (< 200 s): 1M atrium lights at r = 0.3 / 0.4 / 0.5 m (tiled-deferred, tiled-gpu,
#      clustered; depth bounds off / bitmask), Sponza at 256 / 1024 lights x the renderers (the bar)
#   S: session 16 (< 270 s): the binning tests and the refined-rows / goal benchmarks on the host's
#      CPU, Sponza at 256 / 1024 lights x the renderers (the bar) at HEAD, and tiled-cpu there with
#      each CPU tiler and row refinement on / off (the binning's share of a frame)
#   U: session 17 (< 300 s): the staged uploads (gl::UploadRing): gpurun/gl_tests' upload and
#      tiled-cpu tests on the GPU, then tiled-cpu (both layouts, depth bounds off / bitmask) and
#      CPU-built clustered lists in Sponza at 1024 / 4096 lights, alternated twice between
#      gpurun/tilelab-headless-old (the uploads by glNamedBufferSubData) and this build
#   C: the goals only, for a short call (< 300 s): tiled-gpu / atomic / cpu culling at 1k..1M lights
#      (atrium, depth bounds off), clustered vs tiled-gpu (atrium), the renderers at 2000 lights
#      (atrium, MSAA 1/4, transparency on/off), 1M lights in the atrium, bench_binning, 3k-frame soak
# Every step has its own time cap (SIGINT: a sweep keeps the rows done), so a slow step cannot
# take the others' results with it.
set -u
STAGE="$1"; OUT="$2"; mkdir -p "$OUT"
export LD_LIBRARY_PATH="$PWD/gpurun${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}" TILELAB_SHADER_DIR="$PWD/shaders"
BIN=gpurun/tilelab-headless
SPONZA=gpurun/sponza/Sponza.gltf
{ nvidia-smi --query-gpu=name,driver_version --format=csv,noheader; nproc; lscpu | grep -i "model name"; grep -o -m1 -w 'avx512f' /proc/cpuinfo; } > "$OUT/gpu.txt" 2>&1
# TAR_TO=FILE: after every step, pack OUT_DIR into FILE (a device call killed by its limit still
# returns what was packed).
pack() { [ -n "${TAR_TO:-}" ] && tar czf "$TAR_TO.tmp" -C "$(dirname "$OUT")" "$(basename "$OUT")" && mv "$TAR_TO.tmp" "$TAR_TO"; true; }
sweep() {   # sweep CAP_S NAME FILE [extra args]
  local cap="$1" name="$2" file="$3"; shift 3
  local t0=$SECONDS
  timeout -s INT -k 10 "$cap" $BIN --headless --sweep "$file" --out "$OUT/$name.csv" "$@" 2>>"$OUT/stderr.txt"
  echo "$name: rc=$? $((SECONDS - t0)) s" >> "$OUT/log.txt"
  pack
}
bench_binning() {   # bench_binning CAP_S: issue 3's goal cases on this machine's cores, thread scaling
  timeout "$1" gpurun/bench_binning --benchmark_filter='((thesis|fast)/sphere/drop/S16/L(2000|100000)(/T.*)?/real|goal/|paced/)' \
    --benchmark_min_time=0.2 --benchmark_repetitions=3 --benchmark_report_aggregates_only=true \
    --benchmark_out="$OUT/bench_binning.json" --benchmark_out_format=json > "$OUT/bench_binning.txt" 2>&1
  echo "bench_binning: rc=$?" >> "$OUT/log.txt"
  pack
}
renderers2000() {   # renderers2000 ROUND: stages D / E, the renderers at 2000 lights with every depth-bounds mode
  sweep 120 "r2000-round$1" assets/sweeps/gpu-renderers.json --sweep-axis scene=atrium,landscape --sweep-axis lights=2000 \
    --sweep-axis renderer=deferred,tiled-cpu,tiled-gpu,clustered,tiled-deferred --sweep-axis depth_bounds=off,minmax,bitmask
}
bench_goal() {   # stages D / E: issue 3's goal cases on this machine's cores, briefly
  timeout 30 gpurun/bench_binning --benchmark_filter='goal/|(landscape|courtyard)/(thesis|fast)/sphere/drop/S16/L2000(/T1)?/real' \
    --benchmark_min_time=0.2 > "$OUT/bench_binning.txt" 2>&1; echo "bench_binning: rc=$?" >> "$OUT/log.txt"; pack
}
transparent_ab() {   # transparent_ab CAP_S: session 9's transparent lists by their own range, on / off, alternated
  local t0=$SECONDS
  for r in 1 2; do
    for on in 1 0; do
      TILELAB_TRANSPARENT_RANGE=$on timeout -s INT -k 5 $(( $1 / 4 )) $BIN --headless --sweep assets/sweeps/gpu-tiling.json \
        --sweep-axis scene=atrium --sweep-axis lights=1000000 --sweep-axis light_radius=0.5 \
        --sweep-axis renderer=tiled-deferred,tiled-gpu --sweep-axis depth_bounds=off,minmax \
        --out "$OUT/transparent-range$on-round$r.csv" 2>>"$OUT/stderr.txt"
      echo "transparent range=$on round $r: rc=$?" >> "$OUT/log.txt"
    done
  done
  echo "transparent_ab: $((SECONDS - t0)) s" >> "$OUT/log.txt"
  pack
}
bench_split() {   # bench_split CAP_S: session 8's row pieces of heavy bands on and off, alternated 3 times
  local t0=$SECONDS
  for r in 1 2 3; do
    for split in 1 0; do
      TILELAB_CPU_SPLIT_BANDS=$split timeout $(( $1 / 6 )) gpurun/bench_binning \
        --benchmark_filter='fast/sphere/drop/S16/L(2000|100000)(/T[0-9]+)?/real' --benchmark_min_time=0.1 \
        2>&1 | sed "s/^/split=$split round=$r /" >> "$OUT/bench_split.txt"
    done
  done
  echo "bench_split: $((SECONDS - t0)) s" >> "$OUT/log.txt"
  pack
}
case "$STAGE" in
  1)   # issues 4, 5, 8
    sweep 230 tiling assets/sweeps/gpu-tiling.json
    sweep 150 renderers assets/sweeps/gpu-renderers.json
    sweep 90 clustered assets/sweeps/gpu-clustered.json --sweep-axis scene=atrium,$SPONZA
    timeout 100 gpurun/tilelab-soak 10000 7 > "$OUT/soak.txt" 2>&1; echo "soak: rc=$?" >> "$OUT/log.txt"; pack
    ;;
  2)   # issue 7, issue 3's 16-core benchmark, Sponza x every renderer
    sweep 200 thesis assets/sweeps/thesis-appendix2.json --sweep-axis scene=landscape,$SPONZA
    sweep 70 scale assets/sweeps/scale.json
    bench_binning 70
    t0=$SECONDS
    RENDERERS="forward tiled-cpu tiled-gpu tiled-gpu-atomic deferred tiled-deferred clustered" LIGHTS="256 1024 4096" \
      SCENES=sponza LAYOUTS=compact timeout 150 scripts/gpu-bench.sh gpurun "$OUT/sponza" $SPONZA 20
    echo "sponza bench: rc=$? $((SECONDS - t0)) s" >> "$OUT/log.txt"; pack
    sweep 40 tile-sizes assets/sweeps/gpu-tile-sizes.json
    ;;
  3)   # after the session-3 culling changes: 1M lights with every renderer that takes them, the
       # tilers again, clustered slice counts, clustered vs 2D, scale
    sweep 50 million assets/sweeps/gpu-tiling.json --sweep-axis scene=atrium --sweep-axis lights=1000000 \
      --sweep-axis renderer=tiled-deferred,tiled-gpu,clustered --sweep-axis depth_bounds=off,bitmask \
      --sweep-axis tile_size=16,32 --sweep-axis light_radius=0.5
    sweep 60 tiling assets/sweeps/gpu-tiling.json --sweep-axis renderer=tiled-gpu,tiled-gpu-atomic
    sweep 40 slices assets/sweeps/gpu-clustered.json --sweep-axis renderer=clustered --sweep-axis cluster_slices=16,24,32,48,64 --sweep-axis cluster_near=0,2,4 \
      --sweep-axis lights=1024,4096,16384 --sweep-axis depth_bounds=off --sweep-axis scene=atrium,$SPONZA
    sweep 40 clustered assets/sweeps/gpu-clustered.json --sweep-axis scene=atrium,$SPONZA
    sweep 40 scale assets/sweeps/scale.json
    bench_binning 40
    ;;
  4)
    sweep 50 million assets/sweeps/gpu-tiling.json --sweep-axis scene=atrium --sweep-axis lights=1000000 \
      --sweep-axis renderer=tiled-deferred,clustered,tiled-gpu --sweep-axis depth_bounds=off --sweep-axis tile_size=16 \
      --sweep-axis light_radius=0.5
    sweep 50 deferred-depth assets/sweeps/gpu-tiling.json --sweep-axis scene=atrium --sweep-axis lights=100000,1000000 \
      --sweep-axis renderer=tiled-deferred --sweep-axis depth_bounds=minmax,bitmask --sweep-axis light_radius=0.5
    TILELAB_RECT_COUNTS=0 sweep 40 million-tested assets/sweeps/gpu-tiling.json --sweep-axis scene=atrium --sweep-axis lights=1000000 \
      --sweep-axis renderer=tiled-deferred,tiled-gpu --sweep-axis depth_bounds=off --sweep-axis tile_size=16 \
      --sweep-axis light_radius=0.5
    sweep 70 tiling assets/sweeps/gpu-tiling.json --sweep-axis renderer=tiled-gpu,tiled-gpu-atomic \
      --sweep-axis lights=1024,4096,16384,100000,1000000 --sweep-axis depth_bounds=off,bitmask
    TILELAB_RECT_COUNTS=0 sweep 40 tiling-tested assets/sweeps/gpu-tiling.json --sweep-axis renderer=tiled-gpu \
      --sweep-axis lights=1024,4096,16384,100000,1000000 --sweep-axis depth_bounds=off
    timeout 30 $BIN --headless --scene atrium --camera bench --renderer tiled-deferred --lights 1000000 --light-radius 0.5 \
      --frames 6 --screenshot "$OUT/tiled-deferred-1m.png" --timings "$OUT/tiled-deferred-1m.csv" 2>>"$OUT/stderr.txt"
    echo "screenshot: rc=$?" >> "$OUT/log.txt"; pack
    bench_binning 30
    ;;
  5)   # session 5's short call (the ones that matter most for issues 4 and 7, < 130 s)
    sweep 45 million assets/sweeps/gpu-tiling.json --sweep-axis scene=atrium --sweep-axis depth_bounds=minmax,off \
      --sweep-axis lights=1000000 --sweep-axis renderer=tiled-deferred --sweep-axis light_radius=0.5
    sweep 30 tiling assets/sweeps/gpu-tiling.json --sweep-axis scene=atrium --sweep-axis depth_bounds=off \
      --sweep-axis lights=100000 --sweep-axis renderer=tiled-gpu,tiled-gpu-atomic
    TILELAB_RECT_COUNTS=0 sweep 20 tiling-tested assets/sweeps/gpu-tiling.json --sweep-axis scene=atrium \
      --sweep-axis depth_bounds=off --sweep-axis lights=100000 --sweep-axis renderer=tiled-gpu
    sweep 25 clustered assets/sweeps/gpu-tiling.json --sweep-axis scene=atrium --sweep-axis depth_bounds=off \
      --sweep-axis lights=1000000 --sweep-axis renderer=clustered --sweep-axis light_radius=0.5
    ;;
  6)
    transparent_ab 100
    sweep 90 radius assets/sweeps/gpu-tiling.json --sweep-axis scene=atrium --sweep-axis lights=1000000 \
      --sweep-axis renderer=clustered,tiled-gpu,tiled-deferred --sweep-axis depth_bounds=off,bitmask \
      --sweep-axis light_radius=0.1,0.2,0.3
    sweep 30 landscape-100k assets/sweeps/gpu-tiling.json --sweep-axis scene=landscape --sweep-axis lights=100000 \
      --sweep-axis renderer=tiled-gpu --sweep-axis depth_bounds=off --sweep-axis tile_size=16,32
    sweep 40 split assets/sweeps/gpu-tiling.json --sweep-axis renderer=tiled-gpu --sweep-axis lights=16384,100000,1000000 \
      --sweep-axis depth_bounds=off,bitmask
    timeout 30 $BIN --headless --scene atrium --camera bench --renderer clustered --lights 1000000 --light-radius 0.2 \
      --frames 6 --screenshot "$OUT/clustered-1m-r0.2.png" --timings "$OUT/clustered-1m-r0.2.csv" 2>>"$OUT/stderr.txt"
    echo "screenshot: rc=$?" >> "$OUT/log.txt"; pack
    bench_binning 90
    bench_split 60
    ;;
  8)   # the CPU binning only (a short call, < 150 s): the goal cases and thread scaling, split on / off
    bench_binning 80
    bench_split 60
    ;;
  7)   # stage 6 without the CPU benchmark, for a short call (< 270 s)
    transparent_ab 100
    sweep 80 radius assets/sweeps/gpu-tiling.json --sweep-axis scene=atrium --sweep-axis lights=1000000 \
      --sweep-axis renderer=clustered,tiled-gpu,tiled-deferred --sweep-axis depth_bounds=off,bitmask \
      --sweep-axis light_radius=0.1,0.2,0.3
    sweep 40 split assets/sweeps/gpu-tiling.json --sweep-axis renderer=tiled-gpu --sweep-axis lights=16384,100000,1000000 \
      --sweep-axis depth_bounds=off,bitmask
    sweep 25 landscape-100k assets/sweeps/gpu-tiling.json --sweep-axis scene=landscape --sweep-axis lights=100000 \
      --sweep-axis renderer=tiled-gpu --sweep-axis depth_bounds=off --sweep-axis tile_size=16,32
    timeout 25 $BIN --headless --scene atrium --camera bench --renderer clustered --lights 1000000 --light-radius 0.2 \
      --width 1920 --height 1080 --frames 6 --screenshot "$OUT/clustered-1m-r0.2.png" --timings "$OUT/clustered-1m-r0.2.csv" 2>>"$OUT/stderr.txt"
    echo "screenshot: rc=$?" >> "$OUT/log.txt"; pack
    ;;
  T)   # session 9's short call (< 220 s): the transparent A/B, then the 1M radius sweep
    transparent_ab 100
    sweep 80 radius assets/sweeps/gpu-tiling.json --sweep-axis scene=atrium --sweep-axis lights=1000000 \
      --sweep-axis renderer=clustered,tiled-gpu,tiled-deferred --sweep-axis depth_bounds=off,bitmask \
      --sweep-axis light_radius=0.1,0.2,0.3
    ;;
  D)   # session 11 (< 330 s): issue 7's 2000-light comparison with tiled-cpu's depth bounds (its CPU
       # lists refined on the GPU) beside tiled-gpu's, both scenes, MSAA 1/4, transparency on/off, in
       # two rounds; between them the atrium at 1k-16k lights (tiled-cpu / tiled-gpu / clustered)
    renderers2000 1
    sweep 45 atrium-lights assets/sweeps/gpu-clustered.json --sweep-axis renderer=tiled-cpu,tiled-gpu,clustered \
      --sweep-axis depth_bounds=off,bitmask --sweep-axis lights=1024,4096,16384 --sweep-axis tile_size=16
    renderers2000 2
    bench_goal
    ;;
  E)   # stage D's first round and the CPU cases only (< 170 s), for a short device budget
    renderers2000 1
    bench_goal
    ;;
  M)
    sweep 110 million-radius assets/sweeps/gpu-tiling.json --sweep-axis scene=atrium --sweep-axis lights=1000000 \
      --sweep-axis renderer=tiled-deferred,tiled-gpu,clustered --sweep-axis depth_bounds=off,bitmask \
      --sweep-axis light_radius=0.3,0.4,0.5
    sweep 80 sponza assets/sweeps/gpu-renderers.json --sweep-axis scene=$SPONZA --sweep-axis lights=256,1024 \
      --sweep-axis renderer=forward,deferred,tiled-cpu,tiled-gpu,tiled-deferred,clustered \
      --sweep-axis depth_bounds=off,bitmask --sweep-axis msaa=1 --sweep-axis transparency=false
    ;;
  S)
    timeout 60 gpurun/binning_tests > "$OUT/binning_tests.txt" 2>&1; echo "binning_tests: rc=$?" >> "$OUT/log.txt"
    timeout 60 gpurun/bench_binning --benchmark_filter='goal/|bin/(landscape|courtyard)/(thesis|fast)/sphere\+rows/drop/S16/L(2000|100000)/(T1/)?real' \
      --benchmark_min_time=0.2 > "$OUT/bench_binning.txt" 2>&1; echo "bench_binning: rc=$?" >> "$OUT/log.txt"; pack
    sweep 80 sponza assets/sweeps/gpu-renderers.json --sweep-axis scene=$SPONZA --sweep-axis lights=256,1024 \
      --sweep-axis renderer=forward,deferred,tiled-cpu,tiled-gpu,tiled-deferred,clustered \
      --sweep-axis depth_bounds=off,bitmask --sweep-axis msaa=1 --sweep-axis transparency=false
    sweep 70 sponza-cpu assets/sweeps/gpu-renderers.json --sweep-axis scene=$SPONZA --sweep-axis lights=256,1024,4096 \
      --sweep-axis renderer=tiled-cpu --sweep-axis cpu_tiler=thesis,fast --sweep-axis row_spans=false,true \
      --sweep-axis depth_bounds=off,bitmask --sweep-axis msaa=1 --sweep-axis transparency=false
    ;;
  U)
    timeout 90 gpurun/gl_tests --gtest_filter='GlUpload*:TiledCpu*:GlContext.Device*' > "$OUT/gl_tests.txt" 2>&1
    echo "gl_tests: rc=$?" >> "$OUT/log.txt"; pack
    for r in 1 2; do
      for b in old new; do
        BIN=gpurun/tilelab-headless; [ $b = old ] && BIN=gpurun/tilelab-headless-old
        sweep 45 "upload-$b-round$r" assets/sweeps/gpu-renderers.json --sweep-axis scene=$SPONZA --sweep-axis lights=1024,4096 \
          --sweep-axis renderer=tiled-cpu --sweep-axis cpu_layout=compact,texture3d --sweep-axis depth_bounds=off,bitmask \
          --sweep-axis msaa=1 --sweep-axis transparency=false
        sweep 25 "upload-clustered-$b-round$r" assets/sweeps/gpu-renderers.json --sweep-axis scene=$SPONZA --sweep-axis lights=1024,4096 \
          --sweep-axis renderer=clustered --sweep-axis cluster_builder=cpu --sweep-axis msaa=1 --sweep-axis transparency=false
      done
    done
    BIN=gpurun/tilelab-headless
    ;;
  C)
    sweep 45 clustered assets/sweeps/gpu-clustered.json --sweep-axis depth_bounds=off,bitmask --sweep-axis lights=1024,4096,16384
    sweep 70 tiling assets/sweeps/gpu-tiling.json --sweep-axis scene=atrium --sweep-axis depth_bounds=off \
      --sweep-axis lights=1024,4096,100000,1000000
    sweep 70 renderers assets/sweeps/gpu-renderers.json --sweep-axis scene=atrium --sweep-axis lights=2000
    sweep 35 million assets/sweeps/gpu-tiling.json --sweep-axis scene=atrium --sweep-axis lights=1000000 \
      --sweep-axis renderer=tiled-gpu,clustered --sweep-axis depth_bounds=off,bitmask --sweep-axis tile_size=16,32 \
      --sweep-axis light_radius=0.5
    timeout 25 gpurun/bench_binning --benchmark_filter='(thesis|fast)/sphere/drop/S16/L(2000|100000)/real' \
      --benchmark_min_time=0.1 > "$OUT/bench_binning.txt" 2>&1; echo "bench_binning: rc=$?" >> "$OUT/log.txt"; pack
    timeout 40 gpurun/tilelab-soak 3000 7 > "$OUT/soak.txt" 2>&1; echo "soak: rc=$?" >> "$OUT/log.txt"; pack
    ;;
esac
echo "stage $STAGE done: $(ls "$OUT" | wc -l) files" >> "$OUT/log.txt"
pack
