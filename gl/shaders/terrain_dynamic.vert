#version 450 core
// DrawKind::DynamicMesh (ROAM): this frame's own mesh in world metres, streamed by the CPU; the geomorph is
// already in the positions (roam.h), so the vertex shader only transforms.
#include "terrain_vertex.glsl"

layout(location = KRAJINA_ATTR_POSITION) in vec3 position_m;

void main() { emitTerrainVertex(position_m, 0.0); }
