// The far field's pass (gl/far_field.h).
#include "krajina/gl/far_field.h"

#include <algorithm>
#include <cmath>

#include "bindings.h"
#include "krajina/gl/sky.h"
#include "terrain_drawer.h"
#include "terrain_shading.h"
#include "terrain_staging.h"
#include "uniform_blocks.h"

namespace krajina::gl {

// terrain_vertex.glsl's KRAJINA_FAR_FIELD_HOLE uniforms.
constexpr GLint kHoleLocation = 0, kDropLocation = 1;

FarFieldTerrain::FarFieldTerrain() = default;
FarFieldTerrain::~FarFieldTerrain() = default;

Result<std::unique_ptr<FarFieldTerrain>> FarFieldTerrain::create(const Heightfield& field,
                                                                 const LodMethod& method,
                                                                 const TerrainMaterialsOptions& materials) {
  if (method.drawKind() != DrawKind::GridInstances)
    return Error{"far field: its windows are drawn by CDLOD (a grid-instance method)"};
  if (materials.holes) return Error{"far field: a coarse window has no holes"};
  std::unique_ptr<FarFieldTerrain> f(new FarFieldTerrain());
  auto drawer = createTerrainDrawer(method, false);
  if (!drawer) return drawer.error();
  f->drawer_ = std::move(*drawer);
  auto lighting = TerrainLighting::create(field, false);
  if (!lighting) return lighting.error();
  f->lighting_ = std::move(*lighting);
  auto made = TerrainMaterials::create(field, {}, materials);
  if (!made) return made.error();
  f->materials_ = std::move(*made);
  f->frame_ubo_ = createBuffer(sizeof(FrameBlock), nullptr, GL_DYNAMIC_STORAGE_BIT);
  return f;
}

Status FarFieldTerrain::stage(const Heightfield& field, SplatMap splat, MapTexels colour,
                              glm::dvec2 world_origin_m,
                              std::vector<std::vector<std::uint32_t>> colour_levels) {
  if (!staged_) staged_ = std::make_unique<TerrainStaging>();
  return staged_->stage(*lighting_, *materials_, field, std::move(splat), std::move(colour), world_origin_m,
                        {}, std::move(colour_levels), {});
}

bool FarFieldTerrain::uploadStaged(std::size_t budget_bytes) {
  return staged_ && staged_->upload(*lighting_, *materials_, budget_bytes);
}

void FarFieldTerrain::reserveStaging() {
  TerrainStaging::reserve(*lighting_, *materials_);
}

bool FarFieldTerrain::staging() const {
  return staged_ && staged_->staging();
}

std::size_t FarFieldTerrain::stagedBytesLeft() const {
  return staged_ ? staged_->bytesLeft() : 0;
}

void FarFieldTerrain::setFrame(const DrawList& list, glm::vec2 offset_m, const FarFieldHole& hole,
                               const FarFieldDrop& drop, glm::vec3 eye_fine_local) {
  offset_m_ = offset_m;
  hole_ = hole;
  drop_ = drop;
  drawer_->prepare(list, eye_fine_local + glm::vec3(offset_m.x, 0.0f, offset_m.y));
  draws_ = list.instances.size();
}

double FarFieldTerrain::farthestCorner_m(glm::vec3 eye) const {
  const Heightfield& f = lighting_->field();
  const glm::dvec2 e = glm::dvec2(eye.x + offset_m_.x, eye.z + offset_m_.y);
  double farthest = 0.0;
  for (double cx : {0.0, double(f.extentX())})
    for (double cz : {0.0, double(f.extentZ())})
      farthest = std::max(farthest, std::hypot(cx - e.x, cz - e.y));
  return farthest;
}

const Heightfield& FarFieldTerrain::field() const {
  return lighting_->field();
}

std::size_t FarFieldTerrain::gpuBytes() const {
  return drawer_->gpuBytes() + lighting_->gpuBytes() + materials_->gpuBytes() + sizeof(FrameBlock);
}

Pass FarFieldTerrain::pass(const PassTarget& target, const FrameBlock& frame, const TerrainShading& shading,
                           const TerrainLightingFrame& light, TerrainLightingModel lighting, bool wireframe,
                           const Sky& sky) {
  FrameBlock u = frame;
  u.cameraPos += glm::vec4(offset_m_.x, 0.0f, offset_m_.y, 0.0f);
  glNamedBufferSubData(frame_ubo_.id(), 0, sizeof(u), &u);
  TerrainLightingFrame l = light;
  l.shadows = TerrainShadows::Off;
  l.ambientOcclusion = false;
  const TerrainLighting::Update lit = lighting_->update(l);
  TerrainMaterialsFrame look;
  look.mode = MaterialMode::Texture;
  look.lighting = TerrainLightingModel::PerPixel;
  look.sunDirection = light.sunDirection;
  materials_->update(look);
  (void)lighting;

  // The cheap variant: the colour map lit per pixel, no shadows, no AO, the hole's drop.
  TerrainShading cheap = shading;
  cheap.materials = MaterialMode::Texture;
  cheap.lighting = TerrainLightingModel::PerPixel;
  cheap.shadowMode = lit.shadowMode;
  cheap.sunTransposed = lit.sunTransposed;
  cheap.sunInSurface = lit.sunInSurface;
  cheap.ambientOcclusion = lit.ambientOcclusion;
  cheap.topOnly = false;
  cheap.farFieldHole = true;

  Pass p;
  p.name = "terrain beyond the window";
  p.target = target;
  p.state.wireframe = wireframe;
  p.program = drawer_->program(cheap);
  // (A variant that failed to build falls back to the generic program, which has no hole: drawn undropped.)
  if (p.program != drawer_->program()) {
    glProgramUniform4f(p.program, kHoleLocation, hole_.lo.x, hole_.lo.y, hole_.hi.x, hole_.hi.y);
    glProgramUniform3f(p.program, kDropLocation, drop_.base_m, drop_.perMetre, std::max(drop_.ramp_m, 1e-3f));
  }
  p.uniforms(KRAJINA_UBO_FRAME, frame_ubo_.id());
  lighting_->addInputs(p);
  materials_->addInputs(p);
  sky.addSurfaceInputs(p);
  drawer_->addInputs(p);
  p.draw = [this] {
    drawer_->draw();
  };
  return p;
}

}  // namespace krajina::gl
