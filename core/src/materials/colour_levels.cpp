// The colour map's mip levels (materials.h's colourMapLevels).
#include <algorithm>
#include <cmath>

#include "krajina/core/materials.h"

namespace krajina {
namespace {

// Per destination texel of one axis: the two source texels and the second's weight of a linear fetch at
// the destination texel's centre scaled onto the source (a 2:1 box where the source is even).
struct Taps {
  std::vector<int> first;
  std::vector<float> weight;
};

Taps taps(int source, int dest) {
  Taps t;
  t.first.resize(std::size_t(dest));
  t.weight.resize(std::size_t(dest));
  for (int i = 0; i < dest; ++i) {
    const double x = (double(i) + 0.5) * double(source) / double(dest) - 0.5;
    const double x0 = std::floor(x);
    t.first[std::size_t(i)] = int(x0);
    t.weight[std::size_t(i)] = float(x - x0);
  }
  return t;
}

}  // namespace

std::vector<std::vector<std::uint32_t>> colourMapLevels(std::span<const std::uint32_t> colour, int width,
                                                        int height) {
  std::vector<std::vector<std::uint32_t>> levels;
  if (width < 1 || height < 1 || colour.size() != std::size_t(width) * std::size_t(height)) return levels;
  std::array<float, 256> linear{};
  for (int k = 0; k < 256; ++k) linear[std::size_t(k)] = srgb8ToLinear(std::uint8_t(k));
  std::span<const std::uint32_t> above = colour;
  int w = width, h = height;
  while (w > 1 || h > 1) {
    const int nw = std::max(1, w / 2), nh = std::max(1, h / 2);
    const Taps tx = taps(w, nw), tz = taps(h, nh);
    const auto at = [&](int i, int j) {
      return above[std::size_t(std::clamp(j, 0, h - 1)) * std::size_t(w) +
                   std::size_t(std::clamp(i, 0, w - 1))];
    };
    std::vector<std::uint32_t> level(std::size_t(nw) * std::size_t(nh));
    for (int j = 0; j < nh; ++j) {
      const int j0 = tz.first[std::size_t(j)];
      const float fz = tz.weight[std::size_t(j)];
      for (int i = 0; i < nw; ++i) {
        const int i0 = tx.first[std::size_t(i)];
        const float fx = tx.weight[std::size_t(i)];
        const std::uint32_t t[4] = {at(i0, j0), at(i0 + 1, j0), at(i0, j0 + 1), at(i0 + 1, j0 + 1)};
        const float wt[4] = {(1 - fx) * (1 - fz), fx * (1 - fz), (1 - fx) * fz, fx * fz};
        std::uint32_t out = 0;
        for (int c = 0; c < 3; ++c) {
          float sum = 0.0f;
          for (int k = 0; k < 4; ++k) sum += wt[k] * linear[(t[k] >> (8 * c)) & 255u];
          out |= std::uint32_t(linearToSrgb8(sum)) << (8 * c);
        }
        float alpha = 0.0f;
        for (int k = 0; k < 4; ++k) alpha += wt[k] * float(t[k] >> 24);
        out |= std::uint32_t(std::lround(std::clamp(alpha, 0.0f, 255.0f))) << 24;
        level[std::size_t(j) * std::size_t(nw) + std::size_t(i)] = out;
      }
    }
    levels.push_back(std::move(level));
    above = levels.back();
    w = nw;
    h = nh;
  }
  return levels;
}

}  // namespace krajina
