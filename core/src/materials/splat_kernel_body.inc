// Private: the body of one vector kernel set (splat_kernels.cpp includes it once per width, inside its own
// namespace and, for AVX2 and AVX-512, its own target). KRAJINA_VEC_BYTES is 16 (SSE2), 32 (AVX2) or 64
// (AVX-512). Every function
// repeats rule_steps.h's and rules.cpp's float operations in their order, on GCC vectors (vmax and vmin are
// std::max and std::min lane by lane, NaN and signed zeros included).

using VF = float __attribute__((vector_size(KRAJINA_VEC_BYTES)));
using VI = std::int32_t __attribute__((vector_size(KRAJINA_VEC_BYTES)));
using VU = std::uint32_t __attribute__((vector_size(KRAJINA_VEC_BYTES)));
inline constexpr int kLanes = KRAJINA_VEC_BYTES / 4;

[[gnu::always_inline]] inline VF loadF(const float* p) {
  VF v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
[[gnu::always_inline]] inline VU loadU(const std::uint32_t* p) {
  VU v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
[[gnu::always_inline]] inline VI loadI(const std::int32_t* p) {
  VI v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
[[gnu::always_inline]] inline void storeU(std::uint32_t* p, VU v) {
  std::memcpy(p, &v, sizeof v);
}
[[gnu::always_inline]] inline void storeF(float* p, VF v) {
  std::memcpy(p, &v, sizeof v);
}
[[gnu::always_inline]] inline VF all(float x) {
  return VF{} + x;
}
// std::max(a, b) = a < b ? b : a and std::min(a, b) = b < a ? b : a, NaN and signed zeros included, are
// maxps(b, a) = b > a ? b : a and minps(b, a) = b < a ? b : a: one instruction each (GCC makes a comparison
// and a blend of the conditional).
[[gnu::always_inline]] inline VF vmax(VF a, VF b) {
#if KRAJINA_VEC_BYTES == 64
  return __builtin_bit_cast(VF, _mm512_max_ps(__builtin_bit_cast(__m512, b), __builtin_bit_cast(__m512, a)));
#elif KRAJINA_VEC_BYTES == 32
  return __builtin_bit_cast(VF, _mm256_max_ps(__builtin_bit_cast(__m256, b), __builtin_bit_cast(__m256, a)));
#else
  return __builtin_bit_cast(VF, _mm_max_ps(__builtin_bit_cast(__m128, b), __builtin_bit_cast(__m128, a)));
#endif
}
[[gnu::always_inline]] inline VF vmin(VF a, VF b) {
#if KRAJINA_VEC_BYTES == 64
  return __builtin_bit_cast(VF, _mm512_min_ps(__builtin_bit_cast(__m512, b), __builtin_bit_cast(__m512, a)));
#elif KRAJINA_VEC_BYTES == 32
  return __builtin_bit_cast(VF, _mm256_min_ps(__builtin_bit_cast(__m256, b), __builtin_bit_cast(__m256, a)));
#else
  return __builtin_bit_cast(VF, _mm_min_ps(__builtin_bit_cast(__m128, b), __builtin_bit_cast(__m128, a)));
#endif
}
// Truncation to int, INT_MIN outside int's range and for NaN (cvttps2dq; splat_texels.h's truncateToInt).
[[gnu::always_inline]] inline VI vtruncate(VF x) {
#if KRAJINA_VEC_BYTES == 64
  return __builtin_bit_cast(VI, _mm512_cvttps_epi32(__builtin_bit_cast(__m512, x)));
#elif KRAJINA_VEC_BYTES == 32
  return __builtin_bit_cast(VI, _mm256_cvttps_epi32(__builtin_bit_cast(__m256, x)));
#else
  return __builtin_bit_cast(VI, _mm_cvttps_epi32(__builtin_bit_cast(__m128, x)));
#endif
}
[[gnu::always_inline]] inline VF vsqrt(VF x) {
#if KRAJINA_VEC_BYTES == 64
  return __builtin_bit_cast(VF, _mm512_sqrt_ps(__builtin_bit_cast(__m512, x)));
#elif KRAJINA_VEC_BYTES == 32
  return __builtin_bit_cast(VF, _mm256_sqrt_ps(__builtin_bit_cast(__m256, x)));
#else
  return __builtin_bit_cast(VF, _mm_sqrt_ps(__builtin_bit_cast(__m128, x)));
#endif
}
// Step::operator() with its edge and reciprocal width broadcast.
struct VStep {
  VF e0, inv;
  explicit VStep(const Step& s) : e0(all(s.e0)), inv(all(s.inv)) {}
  [[gnu::always_inline]] VF operator()(VF x) const {
    const VF t = vmin(vmax((x - e0) * inv, all(0.0f)), all(1.0f));
    return t * t * (3.0f - 2.0f * t);
  }
};
[[gnu::always_inline]] inline VF vclamp01(VF x) {
  return vmin(vmax(x, all(0.0f)), all(1.0f));
}

// atanDeg.
[[gnu::always_inline]] inline VF vatanDeg(VF t) {
  const VI big = t > 2.414213562f, mid = t > 0.414213562f;
  // One division for the three cases: −1 / t (t > 2.41 is its max with 1e-30), (t − 1) / (t + 1), t / 1 = t.
  const VF x = (big ? all(-1.0f) : mid ? t - 1.0f : t) / (big ? t : mid ? t + 1.0f : all(1.0f));
  const VF y0 = big ? all(90.0f) : mid ? all(45.0f) : all(0.0f);
  const VF z = x * x;
  const VF p =
      (((8.05374449538e-2f * z - 1.38776856032e-1f) * z + 1.99777106478e-1f) * z - 3.33329491539e-1f) * z *
          x +
      x;
  return y0 + p * float(180.0 / std::numbers::pi);
}

// The rule steps broadcast once per row.
struct VSteps {
  VStep rock, snowLine, snowSlope, iceLine, iceSlope, shore, shoreSlope, alpine, screeSlope, convex, concave,
      sheltered, patches, dryLine;
  VF noiseAmplitude_m;
  explicit VSteps(const RuleSteps& k)
      : rock(k.rock),
        snowLine(k.snowLine),
        snowSlope(k.snowSlope),
        iceLine(k.iceLine),
        iceSlope(k.iceSlope),
        shore(k.shore),
        shoreSlope(k.shoreSlope),
        alpine(k.alpine),
        screeSlope(k.screeSlope),
        convex(k.convex),
        concave(k.concave),
        sheltered(k.sheltered),
        patches(k.patches),
        dryLine(k.dryLine),
        noiseAmplitude_m(all(k.noiseAmplitude_m)) {}
};

// ruleWeights.
[[gnu::always_inline]] inline void vruleWeights(const VSteps& k, VF height_m, VF slope_deg,
                                                VF curvature_per_m, VF sky_visibility, VF noise, VF noise2,
                                                VF* w) {
  const VF h = height_m + k.noiseAmplitude_m * noise;
  const VF rock = k.rock(slope_deg);
  const VF snow_cover = k.snowLine(h) * (1.0f - k.snowSlope(slope_deg));
  const VF ice = snow_cover * k.iceLine(h) * (1.0f - k.iceSlope(slope_deg));
  const VF sand = (1.0f - k.shore(height_m)) * (1.0f - k.shoreSlope(slope_deg));
  const VF scree = k.alpine(h) * vclamp01(k.screeSlope(slope_deg) + k.convex(-curvature_per_m));
  const VF soil = vclamp01(0.7f * k.concave(curvature_per_m) + 0.6f * (1.0f - k.sheltered(sky_visibility)) +
                           0.5f * k.patches(noise2));
  const VF dry = vclamp01(k.dryLine(h) + 0.4f * noise2);

  const VF open = (1.0f - rock) * (1.0f - snow_cover);
  w[int(MaterialLayer::Rock)] = rock;
  w[int(MaterialLayer::Snow)] = (1.0f - rock) * (snow_cover - ice);
  w[int(MaterialLayer::Ice)] = (1.0f - rock) * ice;
  w[int(MaterialLayer::Sand)] = open * sand;
  const VF ground = open * (1.0f - sand);
  w[int(MaterialLayer::Scree)] = ground * scree;
  const VF soft = ground * (1.0f - scree);
  w[int(MaterialLayer::Soil)] = soft * soil * 0.6f;
  const VF vegetation = soft * (1.0f - soil * 0.6f);
  w[int(MaterialLayer::DryGrass)] = vegetation * dry;
  w[int(MaterialLayer::Grass)] = vegetation * (1.0f - dry);
  VF sum = all(0.0f);
  for (int l = 0; l < kMaterialLayers; ++l) sum += w[l] = vmax(w[l], all(0.0f));
  const VI none = sum <= 1e-6f;
  const VF inv = none ? all(0.0f) : 1.0f / vmax(sum, all(1e-30f));
  for (int l = 0; l < kMaterialLayers; ++l) w[l] *= inv;
  w[int(MaterialLayer::Rock)] = none ? all(1.0f) : w[int(MaterialLayer::Rock)];
}

// Whether any lane of a comparison's mask is set.
[[gnu::always_inline]] inline bool anyLane(VI mask) {
#if KRAJINA_VEC_BYTES == 64
  return _mm512_movepi32_mask(__builtin_bit_cast(__m512i, mask)) != 0;
#elif KRAJINA_VEC_BYTES == 32
  return _mm256_movemask_ps(__builtin_bit_cast(__m256, mask)) != 0;
#else
  return _mm_movemask_ps(__builtin_bit_cast(__m128, mask)) != 0;
#endif
}

// quantizeWeights for any weights (NaN, negative, not summing to one). The remainders are ranked by integer
// keys that order like the floats (−0 made +0 first); a NaN remainder takes no unit's rank from another layer
// and gets rank 0 itself, as the reference's comparisons give.
[[gnu::noinline]] inline void vquantizeAnyWeights(const float* const* weights, int i, VU& texel0123,
                                                  VU& texel4567) {
  VI q[kMaterialLayers], key[kMaterialLayers], nan[kMaterialLayers];
  VU total = VU{};
  for (int l = 0; l < kMaterialLayers; ++l) {
    const VF scaled = loadF(weights[l] + i) * 255.0f;
    q[l] = vtruncate(scaled);
    const VF rest = scaled - __builtin_convertvector(q[l], VF);
    total += __builtin_bit_cast(VU, q[l]);
    nan[l] = rest != rest;
    const VI bits = __builtin_bit_cast(VI, rest + 0.0f);
    const VI ordered = bits ^ ((bits >> 31) & 0x7FFFFFFF);
    key[l] = nan[l] ? VI{} + std::int32_t(0x80000000u) : ordered;
  }
  const VI missing = __builtin_bit_cast(VI, 255u - total);
  // before[l] = #{m < l: key[m] ≥ key[l]} + #{m > l: key[m] > key[l]}: each pair compared once.
  VI before[kMaterialLayers];
  for (int l = 0; l < kMaterialLayers; ++l) before[l] = VI{} + l;
  for (int a = 0; a < kMaterialLayers; ++a)
    for (int b = a + 1; b < kMaterialLayers; ++b) {
      const VI later_larger = key[b] > key[a];  // -1 or 0
      before[a] -= later_larger;
      before[b] += later_larger;
    }
  VU t0 = VU{}, t1 = VU{};
  for (int l = 0; l < kMaterialLayers; ++l) {
    const VI rank = nan[l] ? VI{} : before[l];
    const VU unit = __builtin_bit_cast(VU, q[l]) - __builtin_bit_cast(VU, rank < missing);
    (l < 4 ? t0 : t1) |= unit << (8 * (l % 4));
  }
  texel0123 = t0;
  texel4567 = t1;
}

// Bits 0, 4, 8, 12 to bits 0, 8, 16, 24 (the others dropped).
[[gnu::always_inline]] inline VU spreadNibbles(VU x) {
  x &= 0x1111u;
  x = (x | x << 8) & 0x00FF00FFu;
  return (x | x << 4) & 0x0F0F0F0Fu;
}

// quantizeWeights (splat_texels.h). Where every lane's floors lie in 0..255 and sum to at most 255 (weights
// that sum to one; anything else goes to vquantizeAnyWeights), the remainders are finite, so one float
// comparison per pair of layers ranks them as the reference's two do; the ranks are counted in the nibbles
// of one integer (nibble l: the layers before l, 0..7 at every step, so no nibble carries into the next),
// compared with the missing units (at most 8) nibble by nibble, and the units moved into the texels' bytes,
// where a floor plus its unit stays within its byte (a floor of 255 leaves none missing).
[[gnu::always_inline]] inline void vquantizeWeights(const float* const* weights, int i, VU& texel0123,
                                                    VU& texel4567) {
  VF rest[kMaterialLayers];
  VU total = VU{}, floors = VU{}, t0 = VU{}, t1 = VU{};
  for (int l = 0; l < kMaterialLayers; ++l) {
    const VF scaled = loadF(weights[l] + i) * 255.0f;
    const VI q = vtruncate(scaled);
    rest[l] = scaled - __builtin_convertvector(q, VF);
    const VU uq = __builtin_bit_cast(VU, q);
    total += uq;
    floors |= uq;
    (l < 4 ? t0 : t1) |= uq << (8 * (l % 4));
  }
  const VI missing = __builtin_bit_cast(VI, 255u - total);
  if (anyLane(__builtin_bit_cast(VI, floors > 255u) | (missing < 0))) {
    vquantizeAnyWeights(weights, i, texel0123, texel4567);
    return;
  }
  // Nibble l starts at l (the layers before it) and moves as quantizeWeights's `before`: for a < b, a later
  // larger remainder puts one more before a and one fewer before b.
  // The pairs' steps as vectors in memory: GCC would otherwise make each constant anew in every iteration
  // (mov, vmovd, vpbroadcastd).
  struct PairSteps {
    VU step[kMaterialLayers * (kMaterialLayers - 1) / 2];
    constexpr PairSteps() : step{} {
      int k = 0;
      for (int a = 0; a < kMaterialLayers; ++a)
        for (int b = a + 1; b < kMaterialLayers; ++b) step[k++] = VU{} + ((1u << (4 * a)) - (1u << (4 * b)));
    }
  };
  static constexpr PairSteps kPairSteps;
  const VU* pair_steps = kPairSteps.step;
  asm("" : "+r"(pair_steps));  // their values unknown to the optimiser: loaded, not made
  // Four sums, not one chain of 28 additions (integers: the order does not change the total).
  VU sums[4] = {VU{} + 0x76543210u, VU{}, VU{}, VU{}};
#pragma GCC unroll 8
  for (int a = 0; a < kMaterialLayers; ++a)
#pragma GCC unroll 8
    for (int b = a + 1; b < kMaterialLayers; ++b) {
      const int pair = a * (15 - a) / 2 + b - a - 1;
      sums[pair % 4] += __builtin_bit_cast(VU, rest[b] > rest[a]) & pair_steps[pair];
    }
  const VU before = (sums[0] + sums[1]) + (sums[2] + sums[3]);
  // Bit 3 of nibble l: before[l] ≥ missing (8 + before − missing, 0..15, borrows from no other nibble).
  const VU missing_per_nibble = __builtin_bit_cast(VU, missing < 8 ? missing : VI{} + 8) * 0x11111111u;
  const VU at_least = ((before | 0x88888888u) - missing_per_nibble) & 0x88888888u;
  const VU units = (~at_least & 0x88888888u) >> 3;  // bit 4l: layer l gets a unit
  texel0123 = t0 + spreadNibbles(units);
  texel4567 = t1 + spreadNibbles(units >> 16);
}

int quantizeRow(const float* const* weights, int width, std::uint32_t* out0123, std::uint32_t* out4567) {
  int i = 0;
  for (; i + kLanes <= width; i += kLanes) {
    VU t0, t1;
    vquantizeWeights(weights, i, t0, t1);
    storeU(out0123 + i, t0);
    storeU(out4567 + i, t1);
  }
  return i;
}

// One pass of the per-sample chain (slope, rules, rounding) is some 200 cycles of dependent operations for
// every 8 samples, more than the out-of-order window overlaps, so the row goes in chunks, each through three
// passes with shorter chains: the slopes and curvatures, the weights, the rounding (L1-resident scratch).
int splatRow(const RuleSteps& steps, const SplatRowInputs& in, int width, std::uint32_t* out0123,
             std::uint32_t* out4567) {
  constexpr int kChunk = 256;
  const VSteps k(steps);
  const VF step_z = all(in.step_z), spacing2 = all(in.spacing2);
  alignas(KRAJINA_VEC_BYTES) float slope[kChunk], curvature[kChunk], weights[kMaterialLayers][kChunk];
  const float* const rows[kMaterialLayers] = {weights[0], weights[1], weights[2], weights[3],
                                              weights[4], weights[5], weights[6], weights[7]};
  const int vectors = width / kLanes * kLanes;
  for (int from = 0; from < vectors; from += kChunk) {
    const int n = std::min(kChunk, vectors - from);
    for (int c = 0; c < n; c += kLanes) {
      const int i = from + c;
      const VF hw = loadF(in.west + i), he = loadF(in.east + i), hn = loadF(in.north + i),
               hs = loadF(in.south + i), hc = loadF(in.centre + i);
      const VF dx = (he - hw) / loadF(in.step_x + i), dz = (hs - hn) / step_z;
      storeF(slope + c, vatanDeg(vsqrt(dx * dx + dz * dz)));
      storeF(curvature + c, (hw + he + hn + hs - 4.0f * hc) / spacing2);
    }
    for (int c = 0; c < n; c += kLanes) {
      const int i = from + c;
      VF w[kMaterialLayers];
      vruleWeights(k, loadF(in.centre + i), loadF(slope + c), loadF(curvature + c), loadF(in.sky + i),
                   loadF(in.noise + i), loadF(in.noise2 + i), w);
      for (int l = 0; l < kMaterialLayers; ++l) storeF(weights[l] + c, w[l]);
    }
    quantizeRow(rows, n, out0123 + from, out4567 + from);
  }
  return vectors;
}

// linearToSrgb8 lane by lane, with one table entry per lane (ColourRowInputs::srgb_buckets): the bucket's
// first code, plus one where the value's bit pattern reaches the next code's least value.
[[gnu::always_inline]] inline VU vsrgb(const ColourRowInputs& in, VF linear) {
  const VI positive = linear >= 1.0f / float(kSrgbBuckets), saturated = linear >= 1.0f;
  const VI bucket = vtruncate((positive & ~saturated) ? linear * float(kSrgbBuckets) : all(0.0f));
#if KRAJINA_VEC_BYTES == 64
  const VI entry =
      __builtin_bit_cast(VI, _mm512_i32gather_epi32(__builtin_bit_cast(__m512i, bucket), in.srgb_buckets, 4));
#elif KRAJINA_VEC_BYTES == 32
  const VI entry =
      __builtin_bit_cast(VI, _mm256_i32gather_epi32(in.srgb_buckets, __builtin_bit_cast(__m256i, bucket), 4));
#else
  VI entry;
  for (int l = 0; l < kLanes; ++l) entry[l] = in.srgb_buckets[bucket[l]];
#endif
  // bucket / kSrgbBuckets exactly (a power of two), and the next code's least value's bit pattern.
  const VI base = __builtin_bit_cast(VI, __builtin_convertvector(bucket, VF) * (1.0f / float(kSrgbBuckets)));
  const VI next = base + __builtin_bit_cast(VI, __builtin_bit_cast(VU, entry) >> 8);
  const VI encoded = (entry & 0xFF) - (__builtin_bit_cast(VI, linear) >= next);
  return __builtin_bit_cast(VU, positive ? (saturated ? VI{} + 255 : encoded) : VI{});
}

int colourRow(const ColourRowInputs& in, const std::uint32_t* layers0123, const std::uint32_t* layers4567,
              int width, std::uint32_t* out) {
  VF unit_r[kMaterialLayers], unit_g[kMaterialLayers], unit_b[kMaterialLayers];
  for (int l = 0; l < kMaterialLayers; ++l) {
    unit_r[l] = all(in.unit[std::size_t(l)].x);
    unit_g[l] = all(in.unit[std::size_t(l)].y);
    unit_b[l] = all(in.unit[std::size_t(l)].z);
  }
  int i = 0;
  for (; i + kLanes <= width; i += kLanes) {
    const VU texels[2] = {loadU(layers0123 + i), loadU(layers4567 + i)};
    VF r = all(0.0f), g = all(0.0f), b = all(0.0f);
    for (int l = 0; l < kMaterialLayers; ++l) {
      const VF weight =
          __builtin_convertvector(__builtin_bit_cast(VI, (texels[l / 4] >> (8 * (l % 4))) & 0xFFu), VF);
      r = r + weight * unit_r[l];
      g = g + weight * unit_g[l];
      b = b + weight * unit_b[l];
    }
    storeU(out + i, vsrgb(in, r) | vsrgb(in, g) << 8 | vsrgb(in, b) << 16 | 0xFF000000u);
  }
  return i;
}

int noiseRow(const NoiseOctaveRow* octaves, int width, float* out) {
  int i = 0;
  for (; i + kLanes <= width; i += kLanes) {
    VF sum = all(0.0f);
    for (int o = 0; o < 4; ++o) {
      const NoiseOctaveRow& in = octaves[o];
      const VF t = loadF(in.top + i), b = loadF(in.bottom + i);
      sum += in.amplitude * (t + in.sz * (b - t));
    }
    // std::clamp(v, -1, 1): v < -1 ? -1 : 1 < v ? 1 : v.
    const VF v = sum / 0.9375f;
    storeF(out + i, v < -1.0f ? all(-1.0f) : 1.0f < v ? all(1.0f) : v);
  }
  return i;
}

#if KRAJINA_VEC_BYTES >= 32
// alongXKernel (splat_kernels.h): values[c] + sx · differences[c], the two looked up by gathers.
int alongX(const float* values, const float* differences, const std::int32_t* cell, const float* sx,
           int width, float* out) {
  int i = 0;
  for (; i + kLanes <= width; i += kLanes) {
#if KRAJINA_VEC_BYTES == 64
    const __m512i c = __builtin_bit_cast(__m512i, loadI(cell + i));
    const VF v = __builtin_bit_cast(VF, _mm512_i32gather_ps(c, values, 4));
    const VF d = __builtin_bit_cast(VF, _mm512_i32gather_ps(c, differences, 4));
#else
    const __m256i c = __builtin_bit_cast(__m256i, loadI(cell + i));
    const VF v = __builtin_bit_cast(VF, _mm256_i32gather_ps(values, c, 4));
    const VF d = __builtin_bit_cast(VF, _mm256_i32gather_ps(differences, c, 4));
#endif
    storeF(out + i, v + loadF(sx + i) * d);
  }
  return i;
}
#endif
