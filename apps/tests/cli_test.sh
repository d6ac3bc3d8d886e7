#!/usr/bin/env bash
# CLI tests: run the real `krajina` as a user would. Usage: cli_test.sh <path-to-krajina> <test-name>
set -uo pipefail
krajina="$1"
name="$2"
data_dir="$(cd "$(dirname "$0")/../../core/tests/data" && pwd)"  # the real DEM fixtures (README there)
work=$(mktemp -d "${TMPDIR:-/tmp}/krajina-cli-$name.XXXXXX")
trap 'rm -rf "$work"' EXIT
cd "$work" || exit 1
failures=0

fail() { echo "FAIL: $*"; failures=$((failures + 1)); }
# expect_exit CODE DESCRIPTION -- command...: runs it, checks the exit code, keeps stderr in $work/err.
expect_exit() {
  local want=$1 what=$2
  shift 3
  "$@" >"$work/out" 2>"$work/err"
  local got=$?
  if [ "$got" != "$want" ]; then
    fail "$what: exit $got, expected $want"; sed 's/^/    /' "$work/err" | head -5
  fi
}
# One line of stderr that mentions the given text.
expect_err_mentions() {
  grep -q -- "$1" "$work/err" || { fail "stderr does not mention '$1':"; sed 's/^/    /' "$work/err" | head -5; }
}
png_size() { python3 -c "import struct,sys; d=open(sys.argv[1],'rb').read(24); print(*struct.unpack('>II', d[16:24]))" "$1"; }
small=(--terrain-size 129)

# png_rgb.py in the test's directory: rgb(path) reads an 8-bit RGB PNG (every filter) as rows of bytes.
write_png_rgb_py() {
  cat > png_rgb.py <<'PY'
import struct, zlib
def rgb(path):  # an 8-bit RGB PNG, every filter
  d = open(path, "rb").read()
  pos, idat, w, h = 8, b"", 0, 0
  while pos < len(d):
      n, kind = struct.unpack(">I4s", d[pos:pos + 8])
      body = d[pos + 8:pos + 8 + n]
      if kind == b"IHDR":
          w, h, depth, colour = struct.unpack(">IIBB", body[:10])
          assert depth == 8 and colour == 2, (depth, colour)
      elif kind == b"IDAT":
          idat += body
      pos += 12 + n
  raw, out, stride = zlib.decompress(idat), [], 3 * w
  prev = bytearray(stride)
  for y in range(h):
      f, line = raw[y * (stride + 1)], bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
      for x in range(stride):
          a = line[x - 3] if x >= 3 else 0
          b, c = prev[x], prev[x - 3] if x >= 3 else 0
          p = a + b - c
          pr = a if abs(p - a) <= abs(p - b) and abs(p - a) <= abs(p - c) else (b if abs(p - b) <= abs(p - c) else c)
          line[x] = (line[x] + [0, a, b, (a + b) // 2, pr][f]) & 255
      out.append(bytes(line))
      prev = line
  return w, h, out
PY
}

case "$name" in
  render_default)
    expect_exit 0 "render" -- "$krajina" render "${small[@]}" --size 320x180 -o out.png
    [ -f out.png ] || fail "no out.png"
    [ "$(png_size out.png)" = "320 180" ] || fail "out.png is $(png_size out.png), expected 320 180"
    [ -f out.json ] || fail "no out.json sidecar"
    python3 - out.json <<'PY' || fail "sidecar content"
import json, sys
j = json.load(open(sys.argv[1]))
assert j["triangles"] > 0 and j["vertices"] > 0, j
for k in ("load", "lod_build", "lod_select", "gpu_terrain", "gpu_sky", "total"):
    assert k in j["ms"], k
assert j["size"] == [320, 180]
PY
    ;;
  render_options)
    expect_exit 0 "render with camera" -- "$krajina" render "${small[@]}" --size 160x90 -o a.png --camera 640,400,1200 \
      --yaw 30 --pitch -20 --fov 50 --sun-azimuth 270 --sun-elevation 5 --wireframe --fog 0.0002
    python3 - a.json <<'PY' || fail "camera not applied"
import json, sys
c = json.load(open(sys.argv[1]))["camera"]
assert c["position_m"] == [640, 400, 1200] and c["yaw_deg"] == 30 and c["pitch_deg"] == -20 and c["fov_deg"] == 50, c
PY
    ! grep -q "below the terrain" "$work/err" || fail "a camera above the terrain is warned about"
    # A camera under the ground renders (the user may mean it) but says so: the picture shows the terrain from
    # below.
    expect_exit 0 "render under the ground" -- "$krajina" render "${small[@]}" --size 32x18 -o under.png \
      --camera 640,-50,640
    expect_err_mentions "below the terrain"
    # The sidecar never overwrites the image.
    expect_exit 0 "render to .json" -- "$krajina" render "${small[@]}" --size 32x32 -o same.json
    [ "$(head -c 4 same.json | tail -c 3)" = "PNG" ] || fail "same.json is not the PNG"
    [ -f same.json.json ] || fail "no same.json.json sidecar"
    # The linear HDR frame: .pfm (3 floats per pixel after a "PF" header) and Radiance .hdr, beside a PNG of the
    # same view; the linear frame's brightest value is above what a PNG can hold (the sun: 50× the sunlight).
    expect_exit 0 "render to .pfm" -- "$krajina" render "${small[@]}" --size 64x36 -o lin.pfm --yaw 135 --pitch 30
    python3 - lin.pfm lin.json <<'PY' || fail "PFM content"
import json, struct, sys
d = open(sys.argv[1], "rb").read()
head, rest = d.split(b"\n", 3)[:3], d.split(b"\n", 3)[3]
assert head == [b"PF", b"64 36", b"-1"], head
assert len(rest) == 64 * 36 * 12, len(rest)
v = struct.unpack("<%df" % (64 * 36 * 3), rest)
assert min(v) >= 0.0 and max(v) > 1.0, (min(v), max(v))
j = json.load(open(sys.argv[2]))
assert j["image_encoding"].startswith("linear"), j["image_encoding"]
assert "gpu_resolve" in j["ms"], j["ms"]
PY
    expect_exit 0 "render to .hdr" -- "$krajina" render "${small[@]}" --size 64x36 -o lin.hdr
    [ "$(head -c 10 lin.hdr)" = "#?RADIANCE" ] || fail "lin.hdr is not a Radiance file"
    expect_exit 0 "render no-cull" -- "$krajina" render "${small[@]}" --size 160x90 -o b.png --no-cull
    python3 -c "import json; a=json.load(open('b.json')); assert a['triangles'] == 128*128*2, a['triangles']" ||
      fail "--no-cull should draw the full grid"
    ;;
  info)
    "$krajina" generate --size 65 --seed 3 -o g.png >/dev/null || fail "generate"
    expect_exit 0 "info" -- "$krajina" info g.png
    grep -q "65 x 65" "$work/out" || fail "info does not show the dimensions: $(cat "$work/out")"
    grep -q "png16" "$work/out" || fail "info does not show the format"
    expect_exit 0 "info --json" -- "$krajina" info g.png --json
    python3 -c "import json,sys; j=json.load(open('$work/out')); assert j['width']==65 and j['voids']==0 and j['max_m']>j['min_m']" ||
      fail "info --json"
    ;;
  generate_roundtrip)
    expect_exit 0 "generate" -- "$krajina" generate --size 129 --seed 7 --spacing 12.5 -o t.png
    [ "$(png_size t.png)" = "129 129" ] || fail "generated PNG is $(png_size t.png)"
    # Loading it back gives the generator's spacing and height range.
    "$krajina" info t.png --json >info.json || fail "info on generated file"
    "$krajina" info --terrain-size 129 --seed 7 --spacing 12.5 --json >gen.json || fail "info on generator"
    python3 - info.json gen.json <<'PY' || fail "round trip differs"
import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:3])
assert a["spacing_m"] == 12.5, a
step = (b["max_m"] - b["min_m"]) / 65535
assert abs(a["min_m"] - b["min_m"]) <= step and abs(a["max_m"] - b["max_m"]) <= step, (a, b)
assert abs(a["mean_m"] - b["mean_m"]) <= step, (a, b)
PY
    ;;
  mesh_obj)
    # Every method, with its build parameters from the command line: a mesh that covers the terrain.
    for m in "geomipmap --block-size 17" "cdlod --cdlod-grid 16" "rings --ring-variant 13" \
      "roam --roam-mode rebuild --roam-segments 4" "roam --roam-target 3000 --roam-morph 0" \
      "clipmap --clipmap-size 31" "rustic --rustic-cluster 4" "rustic --roam-mode rebuild --rustic-cluster 8 --roam-segments 4"; do
      # shellcheck disable=SC2086
      expect_exit 0 "mesh $m" -- "$krajina" mesh --terrain-size 129 --no-cull --method $m -o lod.obj
      [ "$(grep -c '^f ' lod.obj)" -gt 100 ] || fail "mesh $m: too few faces"
    done
    expect_exit 0 "mesh" -- "$krajina" mesh --terrain-size 33 --no-cull -o m.obj
    v=$(grep -c '^v ' m.obj); f=$(grep -c '^f ' m.obj)
    [ "$v" = 1089 ] || fail "expected 33*33 vertices, got $v"
    [ "$f" = 2048 ] || fail "expected 32*32*2 faces, got $f"
    ;;
  lod_error_within_tau)
    # Every method's measured screen-space error is within τ in mesh, render's JSON and bench lod (the rings
    # are made for τ by default); a rings layout not made for τ says so, with the bound it achieves.
    for m in reference geomipmap cdlod rings clipmap rustic; do
      for tau in 1 3; do
        expect_exit 0 "mesh $m τ $tau" -- "$krajina" mesh --terrain-size 257 --method $m --error $tau --size 320x180 -o m.obj
        e=$(sed -n 's/.*measured error max \([0-9.]*\) px.*/\1/p' "$work/out")
        [ -n "$e" ] || fail "mesh $m: no measured error in: $(cat "$work/out")"
        python3 -c "import sys; sys.exit(0 if 0 <= float('$e') <= $tau else 1)" || fail "mesh $m τ $tau: measured $e px"
        expect_exit 0 "render $m τ $tau" -- "$krajina" render --terrain-size 257 --method $m --error $tau --size 160x90 -o r.png
        python3 - r.json "$tau" <<'PY' || fail "render $m τ $tau: measured error above τ"
