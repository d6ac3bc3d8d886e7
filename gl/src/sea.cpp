#include "krajina/gl/sea.h"

#include <vector>

#include "bindings.h"
#include "krajina/gl/shaders.h"
#include "terrain_shading.h"

namespace krajina::gl {

Result<SeaSurface> SeaSurface::create(bool holes) {
  SeaSurface s;
  const std::string_view hole_define[] = {"KRAJINA_HOLES"};
  auto program = buildProgram({"sea.vert", "sea.frag"}, std::span(hole_define).first(holes ? 1 : 0));
  if (!program) return program.error();
  s.program_ = std::move(*program);
  s.holes_ = holes;
  s.empty_vao_ = createVertexArray();
  return s;
}

GLuint SeaSurface::program(const std::vector<std::string>& defines) const {
  auto it = variants_.find(defines);
  if (it == variants_.end()) {
    std::vector<std::string_view> views(defines.begin(), defines.end());
    if (holes_) views.emplace_back("KRAJINA_HOLES");
    auto built = buildProgram({"sea.vert", "sea.frag"}, views);
    if (!built) variant_error_ = built.error().message;
    it = variants_.emplace(defines, built ? std::move(*built) : Program()).first;
  }
  return it->second.id() != 0 ? it->second.id() : program_.id();
}

Pass SeaSurface::pass(const PassTarget& target, GLuint frame_ubo, const TerrainLighting& lighting,
                      const Sky& sky, const Heightfield& field, float sea_level_m, bool wireframe,
                      GLuint holes_texture, const TerrainShading* shading) const {
  Pass p;
  p.name = "sea";
  p.target = target;
  p.state.cullBackFaces = false;  // seen from above and, diving, from below
  p.state.wireframe = wireframe;
  p.program = shading ? program(shading->atmosphereDefines()) : program_.id();
  p.uniforms(KRAJINA_UBO_FRAME, frame_ubo);
  lighting.addHeightInputs(p);
  sky.addSurfaceInputs(p);
  if (holes_texture != 0) p.read(KRAJINA_TEX_HOLES, holes_texture);
  const float ex = field.extentX(), ez = field.extentZ();
  const GLuint vao = empty_vao_.id();
  p.draw = [vao, sea_level_m, ex, ez] {
    glUniform4f(0, sea_level_m, ex, ez, 0.0f);
    glBindVertexArray(vao);
    glDrawArrays(GL_TRIANGLE_STRIP, 0, 4);
    glBindVertexArray(0);
  };
  return p;
}

}  // namespace krajina::gl
