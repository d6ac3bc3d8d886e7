// Seeded fractal noise for the generator: fBm and Musgrave's ridged multifractal over stb_perlin's
// gradient noise (Perlin 2002 "improved noise", the implementation inside libstb.so).
#pragma once

#include <array>
#include <cstdint>

namespace krajina::generator {

// A stack of up to kMaxOctaves noise octaves, each with its own seed-derived offset, rotation and stb_perlin
// permutation. The rotation keeps the octaves' lattices from lining up (axis-aligned artefacts) and the
// offsets (including the z slice through stb's 3-D noise) are what turns the 64-bit seed into a landscape.
class OctaveNoise {
 public:
  static constexpr int kMaxOctaves = 12;

  // Precondition: 1 <= octaves <= kMaxOctaves, lacunarity > 1.
  OctaveNoise(std::uint64_t seed, int octaves, float lacunarity = 2.0f);

  int octaves() const { return octaves_; }

  // Octave i at (x, y) (in units of the base wavelength): about [-1, 1].
  float octave(int i, float x, float y) const;

  // Classic fBm: sum of gain^i * octave(i). About [-1, 1] for gain 0.5 (the sum is not normalised).
  float fbm(float x, float y, float gain = 0.5f) const { return fbm(x, y, gain, 0, octaves_); }
  // The same sum over octaves [first, end) only, so a smooth low band and a detailed high band can be
  // evaluated at different resolutions and added.
  float fbm(float x, float y, float gain, int first, int end) const;

  // Musgrave's ridged multifractal (Ebert et al., "Texturing & Modeling: A Procedural Approach", 3rd ed.,
  // ch. 16, RidgedMultifractal): each octave is (offset - |noise|)^2, weighted by the previous octave's
  // signal, so detail piles up on the ridges and valleys stay smooth. With offset 1 and gain 2 the result
  // lies in [0, ~2]; h is the fractal increment (spectral exponent), 1 gives 1/f amplitudes.
  float ridged(float x, float y, float h = 1.0f, float offset = 1.0f, float gain = 2.0f) const;

 private:
  struct Octave {
    float frequency;
    float cos_a, sin_a;  // rotation of the octave's lattice
    float offset_x, offset_y, z;
    int permutation;  // stb_perlin seed (it uses the low 8 bits)
  };
  int octaves_;
  std::array<Octave, kMaxOctaves> octave_{};
  std::array<float, kMaxOctaves> ridged_weight_h1_{};  // lacunarity^(-i) for h = 1
};

}  // namespace krajina::generator
