#include "krajina/gl/splat_cache.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>

#include <fmt/format.h>

#include "krajina/gl/renderer.h"
#include "krajina/gl/shaders.h"
#include "krajina/gl/terrain_lighting.h"
#include "krajina/gl/terrain_materials.h"
#include "timing.h"
#include "uniform_blocks.h"

namespace krajina::gl {

Result<std::unique_ptr<SplatCache>> SplatCache::create(const SplatCacheParams& params, float blend_texels,
                                                       float lod_bias) {
  auto layout = SplatCacheLayout::make(params);
  if (!layout) return layout.error();
  if (layout->slots() > KRAJINA_SPLAT_CACHE_MAX_LEVELS)
    return Error{"splat cache: more slots than the shader's levels"};
  auto program = buildProgram({"sky.vert", "splat_cache_fill.frag"});
  if (!program) return program.error();
  std::unique_ptr<SplatCache> c(new SplatCache(*layout));
  c->blend_texels_ = std::max(1.0f, blend_texels);
  // The half window that surely holds a point (update's invReach0) must leave room for the blend ramp.
  if (0.5 * layout->texels() - layout->params().snap - 1.0 - c->blend_texels_ < 2.0 * c->blend_texels_)
    return Error{
        fmt::format("splat cache: {} texels a side leave no room for a {}-texel snap and a {}-texel blend",
                    layout->texels(), layout->params().snap, c->blend_texels_)};
  c->lod_bias_ = std::isfinite(lod_bias) ? std::clamp(lod_bias, -4.0f, 4.0f) : 0.0f;
  c->program_ = std::move(*program);
  const int n = layout->texels(), slots = layout->slots();
  c->albedo_ = createTexture(GL_TEXTURE_2D_ARRAY);
  c->tilt_ = createTexture(GL_TEXTURE_2D_ARRAY);
  glTextureStorage3D(c->albedo_.id(), 1, GL_RGBA8, n, n, slots);
  glTextureStorage3D(c->tilt_.id(), 1, GL_RGBA8, n, n, slots);
  for (GLuint t : {c->albedo_.id(), c->tilt_.id()}) {
    glTextureParameteri(t, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    glTextureParameteri(t, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    glTextureParameteri(t, GL_TEXTURE_WRAP_S, GL_REPEAT);
    glTextureParameteri(t, GL_TEXTURE_WRAP_T, GL_REPEAT);
  }
  c->fbo_ = createFramebuffer();
  const GLenum draw_buffers[2] = {GL_COLOR_ATTACHMENT0, GL_COLOR_ATTACHMENT1};
  glNamedFramebufferDrawBuffers(c->fbo_.id(), 2, draw_buffers);
  c->ubo_ = createBuffer(sizeof(SplatCacheBlock), nullptr, GL_DYNAMIC_STORAGE_BIT);
  c->vao_ = createVertexArray();
  return c;
}

int SplatCache::update(const SplatCacheFrame& f, const Heightfield& field, const TerrainLighting& lighting,
                       const TerrainMaterials& materials) {
  const auto t0 = std::chrono::steady_clock::now();
  const SplatCacheLayout& l = layout();
  const int n = l.texels();
  const glm::dvec2 ground(f.camera_m.x, f.camera_m.z);
  const double below = double(field.sampleBilinear(float(ground.x), float(ground.y)));
  // The level the shader reads at the nearest ground's footprint, the bias included.
  // With hysteresis (a third of a level): a camera hovering at a level's boundary would otherwise swap a
  // slot's level back and forth, refilling a whole level each time.
  const int first = l.firstLevel(f.camera_m.y - below, f.pixelAngle_rad * std::exp2(double(lod_bias_)),
                                 f.steepestDown_rad, first_level_, 0.3);
  first_level_ = first;
  // The coarsest level filled: the first whose reliable half window (the shader's invReach0 below) holds
  // every point the splat shows (out to the far field, farFieldFrom_m), and one more, its blend partner in
  // the shader. Pixels whose footprint asks for a coarser level (grazing ones far out, where the splat has
  // nearly faded into the colour map) read the colour map there. Coarser levels are not filled (on bench
  // flight's path 4 of the 9).
  const double reliable = 0.5 * n - l.params().snap - 1.0 - blend_texels_;
  const double reach_m = double(materials.farFieldFrom_m()) * 0.5 * n / reliable;
  const int last = std::isfinite(reach_m) ? std::min(first + l.slots() - 1, l.lastLevel(first, reach_m) + 1)
                                          : first + l.slots() - 1;
  fills_.clear();
  stats_.lastTexels = schedule_.plan(ground, first, last, f.budget_texels, fills_);
  stats_.totalTexels += stats_.lastTexels;
  stats_.lastFills = 0;
  stats_.firstLevel = first;

  // One pass per run of fills into the same slot (the schedule gives them level by level).
  int passes = 0;
  for (std::size_t k = 0; k < fills_.size();) {
    std::size_t end = k;
    while (end < fills_.size() && fills_[end].slot == fills_[k].slot) ++end;
    const int slot = fills_[k].slot;
    glNamedFramebufferTextureLayer(fbo_.id(), GL_COLOR_ATTACHMENT0, albedo_.id(), 0, slot);
    glNamedFramebufferTextureLayer(fbo_.id(), GL_COLOR_ATTACHMENT1, tilt_.id(), 0, slot);
    pieces_.clear();
    piece_texel_m_.clear();
    for (std::size_t j = k; j < end; ++j) {
      splatCacheToroidal(n, fills_[j].world, pieces_);
      piece_texel_m_.resize(pieces_.size(), float(l.texel_m(fills_[j].level)));
    }
    Pass fill;
    fill.name = "splat cache fill";
    fill.target = {fbo_.id(), n, n};
    fill.state = PipelineState::fullScreen();
    fill.program = program_.id();
    lighting.addHeightInputs(fill);
    materials.addInputs(fill);
    fill.draw = [this] {
      // The fill's own state, set and reset here: each toroidal piece is a scissored full-screen triangle.
      glEnable(GL_SCISSOR_TEST);
      glBindVertexArray(vao_.id());
      for (std::size_t p = 0; p < pieces_.size(); ++p) {
        const ToroidalPiece& piece = pieces_[p];
        const TexelRect& a = piece.address;
        glScissor(a.lo.x, a.lo.y, a.hi.x - a.lo.x, a.hi.y - a.lo.y);
        const glm::ivec2 offset = piece.world_lo - a.lo;
        glUniform4f(0, float(offset.x), float(offset.y), piece_texel_m_[p], 0.0f);
        glDrawArrays(GL_TRIANGLES, 0, 3);
      }
      glBindVertexArray(0);
      glDisable(GL_SCISSOR_TEST);
    };
    runOffscreenPass(fill);
    stats_.lastFills += int(pieces_.size());
    ++passes;
    k = end;
  }

  SplatCacheBlock u{};
  // The level bias folded into the footprint's scale: λ = log2(footprint / t_first) + bias.
  u.invFinestTexel = float(std::exp2(double(lod_bias_)) / l.texel_m(first));
  u.levels = l.slots();
  u.blendTexels = blend_texels_;
  // Level 0's half window that surely holds a point: the camera lies within `snap` texels of its centre,
  // and a level fades out over blendTexels inside a texel of margin.
  u.invReach0 = float(1.0 / (reliable * l.texel_m(first)));
  u.texels = float(n);
  stats_.validLevels = 0;
  // Coarse to fine: an active level that is not valid (the camera outran it, or it is being refilled) gets
  // the entry of the next valid coarser one, whose layer the shader then reads in its place
  // (splat_cache.glsl: an entry with its successor's layer), rather than the colour map; −1 where none is
  // valid, and past the active levels.
  for (glm::vec4& entry : u.level) entry = glm::vec4(0.0f, 0.0f, 0.0f, -1.0f);
  for (int k = l.slots() - 1; k >= 0; --k) {
    const int level = first + k;
    const int s = schedule_.slotOf(level);
    const SplatCacheSchedule::Slot& sl = schedule_.slot(s);
    const bool valid = sl.level == level && sl.valid;
    stats_.validLevels += valid;
    const double t = l.texel_m(level);
    if (valid)
      u.level[k] =
          glm::vec4(float(sl.origin.x * t), float(sl.origin.y * t), float(1.0 / (double(n) * t)), float(s));
    else if (k + 1 < l.slots())
      u.level[k] = u.level[k + 1];
  }
  glNamedBufferSubData(ubo_.id(), 0, sizeof(u), &u);
  stats_.lastCpu_ms = msSince(t0);
  return passes;
}

void SplatCache::addInputs(Pass& pass) const {
  pass.read(KRAJINA_TEX_SPLAT_CACHE_ALBEDO, albedo_.id())
      .read(KRAJINA_TEX_SPLAT_CACHE_TILT, tilt_.id())
      .uniforms(KRAJINA_UBO_SPLAT_CACHE, ubo_.id());
}

std::size_t SplatCache::gpuBytes() const {
  const std::size_t n = std::size_t(layout().texels());
  return n * n * std::size_t(layout().slots()) * 8 + sizeof(SplatCacheBlock);
}

std::vector<std::uint32_t> SplatCache::readSlot(int slot, bool tilt) const {
  const int n = layout().texels();
  std::vector<std::uint32_t> texels(std::size_t(n) * std::size_t(n));
  glPixelStorei(GL_PACK_ALIGNMENT, 4);
  glGetTextureSubImage(tilt ? tilt_.id() : albedo_.id(), 0, 0, 0, slot, n, n, 1, GL_RGBA, GL_UNSIGNED_BYTE,
                       GLsizei(texels.size() * sizeof(std::uint32_t)), texels.data());
  return texels;
}

// The renderer's side of the cache, kept beside it: made on the first frame that asks for it (a failure is
// kept in splatCacheError() and the frame is drawn without it), then updated for the frame's camera.
bool Renderer::updateSplatCache(const FrameSettings& s, int frame_height_px) {
  if (!splat_cache_ && splat_cache_error_.empty()) {
    auto made = SplatCache::create(splat_cache_params_);
    if (made)
      splat_cache_ = std::move(*made);
    else
      splat_cache_error_ = made.error().message;  // drawn without the cache
  }
  if (!splat_cache_) return false;
  SplatCacheFrame f;
  f.camera_m = s.camera.position_m;
  f.pixelAngle_rad =
      2.0 * std::tan(s.camera.fovY_deg * std::numbers::pi / 180.0 * 0.5) / double(frame_height_px);
  f.budget_texels = s.splatCacheBudget_texels;
  f.steepestDown_rad = (s.camera.fovY_deg * 0.5 - s.camera.pitch_deg) * std::numbers::pi / 180.0;
  if (splat_cache_->update(f, lighting_->field(), *lighting_, *materials_) > 0)
    last_passes_.push_back("splat cache fill");
  return true;
}

}  // namespace krajina::gl
