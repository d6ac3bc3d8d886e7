// The built-in procedural layer set and the detail texture (material_layers.h).
//
// Every image is periodic: its noise lattices wrap at whole periods of the texture, so a tile meets its
// neighbour without a seam. Heights come first (each surface's relief: ridged rock, stones over gravel,
// blades, ripples, cracks); albedo follows the height and its own noise; normals are the height's wrapped
// central differences.
#include <fmt/format.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <functional>

#include "bake/parallel_items.h"
#include "krajina/core/material_layers.h"
#include "materials/hash.h"

namespace krajina {
namespace {

float unit(std::uint32_t h) {
  return float(h >> 8) * (1.0f / 16777215.0f);
}  // 0..1

// a mod period (0..period − 1) for any a.
int wrapCell(int a, int period) {
  const int m = a % period;
  return m < 0 ? m + period : m;
}
// The next cell of a wrapped one.
int nextCell(int a, int period) {
  return a + 1 == period ? 0 : a + 1;
}

// Periodic value noise, 0..1: `period` lattice cells across the unit square.
float periodicValue(float u, float v, int period, std::uint32_t seed) {
  const float x = u * float(period), z = v * float(period);
  const float fx = std::floor(x), fz = std::floor(z);
  const float tx = x - fx, tz = z - fz;
  const float sx = tx * tx * (3.0f - 2.0f * tx), sz = tz * tz * (3.0f - 2.0f * tz);
  // The lattice's corners wrapped once (a division per corner per call cost more than the rest of it).
  const int ix = wrapCell(int(fx), period), iz = wrapCell(int(fz), period);
  const int jx = nextCell(ix, period), jz = nextCell(iz, period);
  const auto at = [&](int a, int b) {
    return unit(materials::hashLattice(std::uint32_t(a), std::uint32_t(b), seed));
  };
  const float a00 = at(ix, iz), a10 = at(jx, iz), a01 = at(ix, jz), a11 = at(jx, jz);
  const float top = a00 + sx * (a10 - a00);
  const float bottom = a01 + sx * (a11 - a01);
  return top + sz * (bottom - top);
}

// Fractal sum of periodic value noise, 0..1; octave k has period·2^k cells.
float fbm(float u, float v, int period, int octaves, std::uint32_t seed, float gain = 0.5f) {
  float sum = 0.0f, amplitude = 1.0f, norm = 0.0f;
  for (int k = 0; k < octaves; ++k) {
    sum += amplitude * periodicValue(u, v, period << k, seed + std::uint32_t(k) * 101u);
    norm += amplitude;
    amplitude *= gain;
  }
  return sum / norm;
}

// Periodic cellular noise: distances to the nearest and second-nearest feature point (one per cell), in
// cells, the nearest cell's hash, and the sample's offset from that cell's feature point (cells).
struct Cells {
  float f1, f2;
  std::uint32_t id;
  float dx = 0.0f, dz = 0.0f;
};
Cells cellular(float u, float v, int period, std::uint32_t seed) {
  const float x = u * float(period), z = v * float(period);
  const int ix = int(std::floor(x)), iz = int(std::floor(z));
  // The squared distances compared, two square roots at the end (std::hypot per cell cost more than the
  // rest of the search).
  Cells c{81.0f, 81.0f, 0};
  // The 3 × 3 cells' wrapped lattice coordinates, each wrapped once.
  const int wx0 = wrapCell(ix - 1, period), wz0 = wrapCell(iz - 1, period);
  const int wx[3] = {wx0, nextCell(wx0, period), nextCell(nextCell(wx0, period), period)};
  const int wz[3] = {wz0, nextCell(wz0, period), nextCell(nextCell(wz0, period), period)};
  for (int dz = -1; dz <= 1; ++dz)
    for (int dx = -1; dx <= 1; ++dx) {
      const int cx = ix + dx, cz = iz + dz;
      const std::uint32_t h =
          materials::hashLattice(std::uint32_t(wx[dx + 1]), std::uint32_t(wz[dz + 1]), seed);
      const float px = float(cx) + 0.1f + 0.8f * unit(h),
                  pz = float(cz) + 0.1f + 0.8f * unit(h * 0x9e3779b9u);
      const float ox = x - px, oz = z - pz, d2 = ox * ox + oz * oz;
      if (d2 < c.f1) {
        c.f2 = c.f1;
        c.f1 = d2;
        c.id = h;
        c.dx = ox;
        c.dz = oz;
      } else if (d2 < c.f2) {
        c.f2 = d2;
      }
    }
  c.f1 = std::sqrt(c.f1);
  c.f2 = std::sqrt(c.f2);
  return c;
}

glm::vec3 mix(const glm::vec3& a, const glm::vec3& b, float t) {
  return a + (b - a) * std::clamp(t, 0.0f, 1.0f);
}

// One surface: height 0..1 and linear albedo at (u, v) in the unit square.
struct Surface {
  float height;
  glm::vec3 albedo;
};
using SurfaceFn = std::function<Surface(float u, float v)>;

struct LayerRecipe {
  float tile_m;
  float bump;  // normal strength: height units per texel that tilt the normal by 45°
  SurfaceFn surface;
};

LayerRecipe recipe(MaterialLayer layer, std::uint32_t seed) {
  const std::uint32_t s = seed * 0x2545f491u + std::uint32_t(layer) * 0x632be5abu;
  switch (layer) {
    case MaterialLayer::Rock:
      return {12.0f, 6.0f, [s](float u, float v) {
                const float ridged = 1.0f - std::abs(2.0f * fbm(u, v, 4, 6, s, 0.55f) - 1.0f);
                const float strata =
                    0.5f + 0.5f * std::sin(v * 2.0f * 3.14159265f * 9.0f + 6.0f * fbm(u, v, 3, 3, s + 9));
                const float h = 0.75f * ridged + 0.25f * strata;
                const float tint = fbm(u, v, 8, 4, s + 17);
                return Surface{h, mix(mix({0.10f, 0.095f, 0.085f}, {0.33f, 0.31f, 0.28f}, h),
                                      {0.30f, 0.25f, 0.19f}, 0.6f * tint)};
              }};
    case MaterialLayer::Scree:
      // Talus: angular fragments of three sizes lying over one another on gravel. Each size is a warped
      // Voronoi diagram (no two outlines alike) whose cells are stones raised by their distance to the
      // cell's edge (F2 − F1: straight edges, not round pebbles), each shrunk within its cell by a gap of its
      // own (sizes that vary, some cells empty); the larger sizes lie higher, so where a stone stands the
      // surface is the highest of the three (a big stone over the smaller ones, which fill its gaps). Each
      // stone's top is tilted by its own random slope (facets that take the light each its own way), its
      // colour a grey of its own; the low parts between them are darker (less sky reaches them).
      return {4.0f, 4.0f, [s](float u, float v) {
                const float wu = u + 0.03f * (fbm(u, v, 6, 2, s + 21) - 0.5f);
                const float wv = v + 0.03f * (fbm(u, v, 6, 2, s + 23) - 0.5f);
                const float grain = fbm(u, v, 48, 2, s + 3);
                const Cells grit = cellular(u, v, 47, s + 31);
                const float gravel = std::clamp((grit.f2 - grit.f1) * 3.0f, 0.0f, 1.0f);
                // The gravel bed: 0.20–0.26.
                float h = 0.2f + 0.06f * gravel;
                std::uint32_t top_id = 0;
                float top_rise = 0.0f;
                struct Size {
                  int period;
                  float base, lift, max_gap;
                  std::uint32_t seed;
                };
                for (const Size& z : {Size{5, 0.36f, 0.52f, 0.3f, s}, Size{11, 0.28f, 0.36f, 0.35f, s + 41},
                                      Size{23, 0.22f, 0.2f, 0.35f, s + 57}}) {
                  const Cells c = cellular(wu, wv, z.period, z.seed);
                  const float gap = 0.04f + z.max_gap * unit(c.id * 0x165667b1u);
                  const float body = std::clamp((c.f2 - c.f1 - gap) * 5.0f, 0.0f, 1.0f);
                  const float rise = body * body * (3.0f - 2.0f * body);
                  const float slant =
                      (unit(c.id * 0x85ebca6bu) - 0.5f) * c.dx + (unit(c.id * 0xc2b2ae35u) - 0.5f) * c.dz;
                  const float stone =
                      z.base + rise * (z.lift * (0.8f + 0.35f * slant) + 0.12f * (grain - 0.5f));
                  if (rise > 0.0f && stone > h) {
                    h = stone;
                    top_id = c.id;
                    top_rise = rise;
                  }
                }
                const float shade = 0.6f + 0.4f * unit(top_id);
                const glm::vec3 grey =
                    mix({0.30f, 0.30f, 0.29f}, {0.36f, 0.31f, 0.25f}, unit(top_id * 0x27d4eb2fu));
                const glm::vec3 rock = grey * shade * (0.85f + 0.3f * grain);
                const glm::vec3 chips =
                    mix({0.09f, 0.085f, 0.075f},
                        glm::vec3{0.24f, 0.22f, 0.20f} * (0.6f + 0.4f * unit(grit.id)), gravel);
                const float cavity = 0.55f + 0.45f * std::clamp((h - 0.2f) / 0.5f, 0.0f, 1.0f);
                return Surface{std::min(h, 1.0f), mix(chips, rock, top_rise) * cavity};
              }};
    case MaterialLayer::Grass:
    case MaterialLayer::DryGrass: {
      const bool dry = layer == MaterialLayer::DryGrass;
      const glm::vec3 dark = dry ? glm::vec3{0.13f, 0.11f, 0.05f} : glm::vec3{0.035f, 0.07f, 0.015f};
      const glm::vec3 light = dry ? glm::vec3{0.38f, 0.32f, 0.15f} : glm::vec3{0.13f, 0.21f, 0.05f};
      return {3.0f, 3.0f, [s, dark, light](float u, float v) {
                // Blades: fine noise stretched along a wandering direction, over clumps.
                const float clumps = fbm(u, v, 6, 3, s + 5);
                const float a = 6.2831853f * fbm(u, v, 4, 2, s + 11);
                const float bu = u * std::cos(a) - v * std::sin(a), bv = u * std::sin(a) + v * std::cos(a);
                const float blades = fbm(u + 0.02f * bu, v + 0.02f * bv, 64, 3, s + 7);
                const float h = 0.55f * blades + 0.45f * clumps;
                return Surface{h, mix(dark, light, 0.25f + 0.9f * (h - 0.3f))};
              }};
    }
    case MaterialLayer::Soil:
      return {4.0f, 3.0f, [s](float u, float v) {
                const Cells c = cellular(u, v, 24, s);
                const float clod = std::clamp(1.0f - c.f1 * 1.6f, 0.0f, 1.0f);
                const float h = 0.5f * fbm(u, v, 8, 5, s + 1) + 0.5f * clod;
                return Surface{h, mix({0.05f, 0.035f, 0.02f}, {0.20f, 0.14f, 0.085f}, 0.2f + h)};
              }};
    case MaterialLayer::Sand:
      return {6.0f, 1.5f, [s](float u, float v) {
                const float ripples = 0.5f + 0.5f * std::sin(6.2831853f * (u * 11.0f + v * 3.0f) +
                                                             5.0f * fbm(u, v, 4, 3, s + 2));
                const float h = 0.6f * ripples + 0.4f * fbm(u, v, 64, 2, s + 4);
                return Surface{h, mix({0.33f, 0.27f, 0.17f}, {0.55f, 0.47f, 0.32f}, 0.3f + 0.7f * h)};
              }};
    case MaterialLayer::Snow:
      return {10.0f, 1.0f, [s](float u, float v) {
                const float h = fbm(u, v, 4, 5, s + 8, 0.45f);
                return Surface{h, mix({0.62f, 0.66f, 0.74f}, {0.86f, 0.88f, 0.92f}, 0.4f + 0.8f * h)};
              }};
    case MaterialLayer::Ice:
      return {10.0f, 2.0f, [s](float u, float v) {
                const Cells c = cellular(u, v, 6, s);
                const float crack = std::clamp((c.f2 - c.f1) * 6.0f, 0.0f, 1.0f);
                const float h = 0.7f * crack + 0.3f * fbm(u, v, 16, 3, s + 6);
                return Surface{h, mix({0.16f, 0.26f, 0.36f}, {0.50f, 0.62f, 0.74f}, 0.3f + 0.7f * h)};
              }};
  }
  return {1.0f, 1.0f, [](float, float) {
            return Surface{0.5f, glm::vec3(0.5f)};
          }};
}

std::uint8_t toByte(float x01) {
  return std::uint8_t(std::lround(255.0f * std::clamp(x01, 0.0f, 1.0f)));
}

// RG8 tangent-space normal of a periodic height image (0..1 per texel) with the given strength.
void normalsFromHeights(const std::vector<float>& h, int size, float bump, std::vector<std::uint16_t>& out,
                        int threads) {
  out.resize(h.size());
  bake::parallelItems(size, threads, [&](int j) {
    const auto at = [&](int i, int jj) {
      return h[std::size_t((jj + size) % size) * std::size_t(size) + std::size_t((i + size) % size)];
    };
    for (int i = 0; i < size; ++i) {
      const float dx = 0.5f * (at(i + 1, j) - at(i - 1, j)) * bump * float(size) / 64.0f;
      const float dz = 0.5f * (at(i, j + 1) - at(i, j - 1)) * bump * float(size) / 64.0f;
      const float inv = 1.0f / std::sqrt(dx * dx + dz * dz + 1.0f);
      out[std::size_t(j) * std::size_t(size) + std::size_t(i)] =
          std::uint16_t(toByte(0.5f - 0.5f * dx * inv) | (toByte(0.5f - 0.5f * dz * inv) << 8));
    }
  });
}

}  // namespace

glm::vec3 meanLinearAlbedo(const std::vector<std::uint32_t>& rgba8_srgb) {
  std::array<float, 256> lut{};
  for (int k = 0; k < 256; ++k) lut[std::size_t(k)] = srgb8ToLinear(std::uint8_t(k));
  glm::dvec3 sum(0.0);
  for (std::uint32_t t : rgba8_srgb)
    sum += glm::dvec3(lut[t & 0xFFu], lut[(t >> 8) & 0xFFu], lut[(t >> 16) & 0xFFu]);
  return rgba8_srgb.empty() ? glm::vec3(0.0f) : glm::vec3(sum / double(rgba8_srgb.size()));
}

Result<MaterialLayerSet> synthesizeLayerSet(int size, std::uint32_t seed, int threads) {
  if (size < 16 || size > 4096 || !std::has_single_bit(unsigned(size))) {
    return Error{fmt::format("material layer size {} is not a power of two in 16..4096", size)};
  }
  MaterialLayerSet set;
  set.size = size;
  const std::size_t texels = std::size_t(size) * std::size_t(size);
  const int workers = bake::resolveThreads(threads, texels, 16384);
  std::vector<float> heights(texels);
  for (int l = 0; l < kMaterialLayers; ++l) {
    const LayerRecipe r = recipe(MaterialLayer(l), seed);
    MaterialLayerImages& img = set.layers[std::size_t(l)];
    img.albedoHeight.resize(texels);
    bake::parallelItems(size, workers, [&](int j) {
      for (int i = 0; i < size; ++i) {
        const float u = (float(i) + 0.5f) / float(size), v = (float(j) + 0.5f) / float(size);
        const Surface sf = r.surface(u, v);
        const std::size_t k = std::size_t(j) * std::size_t(size) + std::size_t(i);
        heights[k] = std::clamp(sf.height, 0.0f, 1.0f);
        img.albedoHeight[k] =
            std::uint32_t(linearToSrgb8(sf.albedo.x)) | std::uint32_t(linearToSrgb8(sf.albedo.y)) << 8 |
            std::uint32_t(linearToSrgb8(sf.albedo.z)) << 16 | std::uint32_t(toByte(heights[k])) << 24;
      }
    });
    normalsFromHeights(heights, size, r.bump, img.normal, workers);
    set.meanAlbedo[std::size_t(l)] = meanLinearAlbedo(img.albedoHeight);
    set.tile_m[std::size_t(l)] = r.tile_m;
    set.source[std::size_t(l)] = "procedural";
  }
  return set;
}

std::vector<std::uint8_t> synthesizeDetailTexture(int size, std::uint32_t seed) {
  std::vector<std::uint8_t> out(std::size_t(size) * std::size_t(size));
  std::vector<float> v(out.size());
  double sum = 0.0;
  for (int j = 0; j < size; ++j)
    for (int i = 0; i < size; ++i) {
      const float x =
          fbm((float(i) + 0.5f) / float(size), (float(j) + 0.5f) / float(size), 8, 5, seed * 31u + 5u, 0.6f);
      v[std::size_t(j) * std::size_t(size) + std::size_t(i)] = x;
      sum += x;
    }
  const float mean = float(sum / double(v.size()));
  for (std::size_t k = 0; k < v.size(); ++k) out[k] = toByte(0.5f + 1.6f * (v[k] - mean));
  return out;
}

}  // namespace krajina
