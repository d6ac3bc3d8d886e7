// Shadow mapping from the sun (the thesis's survey, §2.1.3; Williams 1978): a depth pass of the terrain from
// the sun into a square depth texture, orthographic over the terrain's bounding box, looked up with 3×3 PCF
// by the terrain shader. It is the GPU path of terrain shadows (one depth pass per sun change: no CPU sweep)
// and the mechanism for whatever stands on the terrain later; core/shadow_height.h's exact sweep is its
// reference (shadow_gl_test.cpp compares the two).
//
// The caster is an N×N grid (N = min(samples per side, caster_max)) whose heights the vertex shader reads
// from the height texture, so it does not depend on the LOD method's camera-dependent selection. Where N is
// below the terrain's resolution the caster is the coarser surface; the normal offset and depth bias (a few
// shadow texels) hide the difference as they hide acne.
//
// Memory: size² × 4 bytes (16.8 MB at 2048²) plus the caster's index buffer, 6·(N−1)²·4 bytes (25 MB at
// N = 1025).
#pragma once

#include <memory>

#include <glm/mat4x4.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "krajina/core/heightfield.h"
#include "krajina/core/result.h"
#include "krajina/gl/objects.h"
#include "krajina/gl/pass.h"

namespace krajina::gl {

class SunShadowMap {
 public:
  static Result<std::unique_ptr<SunShadowMap>> create(const Heightfield& field, int size = 2048,
                                                      int caster_max = 1025);

  // Renders the depth pass when the sun moved (returns true), otherwise does nothing. `inputs` holds what
  // the caster reads: the height (and surface) texture and the Terrain block
  // (TerrainLighting::addHeightInputs); the pass's target, state, program and draw are this class's.
  bool update(const glm::vec3& sun_direction, Pass inputs);

  const glm::mat4& lightViewProj() const { return light_view_proj_; }  // world metres → light clip
  GLuint texture() const { return depth_.id(); }
  int size() const { return size_; }
  float texelWorld_m() const { return texel_m_; }        // one shadow texel's width on the ground, metres
  float depthRange_m() const { return depth_range_m_; }  // the depth texture's 0..1 in metres
  // The caster grid's step in x and z, metres: the terrain shader puts the receiver on the caster's surface.
  glm::vec2 casterStep_m() const;
  std::size_t gpuBytes() const;

 private:
  SunShadowMap() = default;
  const Heightfield* field_ = nullptr;
  int size_ = 0, caster_n_ = 0;
  Program program_;
  Texture depth_;
  Framebuffer fbo_;
  Buffer indices_;
  VertexArray vao_;
  GLsizei index_count_ = 0;
  glm::mat4 light_view_proj_{1.0f};
  glm::vec3 sun_{0.0f};
  bool valid_ = false;
  float texel_m_ = 1.0f, depth_range_m_ = 1.0f;
};

}  // namespace krajina::gl
