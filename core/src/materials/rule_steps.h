// Private: the material rules' per-sample arithmetic (rules.cpp's scalar reference, which every vector kernel
// in splat_kernels.cpp reproduces bit for bit).
#pragma once

#include <algorithm>
#include <numbers>

#include "krajina/core/materials.h"

namespace krajina::materials {

// smoothstep(e0, e1, x) with the reciprocal of its width taken once, and min/max in the order that keeps
// the row loop below free of branches.
struct Step {
  float e0 = 0.0f, inv = 1.0f;
  Step() = default;
  Step(float edge0, float edge1) : e0(edge0), inv(1.0f / (edge1 - edge0)) {}
  [[gnu::always_inline]] float operator()(float x) const {
    const float t = std::min(std::max((x - e0) * inv, 0.0f), 1.0f);
    return t * t * (3.0f - 2.0f * t);
  }
};

[[gnu::always_inline]] inline float clamp01(float x) {
  return std::min(std::max(x, 0.0f), 1.0f);
}

// The rules' steps, made once per map.
struct RuleSteps {
  Step rock, snowLine, snowSlope, iceLine, iceSlope, shore, shoreSlope, alpine, screeSlope, convex, concave,
      sheltered, patches, dryLine;
  float noiseAmplitude_m;
  explicit RuleSteps(const MaterialRules& r)
      : rock(r.rockSlope_deg - 8.0f, r.rockSlope_deg + 8.0f),
        snowLine(r.snowLine_m - 80.0f, r.snowLine_m + 80.0f),
        snowSlope(r.snowMaxSlope_deg - 6.0f, r.snowMaxSlope_deg + 4.0f),
        iceLine(r.snowLine_m + r.iceAboveSnow_m - 150.0f, r.snowLine_m + r.iceAboveSnow_m + 150.0f),
        iceSlope(12.0f, 24.0f),
        shore(r.seaLevel_m + r.beachHeight_m * 0.5f, r.seaLevel_m + r.beachHeight_m * 1.5f),
        shoreSlope(8.0f, 16.0f),
        alpine(r.treeLine_m - 250.0f, r.treeLine_m + 50.0f),
        screeSlope(r.screeSlope_deg - 6.0f, r.screeSlope_deg + 4.0f),
        convex(0.0005f, 0.003f),
        concave(0.0005f, 0.004f),
        sheltered(0.55f, 0.85f),
        patches(0.45f, 0.85f),
        dryLine(r.treeLine_m - r.dryBand_m, r.treeLine_m),
        noiseAmplitude_m(r.noiseAmplitude_m) {}
};

// The rules' weights at one sample, normalised (bare rock where nothing applies); the splat map's row loop
// inlines it.
[[gnu::always_inline]] inline void ruleWeights(const RuleSteps& k, float height_m, float slope_deg,
                                               float curvature_per_m, float sky_visibility, float noise,
                                               float noise2, float* w) {
  // The lines wander with the noise, so no boundary is a contour line.
  const float h = height_m + k.noiseAmplitude_m * noise;
  const float rock = k.rock(slope_deg);
  const float snow_cover = k.snowLine(h) * (1.0f - k.snowSlope(slope_deg));
  const float ice = snow_cover * k.iceLine(h) * (1.0f - k.iceSlope(slope_deg));
  const float sand = (1.0f - k.shore(height_m)) * (1.0f - k.shoreSlope(slope_deg));
  // Scree on steepish slopes near and above the tree line, and on convex ridges there.
  const float scree = k.alpine(h) * clamp01(k.screeSlope(slope_deg) + k.convex(-curvature_per_m));
  // Soil where water gathers (concave, little sky) and in patches.
  const float soil = clamp01(0.7f * k.concave(curvature_per_m) + 0.6f * (1.0f - k.sheltered(sky_visibility)) +
                             0.5f * k.patches(noise2));
  // Dry grass towards and above the tree line and on the noise's dry patches.
  const float dry = clamp01(k.dryLine(h) + 0.4f * noise2);

  const float open = (1.0f - rock) * (1.0f - snow_cover);  // neither rock nor snow
  w[int(MaterialLayer::Rock)] = rock;
  w[int(MaterialLayer::Snow)] = (1.0f - rock) * (snow_cover - ice);
  w[int(MaterialLayer::Ice)] = (1.0f - rock) * ice;
  w[int(MaterialLayer::Sand)] = open * sand;
  const float ground = open * (1.0f - sand);
  w[int(MaterialLayer::Scree)] = ground * scree;
  const float soft = ground * (1.0f - scree);
  w[int(MaterialLayer::Soil)] = soft * soil * 0.6f;
  const float vegetation = soft * (1.0f - soil * 0.6f);
  w[int(MaterialLayer::DryGrass)] = vegetation * dry;
  w[int(MaterialLayer::Grass)] = vegetation * (1.0f - dry);
  float sum = 0.0f;
  for (int l = 0; l < kMaterialLayers; ++l) sum += w[l] = std::max(w[l], 0.0f);
  // Nothing applies (cannot happen with these rules, kept for custom ones): bare rock.
  const bool none = sum <= 1e-6f;
  const float inv = none ? 0.0f : 1.0f / std::max(sum, 1e-30f);
  for (int l = 0; l < kMaterialLayers; ++l) w[l] *= inv;
  w[int(MaterialLayer::Rock)] = none ? 1.0f : w[int(MaterialLayer::Rock)];
}

// atan(t) in degrees for t ≥ 0 (Cephes' atanf reduction: t > tan 3π/8 → 90° − atan(1/t), t > tan π/8 →
// 45° + atan((t − 1)/(t + 1)), then its degree-9 odd polynomial), in float, without branches.
[[gnu::always_inline]] inline float atanDeg(float t) {
  const bool big = t > 2.414213562f, mid = t > 0.414213562f;
  // Both quotients always: a division under a condition would keep the branch (it may trap).
  const float reciprocal = -1.0f / std::max(t, 1e-30f), moved = (t - 1.0f) / (t + 1.0f);
  const float x = big ? reciprocal : mid ? moved : t;
  const float y0 = big ? 90.0f : mid ? 45.0f : 0.0f;
  const float z = x * x;
  const float p =
      (((8.05374449538e-2f * z - 1.38776856032e-1f) * z + 1.99777106478e-1f) * z - 3.33329491539e-1f) * z *
          x +
      x;
  return y0 + p * float(180.0 / std::numbers::pi);
}

}  // namespace krajina::materials