import json, sys
j = json.load(open(sys.argv[1]))
tau = float(sys.argv[2])
assert j["error_px"] == tau and j["measured_error_px"]["samples"] > 100, j
assert j["measured_error_px"]["max"] <= tau, j["measured_error_px"]
if j["method"] == "rings":
    assert j["lod"]["ring_layout"] == "error" and j["lod"]["error_bound_px"] <= tau, j["lod"]
if j["method"] == "clipmap":
    assert j["lod"]["clipmap_size_from"] == "error" and j["lod"]["error_bound_px"] <= tau, j["lod"]
    assert j["lod"]["clipmap_ring_size"] in (15, 31, 63, 127, 255, 511, 1023), j["lod"]
PY
      done
    done
    expect_exit 0 "bench lod" -- "$krajina" bench lod --terrain-size 257 --errors 1,3 --frames 6 --error-every 2 --csv lod.csv
    python3 - lod.csv <<'PY' || fail "bench lod: measured error above τ"
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
assert {r["method"] for r in rows} >= {"reference", "geomipmap", "cdlod", "rings", "clipmap"}, rows
for r in rows:
    assert float(r["measured_error_max_px"]) <= float(r["error_px"]), r
PY
    expect_exit 0 "rings budget" -- "$krajina" mesh --terrain-size 257 --method rings --ring-layout budget -o m.obj
    grep -q "budget layout (.* triangles), not made for τ: error bound [0-9.]* px" "$work/out" ||
      fail "budget mode does not say so: $(cat "$work/out")"
    expect_exit 0 "rings thesis" -- "$krajina" render --terrain-size 257 --method rings --ring-layout thesis --size 64x36 -o t.png
    python3 - t.json <<'PY' || fail "thesis layout JSON"
import json, sys
lod = json.load(open(sys.argv[1]))["lod"]
assert lod["ring_layout"] == "thesis" and lod["ring_triangles"] == 39552 and lod["error_bound_px"] > 0, lod
PY
    # region: the layout for τ per view, from per-region bounds; fewer triangles than the whole map's (error).
    expect_exit 0 "rings error" -- "$krajina" mesh --terrain-size 257 --method rings --error 2 -o m.obj
    grep -q "rings: layout for τ = 2 px (.* triangles), error bound [0-9.]* px" "$work/out" ||
      fail "rings error layout line: $(cat "$work/out")"
    whole=$(sed -n 's/.*rings: layout for τ = 2 px (\([0-9]*\) triangles).*/\1/p' "$work/out")
    expect_exit 0 "rings region" -- "$krajina" mesh --terrain-size 257 --method rings --error 2 --ring-layout region -o m.obj
    region=$(sed -n 's/.*rings: per-view layout for τ = 2 px (\([0-9]*\) triangles).*/\1/p' "$work/out")
    [ -n "$region" ] && [ -n "$whole" ] && [ "$region" -le "$whole" ] ||
      fail "region layout: '$region' triangles against the whole map's '$whole': $(cat "$work/out")"
    expect_exit 0 "bench lod region" -- "$krajina" bench lod --terrain-size 257 --methods rings --errors 2 --frames 4 --error-every 2 --ring-layout region --csv lodr.csv
    python3 - lodr.csv <<'PY' || fail "bench lod --ring-layout region: measured error above τ"
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
assert rows and all(float(r["measured_error_max_px"]) <= float(r["error_px"]) for r in rows), rows
PY
    expect_exit 2 "bad bench lod ring layout" -- "$krajina" bench lod --terrain-size 65 --methods rings --frames 1 --ring-layout budget
    expect_err_mentions "--ring-layout"
    expect_exit 2 "bad ring layout" -- "$krajina" mesh --terrain-size 65 --method rings --ring-layout wide -o m.obj
    expect_err_mentions "--ring-layout"
    expect_exit 0 "clipmap given size" -- "$krajina" mesh --terrain-size 257 --method clipmap --clipmap-size 15 -o m.obj
    grep -q "clipmap: ring size 15 (.* levels) from --clipmap-size, not made for τ: error bound [0-9.]* px" "$work/out" ||
      fail "a given clipmap size does not say so: $(cat "$work/out")"
    expect_exit 2 "bad clipmap size" -- "$krajina" mesh --terrain-size 65 --method clipmap --clipmap-size 100 -o m.obj
    expect_err_mentions "--clipmap-size"
    expect_exit 2 "bad bench lod grid" -- "$krajina" bench lod --terrain-size 65 --methods cdlod --frames 1 --cdlod-grid 24
    expect_err_mentions "--cdlod-grid"
    # bench lod takes RUSTiC's cluster depth: larger clusters, more triangles for the same τ.
    for c in 4 6; do
      expect_exit 0 "bench lod rustic $c" -- "$krajina" bench lod --terrain-size 257 --methods rustic --errors 2 --frames 4 --error-every 2 --rustic-cluster "$c" --csv "lodc$c.csv"
    done
    python3 - lodc4.csv lodc6.csv <<'PY' || fail "bench lod --rustic-cluster: the cluster depth changes nothing"
import csv, sys
a, b = (list(csv.DictReader(open(f)))[0] for f in sys.argv[1:3])
assert int(b["triangles_median"]) > int(a["triangles_median"]), (a, b)
assert float(b["measured_error_max_px"]) <= 2.0, b
PY
    expect_exit 2 "bad bench lod rustic cluster" -- "$krajina" bench lod --terrain-size 65 --methods rustic --frames 1 --rustic-cluster 5
    expect_err_mentions "--rustic-cluster"
    ;;
  bad_input_exit_codes)
    expect_exit 2 "missing file" -- "$krajina" info does-not-exist.png
    expect_err_mentions "does-not-exist.png"
    [ "$(wc -l <"$work/err")" -le 2 ] || fail "more than one line of error: $(cat "$work/err")"
    head -c 1000 /dev/urandom >junk.xyz
    expect_exit 2 "unknown format" -- "$krajina" info junk.xyz
    expect_err_mentions "junk.xyz"
    printf 'not a png' >fake.png
    expect_exit 2 "fake png" -- "$krajina" render fake.png -o x.png --size 32x32
    expect_err_mentions "fake.png"
    head -c 1001 /dev/zero >odd.r16
    expect_exit 2 "wrong-size raw" -- "$krajina" info odd.r16
    expect_exit 2 "bad size" -- "$krajina" render --size 0x10 -o x.png
    expect_err_mentions "--size"
    expect_exit 2 "bad camera" -- "$krajina" render --camera 1,2 -o x.png
    expect_err_mentions "--camera"
    expect_exit 2 "unknown option" -- "$krajina" render --frobnicate
    expect_exit 2 "unknown method" -- "$krajina" render "${small[@]}" --method roam9000 -o x.png --size 32x32
    expect_err_mentions "roam9000"
    expect_exit 2 "bad block size" -- "$krajina" mesh --terrain-size 65 --method geomipmap --block-size 20 -o m.obj
    expect_err_mentions "--block-size"
    expect_exit 2 "bad roam segments" -- "$krajina" mesh --terrain-size 65 --method roam --roam-segments 3 -o m.obj
    expect_err_mentions "roam-segments"
    expect_exit 2 "bad roam mode" -- "$krajina" mesh --terrain-size 65 --method roam --roam-mode sometimes -o m.obj
    expect_err_mentions "--roam-mode"
    expect_exit 2 "roam on a map not 2^n+1" -- "$krajina" mesh --terrain-size 100 --method roam -o m.obj
    expect_err_mentions "100x100"
    expect_exit 2 "bad rustic cluster" -- "$krajina" mesh --terrain-size 65 --method rustic --rustic-cluster 3 -o m.obj
    expect_err_mentions "--rustic-cluster"
    expect_exit 2 "rustic cluster deeper than the map" -- "$krajina" mesh --terrain-size 17 --method rustic --roam-segments 8 --rustic-cluster 4 -o m.obj
    expect_err_mentions "--rustic-cluster"
    expect_exit 2 "unknown subcommand option" -- "$krajina" bench flight --frames 0 "${small[@]}"
    expect_exit 2 "absurd generator size" -- "$krajina" info --terrain-size 1000000
    # Found by a bad-input hunt: each crashed, hung, destroyed a file or succeeded on garbage before.
    expect_exit 2 "huge spacing" -- "$krajina" mesh --terrain-size 17 --spacing 3e37 -o m.obj
    expect_err_mentions "--spacing"
    expect_exit 2 "NaN pitch" -- "$krajina" render "${small[@]}" --pitch nan -o x.png --size 32x32
    expect_exit 2 "NaN error" -- "$krajina" render "${small[@]}" --error nan -o x.png --size 32x32
    expect_exit 2 "height NaN from a huge range" -- "$krajina" info --terrain-size 65 --height-scale 1e38
    mkfifo fifo
    expect_exit 2 "output to a FIFO" -- timeout 20 "$krajina" generate --size 17 -o fifo
    [ -p fifo ] || fail "the FIFO was replaced"
    expect_exit 2 "settings from /dev/zero" -- timeout 20 "$krajina" --config /dev/zero info --terrain-size 17
    expect_exit 2 "settings from a FIFO" -- timeout 20 "$krajina" --config fifo info --terrain-size 17
    expect_exit 2 "settings directory" -- "$krajina" --config . info --terrain-size 17
    expect_exit 2 "bench lod frames" -- "$krajina" bench lod --terrain-size 17 --frames 2000000000
    expect_exit 2 "negative seed" -- "$krajina" info --seed -1
    expect_exit 2 "max-gib inf" -- "$krajina" info --terrain-size 17 --max-gib inf
    mkdir o.json
    expect_exit 2 "unwritable sidecar" -- "$krajina" render "${small[@]}" --size 32x32 -o o.png
    expect_err_mentions "o.json"
    printf '[window]\nwidth = "wide"\n' >bad.toml
    expect_exit 2 "bad settings" -- "$krajina" --config bad.toml render "${small[@]}" -o x.png --size 32x32
    expect_err_mentions "bad.toml:2:"
    expect_exit 2 "bad settings after the command" -- "$krajina" render "${small[@]}" -o x.png --size 32x32 --config bad.toml
    expect_err_mentions "bad.toml:2:"
    [ ! -f x.png ] || fail "a failed command left an output image"
    ;;
  bench_flight)
    expect_exit 0 "bench flight" -- "$krajina" bench flight "${small[@]}" --frames 5 --size 160x90 --csv f.csv
    expect_exit 0 "bench flight, moving sun" -- "$krajina" bench flight "${small[@]}" --frames 5 --size 160x90 --sun-step 2
    grep -q "relit off the thread" "$work/out" || fail "no shadow line: $(cat "$work/out")"
    grep -q "fps mean" "$work/out" || fail "no summary: $(cat "$work/out")"
    [ "$(wc -l <f.csv)" = 6 ] || fail "expected a header and 5 rows in f.csv"
    head -1 f.csv | grep -q "gpu_terrain_ms" || fail "csv header"
    expect_exit 0 "bench flight --pass-times" -- "$krajina" bench flight "${small[@]}" --frames 3 --size 160x90 --pass-times
    for step in prepare terrain sky resolve; do
      grep -Eq "^ +$step +3 frames +wall +[0-9.]+ +CPU +[0-9.]+ +min wall +[0-9.]+ +CPU +[0-9.]+$" "$work/out" || fail "no $step row: $(cat "$work/out")"
    done
    ;;
  bench_lod)
    expect_exit 0 "bench lod" -- "$krajina" bench lod "${small[@]}" --frames 4 --errors 1,2 --size 160x90 --csv l.csv
    grep -q "^reference" "$work/out" || fail "no reference row: $(cat "$work/out")"
    # The reference draws the full grid: its measured error is zero.
    python3 - l.csv <<'PY' || fail "bench lod csv"
