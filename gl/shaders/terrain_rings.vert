#version 450 core
// DrawKind::Rings (the thesis's nested rings, with snapping and morphing added): a static mesh in metres around
// a centre snapped to the coarsest step; heights re-read from the height texture every frame; a vertex near its
// ring's outer edge blends towards the coarser ring's surface. Step for step the formula in
// core/include/krajina/core/rings.h (CPU twin: RingsLod::drawnTriangles).
#include "terrain_vertex.glsl"
#include "height.glsl"

layout(location = KRAJINA_ATTR_POSITION) in vec3 position_m;  // x, z: offset from the centre; y: level k

// Per level k: [2k] = (centre x, centre z, step size in m, 0), [2k+1] = (morph start, morph end, 0, 0).
layout(std430, binding = KRAJINA_SSBO_RING_LEVELS) readonly buffer RingLevels { vec4 ring_levels[]; };

bool inside(vec2 p, vec2 extent) { return all(greaterThanEqual(p, vec2(0.0))) && all(lessThanEqual(p, extent)); }

void main() {
  int level = int(position_m.y + 0.5);
  vec4 a = ring_levels[2 * level], b = ring_levels[2 * level + 1];
  float size = a.z;
  vec2 extent = (vec2(terrain.widthSamples, terrain.heightSamples) - 1.0) * terrain.spacing_m;
  vec2 p = a.xy + position_m.xz;
  vec2 q = clamp(p, vec2(0.0), extent);
  float y = heightAtWorld(q);
  if (b.y > b.x) {
    float d = max(abs(p.x - frame.cameraPos.x), abs(p.y - frame.cameraPos.z));
    float alpha = clamp((d - b.x) / (b.y - b.x), 0.0, 1.0);
    vec2 g = round(p / size);
    vec2 odd = g - 2.0 * floor(g / 2.0);
    vec2 e = odd * size;
    if (odd.x == 1.0 && odd.y == 1.0 && mod(floor(g.x / 2.0) + floor(g.y / 2.0), 2.0) != 0.0) e.y = -e.y;
    if (inside(p, extent) && inside(p - e, extent) && inside(p + e, extent)) {
      float h1 = 0.5 * (heightAtWorld(p - e) + heightAtWorld(p + e));
      y += alpha * (h1 - y);
    }
  }
  vec3 world = vec3(q.x, y, q.y);
  emitTerrainVertex(world, float(level));
}
