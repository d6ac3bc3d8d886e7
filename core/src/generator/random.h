// A seeded PRNG for the generator. std::rand and the std::*_distribution adaptors are not used anywhere in
// the generator: their output differs between standard-library versions, and krajina promises the same
// terrain for the same seed everywhere.
#pragma once

#include <cstdint>

namespace krajina::generator {

// SplitMix64 (Steele, Lea, Flood 2014, "Fast splittable pseudorandom number generators"; the constants of
// Vigna's reference implementation). Small, fast, and every 64-bit state is a valid seed.
class SplitMix64 {
 public:
  explicit SplitMix64(std::uint64_t seed) : state_(seed) {}

  std::uint64_t next() {
    std::uint64_t z = (state_ += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
  }

  // Uniform in [0, 1) with 24 random bits: exactly representable, so no rounding ever reaches 1.
  float nextFloat01() { return float(next() >> 40) * 0x1.0p-24f; }

 private:
  std::uint64_t state_;
};

// Derives an independent stream seed from a seed and up to two labels (a layer, a tile, a round...).
inline std::uint64_t mixSeed(std::uint64_t seed, std::uint64_t a, std::uint64_t b = 0) {
  SplitMix64 rng(seed ^ (a * 0xd1b54a32d192ed03ull) ^ (b * 0x8cb92ba72f3d8dd7ull));
  rng.next();
  return rng.next();
}

}  // namespace krajina::generator
