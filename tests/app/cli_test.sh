#!/usr/bin/env bash
# CLI errors and exit codes: every bad input exits 2 with one clear line on stderr.
set -u
BIN="$1"
fail=0
expect() {  # expect CODE "substring" args...
  local code="$1" msg="$2"; shift 2
  local err out rc
  err=$("$BIN" --headless "$@" 2>&1 >/dev/null); rc=$?
  if [ "$rc" != "$code" ] || ! grep -qF -- "$msg" <<<"$err"; then
    echo "FAIL: tilelab $* -> rc=$rc (want $code), stderr: $err (want: $msg)"; fail=1
  else
    echo "ok: $* -> $rc: $(grep -F -- "$msg" <<<"$err" | head -1)"
  fi
}
tmp=$(mktemp -d)
expect 2 "unknown value 'raytracer'" --renderer raytracer
expect 2 "cannot open '$tmp/missing.gltf'" --scene "$tmp/missing.gltf"
expect 2 "--lights: -1 is out of range [0, 1000000]" --lights -1
expect 2 "--lights: 'many' is not an integer" --lights many
expect 2 "--tile-size: 1000 is out of range [4, 128]" --tile-size 1000
expect 2 "--width: 0 is out of range [16, 16384]" --width 0
expect 2 "msaa: 3 is not one of 1, 2, 4, 8" --msaa 3
expect 2 "The following argument was not expected: --bogus" --bogus
echo "not a model" > "$tmp/bad.gltf"
expect 2 "bad.gltf" --scene "$tmp/bad.gltf"
mkdir "$tmp/dir.gltf"
expect 2 "dir.gltf" --scene "$tmp/dir.gltf"
echo '{"lights": "x"}' > "$tmp/s.json"
expect 2 "lights: expected an integer" --settings "$tmp/s.json"
echo '{"lights": ' > "$tmp/s2.json"
expect 2 "JSON syntax error" --settings "$tmp/s2.json"
expect 2 "cannot open settings file" --settings "$tmp/none.json"
# hostile JSON: deep nesting (nlohmann recurses on copies / prints), numbers past a double,
# a folder, a FIFO, a key given twice, a sweep axis the sweep itself sets
python3 -c "import sys; open(sys.argv[1],'w').write('{\"lights\": '+'['*100000+']'*100000+'}')" "$tmp/deep.json"
expect 2 "nested deeper than 64 levels" --settings "$tmp/deep.json"
echo '{"lights": 1e400}' > "$tmp/huge.json"
expect 2 "number out of range" --settings "$tmp/huge.json"
expect 2 "is a folder, not a file" --settings "$tmp"
# (a pipe is read: generated settings)
expect 0 "" --settings <(echo '{"lights": 8}') --scene atrium --width 32 --height 32 --frames 1
echo '{"lights": 16, "lights": 32}' > "$tmp/dup.json"
expect 2 "duplicate key 'lights'" --settings "$tmp/dup.json"
echo '{"base": {}, "axes": {"frames": [1, 2]}, "frames": 1}' > "$tmp/fa.json"
expect 2 "axes.frames" --sweep "$tmp/fa.json" --out "$tmp/fa.csv"
python3 -c "import sys; open(sys.argv[1],'w').write('{\"base\": {}, \"axes\": {\"lights\": ['+'['*100000+']'*100000+']}}')" "$tmp/deep-sweep.json"
expect 2 "nested deeper than 64 levels" --sweep "$tmp/deep-sweep.json" --out "$tmp/d.csv"
echo x > "$tmp/file"
expect 2 "cannot" --scene atrium --lights 4 --width 32 --height 32 --screenshot "$tmp/file/a.png"
# a full disk (stbi_write_png does not check its writes; the PNG is written and checked by us)
[ -w /dev/full ] && expect 2 "No space left on device" --scene atrium --lights 4 --width 32 --height 32 --frames 1 --screenshot /dev/full
# an MSAA count the GL implementation cannot allocate is refused up front, naming its limit
# (llvmpipe allows 4; where the implementation allows 8 the run simply succeeds)
err=$("$BIN" --headless --scene atrium --lights 4 --width 32 --height 32 --frames 1 --msaa 8 2>&1 >/dev/null); rc=$?
if [ "$rc" = 2 ] && grep -q "GL_MAX_COLOR_TEXTURE_SAMPLES" <<<"$err"; then echo "ok: --msaa 8 refused: $(tail -1 <<<"$err")"
elif [ "$rc" = 0 ]; then echo "ok: --msaa 8 supported here"
else echo "FAIL: --msaa 8 -> rc=$rc: $err"; fail=1; fi
# a dump the renderer cannot write is refused before the frames
expect 2 "renderer 'forward' builds no tile lists" --renderer forward --lights 4 --width 32 --height 32 --frames 1 --dump-tiles "$tmp/d.json" --screenshot "$tmp/dump-refused.png"
[ ! -e "$tmp/dump-refused.png" ] || { echo "FAIL: --dump-tiles with forward rendered (and wrote its screenshot) before refusing"; fail=1; }
expect 2 "builds no cluster lists" --renderer tiled-gpu --lights 4 --width 32 --height 32 --frames 1 --dump-clusters "$tmp/c.json"
# a sweep point at an MSAA the GL implementation cannot allocate: refused before any point renders
echo '{"base": {"width": 32, "height": 32, "lights": 4}, "axes": {"msaa": [1, 8]}, "frames": 1, "warmup_frames": 0}' > "$tmp/msaa.json"
err=$("$BIN" --headless --sweep "$tmp/msaa.json" --out "$tmp/msaa.csv" 2>&1 >/dev/null); rc=$?
rows=$(($(wc -l < "$tmp/msaa.csv") - 1))
if [ "$rc" = 2 ] && grep -q "configuration 2 of 2.*GL_MAX_COLOR_TEXTURE_SAMPLES" <<<"$err" && [ "$rows" = 0 ]; then echo "ok: sweep msaa 8 refused up front"
elif [ "$rc" = 0 ]; then echo "ok: sweep msaa 8 supported here"
else echo "FAIL: sweep msaa 8 -> rc=$rc rows=$rows: $err"; fail=1; fi
# a missing output folder is made
expect 0 "" --scene atrium --lights 4 --width 32 --height 32 --frames 1 --screenshot "$tmp/new/dir/a.png" --timings "$tmp/new/t.csv"
[ -f "$tmp/new/dir/a.png" ] && [ -f "$tmp/new/t.csv" ] || { echo "FAIL: output folders not made"; fail=1; }
# --help works and lists the settings flags
"$BIN" --help | grep -q -- "--tile-depth" || { echo "FAIL: --help lacks --tile-depth"; fail=1; }
rm -rf "$tmp"
exit $fail
