// The light map by the Phong model (thesis eq. 10–14) with the thesis's two changes: ambient as a diffuse
// light from straight above and soft shadows from a shadow intensity. One pass, texels split between threads;
// the per-texel code is branch-free (selects), so the compiler vectorises it; the specular power is by
// repeated squaring over the exponent's 8 bits (no pow, no trigonometry).
// Without this GCC keeps the clamps (std::max) as branches and will not run the arithmetic behind them on
// every lane, as an FP operation "could trap"; nothing here enables FP traps. (Better as -fno-trapping-math
// on the target.)
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC optimize("no-trapping-math")
#endif
#include "krajina/core/light_map.h"

#include <algorithm>
#include <bit>
#include <cassert>
#include <cmath>

#include "bake/parallel_items.h"
#include "bake/vector_math.h"

namespace krajina {
namespace {

using bake::inverseSqrt;

// The loop-invariant part of the model, premultiplied.
struct Coefficients {
  float lx, ly, lz;      // L
  float vx, vy, vz, lv;  // V and L·V (V·R = 2 (N·L)(N·V) − L·V)
  float ambient[3];      // I_a · r_A
  float diffuse[3];      // I_L · r_D
  float specular[3];     // I_L · r_S
  float exponentBit[8];  // 1 where bit k of n_S is set
};

Coefficients coefficients(const LightMapParams& p) {
  Coefficients c{};
  c.lx = p.sunDirection.x, c.ly = p.sunDirection.y, c.lz = p.sunDirection.z;
  c.vx = p.viewDirection.x, c.vy = p.viewDirection.y, c.vz = p.viewDirection.z;
  c.lv = c.lx * c.vx + c.ly * c.vy + c.lz * c.vz;
  for (int k = 0; k < 3; ++k) {
    c.ambient[k] = p.ambientColor[k] * p.ambientReflectance;
    c.diffuse[k] = p.sunColor[k] * p.diffuseReflectance;
    c.specular[k] = p.sunColor[k] * p.specularReflectance;
  }
  for (int k = 0; k < 8; ++k) c.exponentBit[k] = float((p.specularExponent >> k) & 1);
  return c;
}

// x^n for n < 256, n given by its bits: x^n = Π x^(2^k) over the set bits.
inline float powBits(float x, const float* bits) {
  float r = 1.0f;
  for (int k = 0; k < 8; ++k) {
    r *= 1.0f + bits[k] * (x - 1.0f);
    x *= x;
  }
  return r;
}

// Eq. 10–14 for one normal: out[k] = ambient term + sun term, per channel. Shared by phong() and the map.
template <bool kSpecular>
inline void shade(float nx, float ny, float nz, float sun, float sky, const Coefficients& c, float out[3]) {
  const float nl = nx * c.lx + ny * c.ly + nz * c.lz;
  const float diffuse = std::max(nl, 0.0f) * sun;
  const float up = std::max(ny, 0.0f) * sky;  // the ambient light from straight above: N·(0, 1, 0)
  float spec = 0.0f;
  if constexpr (kSpecular) {
    const float vr =
        2.0f * nl * (nx * c.vx + ny * c.vy + nz * c.vz) - c.lv;  // V·R, R = 2 (N·L) N − L (eq. 14)
    // Only where the sun is in front (N·L > 0); a 0/1 factor rather than a branch keeps the loop vectorised.
    const float front = float(nl > 0.0f);
    spec = powBits(std::max(vr, 0.0f), c.exponentBit) * front * sun;
  }
  for (int k = 0; k < 3; ++k) {
    out[k] = c.ambient[k] * up + c.diffuse[k] * diffuse;
    if constexpr (kSpecular) out[k] += c.specular[k] * spec;
  }
}

inline std::uint32_t toByte(float v) {
  // Round (+0.5, truncate), then clamp as integers: one min and one max instruction, where a float clamp with
  // std::min/max keeps their NaN rules and costs a compare and a blend each. |v| stays far below 2^31 / 255.
  return std::uint32_t(std::clamp(int(v * 255.0f + 0.5f), 0, 255));
}

template <bool kSpecular, bool kSun, bool kSky>
inline __attribute__((always_inline)) void lightBlock(const PackedNormal* __restrict normals,
                                                      const float* __restrict sun,
                                                      const float* __restrict sky, const Coefficients& c,
                                                      std::size_t begin, std::size_t end,
                                                      std::uint32_t* __restrict out) {
  for (std::size_t t = begin; t < end; ++t) {
    const PackedNormal p = normals[t];
    const float nx = float(std::int16_t(std::uint16_t(p & 0xFFFFu))) * (1.0f / 32767.0f);
    const float nz = float(std::int16_t(std::uint16_t(p >> 16))) * (1.0f / 32767.0f);
    const float yy = std::max(1.0f - nx * nx - nz * nz, 0.0f);
    const float ny = yy * inverseSqrt(yy);
    float rgb[3];
    shade<kSpecular>(nx, ny, nz, kSun ? sun[t] : 1.0f, kSky ? sky[t] : 1.0f, c, rgb);
    out[t] = toByte(rgb[0]) | (toByte(rgb[1]) << 8) | (toByte(rgb[2]) << 16) | 0xFF000000u;
  }
}

template <bool kSpecular, bool kSun, bool kSky>
KRAJINA_VECTOR_CLONES void lightRange(const PackedNormal* __restrict normals, const float* __restrict sun,
                                      const float* __restrict sky, const Coefficients& c, std::size_t begin,
                                      std::size_t end, std::uint32_t* __restrict out) {
  // In blocks of one 4 KB page per stream, prefetching two pages ahead: the hardware prefetcher stops at page
  // boundaries, and at 4097² every map is far larger than the caches.
  constexpr std::size_t kBlock = 1024, kAhead = 2 * kBlock, kLine = 16;
  for (std::size_t b = begin; b < end; b += kBlock) {
    if (b + kAhead + kBlock <= end)
      for (std::size_t t = b + kAhead; t < b + kAhead + kBlock; t += kLine) {
        __builtin_prefetch(normals + t, 0, 3);
        if constexpr (kSun) __builtin_prefetch(sun + t, 0, 3);
        if constexpr (kSky) __builtin_prefetch(sky + t, 0, 3);
        __builtin_prefetch(out + t, 1, 3);
      }
    lightBlock<kSpecular, kSun, kSky>(normals, sun, sky, c, b, std::min(end, b + kBlock), out);
  }
}

using RangeFn = void (*)(const PackedNormal*, const float*, const float*, const Coefficients&, std::size_t,
                         std::size_t, std::uint32_t*);

template <bool kSpecular>
RangeFn pickRange(bool has_sun, bool has_sky) {
  if (has_sun) return has_sky ? lightRange<kSpecular, true, true> : lightRange<kSpecular, true, false>;
  return has_sky ? lightRange<kSpecular, false, true> : lightRange<kSpecular, false, false>;
}

}  // namespace

glm::vec3 phong(const glm::vec3& normal, float sun_visibility, float sky_visibility,
                const LightMapParams& params) {
  const Coefficients c = coefficients(params);
  float rgb[3];
  shade<true>(normal.x, normal.y, normal.z, sun_visibility, sky_visibility, c, rgb);
  return {rgb[0], rgb[1], rgb[2]};
}

void computeLightMap(std::span<const PackedNormal> normals, std::span<const float> sun_visibility,
                     std::span<const float> sky_visibility, const LightMapParams& params,
                     std::span<std::uint32_t> out_rgba8) {
  assert(out_rgba8.size() == normals.size());
  assert(sun_visibility.empty() || sun_visibility.size() == normals.size());
  assert(sky_visibility.empty() || sky_visibility.size() == normals.size());
  assert(params.specularExponent >= 0 && params.specularExponent <= 255);
  const Coefficients c = coefficients(params);
  const bool specular = params.specularReflectance != 0.0f;
  const RangeFn fn = specular ? pickRange<true>(!sun_visibility.empty(), !sky_visibility.empty())
                              : pickRange<false>(!sun_visibility.empty(), !sky_visibility.empty());
  const std::size_t n = normals.size();
  const int threads = bake::resolveThreads(params.threads, n);
  constexpr std::size_t kChunk = 1 << 16;  // texels; 256 KB of output, several chunks per thread
  const int chunks = int((n + kChunk - 1) / kChunk);
  bake::parallelItems(chunks, threads, [&](int k) {
    const std::size_t begin = std::size_t(k) * kChunk;
    fn(normals.data(), sun_visibility.data(), sky_visibility.data(), c, begin, std::min(n, begin + kChunk),
       out_rgba8.data());
  });
}

}  // namespace krajina
