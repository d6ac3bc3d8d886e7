// The display transform: linear radiance (display units, sky_common.glsl) → an 8-bit sRGB value. Used once per
// frame by the resolve pass, and by `krajina sky` for its PNG panoramas.
//
// Tone curve: Narkowicz's fit of the ACES reference rendering and output transforms ("ACES Filmic Tone Mapping
// Curve", 2016), x(2.51x + 0.03) / (x(2.43x + 0.59) + 0.14) per channel. Chosen because the exposure rule of
// core/sky.h (autoExposure) and every colour threshold of the GL tests were calibrated on it, it costs five
// operations per channel, and it rolls highlights off smoothly enough for the sun's disc (50× the sunlight)
// and the sky. Its known weakness: per channel, it shifts saturated highlights towards yellow/white (AgX or
// Hill's matrix fit would keep hue better); noted in issue 11's note.

vec3 acesFitted(vec3 x) { return clamp((x * (2.51 * x + 0.03)) / (x * (2.43 * x + 0.59) + 0.14), 0.0, 1.0); }

// The sRGB transfer function (IEC 61966-2-1), exact (not a 2.2 power).
vec3 encodeSrgb(vec3 c) {
  return mix(12.92 * c, 1.055 * pow(c, vec3(1.0 / 2.4)) - 0.055, step(vec3(0.0031308), c));
}

// Interleaved gradient noise (Jimenez 2014), uniform in [0, 1).
float gradientNoise(vec2 p) { return fract(52.9829189 * fract(dot(p, vec2(0.06711056, 0.00583715)))); }

// Exposure, the tone curve, sRGB and a triangular dither of ±1 LSB (two noise values summed), so gradients of the
// sky do not band in 8 bits and the dither's noise power does not depend on the signal.
vec3 toDisplay(vec3 linear, float exposure, vec2 frag_coord) {
  vec3 srgb = encodeSrgb(acesFitted(max(linear, vec3(0.0)) * exposure));
  float dither = gradientNoise(frag_coord) + gradientNoise(frag_coord + vec2(47.0, 17.0)) - 1.0;
  return srgb + dither / 255.0;
}
