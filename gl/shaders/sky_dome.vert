#version 450 core
// The sky per vertex (SkyTier::Vertex, the thesis's way): the skydome of core/skydome.h at infinity (w = 0,
// so depth 0 in reversed-Z, behind everything), coloured per vertex. Instance 1 mirrors the dome below the
// horizon so a view down past the terrain's edge meets sky colour, not the clear colour.
#include "frame.glsl"
#include "sky_common.glsl"

layout(location = KRAJINA_ATTR_SKY_DIRECTION) in vec3 direction;
out vec3 v_color;

void main() {
  vec3 dir = normalize(gl_InstanceID == 0 ? direction : vec3(direction.x, -direction.y, direction.z));
  v_color = skyColor(dir);
  gl_Position = frame.viewProjRel * vec4(dir, 0.0);
}
