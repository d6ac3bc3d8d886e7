// The material rules, the splat map and the colour map (materials.h).
#include <algorithm>
#include <array>
#include <atomic>
#include <bit>
#include <cmath>
#include <numbers>
#include <utility>
#include <vector>

#include "bake/parallel_items.h"
#include "krajina/core/display_transform.h"
#include "krajina/core/materials.h"
#include "materials/hash.h"
#include "materials/splat_kernels.h"
#include "materials/splat_texels.h"

namespace krajina {
namespace {

using materials::atanDeg;
using materials::RuleSteps;
using materials::ruleWeights;
using materials::SplatKernel;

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
// cell and weight per octave computed once for the grid, each lattice row hashed once per cell and
// interpolated along x once per sample (top = v[c] + sx · (v[c + 1] − v[c]), the same for every map row in
// that lattice row), so that a map row does only the interpolation in z and the sum of the octaves, the
// same operations in the same order as materialNoise.
class NoiseRows {
 public:
  NoiseRows(int width, double origin_x_m, float spacing_m, float scale_m, std::uint32_t seed,
            SplatKernel kernel = SplatKernel::Scalar)
      : seed_(seed), kernel_(kernel) {
    float frequency = 1.0f / scale_m;
    for (int o = 0; o < kNoiseOctaves; ++o) {
      Octave& oct = octaves_[std::size_t(o)];
      oct.frequency = frequency;
      oct.cell.resize(std::size_t(width));
      oct.sx.resize(std::size_t(width));
      for (int i = 0; i < width; ++i) {
        const float x = gridCoordinate(origin_x_m, i, spacing_m) * frequency;
        const float fx = std::floor(x), tx = x - fx;
        oct.cell[std::size_t(i)] = std::int32_t(fx);
        oct.sx[std::size_t(i)] = tx * tx * (3.0f - 2.0f * tx);
      }
      oct.first = width > 0 ? oct.cell.front() : 0;
      oct.cells = width > 0 ? oct.cell.back() - oct.first + 2 : 0;
      for (std::int32_t& c : oct.cell) c -= oct.first;
      frequency *= 2.03f;
    }
  }

  // Each octave's two lattice rows interpolated along x, for the last row asked (a thread's own, for one
  // NoiseRows at a time): consecutive rows of the map mostly lie in the same lattice row, or the next.
  struct Scratch {
    std::uint64_t owner = 0;
    std::array<std::int32_t, kNoiseOctaves> iz{};
    std::array<std::vector<float>, kNoiseOctaves> top, bottom;
    std::vector<float> lattice;  // one lattice row and its differences
  };

  // out[i] = materialNoise(origin + i · spacing, z_m, scale, seed); `scratch` is the caller's (one per
  // thread).
  void row(float z_m, std::span<float> out, Scratch& scratch) const {
    const bool known = scratch.owner == id_;
    scratch.owner = id_;
    const std::size_t width = out.size();
    std::array<materials::NoiseOctaveRow, kNoiseOctaves> rows_of{};
    float amplitude = 0.5f;
    for (int o = 0; o < kNoiseOctaves; ++o) {
      const Octave& oct = octaves_[std::size_t(o)];
      const float z = z_m * oct.frequency;
      const float fz = std::floor(z);
      const auto iz = std::int32_t(fz);
      const float tz = z - fz, sz = tz * tz * (3.0f - 2.0f * tz);
      std::vector<float>& top = scratch.top[std::size_t(o)];
      std::vector<float>& bottom = scratch.bottom[std::size_t(o)];
      std::int32_t& cached = scratch.iz[std::size_t(o)];
      const bool fresh = !known || top.size() != width;
      if (fresh) top.resize(width), bottom.resize(width);
      if (!fresh && std::int64_t(iz) == std::int64_t(cached) + 1) {  // the last bottom row is this top row
        top.swap(bottom);
        alongX(oct, octaveSeed(seed_, o), iz + 1, bottom, scratch.lattice);
      } else if (fresh || iz != cached) {
        alongX(oct, octaveSeed(seed_, o), iz, top, scratch.lattice);
        alongX(oct, octaveSeed(seed_, o), iz + 1, bottom, scratch.lattice);
      }
      cached = iz;
      rows_of[std::size_t(o)] = {top.data(), bottom.data(), sz, amplitude};
      amplitude *= 0.5f;
    }
    // Per sample: the octaves summed in order from 0, then scaled and clamped.
    const std::size_t done =
        std::size_t(materials::noiseRowKernel(kernel_, rows_of.data(), int(width), out.data()));
    for (std::size_t i = done; i < width; ++i) {
      float sum = 0.0f;
      for (const materials::NoiseOctaveRow& r : rows_of) {
        const float top = r.top[i], bottom = r.bottom[i];
        sum += r.amplitude * (top + r.sz * (bottom - top));
      }
      out[i] = std::clamp(sum / 0.9375f, -1.0f, 1.0f);
    }
  }

