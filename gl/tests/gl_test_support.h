// Shared by the GL tests: one headless context per test binary, and a synthetic terrain.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

#include <stb/stb_image_write.h>

#include <gtest/gtest.h>

#include "krajina/core/display_transform.h"
#include "krajina/core/heightfield.h"
#include "krajina/core/lod.h"
#include "krajina/gl/context.h"
#include "krajina/gl/render_target.h"
#include "krajina/gl/renderer.h"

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

// A plain at 100 m with a mesa 75 m higher whose flanks are steeper than the biplanar threshold (48°):
// 257² samples, 5 m spacing (1.28 km), centred.
inline Heightfield mesa() {
  Heightfield f(257, 257, 5.0f);
  for (int j = 0; j < f.height(); ++j)
    for (int i = 0; i < f.width(); ++i) {
      const float r = std::hypot(float(i - 128), float(j - 128)) * 5.0f;
      const float t = std::clamp((225.0f - r) / 100.0f, 0.0f, 1.0f);
      f.at(i, j) = 100.0f + 75.0f * t * t * (3.0f - 2.0f * t);
    }
  f.updateRange();
  return f;
}

// A terrain, the reference LOD method built for it and a renderer (members in that order, so the field
// outlives what points into it). Failures are reported to gtest; check ok() before drawing.
struct ReferenceScene {
  Heightfield field;
  std::unique_ptr<LodMethod> method;
  std::unique_ptr<Renderer> renderer;

  // With the reference method, or another by its name (makeLodMethod), and the renderer's options.
  explicit ReferenceScene(Heightfield f, std::string_view method_name = "reference",
                          const RendererOptions& options = {})
      : field(std::move(f)) {
    auto made = makeLodMethod(method_name);
    if (!made) {
      ADD_FAILURE() << made.error().message;
      return;
    }
    if (auto st = (*made)->build(field, {}); !st) {
      ADD_FAILURE() << st.error().message;
      return;
    }
    method = std::move(*made);
    auto r = Renderer::create(field, *method, options);
    if (!r) {
      ADD_FAILURE() << r.error().message;
      return;
    }
    renderer = std::move(*r);
  }
  bool ok() const { return renderer != nullptr; }
  DrawList select(const FrameSettings& fs) const {
    DrawList list;
    method->select(View::fromCamera(fs.camera, fs.width_px, fs.height_px), 1.0f, list);
    return list;
  }
};

// One frame of `list` into `target`, waited for, read back as RGB8 (RenderTarget::readRgb).
inline std::vector<std::uint8_t> renderRgb(Renderer& renderer, RenderTarget& target, const FrameSettings& fs,
                                           const DrawList& list) {
  target.bind();
  renderer.render(fs, list, true);
  return target.readRgb();
}

// The channels of two pictures more than 2 apart (the dither and the edge pixels two draw orders may
// rasterise differently stay within that).
inline int channelsOff(const std::vector<std::uint8_t>& a, const std::vector<std::uint8_t>& b) {
  int differ = 0;
  for (std::size_t k = 0; k < a.size(); ++k) differ += std::abs(int(a[k]) - int(b[k])) > 2;
  return differ;
}

// Image measures of an RGB picture `w` pixels wide (the materials' and the splat cache's tests).
inline float luminance(const std::vector<std::uint8_t>& rgb, int w, int x, int y) {
  const std::size_t k = (std::size_t(y) * std::size_t(w) + std::size_t(x)) * 3;
  return 0.2126f * rgb[k] + 0.7152f * rgb[k + 1] + 0.0722f * rgb[k + 2];
}

// Variance of the 4-neighbour Laplacian of the luminance over rows [y0, y1) of a w × h picture: the image's
// high-frequency energy.
inline double laplacianVariance(const std::vector<std::uint8_t>& rgb, int w, int h, int y0, int y1) {
  std::vector<double> v;
  for (int y = std::max(1, y0); y < std::min(h - 1, y1); ++y)
    for (int x = 1; x < w - 1; ++x)
      v.push_back(luminance(rgb, w, x - 1, y) + luminance(rgb, w, x + 1, y) + luminance(rgb, w, x, y - 1) +
                  luminance(rgb, w, x, y + 1) - 4.0 * luminance(rgb, w, x, y));
  double mean = 0.0;
  for (double x : v) mean += x;
  mean /= double(v.size());
  double var = 0.0;
  for (double x : v) var += (x - mean) * (x - mean);
  return var / double(v.size());
}

// laplacianVariance of the bottom third of a w × h picture (the ground within a few metres in the tests'
// ground-level frames), recorded in the test's XML as laplacian_variance_<name>.
inline double nearGroundEnergy(const std::vector<std::uint8_t>& rgb, int w, int h, const std::string& name) {
  const double e = laplacianVariance(rgb, w, h, 2 * h / 3, h);
  ::testing::Test::RecordProperty("laplacian_variance_" + name, std::to_string(e));
  return e;
}

// Shimmer: the luminance change from picture a to b over rows [y0, y1), relative to a's own horizontal
// contrast there.
inline double changeOverContrast(const std::vector<std::uint8_t>& a, const std::vector<std::uint8_t>& b,
                                 int w, int y0, int y1) {
  double change = 0.0, contrast = 0.0;
  for (int y = y0; y < y1; ++y)
    for (int x = 1; x < w - 1; ++x) {
      change += std::abs(luminance(a, w, x, y) - luminance(b, w, x, y));
      contrast += 0.5 * std::abs(luminance(a, w, x + 1, y) - luminance(a, w, x - 1, y));
    }
  return change / std::max(contrast, 1.0);
}

// With KRAJINA_TEST_OUTPUT_DIR set, writes a test's render there as <name>.png, to look at.
inline void saveForInspection(const std::string& name, const std::vector<std::uint8_t>& rgb, int w, int h) {
  const char* dir = std::getenv("KRAJINA_TEST_OUTPUT_DIR");
  if (!dir || !*dir) return;
  const std::string path = std::string(dir) + "/" + name + ".png";
  stbi_write_png(path.c_str(), w, h, 3, rgb.data(), w * 3);
}

// The same for a linear RGB float frame (Renderer::readLinearRgb), through the CPU display transform.
inline void saveLinearForInspection(const std::string& name, const std::vector<float>& rgb, int w, int h,
                                    float exposure = 1.0f) {
  std::vector<std::uint8_t> out(rgb.size());
  for (std::size_t k = 0; k + 2 < rgb.size(); k += 3) {
    const glm::vec3 d = displayFromLinear({rgb[k], rgb[k + 1], rgb[k + 2]}, exposure);
    for (int c = 0; c < 3; ++c)
      out[k + std::size_t(c)] = std::uint8_t(std::clamp(d[c], 0.0f, 1.0f) * 255.0f + 0.5f);
  }
  saveForInspection(name, out, w, h);
}

}  // namespace krajina::gl::testing
