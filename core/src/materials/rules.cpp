// The material rules, the splat map and the colour map (materials.h).
#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <numbers>
#include <utility>
#include <vector>

#include "bake/parallel_items.h"
#include "krajina/core/display_transform.h"
#include "krajina/core/materials.h"
#include "materials/hash.h"
#include "materials/splat_texels.h"

namespace krajina {
namespace {

// smoothstep(e0, e1, x) with the reciprocal of its width taken once, and min/max in the order that keeps
// the row loop below free of branches.
struct Step {
  float e0 = 0.0f, inv = 1.0f;
  Step() = default;
  Step(float edge0, float edge1) : e0(edge0), inv(1.0f / (edge1 - edge0)) {}
  [[gnu::always_inline]] float operator()(float x) const {
    const float t = std::min(std::max((x - e0) * inv, 0.0f), 1.0f);
    return t * t * (3.0f - 2.0f * t);
  }
};

[[gnu::always_inline]] inline float clamp01(float x) {
  return std::min(std::max(x, 0.0f), 1.0f);
}

// The rules' steps, made once per map.
struct RuleSteps {
  Step rock, snowLine, snowSlope, iceLine, iceSlope, shore, shoreSlope, alpine, screeSlope, convex, concave,
      sheltered, patches, dryLine;
  float noiseAmplitude_m;
  explicit RuleSteps(const MaterialRules& r)
      : rock(r.rockSlope_deg - 8.0f, r.rockSlope_deg + 8.0f),
        snowLine(r.snowLine_m - 80.0f, r.snowLine_m + 80.0f),
        snowSlope(r.snowMaxSlope_deg - 6.0f, r.snowMaxSlope_deg + 4.0f),
        iceLine(r.snowLine_m + r.iceAboveSnow_m - 150.0f, r.snowLine_m + r.iceAboveSnow_m + 150.0f),
        iceSlope(12.0f, 24.0f),
        shore(r.seaLevel_m + r.beachHeight_m * 0.5f, r.seaLevel_m + r.beachHeight_m * 1.5f),
        shoreSlope(8.0f, 16.0f),
        alpine(r.treeLine_m - 250.0f, r.treeLine_m + 50.0f),
        screeSlope(r.screeSlope_deg - 6.0f, r.screeSlope_deg + 4.0f),
        convex(0.0005f, 0.003f),
        concave(0.0005f, 0.004f),
        sheltered(0.55f, 0.85f),
        patches(0.45f, 0.85f),
        dryLine(r.treeLine_m - r.dryBand_m, r.treeLine_m),
        noiseAmplitude_m(r.noiseAmplitude_m) {}
};

// The rules' weights at one sample, normalised (bare rock where nothing applies); the splat map's row loop
// inlines it.
[[gnu::always_inline]] inline void ruleWeights(const RuleSteps& k, float height_m, float slope_deg,
                                               float curvature_per_m, float sky_visibility, float noise,
                                               float noise2, float* w) {
  // The lines wander with the noise, so no boundary is a contour line.
  const float h = height_m + k.noiseAmplitude_m * noise;
  const float rock = k.rock(slope_deg);
  const float snow_cover = k.snowLine(h) * (1.0f - k.snowSlope(slope_deg));
  const float ice = snow_cover * k.iceLine(h) * (1.0f - k.iceSlope(slope_deg));
  const float sand = (1.0f - k.shore(height_m)) * (1.0f - k.shoreSlope(slope_deg));
  // Scree on steepish slopes near and above the tree line, and on convex ridges there.
  const float scree = k.alpine(h) * clamp01(k.screeSlope(slope_deg) + k.convex(-curvature_per_m));
  // Soil where water gathers (concave, little sky) and in patches.
  const float soil = clamp01(0.7f * k.concave(curvature_per_m) + 0.6f * (1.0f - k.sheltered(sky_visibility)) +
                             0.5f * k.patches(noise2));
  // Dry grass towards and above the tree line and on the noise's dry patches.
  const float dry = clamp01(k.dryLine(h) + 0.4f * noise2);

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
  for (int l = 0; l < kMaterialLayers; ++l) sum += w[l] = std::max(w[l], 0.0f);
  // Nothing applies (cannot happen with these rules, kept for custom ones): bare rock.
  const bool none = sum <= 1e-6f;
  const float inv = none ? 0.0f : 1.0f / std::max(sum, 1e-30f);
  for (int l = 0; l < kMaterialLayers; ++l) w[l] *= inv;
  w[int(MaterialLayer::Rock)] = none ? 1.0f : w[int(MaterialLayer::Rock)];
}

// atan(t) in degrees for t ≥ 0 (Cephes' atanf reduction: t > tan 3π/8 → 90° − atan(1/t), t > tan π/8 →
// 45° + atan((t − 1)/(t + 1)), then its degree-9 odd polynomial), in float, without branches.
[[gnu::always_inline]] inline float atanDeg(float t) {
  const bool big = t > 2.414213562f, mid = t > 0.414213562f;
  // Both quotients always: a division under a condition would keep the branch (it may trap).
  const float reciprocal = -1.0f / std::max(t, 1e-30f), moved = (t - 1.0f) / (t + 1.0f);
  const float x = big ? reciprocal : mid ? moved : t;
  const float y0 = big ? 90.0f : mid ? 45.0f : 0.0f;
  const float z = x * x;
  const float p =
      (((8.05374449538e-2f * z - 1.38776856032e-1f) * z + 1.99777106478e-1f) * z - 3.33329491539e-1f) * z *
          x +
      x;
  return y0 + p * float(180.0 / std::numbers::pi);
}

// The lattice's value at (a, b), -1..1.
float latticeValue(std::int32_t a, std::int32_t b, std::uint32_t seed) {
  return float(materials::hashLattice(std::uint32_t(a), std::uint32_t(b), seed) >> 8) * (2.0f / 16777215.0f) -
         1.0f;
}

// Value noise in -1..1 on the integer lattice, smoothly interpolated.
float valueNoise(float x, float z, std::uint32_t seed) {
  const float fx = std::floor(x), fz = std::floor(z);
  const auto ix = std::int32_t(fx), iz = std::int32_t(fz);
  const float tx = x - fx, tz = z - fz;
  const float sx = tx * tx * (3.0f - 2.0f * tx), sz = tz * tz * (3.0f - 2.0f * tz);
  const auto v = [&](std::int32_t a, std::int32_t b) {
    return latticeValue(a, b, seed);
  };
  const float top = v(ix, iz) + sx * (v(ix + 1, iz) - v(ix, iz));
  const float bottom = v(ix, iz + 1) + sx * (v(ix + 1, iz + 1) - v(ix, iz + 1));
  return top + sz * (bottom - top);
}

constexpr int kNoiseOctaves = 4;
std::uint32_t octaveSeed(std::uint32_t seed, int octave) {
  return seed + std::uint32_t(octave) * 7919u;
}

// A grid sample's world coordinate, metres: origin + i · spacing in doubles, rounded once to float. With
// origin 0 it is float(i) · spacing bit for bit (the product of two floats is exact in a double), and the
// same world sample of two windows (origins on the sample grid) gets the same float.
float gridCoordinate(double origin_m, int i, float spacing_m) {
  return float(origin_m + double(i) * double(spacing_m));
}

// materialNoise along the rows of a grid (x = origin + i · spacing), bit for bit: each column's lattice
// cell and weight per octave computed once for the grid, each row's lattice values hashed once per cell
// (not four times per sample), the same operations in the same order after that.
class NoiseRows {
 public:
  NoiseRows(int width, double origin_x_m, float spacing_m, float scale_m, std::uint32_t seed) : seed_(seed) {
    float frequency = 1.0f / scale_m;
    for (int o = 0; o < kNoiseOctaves; ++o) {
      Octave& oct = octaves_[std::size_t(o)];
      oct.frequency = frequency;
      oct.columns.resize(std::size_t(width));
      for (int i = 0; i < width; ++i) {
        const float x = gridCoordinate(origin_x_m, i, spacing_m) * frequency;
        const float fx = std::floor(x), tx = x - fx;
        oct.columns[std::size_t(i)] = {std::int32_t(fx), tx * tx * (3.0f - 2.0f * tx)};
      }
      oct.first = width > 0 ? oct.columns.front().ix : 0;
      oct.cells = width > 0 ? oct.columns.back().ix - oct.first + 2 : 0;
      frequency *= 2.03f;
    }
  }

