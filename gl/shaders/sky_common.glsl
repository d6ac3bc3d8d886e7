// The sky's colour in a direction, shared by the sky pass and the terrain's fog so distant terrain fades into
// exactly the sky behind it.

vec3 skyColor(vec3 dir, bool with_sun_disc) {
  float up = dir.y;
  // Zenith-to-horizon gradient; below the horizon the haze colour continues, slightly darker.
  float t = pow(clamp(up, 0.0, 1.0), 0.45);
  vec3 sky = mix(frame.skyHorizon.rgb, frame.skyZenith.rgb, t);
  if (up < 0.0) sky = frame.skyHorizon.rgb * mix(1.0, 0.75, clamp(-up * 4.0, 0.0, 1.0));
  // Forward scattering around the sun (a Henyey-Greenstein-like glow) tinted by the sunlight.
  float cos_sun = dot(dir, frame.sunDirection.xyz);
  float g = 0.76;
  float hg = (1.0 - g * g) / pow(1.0 + g * g - 2.0 * g * cos_sun, 1.5);
  sky += frame.sunColor.rgb * 0.025 * hg * (1.0 - 0.5 * clamp(up, 0.0, 1.0));
  if (with_sun_disc && cos_sun > frame.sunDirection.w) sky += frame.sunColor.rgb * 40.0;
  return sky;
}

// Exposure, a filmic curve (Narkowicz's fit of ACES), sRGB encoding and a 1/255 dither so gradients don't band.
vec3 toDisplay(vec3 linear, vec2 frag_coord) {
  vec3 x = linear * frame.fogParams.w;
  x = clamp((x * (2.51 * x + 0.03)) / (x * (2.43 * x + 0.59) + 0.14), 0.0, 1.0);
  vec3 srgb = pow(x, vec3(1.0 / 2.2));
  float noise = fract(52.9829189 * fract(dot(frag_coord, vec2(0.06711056, 0.00583715))));
  return srgb + (noise - 0.5) / 255.0;
}
