// Catmull-Rom interpolation, shared by the coarse noise layers and the coarse erosion passes: unlike
// bilinear interpolation it keeps the slope continuous, so no grid of creases shows in the shading.
#pragma once

namespace krajina::generator {

// Weights of the four nodes around a sample at fraction t in [0, 1) between the second and the third.
inline void catmullRomWeights(float t, float w[4]) {
  const float t2 = t * t, t3 = t2 * t;
  w[0] = 0.5f * (-t3 + 2.0f * t2 - t);
  w[1] = 0.5f * (3.0f * t3 - 5.0f * t2 + 2.0f);
  w[2] = 0.5f * (-3.0f * t3 + 4.0f * t2 + t);
  w[3] = 0.5f * (t3 - t2);
}

}  // namespace krajina::generator
