#version 450 core
// The debug overlay (the viewer's F3): each draw's LOD level as a hue, laid over the lit terrain at half
// opacity, so the levels show without hiding the relief. Drawn with the drawer's vertex shader at the terrain's
// own depth (its gl_Position is invariant). The hue is as bright as a sunlit meadow (0.15 in display units, the
// albedo 0.2 under the sun), divided by the exposure so that it resolves alike at any sun.
#include "frame.glsl"

in vec3 v_world;
flat in float v_level;
out vec4 out_color;

void main() {
  const vec3 hues[6] = vec3[](vec3(0.9, 0.2, 0.2), vec3(0.9, 0.7, 0.1), vec3(0.2, 0.8, 0.2), vec3(0.1, 0.7, 0.8),
                              vec3(0.3, 0.3, 0.9), vec3(0.8, 0.3, 0.8));
  out_color = vec4(hues[int(v_level) % 6] * (0.15 / max(frame.exposure, 1e-6)), 0.5);
}
