#version 450 core
// DrawKind::GridInstances (CDLOD, Strugar 2009): one shared N×N grid per selected node, displaced from the
// height texture; odd vertices slide onto their even neighbours as the camera distance crosses the node's
// morph range, so a node meets its coarser neighbour without seams. The CPU twin is in core/src/cdlod/.
#include "frame.glsl"
#include "height.glsl"

layout(location = KRAJINA_ATTR_POSITION) in vec3 grid_pos;  // (i/N, 0, j/N)
layout(location = KRAJINA_ATTR_DRAW_A) in vec4 draw_a;      // per draw: origin x, origin z, size, level
layout(location = KRAJINA_ATTR_DRAW_B) in vec4 draw_b;      // per draw: morph start, morph end, N, unused

out vec3 v_world;
flat out float v_level;

void main() {
  vec2 g = grid_pos.xz;
  vec2 xz = draw_a.xy + g * draw_a.z;
  float d = distance(vec3(xz.x, heightAtWorld(xz), xz.y), frame.cameraPos.xyz);
  float k = clamp((d - draw_b.x) / max(draw_b.y - draw_b.x, 1e-6), 0.0, 1.0);
  float n = draw_b.z;
  vec2 frac = fract(g * n * 0.5) * 2.0 / n;
  xz -= frac * draw_a.z * k;
  vec3 p = vec3(xz.x, heightAtWorld(xz), xz.y);
  v_world = p;
  v_level = draw_a.w;
  gl_Position = frame.viewProjRel * vec4(p - frame.cameraPos.xyz, 1.0);
}
