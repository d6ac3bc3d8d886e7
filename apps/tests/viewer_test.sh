#!/usr/bin/env bash
# The windowed viewer under Xvfb for 30 frames: it must open a GL 4.5 window, draw, and exit 0 with no GL errors.
set -euo pipefail
krajina="$1"
work=$(mktemp -d "${TMPDIR:-/tmp}/krajina-viewer.XXXXXX")
trap 'rm -rf "$work"' EXIT
cd "$work"
xvfb-run -a -s "-screen 0 1280x720x24" "$krajina" view --terrain-size 129 --frames 30 --window 320x180 >out 2>err || {
  echo "viewer failed:"; cat out err; exit 1; }
cat out
grep -q "viewer: 30 frames" out || { echo "viewer did not report 30 frames"; cat err; exit 1; }
if grep -q "GL error" err; then echo "GL errors:"; cat err; exit 1; fi