import csv, sys
rows = [r for r in csv.DictReader(open(sys.argv[1])) if r["method"] == "reference"]
assert len(rows) == 2, rows
assert all(float(r["measured_error_max_px"]) < 0.01 for r in rows), rows
PY
    ;;
  bench_roam)
    expect_exit 0 "bench roam" -- "$krajina" bench roam "${small[@]}" --segments 4,8 --targets 500,1000 --frames 3 --size 160x90 --csv r.csv
    grep -q "thesis" "$work/out" || fail "no thesis line: $(cat "$work/out")"
    [ "$(wc -l <r.csv)" = 9 ] || fail "expected a header and 8 rows in r.csv"
    python3 - r.csv <<'PY' || fail "bench roam csv"
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
assert {r["mode"] for r in rows} == {"rebuild", "queues"}, rows
# The segments are the coarsest mesh: 2·s² triangles at least; more triangles for a larger target.
for r in rows:
    assert float(r["triangles_median"]) >= 2 * int(r["segments"]) ** 2, r
    assert float(r["select_median_ms"]) > 0, r
small = {(r["segments"], r["mode"]): float(r["triangles_median"]) for r in rows if r["target"] == "500"}
big = {(r["segments"], r["mode"]): float(r["triangles_median"]) for r in rows if r["target"] == "1000"}
assert all(big[k] > small[k] for k in small), (small, big)
PY
    expect_exit 2 "bench roam bad segments" -- "$krajina" bench roam "${small[@]}" --segments 3 --frames 1
    expect_err_mentions "roam-segments"
    ;;
  bench_rings)
    expect_exit 0 "bench rings" -- "$krajina" bench rings --terrain-size 257 --repetitions 1
    # Table 2's vertex counts depend only on the thesis's layout and the search: 118656 without a search.
    grep -q "118656" "$work/out" || fail "no 'none' row with 118656 vertices: $(cat "$work/out")"
    ;;
  bake)
    expect_exit 0 "bake" -- "$krajina" bake --terrain-size 65 --sun-azimuth 250 --sun-elevation 10 --out-dir maps
    for f in normals.png light.png colour.png shadow-height.pfm ao.png; do [ -s "maps/$f" ] || fail "no maps/$f"; done
    [ "$(head -c 2 maps/shadow-height.pfm)" = "Pf" ] || fail "shadow-height.pfm is not a greyscale PFM"
    [ "$(png_size maps/normals.png)" = "65 65" ] || fail "normals.png is $(png_size maps/normals.png)"
    expect_exit 0 "bake march" -- "$krajina" bake --terrain-size 65 --method march --out-dir maps2
    expect_exit 2 "bake bad method" -- "$krajina" bake --terrain-size 65 --method guess --out-dir maps3
    expect_exit 2 "bake bad output format" -- "$krajina" bake --terrain-size 65 --out-format jpg --out-dir maps3
    # A georeferenced input (GDAL builds): GeoTIFFs by default, readable back with the input's size; PNG on
    # request; the built-in landscape (no georeference) stays PNG + PFM under auto.
    if "$krajina" info "$data_dir/jacksboro_3s.tif" >/dev/null 2>&1; then
      expect_exit 0 "bake geotiff" -- "$krajina" bake "$data_dir/jacksboro_3s.tif" --out-dir geo
      for f in normals.tif light.tif shadow-height.tif ao.tif; do [ -s "geo/$f" ] || fail "no geo/$f"; done
      expect_exit 0 "info on a baked geotiff" -- "$krajina" info geo/shadow-height.tif --json
      python3 -c "import json,sys; j=json.load(open(sys.argv[1])); assert (j['width'], j['height']) == (403, 344), j" \
        "$work/out" || fail "geo/shadow-height.tif is not 403 x 344"
      expect_exit 0 "bake png from a geotiff" -- "$krajina" bake "$data_dir/jacksboro_3s.tif" --out-format png \
        --no-ao --out-dir geopng
      for f in normals.png light.png shadow-height.pfm; do [ -s "geopng/$f" ] || fail "no geopng/$f"; done
      [ "$(png_size geopng/light.png)" = "403 344" ] || fail "geopng/light.png is $(png_size geopng/light.png)"
    fi
    ;;
  bench_bake)
    # The issue's table: every map, its median, the same run's memcpy of the same bytes, their ratio.
    expect_exit 0 "bench bake" -- "$krajina" bench bake --size 65 --repetitions 3 --threads 1
    for row in "normal map" "light map" "shadow height (exact, az 200)" "shadow height (exact, az 110)" \
        "relight: soft shadow + light" "shadow height (march" "sky visibility" "ROAM error map" \
        "splat map (materials)" "colour map (materials)" "splat map (reused memory)" \
        "colour map (reused memory)"; do
      grep -qF "$row" "$work/out" || fail "bench bake has no '$row' row: $(cat "$work/out")"
    done
    grep -q "memcpy ms.*ratio" "$work/out" || fail "bench bake has no memcpy and ratio columns"
    python3 - "$work/out" <<'PY' || fail "bench bake numbers"
import re, sys
rows = [l for l in open(sys.argv[1]) if re.match(r"\s+(normal|light|shadow|relight|sky)", l)]
assert len(rows) == 8, rows
for l in rows:
    mb, median, memcpy, ratio = (float(x) for x in re.findall(r"\s(\d+\.\d+)", l)[:4])
    assert median > 0 and memcpy >= 0 and ratio > 0, l
PY
    # A heightmap file instead of the built-in landscape.
    "$krajina" generate --size 65 --seed 5 -o h.png >/dev/null || fail "generate"
    expect_exit 0 "bench bake a file" -- "$krajina" bench bake h.png --repetitions 1
    grep -q "65x65 samples (h.png" "$work/out" || fail "bench bake does not name the file: $(head -3 "$work/out")"
    expect_exit 2 "bench bake size too small" -- "$krajina" bench bake --size 1
    expect_err_mentions "--size: expected 17..16385, got 1"
    expect_exit 2 "bench bake size too large" -- "$krajina" bench bake --size 100000
    expect_err_mentions "got 100000"
    expect_exit 2 "bench bake no repetitions" -- "$krajina" bench bake --size 65 --repetitions 0
    expect_err_mentions "--repetitions: expected >= 1"
    expect_exit 2 "bench bake missing file" -- "$krajina" bench bake missing.png
    expect_err_mentions "missing.png: no such file"
    ;;
  settings_file)
    printf '[sun]\nelevation_deg = 60\n[fog]\ndensity = 0.0\n[terrain]\ngenerator_size = 65\n[window]\nwidht = 3\n' >s.toml
    expect_exit 0 "render with settings" -- "$krajina" --config s.toml render -o s.png --size 64x36
    expect_err_mentions "unknown key"
    python3 -c "import json; j=json.load(open('s.json')); assert j['terrain']['width']==65, j['terrain']" ||
      fail "settings not applied"
    ;;
  sun)
    # NREL SPA's worked example (Reda & Andreas, NREL/TP-560-34302).
    expect_exit 0 "sun" -- "$krajina" sun --time 2003-10-17T12:30:30-07:00 --lat 39.742476 --lon -105.1786 \
      --elevation 1830.14 --pressure 820 --temperature 11 --delta-t 67 --json
    python3 - "$work/out" <<'PY' || fail "sun position differs from the NREL example"
import json, sys
j = json.load(open(sys.argv[1]))
assert abs(j["zenith_deg"] - 50.111622) < 5e-4 and abs(j["azimuth_deg"] - 194.340241) < 5e-4, j
assert j["sunrise"] == "06:12:43" and j["sunset"] == "17:20:19", j
PY
    # Meeus, Astronomical Algorithms, example 48.a: 1992 April 12, 0h TD, the moon 67.86 % lit (phase angle
    # 69.0756°). With ΔT = 0 the UT given is TD; the distance is the geocentric 368 409.7 km of example 47.a.
    # Seen from 0° N 0° E: by hand from example 47.a's α = 134.688°, δ = 13.768°, the sidereal time (Meeus
    # 12.4: 200.442°, so H = 65.754°) and the horizontal parallax (0.992°), elevation 23.506° − 0.910° =
    # 22.596° and azimuth 285.04°.
    expect_exit 0 "moon" -- "$krajina" sun --time 1992-04-12T00:00:00Z --lat 0 --lon 0 --delta-t 0 --json
    python3 - "$work/out" <<'PY' || fail "moon differs from Meeus's example 48.a"
