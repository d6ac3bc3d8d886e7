#include "krajina/gl/shadow_map.h"

#include <algorithm>
#include <limits>
#include <vector>

#include <glm/ext/matrix_clip_space.hpp>
#include <glm/ext/matrix_transform.hpp>
#include <glm/geometric.hpp>
#include <glm/vec4.hpp>

#include "krajina/gl/pipeline.h"
#include "krajina/gl/shaders.h"

namespace krajina::gl {

Result<std::unique_ptr<SunShadowMap>> SunShadowMap::create(const Heightfield& field, int size,
                                                           int caster_max) {
  if (size < 16 || size > 16384) return Error{"shadow map: size must be 16..16384 texels"};
  std::unique_ptr<SunShadowMap> m(new SunShadowMap());
  m->field_ = &field;
  m->size_ = size;
  auto program = buildProgram({"shadow_caster.vert", "shadow_caster.frag"});
  if (!program) return program.error();
  m->program_ = std::move(*program);

  m->depth_ = createTexture(GL_TEXTURE_2D);
  const GLuint d = m->depth_.id();
  glTextureStorage2D(d, 1, GL_DEPTH_COMPONENT32F, size, size);
  glTextureParameteri(d, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  glTextureParameteri(d, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  // Outside the map: lit (depth 1 compares as "in front").
  glTextureParameteri(d, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_BORDER);
  glTextureParameteri(d, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_BORDER);
  const float border[4] = {1.0f, 1.0f, 1.0f, 1.0f};
  glTextureParameterfv(d, GL_TEXTURE_BORDER_COLOR, border);
  glTextureParameteri(d, GL_TEXTURE_COMPARE_MODE, GL_COMPARE_REF_TO_TEXTURE);
  glTextureParameteri(d, GL_TEXTURE_COMPARE_FUNC, GL_LEQUAL);
  m->fbo_ = createFramebuffer();
  glNamedFramebufferTexture(m->fbo_.id(), GL_DEPTH_ATTACHMENT, d, 0);
  glNamedFramebufferDrawBuffer(m->fbo_.id(), GL_NONE);

  const int n = std::max(2, std::min({field.width(), field.height(), caster_max}));
  m->caster_n_ = n;
  std::vector<std::uint32_t> indices;
  indices.reserve(std::size_t(n - 1) * std::size_t(n - 1) * 6);
  for (int j = 0; j + 1 < n; ++j)
    for (int i = 0; i + 1 < n; ++i) {
      const auto v = [n](int a, int b) {
        return std::uint32_t(b * n + a);
      };
      // The reference mesh's diagonal, (i+1, j)–(i, j+1) (core/src/reference_lod.cpp), so at full resolution
      // the caster is the drawn surface.
      indices.insert(indices.end(),
                     {v(i, j), v(i, j + 1), v(i + 1, j), v(i + 1, j), v(i, j + 1), v(i + 1, j + 1)});
    }
  m->index_count_ = GLsizei(indices.size());
  m->indices_ = createBuffer(GLsizeiptr(indices.size() * sizeof(std::uint32_t)), indices.data(), 0);
  m->vao_ = createVertexArray();
  glVertexArrayElementBuffer(m->vao_.id(), m->indices_.id());
  return m;
}

bool SunShadowMap::update(const glm::vec3& sun_direction, Pass pass) {
  const glm::vec3 sun = glm::normalize(sun_direction);
  if (valid_ && sun == sun_) return false;
  const Heightfield& f = *field_;
  const float ex = float(f.width() - 1) * f.spacing(), ez = float(f.height() - 1) * f.spacing();
  const glm::vec3 lo(0.0f, f.minHeight(), 0.0f), hi(ex, f.maxHeight(), ez);
  const glm::vec3 centre = 0.5f * (lo + hi);
  const float radius = 0.5f * glm::length(hi - lo) + 1.0f;
  const glm::vec3 up = std::abs(sun.y) > 0.99f ? glm::vec3(0.0f, 0.0f, -1.0f) : glm::vec3(0.0f, 1.0f, 0.0f);
  const glm::mat4 view = glm::lookAtRH(centre + sun * (2.0f * radius), centre, up);
  // The orthographic box around the terrain's bounding box seen from the sun.
  glm::vec3 bmin(std::numeric_limits<float>::max()), bmax(-std::numeric_limits<float>::max());
  for (int k = 0; k < 8; ++k) {
    const glm::vec3 corner((k & 1) ? hi.x : lo.x, (k & 2) ? hi.y : lo.y, (k & 4) ? hi.z : lo.z);
    const glm::vec3 v = glm::vec3(view * glm::vec4(corner, 1.0f));
    bmin = glm::min(bmin, v), bmax = glm::max(bmax, v);
  }
  // View space looks down −z: near = −max z, far = −min z.
  const glm::mat4 proj = glm::orthoRH_ZO(bmin.x, bmax.x, bmin.y, bmax.y, -bmax.z - 1.0f, -bmin.z + 1.0f);
  light_view_proj_ = proj * view;
  texel_m_ = std::max(bmax.x - bmin.x, bmax.y - bmin.y) / float(size_);
  depth_range_m_ = (bmax.z - bmin.z) + 2.0f;

  pass.name = "sun shadow map";
  pass.target = {fbo_.id(), size_, size_};
  pass.state.depthFunc = GL_LESS;
  pass.state.cullBackFaces = false;  // a height field: both faces may face the sun at grazing light
  pass.clearDepth = 1.0f;
  pass.program = program_.id();
  pass.draw = [&] {
    glUniformMatrix4fv(0, 1, GL_FALSE, &light_view_proj_[0][0]);
    glUniform4f(1, float(caster_n_), ex / float(caster_n_ - 1), ez / float(caster_n_ - 1), 0.0f);
    glBindVertexArray(vao_.id());
    glDrawElements(GL_TRIANGLES, index_count_, GL_UNSIGNED_INT, nullptr);
    glBindVertexArray(0);
  };
  runPass(pass);
  sun_ = sun;
  valid_ = true;
  return true;
}

glm::vec2 SunShadowMap::casterStep_m() const {
  const Heightfield& f = *field_;
  return {float(f.width() - 1) * f.spacing() / float(caster_n_ - 1),
          float(f.height() - 1) * f.spacing() / float(caster_n_ - 1)};
}

std::size_t SunShadowMap::gpuBytes() const {
  return std::size_t(size_) * std::size_t(size_) * 4 + std::size_t(index_count_) * 4;
}

}  // namespace krajina::gl
