// Shadows cast by the terrain: the thesis's "ShadowVolume" map (§2.1.3, SPEC §1.5) and the sun visibility
// that gives soft shadows.
//
// The shadow height S of a texel is the height of the terrain's shadow volume above it: a point (the terrain,
// a tree, a house) at height y above the texel is in sunlight iff y >= S. Since the terrain is part of its
// own shadow volume, S >= h; the texel itself is lit iff S == h.
//
// Two methods, the same outputs:
//   computeSunShadows       exact: along lines in the light's direction the height a point must reach to see
//   the
//                           sun is a running maximum, S_i = max(h_i, S_{i−1} − Δ·tan e), O(1) per texel, no
//                           range limit, any azimuth, lines in parallel (REFERENCES.md "Lighting and
//                           shadows").
//   computeSunShadowsMarch  the thesis's method: per texel, `samples` heights at `step` texels towards the
//   sun,
//                           each lowered by its distance · tan e; S is the highest. O(samples) per texel and
//                           blind beyond samples · step texels.
//
// Soft shadows: the sun is a disc of angular radius δ. The same sweep runs at the upper limb e + δ and the
// lower limb e − δ; U(e') is the height of the shadow volume cast by the terrain upstream of the texel (not
// by the texel itself). A point at height y sees the whole disc when y >= U(e − δ), none of it when y <= U(e
// + δ), and between the two the visible fraction is taken linear in y (exact when the occluding point does
// not change across the disc, which holds for small δ). sunVisibility stores that fraction for the terrain
// surface, y = h.
//
// Memory: each output map is 4 bytes per texel (float): 4.2 MB at 1025², 67 MB at 4097². Scratch of the exact
// sweep, per band (about one per thread): 2 floats per line and elevation (one to three elevations), at most
// 98 KB at 4097²; for an x-dominant sun also three tiles of (128 + 34) × 32 floats, 62 KB. The march needs
// none.
#pragma once

#include <span>

#include "krajina/core/heightfield.h"
#include "krajina/core/result.h"

namespace krajina {

struct SunShadowParams {
  double sunAzimuth_deg = 135.0;   // from north (−z), eastward (east = +x); any finite value
  double sunElevation_deg = 30.0;  // above the horizon; finite and <= 90
  // δ for the soft shadow. 0.2665° is the real sun's angular radius (its disc is 0.533° across); larger
  // values give wider penumbrae for looks. Finite, 0 <= δ <= 45.
  double sunAngularRadius_deg = 0.2665;
  int threads = 0;  // 0: std::thread::hardware_concurrency()
};

// Thesis march: sample k = 1..samples lies k · step texels towards the sun, bilinearly interpolated; samples
// that leave the grid stop the march.
struct ShadowMarchParams {
  int samples = 64;          // >= 1
  float step_texels = 2.0f;  // > 0
};

// Caller-owned outputs, row-major like the heights. An empty span is not computed (less work).
struct SunShadowMaps {
  std::span<float> shadowHeight_m;  // S at the sun's centre elevation e, metres; +inf where the sun is set
  std::span<float> sunVisibility;   // fraction of the sun's disc visible from the terrain surface, [0, 1]
};

// Bad parameters: a non-finite azimuth, elevation or δ, an elevation above 90° or δ outside [0, 45] return an
// Error and leave the outputs untouched. A sun at or below the horizon is not an error: with e <= 0 every
// texel is in shadow (shadowHeight_m = +inf). For the soft shadow the lower limb is clamped to the horizon (e
// − δ >= 0, so the light fades out while the disc sets instead of switching off when its lower edge touches
// the horizon); when the upper limb is down too (e + δ <= 0) sunVisibility is 0 everywhere.
//
// Exact method, the interpolation it makes: lines run along the dominant axis of the light direction (x when
// |sin azimuth| > |cos azimuth|, else z: diagonal suns run along z), one step per column (row), shifted
// across by t = tan(angle off the axis) <= 1 per step; line heights are linearly interpolated between the two
// samples they pass between (the bilinear surface at that column), and a texel takes its clearance S − h
// linearly interpolated between the two lines passing either side of it (< 1 texel apart). Interpolating the
// clearance rather than S keeps lit texels exactly lit: a texel between two lit lines is lit. Terrain outside
// the grid is taken as absent (the sun shines in over the edges). Axis-aligned and diagonal suns (azimuth a
// multiple of 45°) put every texel on a line: then S is exact for the sampled terrain, equal to a brute-force
// march up to float rounding (a few ulps of the heights per line). Otherwise the error is a fraction of the
// terrain's relief over one texel: against a fine (1/8 texel) march of the bilinear surface on a deliberately
// rough random terrain the largest error was 0.91 and the mean 0.03 of the largest height step between
// neighbouring texels (0.69 away from the two outermost rows and columns); bake_shadow_test.cpp holds it to 1
// and 0.05.
//
// Preconditions: !field.empty(); each non-empty output has field.sampleCount() elements.
Status computeSunShadows(const Heightfield& field, const SunShadowParams& params, const SunShadowMaps& out);

// The thesis's march, same outputs and error rules; additionally march.samples < 1 or a step that is not
// finite and > 0 return an Error.
Status computeSunShadowsMarch(const Heightfield& field, const SunShadowParams& params,
                              const ShadowMarchParams& march, const SunShadowMaps& out);

// Objects on the terrain: in shadow iff below the stored height.
inline bool inShadow(float y_m, float shadow_height_m) {
  return y_m < shadow_height_m;
}

}  // namespace krajina