import json, sys
m = json.load(open(sys.argv[1]))["moon"]
assert abs(m["illuminated_fraction"] - 0.6786) < 5e-4 and abs(m["phase_angle_deg"] - 69.0756) < 0.01, m
assert abs(m["distance_km"] - 368409.7) < 0.5, m
assert abs(m["elevation_deg"] - 22.596) < 0.05 and abs(m["azimuth_deg"] - 285.04) < 0.05, m
PY
    expect_exit 0 "moon, text" -- "$krajina" sun --time 1992-04-12T00:00:00Z --lat 0 --lon 0 --delta-t 0
    grep -q "moon phase:  67.9 % lit" "$work/out" || fail "no moon phase line: $(cat "$work/out")"
    expect_exit 2 "bad time" -- "$krajina" sun --time 2003-13-17T12:00Z --lat 0 --lon 0
    expect_err_mentions "month"
    expect_exit 0 "polar night" -- "$krajina" sun --time 2023-12-21T12:00Z --lat 78.2 --lon 15.6
    grep -q "polar night" "$work/out" || fail "no polar night: $(cat "$work/out")"
    ;;
  sky_panorama)
    expect_exit 0 "sky png" -- "$krajina" sky --sun-elevation 30 --sun-azimuth 120 --size 128x64 -o noon.png
    [ "$(png_size noon.png)" = "128 64" ] || fail "noon.png is $(png_size noon.png)"
    for e in 40 -20; do
      expect_exit 0 "sky pfm at $e" -- "$krajina" sky --sun-elevation "$e" --size 64x32 -o "sky$e.pfm"
    done
    python3 - sky40.pfm sky-20.pfm <<'PY' || fail "pfm content"
import struct, sys
def read(path):
    d = open(path, "rb").read()
    head = d.split(b"\n", 3)
    assert head[0] == b"PF" and head[1] == b"64 32" and head[2] == b"-1", head[:3]
    v = struct.unpack("<%df" % (64 * 32 * 3), head[3])
    assert all(x == x and x >= 0 for x in v), "NaN or negative radiance"
    return v
day, night = read(sys.argv[1]), read(sys.argv[2])
# Rows are stored bottom to top: the last row in the file is the zenith. Blue sky by day, dark at night.
zen = day[-64 * 3:]
assert sum(zen[2::3]) > sum(zen[0::3]), "zenith not blue"
assert sum(night) < 0.01 * sum(day), (sum(night), sum(day))
PY
    for m in gradient thesis1 thesis2 thesis3; do
      expect_exit 0 "sky $m" -- "$krajina" sky --model "$m" --sun-elevation 10 --size 32x16 -o "$m.png"
    done
    expect_exit 2 "sky to .jpg" -- "$krajina" sky -o sky.jpg
    expect_err_mentions "sky.jpg"
    expect_exit 2 "unknown sky model" -- "$krajina" sky --model thesis9 -o s.png
    expect_err_mentions "thesis9"
    expect_exit 2 "sun above the zenith" -- "$krajina" sky --sun-elevation 95 -o s.png
    expect_exit 2 "sky size" -- "$krajina" sky --size 0x16 -o s.png
    expect_exit 2 "NaN sun size" -- "$krajina" sky --sun-size nan -o s.png
    expect_exit 2 "altitude above the LUTs' range" -- "$krajina" sky --altitude 100000 -o s.png
    expect_exit 2 "absurd panorama" -- "$krajina" sky --size 16384x16384 -o s.pfm
    expect_err_mentions "--size"
    [ ! -f s.png ] || fail "a failed sky left an output image"
    expect_exit 0 "upper-case extension" -- "$krajina" sky --size 32x16 -o UPPER.PNG
    expect_exit 2 "bench sky, one bad size among good" -- "$krajina" bench sky "${small[@]}" --frames 1 --sizes 32x18,abc
    grep -q "| 32x18 |" "$work/out" && fail "bench sky measured before refusing a bad size"
    expect_exit 0 "render with a thesis sky" -- "$krajina" render "${small[@]}" --size 96x54 -o t.png --sky thesis2 \
      --sky-tier pixel --sun-shape disc --sun-size 2 --exposure 1.5 --fog 0
    python3 -c "import json; s=json.load(open('t.json'))['sky']; assert s == {'model': 'thesis2', 'tier': 'pixel', 'exposure': 1.5}, s" ||
      fail "render sidecar does not name the sky"
    expect_exit 0 "render with the GPU shadow map" -- "$krajina" render "${small[@]}" --size 96x54 -o sm.png --shadows map --no-ao
    expect_exit 2 "unknown shadow method" -- "$krajina" render "${small[@]}" --size 96x54 -o sm.png --shadows soft
    expect_err_mentions "soft"
    expect_exit 0 "render, physical sky, auto tier" -- "$krajina" render "${small[@]}" --size 96x54 -o p.png
    python3 -c "import json; s=json.load(open('p.json'))['sky']; assert s['model'] == 'physical' and s['tier'] == 'vertex', s" ||
      fail "auto tier on llvmpipe should be vertex"
    ;;
  bench_sky)
    expect_exit 0 "bench sky" -- "$krajina" bench sky "${small[@]}" --frames 2 --sizes 160x90
    grep -q "| 160x90 | physical | vertex |" "$work/out" || fail "no physical vertex row: $(cat "$work/out")"
    grep -q "transmittance 256x64" "$work/out" || fail "no LUT table"
    ;;
  view_headless_fallback)
    # The render scale is auto or 0.25..1.
    for bad in 0.1 1.5 fast nan; do
      expect_exit 2 "view --render-scale $bad" -- env -u DISPLAY -u WAYLAND_DISPLAY "$krajina" view "${small[@]}" \
        --window 32x32 --frames 1 --render-scale "$bad"
      expect_err_mentions "--render-scale"
    done
    # No display: `krajina` alone renders the default view to krajina.png and says where.
    expect_exit 0 "krajina without a display" -- env -u DISPLAY -u WAYLAND_DISPLAY "$krajina" "${small[@]}" --window 160x90
    [ -f krajina.png ] || fail "no krajina.png"
    grep -q "krajina.png" "$work/out" || fail "does not say where it wrote: $(cat "$work/out")"
    # The viewer starts on an adaptive method (not the reference grid); --method still chooses.
    grep -q "(geomipmap, τ = 2 px" "$work/out" || fail "the viewer does not start on geomipmap: $(cat "$work/out")"
    expect_exit 0 "view --method reference" -- env -u DISPLAY -u WAYLAND_DISPLAY "$krajina" view "${small[@]}" \
      --window 160x90 --method reference
    grep -q "(reference, " "$work/out" || fail "--method reference not taken: $(cat "$work/out")"
    ;;
  help)
    for sub in "" view render info generate mesh sky bake sun lab "bench flight" "bench sky" "bench bake"; do
      # shellcheck disable=SC2086
      expect_exit 0 "help $sub" -- "$krajina" $sub --help
      grep -qi "usage" "$work/out" || fail "'krajina $sub --help' prints no usage"
    done
    ;;
  scene_sun_spa)
    # The real sun through the scene options: the sidecar's angles are `krajina sun`'s for the same input.
    when=2026-06-21T06:30:00+05:45
    expect_exit 0 "render, spa sun" -- "$krajina" render "${small[@]}" --size 64x36 --sun-model spa --date "$when" \
      --lat 27.988 --lon 86.925 -o x.png
    expect_exit 0 "sun --json" -- "$krajina" sun --time "$when" --lat 27.988 --lon 86.925 --json
    cp "$work/out" sun.json
    python3 - x.json sun.json <<'PY' || fail "render's sun differs from krajina sun's"
import json, sys
got = json.load(open(sys.argv[1]))["sun"]
want = json.load(open(sys.argv[2]))
assert got["model"] == "spa", got
assert abs(got["azimuth_deg"] - want["azimuth_deg"]) < 1e-6, (got, want)
assert abs(got["elevation_deg"] - want["elevation_deg"]) < 1e-6, (got, want)
assert got["date"] == "2026-06-21T06:30:00+05:45", got
assert got["latitude_deg"] == 27.988 and got["longitude_deg"] == 86.925, got
assert 0 < got["elevation_deg"] < 30 and 45 < got["azimuth_deg"] < 90, got  # after sunrise, north of east
PY
    # A georeferenced map takes the real sun at its own centre when no site is named (here Jacksboro,
    # Tennessee, 36.4–36.7° N, 84.0–84.4° W; the settings' default site is Brno); --lat/--lon, or the
    # settings' latitude_deg, still win; the built-in map keeps the settings' site.
    if "$krajina" info "$data_dir/jacksboro_3s.tif" >/dev/null 2>&1; then
      dusk=2026-06-21T20:00:00-04:00
      expect_exit 0 "render a geotiff, spa sun" -- "$krajina" render "$data_dir/jacksboro_3s.tif" --size 64x36 \
        --sun-model spa --date "$dusk" --shadows off --no-ao -o g.png
      expect_exit 0 "sun at the map's centre" -- "$krajina" sun --time "$dusk" --lat 36.5893 --lon -84.2051 --json
      cp "$work/out" site.json
      expect_exit 0 "render a geotiff, spa sun at --lat/--lon" -- "$krajina" render "$data_dir/jacksboro_3s.tif" \
        --size 64x36 --sun-model spa --date "$dusk" --lat 27.988 --lon 86.925 --shadows off --no-ao -o l.png
      printf '[sun]\nlatitude_deg = 50.0\n' >site.toml
      expect_exit 0 "render a geotiff, spa sun at the settings' site" -- "$krajina" --config site.toml render \
        "$data_dir/jacksboro_3s.tif" --size 64x36 --sun-model spa --date "$dusk" --shadows off --no-ao -o t.png
      expect_exit 0 "render the built-in map, spa sun" -- "$krajina" render "${small[@]}" --size 64x36 \
        --sun-model spa --date "$dusk" -o b.png
      python3 - g.json site.json l.json t.json b.json <<'PY' || fail "the real sun's site"
