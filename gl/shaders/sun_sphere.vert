#version 450 core
// The sun as a sphere (SunShape::Sphere): the skydome mesh (unit directions) and its mirror (instance 1) make a
// unit sphere, placed along the light direction at a large distance D with radius D·sin(α), α the drawn
// angular radius. Finite depth, so only where no terrain was drawn (the sky's depth test).
#include "frame.glsl"
#include "sky_common.glsl"

layout(location = KRAJINA_ATTR_SKY_DIRECTION) in vec3 direction;
out vec3 v_normal;
out vec3 v_to_viewer;
flat out int v_mirrored;  // the mirror's triangles wind the other way

void main() {
  vec3 n = normalize(gl_InstanceID == 0 ? direction : vec3(direction.x, -direction.y, direction.z));
  const float distance = 1.0e7;  // metres; the reversed-Z infinite projection keeps its depth precise
  float radius = distance * sqrt(max(0.0, 1.0 - sky.sunDirection.w * sky.sunDirection.w));
  vec3 p = sky.sunDirection.xyz * distance + n * radius;  // relative to the camera
  v_normal = n;
  v_mirrored = gl_InstanceID;
  v_to_viewer = -p;
  gl_Position = frame.viewProjRel * vec4(p, 1.0);
}
