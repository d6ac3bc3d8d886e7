#version 450 core
// An equirectangular panorama of the sky (`krajina sky`): column x at azimuth (x + ½)/W·360° from north
// eastward, row y at elevation 90° − (y + ½)/H·180° with row 0 at the top (core/atmosphere.h
// renderSkyPanorama's layout), the sun's disc (energy-conserving) added where the shape is not none. u_linear: write display
// units as they are (for .pfm); otherwise the display transform.
#include "sky_common.glsl"
#include "tonemap.glsl"

layout(location = 0) uniform int u_linear;
layout(location = 1) uniform vec2 u_size;  // pixels
layout(location = 2) uniform float u_exposure;
out vec4 out_color;

void main() {
  vec2 size = u_size;
  // gl_FragCoord.y counts from the bottom; the image's row 0 is the top.
  float azimuth = gl_FragCoord.x / size.x * 2.0 * kPi;
  float elevation = (0.5 - (size.y - gl_FragCoord.y) / size.y) * kPi;
  vec3 dir = vec3(cos(elevation) * sin(azimuth), sin(elevation), -cos(elevation) * cos(azimuth));
  vec3 c = skyColor(dir);
  if (sky.sunShape != KRAJINA_SUN_NONE) {  // every shape but none: the disc
    // The sun's disc with its real energy: irradiance sunColor (display units: π·T) spread over the drawn
    // disc's solid angle. A disc under two pixels in radius puts all of it into the pixel holding its centre,
    // a larger one is antialiased, so the panorama's total sunlight does not depend on its size.
    vec3 sun = sky.sunDirection.xyz;
    float omega_disc = 2.0 * kPi * (1.0 - sky.sunDirection.w);
    vec3 disc_radiance = sky.sunColor.rgb * kPi / omega_disc;
    float omega_pixel = (2.0 * kPi / size.x) * (kPi / size.y) * max(cos(elevation), 1e-6);
    float radius = acos(sky.sunDirection.w), pixel_angle = sqrt(omega_pixel);
    if (radius < 2.0 * pixel_angle) {
      float sun_azimuth = atan(sun.x, -sun.z);
      if (sun_azimuth < 0.0) sun_azimuth += 2.0 * kPi;
      vec2 sun_pixel = floor(vec2(sun_azimuth / (2.0 * kPi) * size.x,
                                  (0.5 - asin(clamp(sun.y, -1.0, 1.0)) / kPi) * size.y));
      if (sun_pixel == floor(vec2(gl_FragCoord.x, size.y - gl_FragCoord.y)))
        c += disc_radiance * (omega_disc / omega_pixel);
    } else {
      // Larger: the disc's coverage of the pixel, antialiased over one pixel's angle.
      float angle = acos(clamp(dot(dir, sun), -1.0, 1.0));
      c += disc_radiance * clamp((radius - angle) / pixel_angle + 0.5, 0.0, 1.0);
    }
  }
  out_color = u_linear != 0 ? vec4(c, 1.0) : vec4(toDisplay(c, u_exposure, gl_FragCoord.xy), 1.0);
}