import json, sys
g, want, l, t, b = (json.load(open(p)) for p in sys.argv[1:])
s = g["sun"]
assert 36.4 < s["latitude_deg"] < 36.7 and -84.4 < s["longitude_deg"] < -84.0, s
assert abs(s["elevation_deg"] - want["elevation_deg"]) < 0.01 and abs(s["azimuth_deg"] - want["azimuth_deg"]) < 0.01, (s, want)
assert 5 < s["elevation_deg"] < 15, s  # an hour before sunset in Tennessee; in Brno the sun is 16° below
assert l["sun"]["latitude_deg"] == 27.988 and l["sun"]["longitude_deg"] == 86.925, l["sun"]
assert t["sun"]["latitude_deg"] == 50.0 and t["sun"]["longitude_deg"] == 16.6, t["sun"]
assert b["sun"]["latitude_deg"] == 49.2 and b["sun"]["longitude_deg"] == 16.6, b["sun"]
PY
    fi
    # The manual sun records its angles only; the settings' model and place apply without options.
    expect_exit 0 "render, manual sun" -- "$krajina" render "${small[@]}" --size 64x36 --sun-azimuth 250 \
      --sun-elevation 10 -o m.png
    python3 -c "
import json; s = json.load(open('m.json'))['sun']
assert s == {'model': 'manual', 'azimuth_deg': 250, 'elevation_deg': 10}, s" || fail "manual sun sidecar"
    printf '[sun]\nmodel = "spa"\ndate = "%s"\nlatitude_deg = 27.988\nlongitude_deg = 86.925\n' "$when" >spa.toml
    printf '[lighting]\nshadows = "off"\nambient_occlusion = false\nmodel = "lightmap"\n[fog]\ndensity = 0.0003\n' >>spa.toml
    printf '[materials]\nmode = "vertex"\n' >>spa.toml
    expect_exit 0 "render, spa sun from the settings" -- "$krajina" --config spa.toml render "${small[@]}" \
      --size 64x36 -o s.png
    python3 - s.json sun.json <<'PY' || fail "the settings' sun and lighting"
import json, sys
j = json.load(open(sys.argv[1]))
want = json.load(open(sys.argv[2]))
assert abs(j["sun"]["azimuth_deg"] - want["azimuth_deg"]) < 1e-6, (j["sun"], want)
assert j["lighting"] == {"shadows": "off", "ambient_occlusion": False, "materials": "vertex", "lighting": "lightmap",
                         "fog_density_per_m": 0.0003, "splat_map": None}, j["lighting"]
PY
    # The command line over the settings: --shadows and --fog win, --sun-azimuth picks the manual sun.
    expect_exit 0 "render, options over the settings" -- "$krajina" --config spa.toml render "${small[@]}" \
      --size 64x36 -o o.png --shadows map --fog 0 --sun-azimuth 90 --materials detail --lighting per-pixel
    python3 -c "
import json; j = json.load(open('o.json'))
assert j['lighting']['shadows'] == 'map' and j['lighting']['fog_density_per_m'] == 0, j['lighting']
assert j['lighting']['materials'] == 'detail' and j['lighting']['lighting'] == 'per-pixel', j['lighting']
assert j['sun']['model'] == 'manual' and j['sun']['azimuth_deg'] == 90, j['sun']" || fail "options over settings"
    # The splat cache: off for render by default, on when asked; its JSON says so.
    expect_exit 0 "render with the splat cache" -- "$krajina" render "${small[@]}" --size 64x36 -o c.png --splat-cache on
    python3 -c "
import json; c = json.load(open('c.json'))['splat_cache']; d = json.load(open('o.json'))['splat_cache']
assert c['used'] and c['bytes'] > 0 and c['texels_filled'] > 0 and c['valid_levels'] > 0, c
assert not d['used'], d" || fail "render's splat cache JSON"
    expect_exit 2 "bench flight --camera without --path still" -- "$krajina" bench flight "${small[@]}" --frames 1 \
      --size 32x32 --camera 1,2,3
    expect_err_mentions "--path still"
    ;;
  scene_options)
    # Every scene option on every command that takes them; each entry of a list is one command line's worth,
    # split on spaces. The viewer runs one frame (headless without a display: its fallback renders the view).
    # Small procedural layers: each of these many runs builds the layer set (a Debug + ASan build's start-up).
    printf '[materials]\nlayer_size = 64\n' >layers.toml
    scene_commands=("render ${small[*]} --size 64x36 -o r.png" "bench flight ${small[*]} --frames 2 --size 64x36"
      "view ${small[*]} --window 64x36 --frames 1")
    scene_opts=("--sky gradient" "--sky-tier pixel" "--sun-shape disc" "--sun-size 2" "--exposure 2"
      "--fixed-exposure" "--no-aerial" "--shadows map" "--no-ao" "--fog 0.001" "--materials vertex"
      "--materials texture" "--materials detail" "--lighting lightmap" "--splat-cache on" "--splat-cache off")
    sun_opts=("--sun-model thesis" "--sun-model spa" "--date 2026-06-21T18:00:00+02:00" "--lat 27.988"
      "--lon 86.925" "--site-altitude 5000" "--sun-azimuth 200" "--sun-elevation 20")
    for command in "${scene_commands[@]}"; do
      for opt in "${scene_opts[@]}" "${sun_opts[@]}"; do
        # shellcheck disable=SC2086
        expect_exit 0 "$command $opt" -- "$krajina" --config layers.toml $command $opt
      done
    done
    # The sun part alone: bake, bench bake and the sky panorama.
    sun_commands=("bake --terrain-size 33 --out-dir maps" "sky --size 32x16 -o sky.png")
    for command in "${sun_commands[@]}"; do
      for opt in "${sun_opts[@]}"; do
        # shellcheck disable=SC2086
        expect_exit 0 "$command $opt" -- "$krajina" --config layers.toml $command $opt
      done
    done
    # The option reaches the frame: the thesis's sun at 18:00 sets in the west.
    expect_exit 0 "render, thesis sun" -- "$krajina" render "${small[@]}" --size 64x36 -o t.png --sun-model thesis \
      --date 2026-06-21T18:00:00+02:00
    python3 -c "
import json; s = json.load(open('t.json'))['sun']
assert s['model'] == 'thesis' and abs(s['azimuth_deg'] - 270) < 1e-6 and abs(s['elevation_deg']) < 1e-6, s" ||
      fail "thesis sun at 18:00"
    ;;
  scene_bad_input)
    # Bad scene input exits 2 and names the option (or the settings key), on every command that takes it.
    commands=("render ${small[*]} --size 32x32 -o x.png" "bench flight ${small[*]} --frames 1 --size 32x32"
      "view ${small[*]} --window 32x32 --frames 1")
    bad=("--date garbage|--date" "--lat 100|--lat" "--lon -200|--lon" "--site-altitude 1e6|--site-altitude"
      "--sun-model foo|--sun-model" "--shadows foo|--shadows" "--fog -1|--fog"
      "--materials plastic|--materials" "--lighting flat|--lighting" "--splat-cache maybe|--splat-cache"
      "--sun-model thesis --lat 10|--lat" "--sun-model spa --sun-azimuth 10|--sun-azimuth"
      "--sun-azimuth 10 --date 2026-06-21T10:00:00Z|--sun-model"
      "--sun-model spa --date 7000-01-01T00:00:00Z|--date")
    for command in "${commands[@]}" "bake --terrain-size 33 --out-dir maps"; do
      for case in "${bad[@]}"; do
        opt=${case%|*} named=${case#*|}
        case "$command:$opt" in bake*--shadows* | bake*--fog* | bake*--materials* | bake*--lighting* | bake*--splat-cache*) continue ;; esac  # bake takes the sun part only
        # shellcheck disable=SC2086
        expect_exit 2 "$command $opt" -- "$krajina" $command $opt
        expect_err_mentions "$named"
      done
    done
    [ ! -e x.png ] || fail "a refused render left an image"
    printf '[sun]\nlatitude_deg = 91\n' >sun.toml
    printf '[sun]\nmodel = "moon"\n' >model.toml
    printf '[sun]\ndate = "2026-06-21T10:00:00"\n' >date.toml
    printf '[lighting]\nshadows = "soft"\n' >shadows.toml
    printf '[lighting]\nambient_occlusion = 1\n' >ao.toml
    printf '[materials]\nlayer_size = 100\n' >layers.toml
    printf '[materials.layers]\nmoss = "x"\n' >moss.toml
    printf '[materials.layers]\nrock = "no/such/dir"\n' >missing.toml
    mkdir -p tex && printf 'not an image' >tex/Rock_Color.png
    printf '[materials.layers]\nrock = "tex"\n' >bad_image.toml
    for pair in "sun.toml|sun.toml:2:16: sun.latitude_deg" "model.toml|model.toml:2:9: sun.model" \
        "date.toml|date.toml:2:8: sun.date" "shadows.toml|shadows.toml:2:11: lighting.shadows" \
        "ao.toml|ao.toml:2:21: lighting.ambient_occlusion" "layers.toml|materials.layer_size" \
        "moss.toml|moss.toml:2:1: materials.layers.moss" "missing.toml|no/such/dir" \
        "bad_image.toml|tex/Rock_Color.png"; do
      file=${pair%|*} named=${pair#*|}
      for command in "${commands[@]}"; do
        # shellcheck disable=SC2086
        expect_exit 2 "--config $file $command" -- "$krajina" --config "$file" $command
        expect_err_mentions "$named"
      done
    done
    ;;
  splat_map)
    # A user's splat map from the settings, its path relative to the settings file: it reaches the renderer
    # (the JSON names it) and the bake's colour map; a control map naming no layer is one error naming it.
    mkdir -p cfg/paint
    python3 -c "
import struct, zlib
def chunk(t, d): return struct.pack('>I', len(d)) + t + d + struct.pack('>I', zlib.crc32(t + d))
raw = b''.join(b'\\0' + bytes([255, 0, 0, 0]) * 4 for _ in range(4))
open('cfg/paint/w.png', 'wb').write(b'\\x89PNG\\r\\n\\x1a\\n' + chunk(b'IHDR', struct.pack('>IIBBBBB', 4, 4, 8, 6, 0, 0, 0))
    + chunk(b'IDAT', zlib.compress(raw)) + chunk(b'IEND', b''))"
    printf '[materials]\nlayer_size = 64\nsplat_map = "paint/w.png"\n' >cfg/paint.toml
    expect_exit 0 "render with a splat map" -- "$krajina" --config cfg/paint.toml render --terrain-size 33 \
      --size 64x36 -o p.png --materials texture
    python3 -c "
