#include "uniform_blocks.h"
// The heightmap as the GPU sees it: an R32F texture, one texel per sample, texel centres at the samples, so
// bilinear filtering equals Heightfield::sampleBilinear (clamped at the border).
layout(binding = KRAJINA_TEX_HEIGHT) uniform sampler2D u_height;

float heightAtSample(vec2 sample_pos) { return textureLod(u_height, (sample_pos + 0.5) / vec2(terrain.widthSamples, terrain.heightSamples), 0.0).r; }
float heightAtWorld(vec2 xz_m) { return heightAtSample(xz_m / terrain.spacing_m); }
