// Shared by the GL tests: one headless context per test binary, and a synthetic terrain.
#pragma once

#include <cmath>
#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

#include <stb/stb_image_write.h>

#include <gtest/gtest.h>

#include "krajina/core/heightfield.h"
#include "krajina/gl/context.h"

namespace krajina::gl::testing {

inline HeadlessContext& context() {
  static std::unique_ptr<HeadlessContext> ctx = [] {
    auto made = HeadlessContext::create();
    if (!made) {
      ADD_FAILURE() << made.error().message;
      return std::unique_ptr<HeadlessContext>();
    }
    return std::move(*made);
  }();
  return *ctx;
}

// Rolling hills with a ridge: 257² samples, 20 m spacing (5.12 km), heights 0..~600 m.
inline Heightfield hills() {
  const int n = 257;
  Heightfield f(n, n, 20.0f);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const float x = float(i) / float(n - 1), z = float(j) / float(n - 1);
      f.at(i, j) = 250.0f + 150.0f * std::sin(x * 9.0f) * std::cos(z * 7.0f) +
                   300.0f * std::exp(-40.0f * (z - 0.45f) * (z - 0.45f));
    }
  f.updateRange();
  return f;
}

// With KRAJINA_TEST_OUTPUT_DIR set, writes a test's render there as <name>.png, to look at.
inline void saveForInspection(const std::string& name, const std::vector<std::uint8_t>& rgb, int w, int h) {
  const char* dir = std::getenv("KRAJINA_TEST_OUTPUT_DIR");
  if (!dir || !*dir) return;
  const std::string path = std::string(dir) + "/" + name + ".png";
  stbi_write_png(path.c_str(), w, h, 3, rgb.data(), w * 3);
}

}  // namespace krajina::gl::testing
