#!/usr/bin/env bash
# Sweeps end to end on llvmpipe: assets/sweeps/ci-small.json writes one CSV row per grid
# point (+ results.json), invalid sweep files exit 2 naming the key or value before
# anything renders, Ctrl-C keeps the rows done, --autotune prints its table and winner,
# and scripts/report.py turns the CSV into .md and .svg files.
# Usage: sweep_test.sh TILELAB_HEADLESS SOURCE_DIR WORK_DIR
set -u
BIN="$1"; SRC="$2"; OUT="$3"
fail=0
rm -rf "$OUT"; mkdir -p "$OUT"
cd "$SRC"   # sweep files name scenes relative to the repository root
unset DISPLAY || true
ok() { echo "ok: $*"; }
bad() { echo "FAIL: $*"; fail=1; }

# 1. The CI grid: 2 renderers x 2 light counts x 2 tile sizes = 8 rows.
if "$BIN" --headless --sweep assets/sweeps/ci-small.json --out "$OUT/results.csv" 2>"$OUT/err.txt"; then
  ok "ci-small sweep exit 0"
else
  bad "ci-small sweep exited $?: $(cat "$OUT/err.txt")"
fi
rows=$(($(wc -l < "$OUT/results.csv") - 1))
[ "$rows" -eq 8 ] && ok "8 rows" || bad "expected 8 rows, got $rows"
head -1 "$OUT/results.csv" | grep -q '^renderer,lights,tile_size,scene,' && ok "axis columns first" || bad "header: $(head -1 "$OUT/results.csv")"
for col in tile_depth cpu_layout warmup_frames gpu_frame_ms_median gpu_frame_ms_p95 depth_prepass_ms_median shading_ms_p95 \
           gpu_tiling_ms_median cpu_tiling_ms_median upload_ms_median cpu_frame_ms_p95 fps visible_lights max_tile_lights \
           mean_tile_lights saturated_tiles dropped_refs error_mean error_max error_pixels gpu driver build; do
  head -1 "$OUT/results.csv" | tr ',' '\n' | grep -qx "$col" || bad "column $col missing"
done
[ -s "$OUT/err.txt" ] && bad "stderr not quiet without a terminal: $(cat "$OUT/err.txt")" || ok "quiet stderr"
python3 - "$OUT/results.csv" "$OUT/results.json" <<'PY' && ok "CSV and JSON agree" || fail=1
import csv, json, sys
rows = list(csv.DictReader(open(sys.argv[1])))
j = json.load(open(sys.argv[2]))
assert j["format"] == "tilelab-sweep/1" and len(j["rows"]) == len(rows) == 8, "row counts"
assert j["sweep"]["axes"]["lights"] == [16, 256] and j["gpu"]["renderer"], "sweep / gpu"
assert [r["renderer"] for r in rows] == ["forward"] * 4 + ["tiled-cpu"] * 4, "grid order"
assert [r["tile_size"] for r in rows][:4] == ["16", "32", "16", "32"], "last axis fastest"
for r in rows:
    assert r["fps"] and r["gpu"] and r["driver"] and r["build"], r
    if r["renderer"] == "forward":
        assert float(r["error_mean"]) == 0, "forward is its own reference"
    else:
        assert r["dropped_refs"] != "" and r["max_tile_lights"] != "", "tile stats"
        if float(r["dropped_refs"]) == 0:
            assert float(r["error_pixels"]) == 0, ("no drops but differs from forward", r)
PY