import json; m = json.load(open('p.json'))['lighting']['splat_map']
assert m == 'cfg/paint/w.png', m" || fail "render's JSON does not name the splat map"
    expect_exit 0 "bake with a splat map" -- "$krajina" --config cfg/paint.toml bake --terrain-size 33 --no-ao \
      --out-dir painted --out-format png
    printf '[materials]\nlayer_size = 64\n' >cfg/plain.toml
    expect_exit 0 "bake without" -- "$krajina" --config cfg/plain.toml bake --terrain-size 33 --no-ao \
      --out-dir plain --out-format png
    cmp -s painted/colour.png plain/colour.png && fail "the splat map did not change the bake's colour map"
    cmp -s painted/light.png plain/light.png || fail "the splat map changed the light map"
    printf '[materials]\nlayer_size = 64\ncontrol_map = "paint/w.png"\n' >cfg/control.toml
    for command in "render --terrain-size 33 --size 64x36 -o c.png" "bake --terrain-size 33 --out-dir c"; do
      # shellcheck disable=SC2086
      expect_exit 2 "$command with a bad control map" -- "$krajina" --config cfg/control.toml $command
      expect_err_mentions "cfg/paint/w.png: texel (0, 0) names layer 255"
    done
    [ ! -e c.png ] || fail "a refused render left an image"
    ;;
  lab_quick)
    # The whole lab, small: every experiment's status, every CSV holds numbers, every plot is a PNG, the report
    # has a section per experiment with its numbers, and a rerun skips what is done.
    start=$(date +%s)
    expect_exit 0 "lab --quick" -- "$krajina" lab --out lab --quick
    echo "lab --quick took $(($(date +%s) - start)) s"
    "$krajina" lab --help >"$work/help"
    /usr/bin/python3 - lab <<'PY' || fail "lab output"
import csv, glob, json, os, re, sys
root = sys.argv[1]
meta = json.load(open(os.path.join(root, "meta.json")))
for k in ("cpu", "cores", "gl_renderer", "commit", "date", "terrain", "methods"):
    assert meta.get(k) not in (None, ""), k
names = ["table2", "table3", "graph1", "graph2", "graph3", "methods", "scaling", "sky", "fig41"]
md = open(os.path.join(root, "report.md")).read()
html = open(os.path.join(root, "report.html")).read()
roam = "roam" in meta["methods"]
plots = {"table2": ["table2.png"], "table3": ["table3.png"], "graph1": ["graph1.png"], "graph2": ["graph2.png"],
         "graph3": ["graph3.png"],
         "methods": ["methods_cost.png", "methods_quality.png"], "scaling": ["scaling.png"], "sky": ["sky.png"],
         "fig41": ["fig41.png"]}
for n in names:
    st = json.load(open(os.path.join(root, n, "status.json")))
    sections = re.findall(r"^## " + n + r": .*?(?=^## |\Z)", md, re.S | re.M)
    assert len(sections) == 1, f"report.md has no section {n}"
    assert f"id='{n}'" in html, f"report.html has no section {n}"
    if n in ("graph1", "graph2") and not roam:
        assert st["status"] == "not available" and "needs --method roam" in st["error"], st
        assert "not available" in sections[0] and "needs --method roam" in sections[0], sections[0]
        continue
    assert st["status"] == "ok", st
    csvs = glob.glob(os.path.join(root, n, "*.csv"))
    assert csvs, f"{n}: no CSV"
    for path in csvs:
        rows = list(csv.DictReader(open(path)))
        assert rows, f"{path}: no rows"
        for r in rows:
            if (r.get("note") or "").startswith("not available"):  # table3's error map before ROAM
                continue
            numbers = [v for v in r.values() if re.fullmatch(r"-?[0-9.]+(e[-+]?[0-9]+)?|inf", v or "")]
            assert numbers, f"{path}: a row without numbers: {r}"
    for p in plots[n]:
        data = open(os.path.join(root, n, p), "rb").read()
        assert data[:8] == b"\x89PNG\r\n\x1a\n" and len(data) > 2000, f"{n}/{p} is not a plot"
        assert f"({n}/{p})" in sections[0], f"report.md's {n} does not show {p}"
    table_rows = [l for l in sections[0].splitlines() if l.startswith("| ") and not l.startswith("|---")]
    assert len(table_rows) >= 2 and any(re.search(r"\| [0-9]", l) for l in table_rows[1:]), \
        f"{n}: the report's table holds no numbers"
    assert "failed" not in sections[0], sections[0]
# The metrics: PSNR and SSIM for every non-reference frame, popping against the reference's own change.
q = list(csv.DictReader(open(os.path.join(root, "methods", "quality.csv"))))
assert q and all(float(r["ssim"]) <= 1.0 and float(r["psnr_db"]) > 10 for r in q), q
methods = {r["method"] for r in q}
assert methods == set(meta["methods"]) - {"reference"}, methods
assert os.path.exists(os.path.join(root, "methods", "popping.csv"))
# The machine, commit and settings are in the report.
assert meta["gl_renderer"] in md and meta["commit"] in md
PY
    # A rerun skips the finished experiments (their results untouched) and --force reruns one.
    before=$(stat -c %Y lab/table2/status.json)
    sleep 1
    expect_exit 0 "lab rerun" -- "$krajina" lab --out lab --quick --no-report
    grep -q "table2: done before, skipped" "$work/out" || fail "rerun did not skip table2: $(head -3 "$work/out")"
    [ "$(stat -c %Y lab/table2/status.json)" = "$before" ] || fail "rerun rewrote table2"
    expect_exit 0 "lab --force" -- "$krajina" lab --out lab --quick --no-report --force --only table2
    [ "$(stat -c %Y lab/table2/status.json)" != "$before" ] || fail "--force did not rerun table2"
    ;;
  lab_bad_input)
    expect_exit 2 "lab unknown experiment" -- "$krajina" lab --out o --only table2,nope
    expect_err_mentions "unknown experiment 'nope'"
    [ -e o/table2 ] && fail "an unknown experiment still ran the others"
    expect_exit 2 "lab unwritable out" -- "$krajina" lab --out /proc/self/lab --only table2
    expect_err_mentions "/proc/self/lab"
    printf x >afile
    expect_exit 2 "lab out is a file" -- "$krajina" lab --out afile --only table2
    expect_err_mentions "afile"
    expect_exit 0 "generate tiny" -- "$krajina" generate -o tiny.png --size 33
    expect_exit 2 "lab heightmap too small" -- "$krajina" lab tiny.png --out o --only methods
    expect_err_mentions "too small for experiment methods"
    expect_exit 2 "lab missing heightmap" -- "$krajina" lab missing.png --out o
    expect_err_mentions "missing.png"
    # An experiment that fails (here: a settings file naming an unknown LOD method, which fig41 draws with) is
    # reported with its error while the others run; the exit code says something failed.
    printf '[terrain]\nmethod = "nope"\n' >bad.toml
    expect_exit 1 "lab with a failing experiment" -- "$krajina" --config bad.toml lab --out f --quick \
      --only table2,fig41
    grep -q "unknown LOD method 'nope'" f/report.md || fail "report.md lacks fig41's error: $(grep -A2 fig41 f/report.md)"
    grep -q '"status": "ok"' f/table2/status.json || fail "table2 did not run beside the failing fig41"
    grep -q "| none | 118656" f/report.md || fail "table2's numbers are not in the report"
    ;;
  infinite)
    # The endless procedural terrain (--infinite): a small window of small tiles, one frame and a short flight
    # that moves the window; the cache stays under its cap; what cannot stream is refused.
    inf=(--infinite --tile-size 65 --window-tiles 4)
    expect_exit 0 "render --infinite" -- "$krajina" render "${inf[@]}" --size 160x90 -o inf.png
    python3 - inf.json <<'PY' || fail "render --infinite sidecar"
import json, sys
j = json.load(open(sys.argv[1]))
i = j["infinite"]
assert j["method"] == "cdlod" and j["triangles"] > 0, j
assert 0 < i["cache_peak_bytes"] <= i["cache_cap_bytes"] and i["tiles_resident"] == 36, i  # 4² + a ring of 20
assert i["window_origin_m"] == [-1280.0, -1280.0], i  # the camera's tile is the window's third
assert j["lighting"]["shadows"] == "exact" and j["lighting"]["ambient_occlusion"] is True, j["lighting"]
assert j["terrain"]["width"] == 257, j["terrain"]
PY
    expect_exit 0 "render --infinite --shadows map --no-ao" -- "$krajina" render "${inf[@]}" --size 160x90 \
      --shadows map --no-ao -o inf_map.png
    python3 -c "import json; l=json.load(open('inf_map.json'))['lighting']; assert l['shadows']=='map' and l['ambient_occlusion'] is False, l" \
      || fail "--infinite --shadows map --no-ao not honoured"
    cmp -s inf.png inf_map.png && fail "--infinite: the frame with AO and exact shadows equals the one without"
    expect_exit 2 "--infinite bad --shadows" -- "$krajina" render "${inf[@]}" --shadows soft -o x.png
    expect_exit 0 "render --infinite far away" -- "$krajina" render "${inf[@]}" --size 64x36 -o far.png \
      --camera 1e6,900,-2e6
    python3 -c "import json; o=json.load(open('far.json'))['infinite']['window_origin_m']; assert o==[998400.0,-2001280.0], o" \
      || fail "the window is not around the far camera"
    # Paced at 20 fps (as a display would), so the window's worker has the time between the frames. A
    # sanitizer build's loaders run ~10× slower (measured: the window never moved at 20 fps, twice at 2 fps):
    # its test preset sets KRAJINA_TEST_SLOWDOWN, and the pace is slowed by that factor.
    fps=$((20 / ${KRAJINA_TEST_SLOWDOWN:-1}))
    [ "$fps" -ge 1 ] || fps=1
    expect_exit 0 "bench flight --infinite" -- "$krajina" bench flight "${inf[@]}" --size 64x36 --frames 40 \
      --speed 40 --fps "$fps" --csv f.csv
    grep -q "frames above 2× the median" out || fail "no hitch line: $(cat out)"
    grep -q "peak .* MiB of the 128.0 MiB cap" out || fail "no cache line: $(cat out)"
    python3 - f.csv <<'PY' || fail "the window never moved along the flight"
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
assert len(rows) == 40 and sum(int(r["window_moved"]) for r in rows) >= 2, [r["window_moved"] for r in rows]
PY
    # The far field (--far-field LEVEL, default 3): its pass, its own cache within its cap, its fog; off with 0.
    python3 - inf.json <<'PY' || fail "render --infinite far field"
