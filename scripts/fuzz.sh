#!/usr/bin/env bash
# Fuzzes each heightmap loader and the settings parser with libFuzzer for a while (issue 16 item 7).
# Usage: scripts/fuzz.sh [SECONDS_PER_HARNESS=60] [HARNESS...]   (harnesses: png terrain-rgb terrarium raw hgt
# gdal settings; default all). Needs clang-14 and libfuzzer-14-dev (Debian). Builds krajina_core alone with
# clang, ASan and UBSan in build/fuzz (-DKRAJINA_FUZZ=ON, not part of the default build), makes seed corpora
# from the repository's fixtures and small generated files, runs each harness, and prints per harness the
# executions and the findings (crash-/leak-/timeout- files kept in build/fuzz/findings/<harness>/). Fixed
# findings are kept in core/fuzz/regressions/<harness>/ and replayed first: a harness given files runs each
# once (`build/fuzz/core/krajina_fuzz_gdal core/fuzz/regressions/gdal/*`).
set -euo pipefail
seconds="${1:-60}"
shift || true
here="$(cd "$(dirname "$0")/.." && pwd)"
build="$here/build/fuzz"
harnesses=("$@")
[ ${#harnesses[@]} -gt 0 ] || harnesses=(png terrain-rgb terrarium raw hgt gdal settings)

if [ ! -f "$build/CMakeCache.txt" ]; then
  CC=clang-14 CXX=clang++-14 cmake -S "$here" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DKRAJINA_FUZZ=ON \
    -DKRAJINA_CORE_ONLY=ON -DKRAJINA_BUILD_TESTS=OFF -DKRAJINA_BUILD_BENCHMARKS=OFF >/dev/null
fi
cmake --build "$build" -j"$(nproc)" >/dev/null

# Seeds: the real DEM fixtures for GDAL; tiny valid files of each native format, written here.
seeds="$build/seeds"
rm -rf "$seeds"
mkdir -p "$seeds"/{png,terrain-rgb,terrarium,raw,hgt,gdal,settings}
cp "$here"/core/tests/data/*.tif "$seeds/gdal/"
cp "$here/examples/krajina.toml" "$seeds/settings/"
printf '[sun]\nmodel = "spa"\ndate = "2003-10-17T12:30:30-07:00"\n[fog]\ndensity = 0.0\n' >"$seeds/settings/spa.toml"
python3 - "$seeds" <<'PY'
import struct, sys, zlib
out = sys.argv[1]
def png(path, w, h, bits, colour, rows):
    def chunk(t, d):
        return struct.pack(">I", len(d)) + t + d + struct.pack(">I", zlib.crc32(t + d) & 0xFFFFFFFF)
    raw = b"".join(b"\0" + r for r in rows)
    data = b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, bits, colour, 0, 0, 0))
    data += chunk(b"IDAT", zlib.compress(raw)) + chunk(b"IEND", b"")
    open(path, "wb").write(data)
png(f"{out}/png/grey16.png", 17, 9, 16, 0, [b"".join(struct.pack(">H", (i * 3000 + j * 700) % 65536) for i in range(17)) for j in range(9)])
png(f"{out}/png/grey8.png", 8, 8, 8, 0, [bytes((i * 30 + j) % 256 for i in range(8)) for j in range(8)])
rgb = [bytes(v for i in range(9) for v in (1, 134, (i * 20 + j) % 256)) for j in range(7)]
png(f"{out}/terrain-rgb/rgb.png", 9, 7, 8, 2, rgb)
png(f"{out}/terrarium/rgb.png", 9, 7, 8, 2, [bytes(v for i in range(9) for v in (128, i * 10, j * 30)) for j in range(7)])
open(f"{out}/raw/r16.raw", "wb").write(b"\x01" + bytes((k * 7) % 256 for k in range(33 * 33 * 2 - 1)))
open(f"{out}/raw/r8.raw", "wb").write(bytes((k * 13) % 256 for k in range(17 * 17)))
open(f"{out}/hgt/N45E006.hgt", "wb").write(b"".join(struct.pack(">h", ((k % 1201) + (k // 1201)) % 3000 - 50) for k in range(1201 * 1201)))
PY

for h in "${harnesses[@]}"; do  # the fixed findings must stay fixed
  [ -d "$here/core/fuzz/regressions/$h" ] || continue
  "$build/core/krajina_fuzz_$h" "$here/core/fuzz/regressions/$h"/* >/dev/null 2>&1 || { echo "regression in $h"; exit 1; }
done
printf '| harness | seconds | executions | findings |\n|---|---|---|---|\n'
for h in "${harnesses[@]}"; do
  bin="$build/core/krajina_fuzz_$h"
  corpus="$build/corpus/$h"
  findings="$build/findings/$h"
  rm -rf "$findings"  # this run's findings only
  mkdir -p "$corpus" "$findings" "$build/tmp"
  log="$build/fuzz-$h.log"
  # -rss_limit_mb: the loaders' own limit is 64 MiB of heights here; 2 GiB leaves room for ASan.
  TMPDIR="$build/tmp" "$bin" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 \
    -artifact_prefix="$findings/" "$corpus" "$seeds/$h" >"$log" 2>&1 || true
  execs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' || echo "?")
  found=$(find "$findings" -maxdepth 1 \( -name 'crash-*' -o -name 'leak-*' -o -name 'timeout-*' -o -name 'oom-*' \) | wc -l)
  printf '| %s | %s | %s | %s |\n' "$h" "$seconds" "$execs" "$found"
done