# 2. Invalid sweep files: exit 2, the message names the key or value, nothing is written.
expect2() {  # expect2 "message" 'json'
  local msg="$1" json="$2" err rc
  echo "$json" > "$OUT/bad.json"
  rm -f "$OUT/bad.csv"
  err=$("$BIN" --headless --sweep "$OUT/bad.json" --out "$OUT/bad.csv" 2>&1 >/dev/null); rc=$?
  if [ "$rc" != 2 ] || ! grep -qF -- "$msg" <<<"$err"; then bad "$json -> rc=$rc, stderr: $err (want: $msg)"
  elif [ -e "$OUT/bad.csv" ]; then bad "$json wrote a CSV before failing"
  else ok "rc 2: $err"; fi
}
expect2 "unknown key 'axis'" '{"axis": {"lights": [1]}}'
expect2 "axes: unknown settings key 'colour'" '{"axes": {"colour": [1]}}'
expect2 "axes.lights[1]: lights: -5 is out of range [0, 1000000]" '{"axes": {"lights": [16, -5]}}'
expect2 "axes.tile_size[0]: tile_size: 1000 is out of range [4, 128]" '{"axes": {"tile_size": [1000]}}'
expect2 "axes.lights: expected an array of values, got 16" '{"axes": {"lights": 16}}'
expect2 "axes.lights: empty array" '{"axes": {"lights": []}}'
expect2 "frames: 0 is out of range" '{"axes": {"lights": [1]}, "frames": 0}'
expect2 "base: renderer: unknown value 'raytracer'" '{"base": {"renderer": "raytracer"}, "axes": {"lights": [1]}}'
expect2 "scene file '../nowhere/Sponza.gltf' does not exist" '{"axes": {"scene": ["atrium", "../nowhere/Sponza.gltf"]}}'
expect2 "axes.msaa[1]: msaa: 3 is not one of 1, 2, 4, 8" '{"axes": {"msaa": [1, 3]}}'
expect2 "JSON syntax error" '{"axes": '
err=$("$BIN" --headless --sweep "$OUT/none.json" --out "$OUT/bad.csv" 2>&1); [ $? = 2 ] && grep -q "cannot open sweep file" <<<"$err" \
  && ok "missing sweep file: $err" || bad "missing sweep file: $err"
err=$("$BIN" --sweep assets/sweeps/ci-small.json 2>&1); [ $? = 2 ] && grep -q -- "--sweep needs --out" <<<"$err" \
  && ok "$err" || bad "--sweep without --out: $err"

