// Private: the splat and colour maps' vector kernels (splat_kernels.cpp), and the maps' builders with the
// kernel chosen (rules.cpp), so that the tests compare every kernel this machine runs with the scalar
// reference, bit for bit.
//
// A kernel does the whole width of a row that its vectors cover (a multiple of 4 or 8 samples); the scalar
// reference in rules.cpp does the rest. Every kernel performs the reference's float operations in the
// reference's order (IEEE single precision: +, −, ×, ÷ and √ are exact in every lane and no multiply-add is
// contracted; the AVX2 kernels are built without FMA), so its texels are the reference's.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "krajina/core/heightfield.h"
#include "krajina/core/materials.h"
#include "materials/rule_steps.h"

namespace krajina::materials {

enum class SplatKernel {
  Scalar,  // the reference
  Sse2,    // 4 samples a step (x86-64's baseline)
  Avx2,    // 8 samples a step, chosen at run time where the CPU has AVX2
  Avx512,  // 16 samples a step, where it has AVX-512 F, DQ, BW and VL (on Zen 4: 1.45× AVX2's row kernel)
};
// Whether this CPU (and build) runs the kernel; the best one that it runs.
bool splatKernelAvailable(SplatKernel kernel);
SplatKernel bestSplatKernel();

// One row of the splat map: the sample's four neighbours (clamped at the border, as the reference's), the
// x step's length per column, the row's z step, the spacing², the sky visibility and the two noises.
struct SplatRowInputs {
  const float *centre, *north, *south, *west, *east, *step_x, *sky, *noise, *noise2;
  float step_z, spacing2;
};
// Writes the texels of samples [0, n) and returns n, a multiple of the kernel's width ≤ width (0 for Scalar).
int splatRowKernel(SplatKernel kernel, const RuleSteps& steps, const SplatRowInputs& in, int width,
                   std::uint32_t* out0123, std::uint32_t* out4567);
// The scalar reference for samples [from, width) (rules.cpp).
void splatRowReference(const RuleSteps& steps, const SplatRowInputs& in, int from, int width,
                       std::uint32_t* out0123, std::uint32_t* out4567);

// The splat row's quantisation alone (quantizeWeights of splat_texels.h), of weights[layer][sample].
int quantizeRowKernel(SplatKernel kernel, const float* const* weights, int width, std::uint32_t* out0123,
                      std::uint32_t* out4567);

// One row of the colour map: per layer the linear albedo per unit of weight (1/255), and linearToSrgb8's
// table (rules.cpp) for one gather per channel: per bucket b ≥ 1 of kSrgbBuckets (linear values in
// [b, b + 1) / kSrgbBuckets) its first code c in the low byte and, above, how many float bit patterns past
// b / kSrgbBuckets's the next code's least linear value lies (steps[c] of the scalar table; a bucket holds
// at most 2^23 floats, so it fits, clamped to 2^24 − 1 where that value lies beyond the bucket). Linear
// values below 1 / kSrgbBuckets (bucket 0) encode to 0: code 1 starts at ~1.5e-4.
struct ColourRowInputs {
  std::array<glm::vec3, kMaterialLayers> unit;
  const std::int32_t* srgb_buckets;  // kSrgbBuckets + 1 entries
};
inline constexpr int kSrgbBuckets = 8192;
// The inputs for these albedos (the table is the process's).
ColourRowInputs colourRowInputs(const std::array<glm::vec3, kMaterialLayers>& albedo_linear);
int colourRowKernel(SplatKernel kernel, const ColourRowInputs& in, const std::uint32_t* layers0123,
                    const std::uint32_t* layers4567, int width, std::uint32_t* out);
void colourRowReference(const ColourRowInputs& in, const std::uint32_t* layers0123,
                        const std::uint32_t* layers4567, int from, int width, std::uint32_t* out);

// The rules' value noise along a row, its octaves o = 0..3 each: v_o = lerp(top, bottom, sz) with top[i] and
// bottom[i] the octave's two lattice rows interpolated along x at sample i; out[i] = clamp((((0 + a_0 v_0) +
// a_1 v_1) + a_2 v_2) + a_3 v_3) / 0.9375, −1, 1), materialNoise's sum. Returns how many samples it did (0
// for Scalar).
struct NoiseOctaveRow {
  const float *top, *bottom;
  float sz, amplitude;
};
int noiseRowKernel(SplatKernel kernel, const NoiseOctaveRow* octaves, int width, float* out);
// One lattice row interpolated along x at every column: out[i] = values[c] + sx[i] · differences[c] with c =
// cell[i]. Returns how many samples it did (0 for Scalar and Sse2: it gathers).
int alongXKernel(SplatKernel kernel, const float* values, const float* differences, const std::int32_t* cell,
                 const float* sx, int width, float* out);
// materialNoise(origin_x_m + i · spacing_m, z_m, scale_m, seed) for i in [0, width), by the splat map's
// row-wise noise with the kernel named.
std::vector<float> noiseRowWith(SplatKernel kernel, int width, double origin_x_m, float spacing_m, float z_m,
                                float scale_m, std::uint32_t seed);

// computeSplatMap and computeColourMap (materials.h), and their Into forms, with the kernel named.
SplatMap computeSplatMapWith(SplatKernel kernel, const Heightfield& field,
                             std::span<const float> sky_visibility, const MaterialRules& rules, int threads,
                             glm::dvec2 origin_m);
void computeSplatMapInto(SplatKernel kernel, SplatMap& out, const Heightfield& field,
                         std::span<const float> sky_visibility, const MaterialRules& rules, int threads,
                         glm::dvec2 origin_m);
MapTexels computeColourMapWith(SplatKernel kernel, const SplatMap& splat,
                               const std::array<glm::vec3, kMaterialLayers>& albedo_linear, int threads);
void computeColourMapInto(SplatKernel kernel, MapTexels& out, const SplatMap& splat,
                          const std::array<glm::vec3, kMaterialLayers>& albedo_linear, int threads);

}  // namespace krajina::materials