 private:
  struct Octave {
    float frequency = 0.0f;
    std::vector<std::int32_t> cell;  // relative to `first`
    std::vector<float> sx;
    std::int32_t first = 0, cells = 0;
  };

  // valueNoise's lerp along x of lattice row lattice_z at every column: v[c] + sx · (v[c + 1] − v[c]).
  void alongX(const Octave& oct, std::uint32_t seed, std::int32_t lattice_z, std::vector<float>& out,
              std::vector<float>& lattice) const {
    const std::size_t cells = std::size_t(oct.cells);
    lattice.resize(2 * cells);
    float* values = lattice.data();
    float* differences = values + cells;
    for (std::size_t c = 0; c < cells; ++c)
      values[c] = latticeValue(oct.first + std::int32_t(c), lattice_z, seed);
    for (std::size_t c = 0; c + 1 < cells; ++c) differences[c] = values[c + 1] - values[c];
    const auto done = std::size_t(materials::alongXKernel(kernel_, values, differences, oct.cell.data(),
                                                          oct.sx.data(), int(out.size()), out.data()));
    for (std::size_t i = done; i < out.size(); ++i) {
      const auto c = std::size_t(oct.cell[i]);
      out[i] = values[c] + oct.sx[i] * differences[c];
    }
  }

  std::array<Octave, kNoiseOctaves> octaves_;
  std::uint32_t seed_;
  SplatKernel kernel_;
  std::uint64_t id_ = nextId();  // for Scratch: unique in the process
  static std::uint64_t nextId() {
    static std::atomic<std::uint64_t> next{1};
    return next.fetch_add(1, std::memory_order_relaxed);
  }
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
  static constexpr int kBuckets = materials::kSrgbBuckets;
  std::array<float, 256> steps{};  // steps[255]: above 1, never reached
  std::array<std::uint8_t, kBuckets + 1> first{};
  std::array<std::int32_t, kBuckets + 1> packed{};  // the vector kernels' (ColourRowInputs::srgb_buckets)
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
    for (int b = 0; b <= kBuckets; ++b) {
      first[std::size_t(b)] = exactLinearToSrgb8(float(b) / float(kBuckets));
      const std::uint32_t base = std::bit_cast<std::uint32_t>(float(b) / float(kBuckets));
      const std::uint32_t past = std::bit_cast<std::uint32_t>(steps[first[std::size_t(b)]]) - base;
      packed[std::size_t(b)] = std::int32_t(first[std::size_t(b)] | std::min(past, 0xFFFFFFu) << 8);
    }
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

void materials::splatRowReference(const RuleSteps& steps, const SplatRowInputs& in, int from, int width,
                                  std::uint32_t* out0123, std::uint32_t* out4567) {
  for (int i = from; i < width; ++i) {
    const float hw = in.west[i], he = in.east[i], hn = in.north[i], hs = in.south[i], hc = in.centre[i];
    const float dx = (he - hw) / in.step_x[i], dz = (hs - hn) / in.step_z;
    float wt[kMaterialLayers];
    ruleWeights(steps, hc, atanDeg(std::sqrt(dx * dx + dz * dz)),
                (hw + he + hn + hs - 4.0f * hc) / in.spacing2, in.sky[i], in.noise[i], in.noise2[i], wt);
    const auto [a, b] = materials::quantizeWeights(wt);
    out0123[i] = a;
    out4567[i] = b;
  }
}

std::vector<float> materials::noiseRowWith(SplatKernel kernel, int width, double origin_x_m, float spacing_m,
                                           float z_m, float scale_m, std::uint32_t seed) {
  if (!splatKernelAvailable(kernel)) kernel = SplatKernel::Scalar;
  std::vector<float> out(std::size_t(std::max(width, 0)));
  NoiseRows::Scratch scratch;
  NoiseRows(width, origin_x_m, spacing_m, scale_m, seed, kernel).row(z_m, out, scratch);
  return out;
}

SplatMap computeSplatMap(const Heightfield& field, std::span<const float> sky_visibility,
                         const MaterialRules& rules, int threads, glm::dvec2 origin_m) {
  return materials::computeSplatMapWith(materials::bestSplatKernel(), field, sky_visibility, rules, threads,
                                        origin_m);
}

void computeSplatMapInto(SplatMap& out, const Heightfield& field, std::span<const float> sky_visibility,
                         const MaterialRules& rules, int threads, glm::dvec2 origin_m) {
  materials::computeSplatMapInto(materials::bestSplatKernel(), out, field, sky_visibility, rules, threads,
                                 origin_m);
}

SplatMap materials::computeSplatMapWith(SplatKernel kernel, const Heightfield& field,
                                        std::span<const float> sky_visibility, const MaterialRules& rules,
                                        int threads, glm::dvec2 origin_m) {
  SplatMap out;
  computeSplatMapInto(kernel, out, field, sky_visibility, rules, threads, origin_m);
  return out;
}

void materials::computeSplatMapInto(SplatKernel kernel, SplatMap& out, const Heightfield& field,
                                    std::span<const float> sky_visibility, const MaterialRules& rules,
                                    int threads, glm::dvec2 origin_m) {
  if (!splatKernelAvailable(kernel)) kernel = SplatKernel::Scalar;
  out.width = field.width();
  out.height = field.height();
  out.layers0123.resize(field.sampleCount());  // every texel is written below
  out.layers4567.resize(field.sampleCount());
  if (!sky_visibility.empty() && sky_visibility.size() != field.sampleCount()) sky_visibility = {};
  const int w = field.width();
  const NoiseRows noise(w, origin_m.x, field.spacing(), rules.noiseScale_m, rules.seed, kernel);
  const NoiseRows noise2(w, origin_m.x, field.spacing(), rules.noiseScale_m * 0.5f, rules.seed ^ 0x9e3779b9u,
                         kernel);
  const int h = field.height();
  const float s = field.spacing();
  const RuleSteps steps(rules);
  // Per column: the x step's length, one-sided at the border (surfaceShape's).
  std::vector<float> step_x(static_cast<std::size_t>(w));
  for (int i = 0; i < w; ++i) step_x[std::size_t(i)] = s * float((i > 0) + (i + 1 < w));
  const std::vector<float> open_sky(sky_visibility.empty() ? std::size_t(w) : 0, 1.0f);
  bake::parallelItems(h, bake::resolveThreads(threads, field.sampleCount()), [&](int j) {
    thread_local std::vector<float> row_noise, row_noise2, row_ext;
    thread_local NoiseRows::Scratch scratch, scratch2;
    row_noise.resize(std::size_t(w));
    row_noise2.resize(std::size_t(w));
    const float z = gridCoordinate(origin_m.y, j, s);
    noise.row(z, row_noise, scratch);
    noise2.row(z, row_noise2, scratch2);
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
    const materials::SplatRowInputs in{
        centre, north, south, west, east, step_x.data(), sky, row_noise.data(), row_noise2.data(),
        step_z, s * s};
    materials::splatRowReference(steps, in, materials::splatRowKernel(kernel, steps, in, w, out0, out1), w,
                                 out0, out1);
  });
}

std::uint8_t linearToSrgb8(float linear) {
  return srgbTable()(linear);
}

float srgb8ToLinear(std::uint8_t srgb) {
  const float c = float(srgb) / 255.0f;
  return c <= 0.04045f ? c / 12.92f : std::pow((c + 0.055f) / 1.055f, 2.4f);
}

void materials::colourRowReference(const ColourRowInputs& in, const std::uint32_t* layers0123,
                                   const std::uint32_t* layers4567, int from, int width, std::uint32_t* out) {
  const SrgbTable& srgb = srgbTable();
  for (int i = from; i < width; ++i) {
    const std::uint32_t a = layers0123[i], b = layers4567[i];
    glm::vec3 c(0.0f);
    for (std::size_t l = 0; l < 4; ++l) c += float((a >> (8 * l)) & 0xFFu) * in.unit[l];
    for (std::size_t l = 0; l < 4; ++l) c += float((b >> (8 * l)) & 0xFFu) * in.unit[l + 4];
    out[i] = std::uint32_t(srgb(c.x)) | std::uint32_t(srgb(c.y)) << 8 | std::uint32_t(srgb(c.z)) << 16 |
             0xFF000000u;
  }
}

MapTexels computeColourMap(const SplatMap& splat, const std::array<glm::vec3, kMaterialLayers>& albedo_linear,
                           int threads) {
  return materials::computeColourMapWith(materials::bestSplatKernel(), splat, albedo_linear, threads);
}

materials::ColourRowInputs materials::colourRowInputs(
    const std::array<glm::vec3, kMaterialLayers>& albedo_linear) {
  const SrgbTable& srgb = srgbTable();
  ColourRowInputs in{};
  // Per byte of weight (1/255).
  for (int l = 0; l < kMaterialLayers; ++l) in.unit[std::size_t(l)] = albedo_linear[std::size_t(l)] / 255.0f;
  in.srgb_buckets = srgb.packed.data();
  return in;
}

void computeColourMapInto(MapTexels& out, const SplatMap& splat,
                          const std::array<glm::vec3, kMaterialLayers>& albedo_linear, int threads) {
  materials::computeColourMapInto(materials::bestSplatKernel(), out, splat, albedo_linear, threads);
}

MapTexels materials::computeColourMapWith(SplatKernel kernel, const SplatMap& splat,
                                          const std::array<glm::vec3, kMaterialLayers>& albedo_linear,
                                          int threads) {
  MapTexels out;
  computeColourMapInto(kernel, out, splat, albedo_linear, threads);
  return out;
}

void materials::computeColourMapInto(SplatKernel kernel, MapTexels& out, const SplatMap& splat,
                                     const std::array<glm::vec3, kMaterialLayers>& albedo_linear,
                                     int threads) {
  if (!splatKernelAvailable(kernel)) kernel = SplatKernel::Scalar;
  out.resize(splat.layers0123.size());  // every texel is written below, new pages first touched there
  const ColourRowInputs in = colourRowInputs(albedo_linear);
  bake::parallelItems(splat.height, bake::resolveThreads(threads, out.size()), [&](int j) {
    const std::size_t row = std::size_t(j) * std::size_t(splat.width);
    const int done = colourRowKernel(kernel, in, splat.layers0123.data() + row, splat.layers4567.data() + row,
                                     splat.width, out.data() + row);
    colourRowReference(in, splat.layers0123.data() + row, splat.layers4567.data() + row, done, splat.width,
                       out.data() + row);
  });
}

}  // namespace krajina
