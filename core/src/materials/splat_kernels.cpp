// The splat and colour maps' vector kernels (splat_kernels.h): splat_kernel_body.inc built three times, for
// SSE2 (x86-64's baseline) and for AVX2 and AVX-512 behind run-time checks, so that the binary runs on any
// x86-64. The AVX2 and AVX-512 copies are built without fused multiply-adds: one rounds once where the scalar
// reference rounds twice.
#include "materials/splat_kernels.h"

#include <algorithm>
#include <bit>
#include <cstdint>
#include <cstring>
#include <numbers>

#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#define KRAJINA_SPLAT_X86 1
#endif

namespace krajina::materials {

#if KRAJINA_SPLAT_X86
namespace sse2 {
#define KRAJINA_VEC_BYTES 16
#include "materials/splat_kernel_body.inc"
#undef KRAJINA_VEC_BYTES
}  // namespace sse2

#if defined(__clang__)
#pragma clang attribute push(__attribute__((target("avx2"))), apply_to = function)
#else
#pragma GCC push_options
#pragma GCC target("avx2,no-fma")
#endif
namespace avx2 {
#define KRAJINA_VEC_BYTES 32
#include "materials/splat_kernel_body.inc"
#undef KRAJINA_VEC_BYTES
}  // namespace avx2
#if defined(__clang__)
#pragma clang attribute pop
#else
#pragma GCC pop_options
#endif

// 16 samples a step. AVX-512F provides fused multiply-adds of its own (not behind the FMA flag), so the
// contraction of a · b + c into one is switched off here as well.
#if defined(__clang__)
#pragma clang attribute push(__attribute__((target("avx512f,avx512dq,avx512bw,avx512vl"))), \
                             apply_to = function)
#pragma clang fp contract(off)
#else
#pragma GCC push_options
#pragma GCC target("avx2,avx512f,avx512dq,avx512bw,avx512vl,no-fma")
#pragma GCC optimize("fp-contract=off")
#endif
// GCC 12's _mm512_undefined_ps and _epi32 (behind the unmasked intrinsics) warn of themselves as
// uninitialised.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wuninitialized"
#if !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
namespace avx512 {
#define KRAJINA_VEC_BYTES 64
#include "materials/splat_kernel_body.inc"
#undef KRAJINA_VEC_BYTES
}  // namespace avx512
#pragma GCC diagnostic pop
#if defined(__clang__)
#pragma clang attribute pop
#else
#pragma GCC pop_options
#endif
#endif

bool splatKernelAvailable(SplatKernel kernel) {
  switch (kernel) {
    case SplatKernel::Scalar:
      return true;
#if KRAJINA_SPLAT_X86
    case SplatKernel::Sse2:
      return true;
    case SplatKernel::Avx2:
      return __builtin_cpu_supports("avx2");
    case SplatKernel::Avx512:
      return __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512dq") &&
             __builtin_cpu_supports("avx512bw") && __builtin_cpu_supports("avx512vl");
#else
    default:
      return false;
#endif
  }
  return false;
}

SplatKernel bestSplatKernel() {
  static const SplatKernel best = splatKernelAvailable(SplatKernel::Avx512) ? SplatKernel::Avx512
                                  : splatKernelAvailable(SplatKernel::Avx2) ? SplatKernel::Avx2
                                  : splatKernelAvailable(SplatKernel::Sse2) ? SplatKernel::Sse2
                                                                            : SplatKernel::Scalar;
  return best;
}

int splatRowKernel(SplatKernel kernel, const RuleSteps& steps, const SplatRowInputs& in, int width,
                   std::uint32_t* out0123, std::uint32_t* out4567) {
#if KRAJINA_SPLAT_X86
  if (kernel == SplatKernel::Avx512) return avx512::splatRow(steps, in, width, out0123, out4567);
  if (kernel == SplatKernel::Avx2) return avx2::splatRow(steps, in, width, out0123, out4567);
  if (kernel == SplatKernel::Sse2) return sse2::splatRow(steps, in, width, out0123, out4567);
#endif
  (void)kernel, (void)steps, (void)in, (void)width, (void)out0123, (void)out4567;
  return 0;
}

int quantizeRowKernel(SplatKernel kernel, const float* const* weights, int width, std::uint32_t* out0123,
                      std::uint32_t* out4567) {
#if KRAJINA_SPLAT_X86
  if (kernel == SplatKernel::Avx512) return avx512::quantizeRow(weights, width, out0123, out4567);
  if (kernel == SplatKernel::Avx2) return avx2::quantizeRow(weights, width, out0123, out4567);
  if (kernel == SplatKernel::Sse2) return sse2::quantizeRow(weights, width, out0123, out4567);
#endif
  (void)kernel, (void)weights, (void)width, (void)out0123, (void)out4567;
  return 0;
}

int colourRowKernel(SplatKernel kernel, const ColourRowInputs& in, const std::uint32_t* layers0123,
                    const std::uint32_t* layers4567, int width, std::uint32_t* out) {
#if KRAJINA_SPLAT_X86
  if (kernel == SplatKernel::Avx512) return avx512::colourRow(in, layers0123, layers4567, width, out);
  if (kernel == SplatKernel::Avx2) return avx2::colourRow(in, layers0123, layers4567, width, out);
  if (kernel == SplatKernel::Sse2) return sse2::colourRow(in, layers0123, layers4567, width, out);
#endif
  (void)kernel, (void)in, (void)layers0123, (void)layers4567, (void)width, (void)out;
  return 0;
}

int alongXKernel(SplatKernel kernel, const float* values, const float* differences, const std::int32_t* cell,
                 const float* sx, int width, float* out) {
#if KRAJINA_SPLAT_X86
  if (kernel == SplatKernel::Avx512) return avx512::alongX(values, differences, cell, sx, width, out);
  if (kernel == SplatKernel::Avx2) return avx2::alongX(values, differences, cell, sx, width, out);
#endif
  (void)kernel, (void)values, (void)differences, (void)cell, (void)sx, (void)width, (void)out;
  return 0;
}

int noiseRowKernel(SplatKernel kernel, const NoiseOctaveRow* octaves, int width, float* out) {
#if KRAJINA_SPLAT_X86
  if (kernel == SplatKernel::Avx512) return avx512::noiseRow(octaves, width, out);
  if (kernel == SplatKernel::Avx2) return avx2::noiseRow(octaves, width, out);
  if (kernel == SplatKernel::Sse2) return sse2::noiseRow(octaves, width, out);
#endif
  (void)kernel, (void)octaves, (void)width, (void)out;
  return 0;
}

}  // namespace krajina::materials