import json, sys
j = json.load(open(sys.argv[1]))
f = j["infinite"]["far_field"]
assert "terrain beyond the window" in j["passes"], j["passes"]
assert f["level"] == 3 and f["triangles"] > 0 and 0 < f["cache_peak_bytes"] <= f["cache_cap_bytes"], f
assert f["tiles_resident"] == 100, f  # 8² + a ring of 36
assert abs(j["lighting"]["fog_density_per_m"] - 1.6094379124341003 / (3 * 64 * 8 * 10)) < 1e-12, j["lighting"]
PY
    expect_exit 0 "render --infinite --far-field 0" -- "$krajina" render "${inf[@]}" --size 64x36 --far-field 0 \
      -o nofar.png
    python3 -c "import json; j=json.load(open('nofar.json')); assert 'far_field' not in j['infinite'] and 'terrain beyond the window' not in j['passes'], j" \
      || fail "--far-field 0 still drew a far field"
    expect_exit 2 "--far-field 5" -- "$krajina" render "${inf[@]}" --far-field 5 -o x.png
    expect_err_mentions "--far-field"
    expect_exit 2 "--far-field too narrow" -- "$krajina" render "${inf[@]}" --far-field 1 --far-field-tiles 2 -o x.png
    expect_err_mentions "must exceed the fine window"
    # Windows too large to hold are refused before anything is loaded (kMaxWindowSamples: 8193² samples).
    expect_exit 2 "--window-tiles too large" -- "$krajina" render --infinite --window-tiles 32 --tile-size 513 -o x.png
    expect_err_mentions "a window of 16385² samples; at most 8193²"
    expect_exit 2 "--far-field-tiles too large" -- "$krajina" render --infinite --tile-size 513 --far-field-tiles 32 \
      -o x.png
    expect_err_mentions "a far window of 16385² samples; at most 8193²"
    expect_exit 2 "--infinite with geomipmap" -- "$krajina" render "${inf[@]}" --method geomipmap -o x.png
    expect_err_mentions "method 'geomipmap' cannot stream tiles"
    expect_exit 2 "--infinite bad tile size" -- "$krajina" render --infinite --tile-size 100 -o x.png
    expect_err_mentions "--tile-size 100: expected 2^n+1"
    expect_exit 2 "--infinite with a heightmap" -- "$krajina" render --infinite "$data_dir/jacksboro_3s.tif" -o x.png
    expect_err_mentions "cannot be given with it"
    expect_exit 2 "--infinite small cache" -- "$krajina" render "${inf[@]}" --tile-cache-mib 0.5 -o x.png
    expect_err_mentions "prefetch rings need 36 tiles"
    expect_exit 2 "--infinite --path auto" -- "$krajina" bench flight "${inf[@]}" --path auto --frames 2
    expect_err_mentions "flies --path straight"
    expect_exit 2 "bad --path" -- "$krajina" bench flight --path sideways --frames 2
    expect_err_mentions "expected auto, straight or still"
    # The straight path over a finite map too.
    expect_exit 0 "bench flight --path straight" -- "$krajina" bench flight "${small[@]}" --path straight \
      --size 64x36 --frames 5
    grep -q "straight path" out || fail "no straight-path line: $(cat out)"
    # The viewer without a display renders the start view of the infinite terrain.
    expect_exit 0 "view --infinite headless" -- env -u DISPLAY -u WAYLAND_DISPLAY "$krajina" view "${inf[@]}" \
      --window 64x36
    [ -f krajina.png ] || fail "view --infinite headless wrote no krajina.png"
    ;;
  tiles)
    # A heightmap streamed in tiles (--tiles, GDAL builds): a VRT mosaic of the real DEM fixture's two halves
    # renders byte for byte as the fixture loaded whole (cdlod, no shadows, no AO: what --tiles draws); a
    # flight over it with small tiles and a small cache moves the window and evicts; bad input is refused.
    if ! "$krajina" info "$data_dir/jacksboro_3s.tif" >/dev/null 2>&1; then echo "tiles: no GDAL, skipped"; exit 0; fi
    src="$data_dir/jacksboro_3s.tif"
    source_xml() {  # $1: x offset, $2: width
      printf '<SimpleSource><SourceFilename relativeToVRT="0">%s</SourceFilename><SourceBand>1</SourceBand>' "$src"
      printf '<SrcRect xOff="%s" yOff="0" xSize="%s" ySize="344"/><DstRect xOff="%s" yOff="0" xSize="%s" ySize="344"/></SimpleSource>\n' "$1" "$2" "$1" "$2"
    }
    vrt_head='<VRTDataset rasterXSize="403" rasterYSize="344"><SRS>EPSG:4326</SRS>
<GeoTransform>-8.4413749999999993e+01, 8.3333333333331593e-04, 0, 3.6732916666666668e+01, 0, -8.3333333333333968e-04</GeoTransform>'
    { echo "$vrt_head"; echo '<VRTRasterBand dataType="Int16" band="1">'; source_xml 0 200; source_xml 200 203
      echo '</VRTRasterBand></VRTDataset>'; } > mosaic.vrt
    expect_exit 0 "render --tiles" -- "$krajina" render mosaic.vrt --tiles --shadows off --no-ao --size 320x180 \
      -o tiles.png
    expect_exit 0 "render whole" -- "$krajina" render "$src" --method cdlod --shadows off --no-ao --size 320x180 \
      -o whole.png
    cmp -s tiles.png whole.png || fail "the streamed mosaic does not render as the raster loaded whole"
    # The real sun at the streamed raster's own centre, as for the raster loaded whole (scene_sun_spa).
    expect_exit 0 "render --tiles, spa sun" -- "$krajina" render mosaic.vrt --tiles --shadows off --no-ao \
      --size 64x36 --sun-model spa --date 2026-06-21T20:00:00-04:00 -o tiles_sun.png
    expect_exit 0 "render whole, spa sun" -- "$krajina" render "$src" --method cdlod --shadows off --no-ao \
      --size 64x36 --sun-model spa --date 2026-06-21T20:00:00-04:00 -o whole_sun.png
    python3 - tiles_sun.json whole_sun.json <<'PY' || fail "--tiles: the real sun's site"
import json, sys
t, w = (json.load(open(p))["sun"] for p in sys.argv[1:])
assert 36.4 < t["latitude_deg"] < 36.7 and -84.4 < t["longitude_deg"] < -84.0, t
assert abs(t["latitude_deg"] - w["latitude_deg"]) < 1e-6 and abs(t["longitude_deg"] - w["longitude_deg"]) < 1e-6, (t, w)
PY
    # With the defaults (exact shadows, AO baked per tile with a 64-sample border) against the whole load's
    # own bake and sweep: at most 0.5 % of the channels differ by more than 2, none by more than 8; and the
    # frame differs from the one without shadows and AO (they are drawn).
    expect_exit 0 "render --tiles lit" -- "$krajina" render mosaic.vrt --tiles --size 320x180 -o tiles_lit.png
    expect_exit 0 "render whole lit" -- "$krajina" render "$src" --method cdlod --size 320x180 -o whole_lit.png
    write_png_rgb_py
    python3 - tiles_lit.png whole_lit.png tiles.png <<'PY' || fail "--tiles with AO and shadows: not the whole load's frame"
import sys
from png_rgb import rgb
_, _, a = rgb(sys.argv[1])
_, _, b = rgb(sys.argv[2])
_, _, unlit = rgb(sys.argv[3])
d = [abs(x - y) for ra, rb in zip(a, b) for x, y in zip(ra, rb)]
over = sum(v > 2 for v in d)
print("--tiles lit against the whole load: %d of %d channels differ by more than 2, max %d" % (over, len(d), max(d)))
assert over <= len(d) // 200 and max(d) <= 8, (over, max(d))
lit = sum(x != y for ra, rb in zip(a, unlit) for x, y in zip(ra, rb))
print("--tiles: %d channels differ from the frame without shadows and AO" % lit)
assert lit > len(d) // 50, lit  # the default sun is high: 5.8 % measured
PY
    python3 - tiles.json <<'PY' || fail "render --tiles sidecar"
import json, sys
j = json.load(open(sys.argv[1]))
t = j["tiles"]
assert j["method"] == "cdlod" and (j["terrain"]["width"], j["terrain"]["height"]) == (403, 344), j["terrain"]
assert t["tiles_resident"] == 16 and t["window_origin_m"] == [0.0, 0.0], t  # 4 × 4 tiles of 129 hold it
assert "mosaic.vrt" in t["source"], t
PY
    # Tiles of 33 samples (13 × 11 of them, 0.68 MiB) under a 0.25 MiB cap; paced so the window's worker keeps up;
    # without the per-tile AO bakes (as the --infinite flight above: the loaders fell behind in the sanitizer
    # build).
    expect_exit 0 "bench flight --tiles" -- "$krajina" bench flight mosaic.vrt --tiles --tile-size 33 \
      --window-tiles 4 --tile-cache-mib 0.25 --size 64x36 --frames 40 --speed 900 --fps 20 --no-ao --shadows off \
      --csv f.csv
    grep -q "tiles: GDAL raster" out || fail "no tiles line: $(cat out)"
    python3 - out f.csv <<'PY' || fail "the flight over the mosaic"
