#version 450 core
// One face of the textured skybox's cube map (SkyTier::Cubemap): the model per texel, in display units. Face
// order and (s, t) → direction as GL's cube map selection (major axis table of the GL 4.5 spec, §8.13); the
// framebuffer's row 0 is the face's t = −1.
#include "sky_common.glsl"

layout(location = 0) uniform int u_face;
layout(location = 1) uniform float u_size;
out vec4 out_color;

void main() {
  vec2 st = gl_FragCoord.xy / u_size * 2.0 - 1.0;
  float s = st.x, t = st.y;
  vec3 dir = u_face == 0 ? vec3(1.0, -t, -s)
           : u_face == 1 ? vec3(-1.0, -t, s)
           : u_face == 2 ? vec3(s, 1.0, t)
           : u_face == 3 ? vec3(s, -1.0, -t)
           : u_face == 4 ? vec3(s, -t, 1.0)
                         : vec3(-s, -t, -1.0);
  out_color = vec4(skyColor(normalize(dir)), 1.0);
}
