// Sky choices and the sun sprite (sky.h).
#include "krajina/core/sky.h"

#include <algorithm>
#include <array>
#include <cassert>
#include <cctype>
#include <cmath>
#include <string>

namespace krajina {

// ------------------------------------------------------------------------------------------- [Choices]

namespace {

constexpr std::array<std::string_view, 5> kModelNames = {"gradient", "thesis1", "thesis2", "thesis3",
                                                         "physical"};
constexpr std::array<std::string_view, 5> kTierNames = {"auto", "vertex", "pixel", "box", "cubemap"};
constexpr std::array<std::string_view, 4> kShapeNames = {"quad", "disc", "sphere", "none"};

template <typename Enum, std::size_t N>
std::optional<Enum> parseName(std::string_view name, const std::array<std::string_view, N>& names) {
  for (std::size_t k = 0; k < N; ++k)
    if (names[k] == name) return Enum(k);
  return std::nullopt;
}

std::string lower(std::string_view s) {
  std::string out(s);
  std::transform(out.begin(), out.end(), out.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return out;
}

}  // namespace

std::string_view skyModelName(SkyModel model) {
  return kModelNames[std::size_t(model)];
}
std::string_view skyTierName(SkyTier tier) {
  return kTierNames[std::size_t(tier)];
}
std::string_view sunShapeName(SunShape shape) {
  return kShapeNames[std::size_t(shape)];
}
std::optional<SkyModel> parseSkyModel(std::string_view name) {
  return parseName<SkyModel>(name, kModelNames);
}
std::optional<SkyTier> parseSkyTier(std::string_view name) {
  return parseName<SkyTier>(name, kTierNames);
}
std::optional<SunShape> parseSunShape(std::string_view name) {
  return parseName<SunShape>(name, kShapeNames);
}
std::span<const std::string_view> skyModelNames() {
  return kModelNames;
}
std::span<const std::string_view> skyTierNames() {
  return kTierNames;
}
std::span<const std::string_view> sunShapeNames() {
  return kShapeNames;
}

bool isThesisSky(SkyModel model) {
  return model == SkyModel::Thesis1 || model == SkyModel::Thesis2 || model == SkyModel::Thesis3;
}

bool isSoftwareRenderer(std::string_view gl_renderer) {
  const std::string r = lower(gl_renderer);
  for (std::string_view word : {"llvmpipe", "softpipe", "swiftshader", "software rasterizer", "gdi generic"})
    if (r.find(word) != std::string::npos) return true;
  return false;
}

SkyTier resolveSkyTier(SkyTier requested, std::string_view gl_renderer) {
  if (requested != SkyTier::Auto) return requested;
  return isSoftwareRenderer(gl_renderer) ? SkyTier::Vertex : SkyTier::Pixel;
}

// ------------------------------------------------------------------------------------------ [Exposure]

double autoExposure(const glm::vec3& c, double sun_elevation_sin) {
  const double luminance = 0.2126 * c.x + 0.7152 * c.y + 0.0722 * c.z;
  const double e = std::max(luminance, 0.0) * std::max(sun_elevation_sin, 0.0);
  return std::clamp(std::pow(0.75 / (e + 0.05), 0.6), 0.5, 5.0);
}

// ---------------------------------------------------------------------------------------- [Sun sprite]

std::vector<std::uint8_t> makeSunSprite(int size, float disc_fraction) {
  assert(size >= 4 && disc_fraction > 0.0f && disc_fraction < 1.0f);
  std::vector<std::uint8_t> rgba(std::size_t(size) * std::size_t(size) * 4);
  const float texel = 2.0f / float(size);  // one texel in units of the half-width
  for (int y = 0; y < size; ++y) {
    for (int x = 0; x < size; ++x) {
      const float px = (float(x) + 0.5f) * texel - 1.0f, py = (float(y) + 0.5f) * texel - 1.0f;
      const float rho = std::sqrt(px * px + py * py);
      // Disc coverage over one texel at the edge, limb darkening inside.
      const float coverage = std::clamp((disc_fraction - rho) / texel + 0.5f, 0.0f, 1.0f);
      const float q = std::min(rho / disc_fraction, 1.0f);
      const float limb = 1.0f - 0.6f * (1.0f - std::sqrt(1.0f - q * q));
      const float fade = std::clamp((1.0f - rho) / 0.25f, 0.0f, 1.0f);
      const float glow = rho > disc_fraction ? 0.35f * std::pow(disc_fraction / rho, 3.0f) * fade : 0.35f;
      const float alpha = coverage + (1.0f - coverage) * glow;
      const float color = coverage * limb + (1.0f - coverage) * glow;
      std::uint8_t* t = &rgba[(std::size_t(y) * std::size_t(size) + std::size_t(x)) * 4];
      const auto byte = [](float v) {
        return std::uint8_t(std::lround(std::clamp(v, 0.0f, 1.0f) * 255.0f));
      };
      t[0] = t[1] = t[2] = byte(color);
      t[3] = byte(alpha);
    }
  }
  return rgba;
}

}  // namespace krajina
