// Private: the C++ side of shaders/frame.glsl (std140: only vec4 and mat4, so no padding surprises).
#pragma once

#include <glm/mat4x4.hpp>
#include <glm/vec4.hpp>

namespace krajina::gl {

struct FrameUniforms {
  glm::mat4 viewProjRel;
  glm::mat4 invViewProjRel;
  glm::vec4 cameraPos;
  glm::vec4 fogParams;
  glm::vec4 terrainParams;
  glm::vec4 terrainParams2;
  glm::vec4 viewport;
  glm::mat4 lightViewProj;
  glm::vec4 shadowParams;
  glm::vec4 shadowParams2;
};
static_assert(sizeof(FrameUniforms) == 3 * 64 + 7 * 16, "must match frame.glsl");

}  // namespace krajina::gl