  // out[i] = materialNoise(origin + i · spacing, z_m, scale, seed); `scratch` is the caller's (one per
  // thread).
  void row(float z_m, std::span<float> out, std::vector<float>& scratch) const {
    std::fill(out.begin(), out.end(), 0.0f);
    float amplitude = 0.5f;
    for (int o = 0; o < kNoiseOctaves; ++o) {
      const Octave& oct = octaves_[std::size_t(o)];
      const std::uint32_t seed = octaveSeed(seed_, o);
      const float z = z_m * oct.frequency;
      const float fz = std::floor(z);
      const auto iz = std::int32_t(fz);
      const float tz = z - fz, sz = tz * tz * (3.0f - 2.0f * tz);
      scratch.resize(2 * std::size_t(oct.cells));
      float* top_row = scratch.data();
      float* bottom_row = top_row + oct.cells;
      for (std::int32_t c = 0; c < oct.cells; ++c) {
        top_row[c] = latticeValue(oct.first + c, iz, seed);
        bottom_row[c] = latticeValue(oct.first + c, iz + 1, seed);
      }
      for (std::size_t i = 0; i < out.size(); ++i) {
        const Column col = oct.columns[i];
        const std::int32_t c = col.ix - oct.first;
        const float top = top_row[c] + col.sx * (top_row[c + 1] - top_row[c]);
        const float bottom = bottom_row[c] + col.sx * (bottom_row[c + 1] - bottom_row[c]);
        out[i] += amplitude * (top + sz * (bottom - top));
      }
      amplitude *= 0.5f;
    }
    for (float& v : out) v = std::clamp(v / 0.9375f, -1.0f, 1.0f);
  }

