#!/usr/bin/env bash
# The --tiles measurement of the README ("Mosaics and rasters larger than memory"): writes two VRT mosaics of
# copies of the real DEM fixture core/tests/data/jacksboro_3s.tif (15 × 17 copies, 16.9× an 8 MiB cap; 3 × 3
# copies, under it) and flies bench flight --path straight over each, printing the summary and the process's
# peak RSS. Needs a krajina built with GDAL and /usr/bin/time.
#   scripts/tiles_flight.sh [KRAJINA] [FRAMES] [MOSAICS] [BENCH ARGS…]
# MOSAICS: "big small" (the default), "big" or "small"; BENCH ARGS go to bench flight after the script's
# own (e.g. --tile-upload-mib 0 --csv f.csv). TILE_CACHE_MIB (default 8) sets the cap: with AO (the default)
# each tile also holds its sky visibility, and the window of 324 tiles of 65² needs 8.2 MiB (9 suffices; 8
# with --no-ao). BIG_EW (default 15) sets the big mosaic's copies east–west (17: 289 copies, 152.8 MiB of
# heights, 17.0× a 9 MiB cap).
set -euo pipefail
krajina=${1:-build/ci/krajina}
frames=${2:-400}
mosaics=${3:-big small}
shift $(($# < 3 ? $# : 3))
fixture="$(cd "$(dirname "$0")/../core/tests/data" && pwd)/jacksboro_3s.tif"
work=$(mktemp -d "${TMPDIR:-/tmp}/krajina-tiles-flight.XXXXXX")
trap 'rm -rf "$work"' EXIT

mosaic() {  # $1: file, $2: copies east-west, $3: copies north-south
  {
    printf '<VRTDataset rasterXSize="%d" rasterYSize="%d"><SRS>EPSG:4326</SRS>\n' $((403 * $2)) $((344 * $3))
    printf '<GeoTransform>-8.4413749999999993e+01, 8.3333333333331593e-04, 0, 3.6732916666666668e+01, 0, -8.3333333333333968e-04</GeoTransform>\n'
    printf '<VRTRasterBand dataType="Int16" band="1">\n'
    for ((r = 0; r < $3; ++r)); do
      for ((c = 0; c < $2; ++c)); do
        printf '<SimpleSource><SourceFilename relativeToVRT="0">%s</SourceFilename><SourceBand>1</SourceBand>' "$fixture"
        printf '<SrcRect xOff="0" yOff="0" xSize="403" ySize="344"/><DstRect xOff="%d" yOff="%d" xSize="403" ySize="344"/></SimpleSource>\n' \
          $((c * 403)) $((r * 344))
      done
    done
    printf '</VRTRasterBand></VRTDataset>\n'
  } > "$1"
}
mosaic "$work/big.vrt" "${BIG_EW:-15}" 17
mosaic "$work/small.vrt" 3 3
for m in $mosaics; do
  echo "== $m.vrt"
  LP_NUM_THREADS=${LP_NUM_THREADS:-2} /usr/bin/time -f "peak RSS %M KiB, %e s" "$krajina" bench flight "$work/$m.vrt" \
    --tiles --tile-size 65 --window-tiles 16 --tile-cache-mib "${TILE_CACHE_MIB:-8}" --size 320x180 --frames "$frames" --speed 150 "$@"
done
