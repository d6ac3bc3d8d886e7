#version 450 core
// An equirectangular panorama of the sky (`krajina sky`): column x at azimuth (x + ½)/W·360° from north
// eastward, row y at elevation 90° − (y + ½)/H·180° with row 0 at the top (core/atmosphere.h
// renderSkyPanorama's layout), the sun's disc added where the shape is not none. u_linear: write display
// units as they are (for .pfm); otherwise the display transform.
#include "sky_common.glsl"

layout(location = 0) uniform int u_linear;
layout(location = 1) uniform vec2 u_size;  // pixels
out vec4 out_color;

void main() {
  vec2 size = u_size;
  // gl_FragCoord.y counts from the bottom; the image's row 0 is the top.
  float azimuth = gl_FragCoord.x / size.x * 2.0 * kPi;
  float elevation = (0.5 - (size.y - gl_FragCoord.y) / size.y) * kPi;
  vec3 dir = vec3(cos(elevation) * sin(azimuth), sin(elevation), -cos(elevation) * cos(azimuth));
  vec3 c = skyColor(dir);
  if (sky.sunSprite.y < 1.5 && dot(dir, sky.sunDirection.xyz) > sky.sunDirection.w)
    c += sky.sunColor.rgb * sky.sunColor.w;
  out_color = u_linear != 0 ? vec4(c, 1.0) : vec4(toDisplay(c, gl_FragCoord.xy), 1.0);
}
