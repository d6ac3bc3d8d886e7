#!/usr/bin/env bash
# The whole `krajina bake --no-ao` process against `gdaldem hillshade` on the same 1201² GeoTIFF (issue 16
# item 4), interleaved runs, medians and minima of the wall time. The GeoTIFF is the Jacksboro fixture
# resampled to 1201 × 1201 (gdalwarp, cubic): a 3" SRTM tile's sample count. Needs gdal-bin.
# Usage: scripts/bake_vs_gdaldem.sh <path-to-krajina> [runs]
set -euo pipefail
krajina="$1"
runs="${2:-11}"
here="$(cd "$(dirname "$0")/.." && pwd)"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
gdalwarp -q -ts 1201 1201 -r cubic "$here/core/tests/data/jacksboro_3s.tif" "$work/dem.tif"
t() { local s e; s=$(date +%s.%N); "$@" >/dev/null 2>&1; e=$(date +%s.%N); echo "$e - $s" | bc; }
for i in $(seq "$runs"); do
  echo "tif $(t "$krajina" -q bake "$work/dem.tif" --no-ao --out-dir "$work/tif")"
  echo "png $(t "$krajina" -q bake "$work/dem.tif" --no-ao --out-format png --out-dir "$work/png")"
  echo "gdaldem $(t gdaldem hillshade -q "$work/dem.tif" "$work/hs.tif")"
done | sort -k1,1 -k2,2n | awk '{v[$1]=v[$1]" "$2; n[$1]++} END {for (k in v) {split(substr(v[k],2),a," "); printf "%-8s median %.3f s  min %.3f s  (%d runs)\n", k, a[int((n[k]+1)/2)], a[1], n[k]}}'
