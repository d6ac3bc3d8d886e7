#version 450 core
// The sun's quad: the procedural sprite of core/sky.h (premultiplied alpha, added to the sky), or an analytic
// limb-darkened disc of the same size, antialiased over one pixel. Brightness from the sun's colour.
#include "frame.glsl"
#include "sky_common.glsl"

layout(binding = KRAJINA_TEX_SUN_SPRITE) uniform sampler2D u_sprite;
layout(location = 0) uniform float u_disc_fraction;  // the disc's radius in quad half-sizes

in vec2 v_local;
out vec4 out_color;

void main() {
  vec3 light = sky.sunColor.rgb * sky.sunColor.w;
  vec4 s;
  if (sky.sunShape == KRAJINA_SUN_QUAD) {
    s = texture(u_sprite, v_local * 0.5 + 0.5);
  } else {
    float rho = length(v_local) / u_disc_fraction;
    float coverage = clamp((1.0 - rho) / max(fwidth(rho), 1e-4) + 0.5, 0.0, 1.0);
    float q = min(rho, 1.0);
    float limb = 1.0 - 0.6 * (1.0 - sqrt(1.0 - q * q));
    s = vec4(vec3(limb * coverage), coverage);
  }
  if (s.a <= 0.0) discard;
  // Premultiplied radiance, added to the sky's in the HDR frame.
  out_color = vec4(light * s.rgb, s.a);
}
