// The material rules, the splat map and the colour map (materials.h).
#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

#include "bake/parallel_items.h"
#include "krajina/core/display_transform.h"
#include "krajina/core/materials.h"
#include "materials/hash.h"

namespace krajina {
namespace {

float smoothstep(float e0, float e1, float x) {
  const float t = std::clamp((x - e0) / (e1 - e0), 0.0f, 1.0f);
  return t * t * (3.0f - 2.0f * t);
}

// Value noise in -1..1 on the integer lattice, smoothly interpolated.
float valueNoise(float x, float z, std::uint32_t seed) {
  const float fx = std::floor(x), fz = std::floor(z);
  const auto ix = std::int32_t(fx), iz = std::int32_t(fz);
  const float tx = x - fx, tz = z - fz;
  const float sx = tx * tx * (3.0f - 2.0f * tx), sz = tz * tz * (3.0f - 2.0f * tz);
  const auto v = [&](std::int32_t a, std::int32_t b) {
    return float(materials::hashLattice(std::uint32_t(a), std::uint32_t(b), seed) >> 8) *
               (2.0f / 16777215.0f) -
           1.0f;
  };
  const float top = v(ix, iz) + sx * (v(ix + 1, iz) - v(ix, iz));
  const float bottom = v(ix, iz + 1) + sx * (v(ix + 1, iz + 1) - v(ix, iz + 1));
  return top + sz * (bottom - top);
}

}  // namespace

std::optional<MaterialMode> parseMaterialMode(std::string_view name) {
  for (std::size_t k = 0; k < kMaterialModeNames.size(); ++k)
    if (kMaterialModeNames[k] == name) return MaterialMode(k);
  return std::nullopt;
}

MaterialRules rulesForLatitude(double latitude_deg) {
  MaterialRules r;
  const double c = std::cos(std::clamp(latitude_deg, -90.0, 90.0) * std::numbers::pi / 180.0);
  r.snowLine_m = float(5200.0 * c * c + 300.0);
  r.treeLine_m = std::max(0.0f, r.snowLine_m - 900.0f);
  return r;
}

MaterialRules rulesForRelief(float min_height_m, float max_height_m) {
  MaterialRules r;
  const float range = std::max(max_height_m - min_height_m, 1.0f);
  r.snowLine_m = min_height_m + 0.72f * range;
  r.treeLine_m = min_height_m + 0.45f * range;
  r.dryBand_m = 0.2f * range;
  r.noiseAmplitude_m = std::min(r.noiseAmplitude_m, 0.06f * range);
  return r;
}

float materialNoise(float x_m, float z_m, float scale_m, std::uint32_t seed) {
  float sum = 0.0f, amplitude = 0.5f, frequency = 1.0f / scale_m;
  for (int octave = 0; octave < 4; ++octave) {
    sum += amplitude * valueNoise(x_m * frequency, z_m * frequency, seed + std::uint32_t(octave) * 7919u);
    amplitude *= 0.5f;
    frequency *= 2.03f;
  }
  return std::clamp(sum / 0.9375f, -1.0f, 1.0f);
}

std::array<float, kMaterialLayers> materialWeights(const SurfaceSample& s, const MaterialRules& r) {
  // The lines wander with the noise, so no boundary is a contour line.
  const float h = s.height_m + r.noiseAmplitude_m * s.noise;
  const float rock = smoothstep(r.rockSlope_deg - 8.0f, r.rockSlope_deg + 8.0f, s.slope_deg);
  const float snow_cover =
      smoothstep(r.snowLine_m - 80.0f, r.snowLine_m + 80.0f, h) *
      (1.0f - smoothstep(r.snowMaxSlope_deg - 6.0f, r.snowMaxSlope_deg + 4.0f, s.slope_deg));
  const float ice_line = r.snowLine_m + r.iceAboveSnow_m;
  const float ice = snow_cover * smoothstep(ice_line - 150.0f, ice_line + 150.0f, h) *
                    (1.0f - smoothstep(12.0f, 24.0f, s.slope_deg));
  const float sand = (1.0f - smoothstep(r.seaLevel_m + r.beachHeight_m * 0.5f,
                                        r.seaLevel_m + r.beachHeight_m * 1.5f, s.height_m)) *
                     (1.0f - smoothstep(8.0f, 16.0f, s.slope_deg));
  // Scree on steepish slopes near and above the tree line, and on convex ridges there.
  const float alpine = smoothstep(r.treeLine_m - 250.0f, r.treeLine_m + 50.0f, h);
  const float scree =
      alpine * std::clamp(smoothstep(r.screeSlope_deg - 6.0f, r.screeSlope_deg + 4.0f, s.slope_deg) +
                              smoothstep(0.0005f, 0.003f, -s.curvature_per_m),
                          0.0f, 1.0f);
  // Soil where water gathers (concave, little sky) and in patches.
  const float soil = std::clamp(0.7f * smoothstep(0.0005f, 0.004f, s.curvature_per_m) +
                                    0.6f * (1.0f - smoothstep(0.55f, 0.85f, s.skyVisibility)) +
                                    0.5f * smoothstep(0.45f, 0.85f, s.noise2),
                                0.0f, 1.0f);
  // Dry grass towards and above the tree line and on the noise's dry patches.
  const float dry =
      std::clamp(smoothstep(r.treeLine_m - r.dryBand_m, r.treeLine_m, h) + 0.4f * s.noise2, 0.0f, 1.0f);

  std::array<float, kMaterialLayers> w{};
  const float open = (1.0f - rock) * (1.0f - snow_cover);  // neither rock nor snow
  w[int(MaterialLayer::Rock)] = rock;
  w[int(MaterialLayer::Snow)] = (1.0f - rock) * (snow_cover - ice);
  w[int(MaterialLayer::Ice)] = (1.0f - rock) * ice;
  w[int(MaterialLayer::Sand)] = open * sand;
  const float ground = open * (1.0f - sand);
  w[int(MaterialLayer::Scree)] = ground * scree;
  const float soft = ground * (1.0f - scree);
  w[int(MaterialLayer::Soil)] = soft * soil * 0.6f;
  const float vegetation = soft * (1.0f - soil * 0.6f);
  w[int(MaterialLayer::DryGrass)] = vegetation * dry;
  w[int(MaterialLayer::Grass)] = vegetation * (1.0f - dry);
  float sum = 0.0f;
  for (float& x : w) sum += x = std::max(x, 0.0f);
  if (sum <= 1e-6f) {  // nothing applies (cannot happen with these rules, kept for custom ones): bare rock
    w.fill(0.0f);
    w[int(MaterialLayer::Rock)] = 1.0f;
    return w;
  }
  for (float& x : w) x /= sum;
  return w;
}

SurfaceSample surfaceAt(const Heightfield& field, int i, int j, std::span<const float> sky_visibility,
                        const MaterialRules& rules) {
  const float s = field.spacing();
  const float h = field.at(i, j);
  const float hw = field.atClamped(i - 1, j), he = field.atClamped(i + 1, j);
  const float hn = field.atClamped(i, j - 1), hs = field.atClamped(i, j + 1);
  // One-sided at the border: the clamped neighbour is the sample itself, so the step is one spacing.
  const float dx = (he - hw) / (s * float((i > 0) + (i + 1 < field.width()))),
              dz = (hs - hn) / (s * float((j > 0) + (j + 1 < field.height())));
  SurfaceSample out;
  out.height_m = h;
  out.slope_deg = float(std::atan(std::sqrt(dx * dx + dz * dz)) * 180.0 / std::numbers::pi);
  out.curvature_per_m = (hw + he + hn + hs - 4.0f * h) / (s * s);
  const std::size_t k = std::size_t(j) * std::size_t(field.width()) + std::size_t(i);
  out.skyVisibility = sky_visibility.empty() ? 1.0f : sky_visibility[k];
  const float x = float(i) * s, z = float(j) * s;
  out.noise = materialNoise(x, z, rules.noiseScale_m, rules.seed);
  out.noise2 = materialNoise(x, z, rules.noiseScale_m * 0.5f, rules.seed ^ 0x9e3779b9u);
  return out;
}

float SplatMap::weight(int i, int j, int layer) const {
  const std::size_t k = std::size_t(j) * std::size_t(width) + std::size_t(i);
  const std::uint32_t texel = layer < 4 ? layers0123[k] : layers4567[k];
  return float((texel >> (8 * (layer & 3))) & 0xFFu) / 255.0f;
}

SplatMap computeSplatMap(const Heightfield& field, std::span<const float> sky_visibility,
                         const MaterialRules& rules, int threads) {
  SplatMap out;
  out.width = field.width();
  out.height = field.height();
  out.layers0123.assign(field.sampleCount(), 0u);
  out.layers4567.assign(field.sampleCount(), 0u);
  if (!sky_visibility.empty() && sky_visibility.size() != field.sampleCount()) sky_visibility = {};
  const int rows = field.height();
  bake::parallelItems(rows, bake::resolveThreads(threads, field.sampleCount()), [&](int j) {
    for (int i = 0; i < field.width(); ++i) {
      const auto w = materialWeights(surfaceAt(field, i, j, sky_visibility, rules), rules);
      // Largest remainder: floor every weight·255, then give the missing units to the largest fractions.
      std::array<int, kMaterialLayers> q{};
      std::array<float, kMaterialLayers> rest{};
      int total = 0;
      for (int l = 0; l < kMaterialLayers; ++l) {
        const float scaled = w[std::size_t(l)] * 255.0f;
        q[std::size_t(l)] = int(scaled);
        rest[std::size_t(l)] = scaled - float(q[std::size_t(l)]);
        total += q[std::size_t(l)];
      }
      for (; total < 255; ++total) {
        const auto top = std::size_t(std::max_element(rest.begin(), rest.end()) - rest.begin());
        ++q[top];
        rest[top] = -1.0f;
      }
      std::uint32_t a = 0, b = 0;
      for (int l = 0; l < 4; ++l) {
        a |= std::uint32_t(q[std::size_t(l)]) << (8 * l);
        b |= std::uint32_t(q[std::size_t(l + 4)]) << (8 * l);
      }
      const std::size_t k = std::size_t(j) * std::size_t(field.width()) + std::size_t(i);
      out.layers0123[k] = a;
      out.layers4567[k] = b;
    }
  });
  return out;
}

std::uint8_t linearToSrgb8(float linear) {
  return std::uint8_t(std::lround(255.0f * encodeSrgb(std::clamp(linear, 0.0f, 1.0f))));
}

float srgb8ToLinear(std::uint8_t srgb) {
  const float c = float(srgb) / 255.0f;
  return c <= 0.04045f ? c / 12.92f : std::pow((c + 0.055f) / 1.055f, 2.4f);
}

std::vector<std::uint32_t> computeColourMap(const SplatMap& splat,
                                            const std::array<glm::vec3, kMaterialLayers>& albedo_linear,
                                            int threads) {
  std::vector<std::uint32_t> out(splat.layers0123.size());
  bake::parallelItems(splat.height, bake::resolveThreads(threads, out.size()), [&](int j) {
    for (int i = 0; i < splat.width; ++i) {
      glm::vec3 c(0.0f);
      for (int l = 0; l < kMaterialLayers; ++l) c += splat.weight(i, j, l) * albedo_linear[std::size_t(l)];
      out[std::size_t(j) * std::size_t(splat.width) + std::size_t(i)] =
          std::uint32_t(linearToSrgb8(c.x)) | std::uint32_t(linearToSrgb8(c.y)) << 8 |
          std::uint32_t(linearToSrgb8(c.z)) << 16 | 0xFF000000u;
    }
  });
  return out;
}

}  // namespace krajina