 private:
  struct Column {
    std::int32_t ix;
    float sx;
  };
  struct Octave {
    float frequency = 0.0f;
    std::vector<Column> columns;
    std::int32_t first = 0, cells = 0;
  };
  std::array<Octave, kNoiseOctaves> octaves_;
  std::uint32_t seed_;
};

// surfaceAt without the noises.
SurfaceSample surfaceShape(const Heightfield& field, int i, int j, std::span<const float> sky_visibility) {
  const float s = field.spacing();
  const float h = field.at(i, j);
  const float hw = field.atClamped(i - 1, j), he = field.atClamped(i + 1, j);
  const float hn = field.atClamped(i, j - 1), hs = field.atClamped(i, j + 1);
  // One-sided at the border: the clamped neighbour is the sample itself, so the step is one spacing.
  const float dx = (he - hw) / (s * float((i > 0) + (i + 1 < field.width()))),
              dz = (hs - hn) / (s * float((j > 0) + (j + 1 < field.height())));
  SurfaceSample out;
  out.height_m = h;
  out.slope_deg = atanDeg(std::sqrt(dx * dx + dz * dz));
  out.curvature_per_m = (hw + he + hn + hs - 4.0f * h) / (s * s);
  const std::size_t k = std::size_t(j) * std::size_t(field.width()) + std::size_t(i);
  out.skyVisibility = sky_visibility.empty() ? 1.0f : sky_visibility[k];
  return out;
}

// linearToSrgb8 as a table: steps[k − 1] is the least linear value that encodes to k or more, found by
// bisection over the float bit patterns with the exact transfer; a linear value's bucket of kBuckets holds
// at most one step (the steps are ≥ 1 / (255 · 12.92) apart, the buckets 1 / 8192), so the bucket's first
// code and one comparison give the exact transfer's result.
std::uint8_t exactLinearToSrgb8(float linear) {
  return std::uint8_t(std::lround(255.0f * encodeSrgb(std::clamp(linear, 0.0f, 1.0f))));
}
struct SrgbTable {
  static constexpr int kBuckets = 8192;
  std::array<float, 256> steps{};  // steps[255]: above 1, never reached
  std::array<std::uint8_t, kBuckets + 1> first{};
  SrgbTable() {
    for (int k = 1; k <= 255; ++k) {
      std::uint32_t lo = 0, hi = std::bit_cast<std::uint32_t>(1.0f);  // exact(lo) < k <= exact(hi)
      while (hi - lo > 1) {
        const std::uint32_t mid = lo + (hi - lo) / 2;
        (exactLinearToSrgb8(std::bit_cast<float>(mid)) >= k ? hi : lo) = mid;
      }
      steps[std::size_t(k - 1)] = std::bit_cast<float>(hi);
    }
    steps[255] = 2.0f;
    for (int b = 0; b <= kBuckets; ++b)
      first[std::size_t(b)] = exactLinearToSrgb8(float(b) / float(kBuckets));
  }
  std::uint8_t operator()(float linear) const {
    if (!(linear > 0.0f)) return 0;  // and NaN
    if (linear >= 1.0f) return 255;
    const std::uint8_t code = first[std::size_t(linear * float(kBuckets))];
    return std::uint8_t(code + (linear >= steps[code]));
  }
};
const SrgbTable& srgbTable() {
  static const SrgbTable table;
  return table;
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
  for (int octave = 0; octave < kNoiseOctaves; ++octave) {
    sum += amplitude * valueNoise(x_m * frequency, z_m * frequency, octaveSeed(seed, octave));
    amplitude *= 0.5f;
    frequency *= 2.03f;
  }
  return std::clamp(sum / 0.9375f, -1.0f, 1.0f);
}

std::array<float, kMaterialLayers> materialWeights(const SurfaceSample& s, const MaterialRules& r) {
  std::array<float, kMaterialLayers> w{};
  ruleWeights(RuleSteps(r), s.height_m, s.slope_deg, s.curvature_per_m, s.skyVisibility, s.noise, s.noise2,
              w.data());
  return w;
}

SurfaceSample surfaceAt(const Heightfield& field, int i, int j, std::span<const float> sky_visibility,
                        const MaterialRules& rules, glm::dvec2 origin_m) {
  SurfaceSample out = surfaceShape(field, i, j, sky_visibility);
  const float x = gridCoordinate(origin_m.x, i, field.spacing()),
              z = gridCoordinate(origin_m.y, j, field.spacing());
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
                         const MaterialRules& rules, int threads, glm::dvec2 origin_m) {
  SplatMap out;
  out.width = field.width();
  out.height = field.height();
  out.layers0123.assign(field.sampleCount(), 0u);
  out.layers4567.assign(field.sampleCount(), 0u);
  if (!sky_visibility.empty() && sky_visibility.size() != field.sampleCount()) sky_visibility = {};
  const int w = field.width();
  const NoiseRows noise(w, origin_m.x, field.spacing(), rules.noiseScale_m, rules.seed);
  const NoiseRows noise2(w, origin_m.x, field.spacing(), rules.noiseScale_m * 0.5f, rules.seed ^ 0x9e3779b9u);
  const int h = field.height();
  const float s = field.spacing();
  const RuleSteps steps(rules);
  // Per column: the x step's length, one-sided at the border (surfaceShape's).
  std::vector<float> step_x(static_cast<std::size_t>(w));
  for (int i = 0; i < w; ++i) step_x[std::size_t(i)] = s * float((i > 0) + (i + 1 < w));
  const std::vector<float> open_sky(sky_visibility.empty() ? std::size_t(w) : 0, 1.0f);
  bake::parallelItems(h, bake::resolveThreads(threads, field.sampleCount()), [&](int j) {
    thread_local std::vector<float> row_noise, row_noise2, scratch, row_ext;
    row_noise.resize(std::size_t(w));
    row_noise2.resize(std::size_t(w));
    const float z = gridCoordinate(origin_m.y, j, s);
    noise.row(z, row_noise, scratch);
    noise2.row(z, row_noise2, scratch);
    // surfaceShape for a whole row, its clamped neighbours made plain loads.
    const auto row = [&](int r) {
      return field.heights().data() + std::size_t(r) * std::size_t(w);
    };
    const float *centre = row(j), *north = row(std::max(j - 1, 0)), *south = row(std::min(j + 1, h - 1));
    row_ext.resize(std::size_t(w) + 2);
    row_ext[0] = centre[0];
    std::copy(centre, centre + w, row_ext.begin() + 1);
    row_ext[std::size_t(w) + 1] = centre[w - 1];
    const float* west = row_ext.data();
    const float* east = row_ext.data() + 2;
    const float step_z = s * float((j > 0) + (j + 1 < h));
    const float* sky =
        sky_visibility.empty() ? open_sky.data() : sky_visibility.data() + std::size_t(j) * std::size_t(w);
    std::uint32_t* out0 = out.layers0123.data() + std::size_t(j) * std::size_t(w);
    std::uint32_t* out1 = out.layers4567.data() + std::size_t(j) * std::size_t(w);
    for (int i = 0; i < w; ++i) {
      const float hw = west[i], he = east[i], hn = north[i], hs = south[i], hc = centre[i];
      const float dx = (he - hw) / step_x[std::size_t(i)], dz = (hs - hn) / step_z;
      float wt[kMaterialLayers];
      ruleWeights(steps, hc, atanDeg(std::sqrt(dx * dx + dz * dz)), (hw + he + hn + hs - 4.0f * hc) / (s * s),
                  sky[i], row_noise[std::size_t(i)], row_noise2[std::size_t(i)], wt);
      const auto [a, b] = materials::quantizeWeights(wt);
      out0[i] = a;
      out1[i] = b;
    }
  });
  return out;
}

std::uint8_t linearToSrgb8(float linear) {
  return srgbTable()(linear);
}

float srgb8ToLinear(std::uint8_t srgb) {
  const float c = float(srgb) / 255.0f;
  return c <= 0.04045f ? c / 12.92f : std::pow((c + 0.055f) / 1.055f, 2.4f);
}

std::vector<std::uint32_t> computeColourMap(const SplatMap& splat,
                                            const std::array<glm::vec3, kMaterialLayers>& albedo_linear,
                                            int threads) {
  std::vector<std::uint32_t> out(splat.layers0123.size());
  const SrgbTable& srgb = srgbTable();
  std::array<glm::vec3, kMaterialLayers> per_unit{};  // per byte of weight (1/255)
  for (int l = 0; l < kMaterialLayers; ++l) per_unit[std::size_t(l)] = albedo_linear[std::size_t(l)] / 255.0f;
  bake::parallelItems(splat.height, bake::resolveThreads(threads, out.size()), [&](int j) {
    const std::size_t row = std::size_t(j) * std::size_t(splat.width);
    for (int i = 0; i < splat.width; ++i) {
      const std::uint32_t a = splat.layers0123[row + std::size_t(i)],
                          b = splat.layers4567[row + std::size_t(i)];
      glm::vec3 c(0.0f);
      for (int l = 0; l < 4; ++l) c += float((a >> (8 * l)) & 0xFFu) * per_unit[std::size_t(l)];
      for (int l = 0; l < 4; ++l) c += float((b >> (8 * l)) & 0xFFu) * per_unit[std::size_t(l + 4)];
      out[row + std::size_t(i)] = std::uint32_t(srgb(c.x)) | std::uint32_t(srgb(c.y)) << 8 |
                                  std::uint32_t(srgb(c.z)) << 16 | 0xFF000000u;
    }
  });
  return out;
}

}  // namespace krajina
