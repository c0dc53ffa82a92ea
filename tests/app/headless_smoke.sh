#!/usr/bin/env bash
# The acceptance commands of the foundation and tiled-cpu issues, at a small size:
# they must succeed without DISPLAY and write a PNG, a CSV with one row per frame and a
# tile dump of the documented format.
set -eu
BIN="$1"; OUT="$2"
rm -rf "$OUT"; mkdir -p "$OUT"; cd "$OUT"
unset DISPLAY || true
"$BIN" --headless --scene atrium --renderer forward --lights 256 --frames 5 --width 320 --height 180 \
       --screenshot a.png --timings t.csv
test -s a.png
test "$(wc -l < t.csv)" -eq 6
head -1 t.csv | grep -q '^frame,renderer,scene,lights,tile_size,tile_depth,msaa,width,height,'
for layout in texture3d compact; do
  "$BIN" --headless --renderer tiled-cpu --cpu-layout $layout --lights 1024 --tile-size 16 --tile-depth 128 --frames 5 \
         --width 320 --height 180 --screenshot t-$layout.png --dump-tiles t-$layout.json --timings t-$layout.csv
  test -s t-$layout.png
  grep -q '"format":"tilelab-tiles/1"' t-$layout.json
  grep -q '"tile_lists"' t-$layout.json
  test "$(wc -l < t-$layout.csv)" -eq 6
done
cmp t-texture3d.json t-compact.json || { echo "the two layouts must bin identically"; exit 1; }
echo "headless smoke ok"
