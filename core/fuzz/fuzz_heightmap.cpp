// libFuzzer harness for one heightmap format (KRAJINA_FUZZ_FORMAT: png, terrain-rgb, terrarium, raw, hgt,
// gdal): the input is written to a file in the fuzzer's temporary directory and loaded through
// loadHeightmap with that format forced. The loader must return a value or an Error, never crash, hang or
// allocate past LoadOptions::maxBytes (64 MiB here, so a claimed huge raster is refused, not attempted).
// Built by -DKRAJINA_FUZZ=ON (scripts/fuzz.sh); without libFuzzer, fuzz_replay_main.cpp replays a corpus.
#include <unistd.h>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>

#include "krajina/core/heightmap_io.h"

#ifndef KRAJINA_FUZZ_FORMAT
#error "define KRAJINA_FUZZ_FORMAT"
#endif

namespace {

// .hgt needs its extension for nothing (the format is forced) but a tile name gives it a position to parse.
std::string inputPath() {
  const char* dir = std::getenv("TMPDIR");
  const std::string name = std::string(KRAJINA_FUZZ_FORMAT) == "hgt" ? "N45E006.hgt" : "input.bin";
  return std::string(dir && *dir ? dir : "/tmp") + "/krajina-fuzz-" + std::to_string(getpid()) + "-" + name;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::string path = inputPath();
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), std::streamsize(size));
  }
  krajina::LoadOptions options;
  bool known = false;
  options.format = krajina::parseHeightmapFormat(KRAJINA_FUZZ_FORMAT, &known);
  options.maxBytes = std::size_t(64) << 20;
  if (std::string(KRAJINA_FUZZ_FORMAT) == "raw") {
    // The first byte picks the bit depth and endianness, so one corpus covers the raw variants.
    const int bits[] = {8, 16, 32};
    options.raw.bits = size > 0 ? bits[data[0] % 3] : 16;
    options.raw.bigEndian = size > 0 && (data[0] & 4) != 0;
  }
  auto loaded = krajina::loadHeightmap(path, options);
  if (loaded) {
    // A loaded field is well formed: the sizes agree and every height is finite (voids were filled).
    const auto& f = loaded->field;
    if (f.sampleCount() != std::size_t(f.width()) * std::size_t(f.height())) __builtin_trap();
    for (float h : f.heights())
      if (!std::isfinite(h)) __builtin_trap();
  }
  return 0;
}
