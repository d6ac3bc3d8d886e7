#!/usr/bin/env bash
# The viewer's tests that run the real program.
#   viewer_test.sh KRAJINA            the windowed viewer under Xvfb (30 frames, then 5 with other scene
#                                     options): it must open a GL 4.5 window, draw, and exit 0 with no GL
#                                     errors
#   viewer_test.sh KRAJINA keys README
#                                     README's "Viewer controls" table must be exactly `krajina view --keys`
#                                     (the key table the viewer dispatches on)
set -euo pipefail
krajina="$1"
mode="${2:-frames}"

if [ "$mode" = keys ]; then
  readme="$3"
  keys=$("$krajina" view --keys)
  [ -n "$keys" ] || { echo "krajina view --keys printed nothing"; exit 1; }
  # The section's table: its lines starting with '|', between its heading and the next heading.
  section=$(awk '/^## /{in_section = ($0 == "## Viewer controls")} in_section && /^\|/' "$readme")
  [ -n "$section" ] || { echo "$readme has no table under '## Viewer controls'"; exit 1; }
  if ! diff -u <(printf '%s\n' "$section") <(printf '%s\n' "$keys"); then
    echo "README's 'Viewer controls' differs from 'krajina view --keys' (- README, + the key table)"
    exit 1
  fi
  echo "viewer keys: README matches ($(printf '%s\n' "$keys" | wc -l) lines)"
  exit 0
fi

work=$(mktemp -d "${TMPDIR:-/tmp}/krajina-viewer.XXXXXX")
trap 'rm -rf "$work"' EXIT
cd "$work"
# view ARGS... EXPECTED_FRAMES: runs the windowed viewer, which must report that many frames and no GL error.
view() {
  local frames="${*: -1}"
  xvfb-run -a -s "-screen 0 1280x720x24" "$krajina" view --terrain-size 129 --window 320x180 "${@:1:$#-1}" \
    --frames "$frames" >out 2>err || { echo "viewer failed ($*):"; cat out err; exit 1; }
  cat out
  grep -q "viewer: $frames frames" out || { echo "viewer did not report $frames frames ($*)"; cat err; exit 1; }
  if grep -q "GL error" err; then echo "GL errors ($*):"; cat err; exit 1; fi
}
view 30
# The day cycle's other suns through core's SunSource, another method, the GPU shadow map.
view --sun-model spa --date 2026-06-21T20:30:00+02:00 --method cdlod --shadows map 5
view --sun-model thesis --method geomipmap --no-ao --fog 0.0005 5
# A fixed render scale: the frame at half the window's size, upscaled by the resolve.
view --render-scale 0.5 5
# The endless terrain streamed around the camera.
view --infinite --tile-size 65 --window-tiles 4 5
