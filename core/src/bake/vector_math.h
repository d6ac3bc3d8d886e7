// Private to the bakes: what lets their per-texel loops vectorise.
#pragma once

#include <bit>
#include <cstdint>

namespace krajina::bake {

// 1/√x for finite x >= 0 with a relative error under 5e-6 (below PackedNormal's 1.5e-5 step): the bit-level
// first guess (Lomont's 0x5f375a86) and two Newton steps. std::sqrt would do, but it may set errno, and that
// keeps GCC (without -fno-math-errno) from vectorising the loop around it; this vectorises.
inline float inverseSqrt(float x) {
  float y = std::bit_cast<float>(0x5f375a86u - (std::bit_cast<std::uint32_t>(x) >> 1));
  y = y * (1.5f - 0.5f * x * y * y);
  y = y * (1.5f - 0.5f * x * y * y);
  return y;
}

}  // namespace krajina::bake

// The per-texel loops are compiled for AVX-512, AVX2 and baseline x86-64 and picked at run time (GCC function
// multiversioning); results may differ in the last bit between them (the AVX clones contract a·b + c to FMA).
// Not under ThreadSanitizer, whose runtime is not up yet when the dynamic loader runs the clones' resolvers.
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && !defined(__SANITIZE_THREAD__)
#define KRAJINA_VECTOR_CLONES __attribute__((target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default")))
#else
#define KRAJINA_VECTOR_CLONES
#endif