# 3. Every shipped sweep file validates: add a last axis with a bad value; the message must be
#    about that axis, so everything before it (base, every axis, scene files) passed.
for f in assets/sweeps/*.json; do
  if grep -q "shared/assets/sponza" "$f" && [ ! -f ../shared/assets/sponza/Sponza.gltf ]; then
    echo "skip: $f (no ../shared/assets/sponza)"; continue
  fi
  python3 - "$f" "$OUT/check.json" <<'PY'
import json, sys
j = json.load(open(sys.argv[1]))
j["axes"]["msaa"] = [3]
json.dump(j, open(sys.argv[2], "w"))
PY
  err=$("$BIN" --sweep "$OUT/check.json" --out "$OUT/bad.csv" 2>&1)
  grep -q "axes.msaa\[0\]: msaa: 3" <<<"$err" && ok "$f validates" || bad "$f: $err"
done

# 4. SIGINT stops after the current configuration and keeps the rows done.
"$BIN" --headless --sweep assets/sweeps/ci-small.json --out "$OUT/int.csv" 2>"$OUT/int.err" &
pid=$!
for _ in $(seq 1 300); do
  [ -f "$OUT/int.csv" ] && [ "$(wc -l < "$OUT/int.csv")" -ge 2 ] && break
  sleep 0.1
done
kill -INT "$pid"
wait "$pid"; rc=$?
n=$(($(wc -l < "$OUT/int.csv") - 1))
if [ "$rc" = 130 ] && [ "$n" -ge 1 ] && [ "$n" -lt 8 ] && grep -q '"interrupted": true' "$OUT/int.json"; then
  ok "SIGINT: rc 130, $n rows kept"
else
  bad "SIGINT: rc=$rc rows=$n $(cat "$OUT/int.err")"
fi

# 5. --autotune (unbounded lists: 4 tile sizes) prints the table and the winner.
if "$BIN" --headless --autotune --renderer tiled-cpu --overflow unbounded --lights 64 --width 64 --height 36 --frames 1 \
     >"$OUT/autotune.md" 2>"$OUT/autotune.err"; then
  grep -q "^| renderer | tile size | tile depth |" "$OUT/autotune.md" && grep -q "Fastest without dropped lights" "$OUT/autotune.md" \
    && [ "$(grep -c '^| \**tiled-cpu' "$OUT/autotune.md")" -eq 4 ] && ok "autotune" || bad "autotune output: $(cat "$OUT/autotune.md")"
else
  bad "autotune exited $?: $(cat "$OUT/autotune.err")"
fi
err=$("$BIN" --autotune --renderer forward 2>&1); [ $? = 2 ] && grep -q "builds no tile lists" <<<"$err" && ok "$err" || bad "autotune forward: $err"

# 6. The report.
if python3 "$SRC/scripts/report.py" "$OUT/results.csv" --out-dir "$OUT/report" >/dev/null; then
  grep -q "^| Lights | forward | tiled-cpu 16 | tiled-cpu 32 |" "$OUT/report/results.md" && ok "report table" \
    || bad "report table: $(cat "$OUT/report/results.md")"
  for svg in fps-vs-lights-atrium-d64.svg ms-vs-tile-size-atrium-d64.svg saturation-frontier-atrium.svg; do
    python3 -c "import sys, xml.etree.ElementTree as E; E.parse(sys.argv[1])" "$OUT/report/$svg" && ok "$svg" || bad "$svg missing or not XML"
  done
else
  bad "report.py failed"
fi
# 7. The thesis's grid (assets/sweeps/thesis-appendix2.json) end to end, reduced with --sweep-axis
#    (landscape only, 2 light counts, one depth, 2 tile sizes, 240x136): every renderer of the file,
#    one row per point; forward / deferred / tiled-deferred rows past the first reuse its numbers
#    (same_as_row: they ignore the tile axes).
if "$BIN" --headless --sweep assets/sweeps/thesis-appendix2.json --sweep-axis scene=landscape --sweep-axis lights=16,128 \
     --sweep-axis tile_depth=16 --sweep-axis tile_size=32,64 --sweep-axis width=240 --sweep-axis height=136 \
     --sweep-frames 1,2 --out "$OUT/thesis.csv" 2>"$OUT/thesis.err"; then
  python3 - "$OUT/thesis.csv" <<'PY' && ok "thesis grid (reduced): 28 rows, reuse only where the renderer ignores tiles" || bad "thesis grid rows"
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
assert len(rows) == 7 * 2 * 2, len(rows)
assert {r["renderer"] for r in rows} == {"forward", "deferred", "tiled-cpu", "tiled-gpu-atomic", "tiled-gpu", "tiled-deferred", "clustered"}
for i, r in enumerate(rows):
    reused = r["same_as_row"] != ""
    assert reused == (r["renderer"] in ("forward", "deferred", "tiled-deferred") and r["tile_size"] == "64"), (i, r["renderer"], r["same_as_row"])
    if reused:
        assert rows[int(r["same_as_row"])]["fps"] == r["fps"]
    assert r["fps"] and r["bounds"] == "aabb-corners" and r["cpu_tiler"] == "thesis" and r["cpu_layout"] == "texture3d"
PY
else
  bad "thesis grid (reduced) exited $?: $(cat "$OUT/thesis.err")"
fi
err=$("$BIN" --headless --sweep assets/sweeps/thesis-appendix2.json --sweep-axis tile_sizes=8 --out "$OUT/x.csv" 2>&1)
[ $? = 2 ] && grep -q "unknown settings key 'tile_sizes'" <<<"$err" && ok "$err" || bad "bad --sweep-axis: $err"
if [ ! -e ../shared/assets/sponza/Sponza.gltf ]; then   # the full file names the real Sponza
  err=$("$BIN" --headless --sweep assets/sweeps/thesis-appendix2.json --out "$OUT/x.csv" 2>&1)
  [ $? = 2 ] && grep -q "Sponza.gltf" <<<"$err" && ok "missing Sponza: $err" || bad "missing Sponza: $err"
fi
exit $fail
