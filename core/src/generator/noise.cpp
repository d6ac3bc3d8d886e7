// Seeded fBm and ridged multifractal over stb_perlin (see noise.h for the sources).
#include "generator/noise.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <numbers>

#include <stb/stb_perlin.h>

#include "generator/random.h"

namespace krajina::generator {

OctaveNoise::OctaveNoise(std::uint64_t seed, int octaves, float lacunarity) : octaves_(octaves) {
  assert(octaves >= 1 && octaves <= kMaxOctaves && lacunarity > 1.0f);
  SplitMix64 rng(seed);
  float frequency = 1.0f;
  for (int i = 0; i < octaves_; ++i) {
    Octave& o = octave_[std::size_t(i)];
    o.frequency = frequency;
    const float angle = rng.nextFloat01() * 2.0f * std::numbers::pi_v<float>;
    o.cos_a = std::cos(angle);
    o.sin_a = std::sin(angle);
    // stb_perlin repeats every 256 units; offsets anywhere in that period are equally good.
    o.offset_x = rng.nextFloat01() * 256.0f;
    o.offset_y = rng.nextFloat01() * 256.0f;
    o.z = rng.nextFloat01() * 256.0f;
    o.permutation = int(rng.next() & 0xff);
    ridged_weight_h1_[std::size_t(i)] = 1.0f / frequency;
    frequency *= lacunarity;
  }
}

float OctaveNoise::octave(int i, float x, float y) const {
  const Octave& o = octave_[std::size_t(i)];
  const float u = (o.cos_a * x - o.sin_a * y) * o.frequency + o.offset_x;
  const float v = (o.sin_a * x + o.cos_a * y) * o.frequency + o.offset_y;
  return stb_perlin_noise3_seed(u, v, o.z, 0, 0, 0, o.permutation);
}

float OctaveNoise::fbm(float x, float y, float gain, int first, int end) const {
  assert(0 <= first && first <= end && end <= octaves_);
  float sum = 0.0f;
  float amplitude = std::pow(gain, float(first));
  for (int i = first; i < end; ++i) {
    sum += amplitude * octave(i, x, y);
    amplitude *= gain;
  }
  return sum;
}

float OctaveNoise::ridged(float x, float y, float h, float offset, float gain) const {
  // stb_perlin's 3-D noise has a standard deviation of ~0.28 and rarely passes ±0.9. Without a stretch the
  // signal stays near 1 everywhere and ridges crinkle the whole map; stretched by 1.25 the valleys between
  // them open up. (At 2 whole basins clip to zero and come out dead flat.)
  constexpr float kStretch = 1.25f;
  float signal = std::max(0.0f, offset - kStretch * std::fabs(octave(0, x, y)));
  signal *= signal;
  float result = signal;
  for (int i = 1; i < octaves_; ++i) {
    const float weight = std::clamp(signal * gain, 0.0f, 1.0f);
    signal = std::max(0.0f, offset - kStretch * std::fabs(octave(i, x, y)));
    signal *= signal * weight;
    const float amplitude =
        h == 1.0f ? ridged_weight_h1_[std::size_t(i)] : std::pow(octave_[std::size_t(i)].frequency, -h);
    result += signal * amplitude;
  }
  return result;
}

}  // namespace krajina::generator