import csv, re, sys
text = open(sys.argv[1]).read()
m = re.search(r"tile cache: (\d+) loaded, (\d+) evicted, .* peak ([\d.]+) MiB of the ([\d.]+) MiB cap", text)
assert m and int(m.group(2)) > 0 and float(m.group(3)) <= float(m.group(4)), text
rows = list(csv.DictReader(open(sys.argv[2])))
assert sum(int(r["window_moved"]) for r in rows) >= 2, [r["window_moved"] for r in rows]
PY
    # The same flight with a window move's uploads spread over frames (52 KiB each; a 129² window uploads
    # about 283 KiB): each frame's slice within the budget (one 516-byte row beyond it at most), several
    # slices per move, and the window still moves.
    expect_exit 0 "bench flight --tiles --tile-upload-mib 0.05" -- "$krajina" bench flight mosaic.vrt --tiles \
      --tile-size 33 --window-tiles 4 --tile-cache-mib 0.25 --size 64x36 --frames 40 --speed 900 --fps 20 \
      --no-ao --shadows off --tile-upload-mib 0.05 --csv g.csv
    grep -q "window uploads: .* frames uploaded a slice (at most .* MiB, --tile-upload-mib 0.05)" out \
      || fail "no window uploads line: $(cat out)"
    python3 - g.csv <<'PY' || fail "the uploads were not spread over frames"
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
moves = sum(int(r["window_moved"]) for r in rows)
slices = [int(r["upload_bytes"]) for r in rows if int(r["upload_bytes"]) > 0]
assert moves >= 1 and len(slices) >= 4 * moves, (moves, slices)
assert max(slices) <= int(0.05 * 1048576) + 129 * 4, max(slices)
PY
    expect_exit 2 "--tile-upload-mib -1" -- "$krajina" render mosaic.vrt --tiles --tile-upload-mib -1 -o x.png
    expect_err_mentions "--tile-upload-mib"
    expect_exit 0 "view --tiles headless" -- env -u DISPLAY -u WAYLAND_DISPLAY "$krajina" view mosaic.vrt --tiles \
      --window 64x36
    [ -f krajina.png ] || fail "view --tiles headless wrote no krajina.png"
    # Bad input: one clear error each, exit 2.
    expect_exit 2 "whole load over --max-gib" -- "$krajina" render mosaic.vrt --max-gib 0.0001 -o x.png
    expect_err_mentions "over the limit of 107374 bytes (--max-gib); .* with --tiles"
    expect_exit 2 "--tiles missing file" -- "$krajina" render --tiles nope.vrt -o x.png
    expect_err_mentions "nope.vrt: no such file or directory"
    { echo "$vrt_head"; echo '<VRTRasterBand dataType="Int16" band="1">'; source_xml 0 200
      echo '<SimpleSource><SourceFilename relativeToVRT="1">gone.tif</SourceFilename><SourceBand>1</SourceBand></SimpleSource>'
      echo '</VRTRasterBand></VRTDataset>'; } > broken.vrt
    expect_exit 2 "--tiles VRT naming a missing source" -- "$krajina" render --tiles broken.vrt -o x.png
    expect_err_mentions "broken.vrt: the VRT names a source that does not exist: '.*gone.tif'"
    { echo "$vrt_head"; echo '<VRTRasterBand dataType="Float32" band="1"><NoDataValue>-7</NoDataValue>'
      printf '<ComplexSource><SourceFilename relativeToVRT="0">%s</SourceFilename><SourceBand>1</SourceBand>' "$src"
      echo '<ScaleOffset>-7</ScaleOffset><ScaleRatio>0</ScaleRatio></ComplexSource></VRTRasterBand></VRTDataset>'; } > void.vrt
    expect_exit 2 "--tiles all NoData" -- "$krajina" render --tiles void.vrt -o x.png
    expect_err_mentions "void.vrt: no data at all"
    mkdir empty mixed && cp "$src" "$data_dir/topobathy_2m.tif" mixed/
    expect_exit 2 "--tiles empty directory" -- "$krajina" render --tiles empty -o x.png
    expect_err_mentions "empty: no data at all: the directory holds no .hgt"
    expect_exit 2 "--tiles mismatched spacing" -- "$krajina" render --tiles mixed -o x.png
    expect_err_mentions "mixed: mismatched spacing: 'jacksboro_3s.tif' has pixels of"
    expect_exit 2 "--tiles without a path" -- "$krajina" render --tiles -o x.png
    expect_err_mentions "give its path"
    expect_exit 2 "--tiles and --infinite" -- "$krajina" render --tiles --infinite mosaic.vrt -o x.png
    expect_err_mentions "give one"
    expect_exit 2 "--tiles with geomipmap" -- "$krajina" render --tiles mosaic.vrt --method geomipmap -o x.png
    expect_err_mentions "--tiles: method 'geomipmap' cannot stream tiles"
    expect_exit 2 "--tiles --flip" -- "$krajina" render --tiles mosaic.vrt --flip -o x.png
    expect_err_mentions "--flip is not supported"
    expect_exit 2 "--tiles --path auto" -- "$krajina" bench flight --tiles mosaic.vrt --path auto --frames 2
    expect_err_mentions "flies --path straight"
    ;;
  nodata)
    # --nodata hole (GDAL builds): a VRT of the DEM fixture with a 120 × 80 NoData block renders with the sky
    # through the block, and filled with --nodata fill (the default); a raster without voids renders the same
    # either way (no hole program); info reports the void fraction; bad input exits 2.
    if ! "$krajina" info "$data_dir/jacksboro_3s.tif" >/dev/null 2>&1; then echo "nodata: no GDAL, skipped"; exit 0; fi
    src="$data_dir/jacksboro_3s.tif"
    piece() { printf '<SimpleSource><SourceFilename relativeToVRT="0">%s</SourceFilename><SourceBand>1</SourceBand><SrcRect xOff="%s" yOff="%s" xSize="%s" ySize="%s"/><DstRect xOff="%s" yOff="%s" xSize="%s" ySize="%s"/></SimpleSource>\n' "$src" "$1" "$2" "$3" "$4" "$1" "$2" "$3" "$4"; }
    { echo '<VRTDataset rasterXSize="403" rasterYSize="344"><SRS>EPSG:4326</SRS>
<GeoTransform>-8.4413749999999993e+01, 8.3333333333331593e-04, 0, 3.6732916666666668e+01, 0, -8.3333333333333968e-04</GeoTransform>'
      echo '<VRTRasterBand dataType="Int16" band="1"><NoDataValue>-32768</NoDataValue>'
      piece 0 0 403 130; piece 0 130 150 80; piece 270 130 133 80; piece 0 210 403 134  # columns 150..269, rows 130..209 void
      echo '</VRTRasterBand></VRTDataset>'; } > hole.vrt
    expect_exit 0 "info" -- "$krajina" info hole.vrt
    grep -q "voids:      9600 (6.925 % of the samples; filled by interpolation)" out || fail "info: $(cat out)"
    expect_exit 0 "info --nodata hole --json" -- "$krajina" info hole.vrt --nodata hole --json
    python3 -c "import json,sys; j=json.load(open(sys.argv[1])); assert j['voids']==9600 and abs(j['void_fraction']-9600/(403*344))<1e-12, j" out \
      || fail "info --json: $(cat out)"
    expect_exit 0 "render --nodata hole" -- "$krajina" render hole.vrt --nodata hole --size 320x180 -o hole.png
    expect_exit 0 "render --nodata fill" -- "$krajina" render hole.vrt --nodata fill --size 320x180 -o fill.png
    expect_exit 0 "render (default)" -- "$krajina" render hole.vrt --size 320x180 -o default.png
    cmp -s fill.png default.png || fail "--nodata fill is not the default"
    write_png_rgb_py
    python3 - hole.png fill.png <<'PY' || fail "the hole does not show the sky"
import sys
from png_rgb import rgb
w, h, hole = rgb(sys.argv[1])
_, _, fill = rgb(sys.argv[2])
opened = sky = 0
for y in range(h):
    for x in range(w):
        a, b = hole[y][3 * x:3 * x + 3], fill[y][3 * x:3 * x + 3]
        if max(abs(a[k] - b[k]) for k in range(3)) > 24:
            opened += 1
            sky += a[2] > a[1] and a[2] > a[0]  # blue: the sky, where the terrain is green or brown
assert opened > w * h // 50 and sky > 0.95 * opened, (opened, sky)
PY
    expect_exit 0 "render no voids --nodata hole" -- "$krajina" render "$src" --nodata hole --size 160x90 -o a.png
    expect_exit 0 "render no voids" -- "$krajina" render "$src" --size 160x90 -o b.png
    cmp -s a.png b.png || fail "--nodata hole changed a raster without voids"
    expect_exit 2 "--nodata unknown" -- "$krajina" render hole.vrt --nodata bogus -o x.png
    expect_err_mentions "--nodata: bogus not in {fill,hole}"
    expect_exit 2 "--nodata hole --nodata-height" -- "$krajina" render hole.vrt --nodata hole --nodata-height 3 -o x.png
    expect_err_mentions "a void is either a hole or at that height"
    # Streamed (--tiles): each tile carries its void mask into the window's; the holes are the whole load's
    # (drawn by the same method, shadows and AO off, as --tiles draws). The heights under and at the rim of
    # a hole are filled per tile (from a 32-sample margin), not over the whole raster, so the rim may differ
    # by a few pixels: at most 1 % of the pixels the hole opens.
    expect_exit 0 "render --tiles --nodata hole" -- "$krajina" render hole.vrt --tiles --nodata hole --shadows off --no-ao --size 320x180 -o tiles_hole.png
    expect_exit 0 "render --tiles" -- "$krajina" render hole.vrt --tiles --shadows off --no-ao --size 320x180 -o tiles_fill.png
    expect_exit 0 "render whole --nodata hole, cdlod" -- "$krajina" render hole.vrt --nodata hole --method cdlod --shadows off --no-ao --size 320x180 -o whole_hole.png
    python3 - tiles_hole.png tiles_fill.png whole_hole.png <<'PY' || fail "--tiles --nodata hole: not the whole load's holes"
import sys
from png_rgb import rgb
w, h, tiles = rgb(sys.argv[1])
_, _, fill = rgb(sys.argv[2])
_, _, whole = rgb(sys.argv[3])
def px(img, x, y): return img[y][3 * x:3 * x + 3]
def far(a, b): return max(abs(a[k] - b[k]) for k in range(3)) > 24
opened = sum(far(px(tiles, x, y), px(fill, x, y)) for y in range(h) for x in range(w))
other = sum(far(px(tiles, x, y), px(whole, x, y)) for y in range(h) for x in range(w))
print("--tiles --nodata hole: %d pixels opened, %d differ from the whole load" % (opened, other))
assert opened > w * h // 50 and other <= opened // 100, (opened, other)
PY
    ;;
  *) echo "unknown test $name"; exit 1 ;;
esac

if [ "$failures" -ne 0 ]; then echo "$name: $failures failure(s)"; exit 1; fi
echo "$name: ok"
