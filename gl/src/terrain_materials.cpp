#include "krajina/gl/terrain_materials.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <mutex>
#include <string>

#include <fmt/format.h>
#include <glm/common.hpp>

#include "krajina/core/light_map.h"
#include "staged_uploads.h"
#include "timing.h"
#include "uniform_blocks.h"

namespace krajina::gl {
namespace {

int mipLevels(int w, int h) {
  int levels = 1;
  while ((std::max(w, h) >> levels) > 0) ++levels;
  return levels;
}

// Whether to filter anisotropically: where the driver has it (GL 4.6 core or EXT_texture_filter_anisotropic),
// but not on a software rasteriser: llvmpipe (Mesa 22.3) compiles a fragment-shader variant with
// anisotropic sampling of the splat layers for minutes (a 160×90 splat frame took over 300 s with it, 10 s
// without), and its cost per fetch is a multiple of trilinear's.
bool useAnisotropy() {
  static const bool use = [] {
    if (!(epoxy_gl_version() >= 46 || epoxy_has_gl_extension("GL_EXT_texture_filter_anisotropic")))
      return false;
    const auto* renderer = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
    const std::string name = renderer ? renderer : "";
    for (const char* software : {"llvmpipe", "softpipe", "swrast", "SwiftShader"})
      if (name.find(software) != std::string::npos) return false;
    return true;
  }();
  return use;
}

// Repeating, trilinear, anisotropic where useAnisotropy().
void setTiledFiltering(GLuint texture) {
  glTextureParameteri(texture, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_LINEAR);
  glTextureParameteri(texture, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  glTextureParameteri(texture, GL_TEXTURE_WRAP_S, GL_REPEAT);
  glTextureParameteri(texture, GL_TEXTURE_WRAP_T, GL_REPEAT);
  if (useAnisotropy()) {
    GLfloat max_aniso = 1.0f;
    glGetFloatv(GL_MAX_TEXTURE_MAX_ANISOTROPY_EXT, &max_aniso);
    glTextureParameterf(texture, GL_TEXTURE_MAX_ANISOTROPY_EXT, std::min(8.0f, max_aniso));
  }
}

Texture perSampleTexture(GLenum format, int w, int h, const void* texels, bool mipmapped) {
  Texture t = createTexture2D(GL_TEXTURE_2D, format, w, h, mipmapped ? mipLevels(w, h) : 1);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
  glTextureSubImage2D(t.id(), 0, 0, 0, w, h, GL_RGBA, GL_UNSIGNED_BYTE, texels);
  if (mipmapped) glGenerateTextureMipmap(t.id());
  return t;
}

// The procedural layer set is deterministic by (size, seed): renderers of one process share it while any
// holds it (a viewer's LOD switch, the test suite's many renderers).
std::shared_ptr<const MaterialLayerSet> sharedLayerSet(int size, std::uint32_t seed, std::string& error) {
  static std::mutex mutex;
  static std::map<std::pair<int, std::uint32_t>, std::weak_ptr<const MaterialLayerSet>> sets;
  const std::lock_guard lock(mutex);
  auto& slot = sets[{size, seed}];
  if (auto held = slot.lock()) return held;
  auto made = synthesizeLayerSet(size, seed);
  if (!made) {
    error = made.error().message;
    return nullptr;
  }
  auto set = std::make_shared<const MaterialLayerSet>(std::move(*made));
  slot = set;
  return set;
}

}  // namespace

Result<std::unique_ptr<TerrainMaterials>> TerrainMaterials::create(const Heightfield& field,
                                                                   std::span<const float> sky_visibility,
                                                                   const TerrainMaterialsOptions& options) {
  std::unique_ptr<TerrainMaterials> m(new TerrainMaterials());
  m->field_ = &field;
  m->options_ = options;
  std::string error;
  const auto set = options.layers ? options.layers : sharedLayerSet(options.layerSize, options.seed, error);
  if (!set) return Error{error};
  m->layers_ = set;
  if (sky_visibility.size() == field.sampleCount())
    m->sky_visibility_.assign(sky_visibility.begin(), sky_visibility.end());
  m->splat_ = computeSplatMap(field, m->sky_visibility_,
                              options.rules.value_or(rulesForRelief(field.minHeight(), field.maxHeight())), 0,
                              options.worldOrigin_m);
  if (options.userSplat) m->splat_ = applyUserSplatMap(*options.userSplat, m->splat_);
  m->colour_ = computeColourMap(m->splat_, m->layers_->meanAlbedo);

  const int w = field.width(), h = field.height();
  m->splat0_ = perSampleTexture(GL_RGBA8, w, h, m->splat_.layers0123.data(), false);
  m->splat1_ = perSampleTexture(GL_RGBA8, w, h, m->splat_.layers4567.data(), false);
  m->colour_texture_ = perSampleTexture(GL_SRGB8_ALPHA8, w, h, m->colour_.data(), true);
  m->gpu_bytes_ = field.sampleCount() * (8 + 4 * 4 / 3);
  if (options.holes) {
    if (options.holes->size() != field.sampleCount())
      return Error{fmt::format("terrain materials: the hole mask has {} samples, the terrain {}",
                               options.holes->size(), field.sampleCount())};
    std::vector<std::uint8_t> texels(field.sampleCount());
    for (std::size_t k = 0; k < texels.size(); ++k) texels[k] = (*options.holes)[k] ? 255 : 0;
    m->holes_ = createTexture2D(GL_TEXTURE_2D, GL_R8, w, h);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    glTextureSubImage2D(m->holes_.id(), 0, 0, 0, w, h, GL_RED, GL_UNSIGNED_BYTE, texels.data());
    glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
    m->gpu_bytes_ += field.sampleCount();
  }
  m->ubo_ = createBuffer(sizeof(MaterialBlock), nullptr, GL_DYNAMIC_STORAGE_BIT);
  m->far_ubo_ = createBuffer(sizeof(MaterialBlock), nullptr, GL_DYNAMIC_STORAGE_BIT);
  return m;
}

Status TerrainMaterials::replaceMaps(const Heightfield& field, SplatMap splat, MapTexels colour,
                                     glm::dvec2 world_origin_m) {
  if (holes_) return Error{"terrain materials: a terrain with holes is replaced with its mask (stageMaps)"};
  StagedUploads uploads;
  if (Status s = stageMaps(field, std::move(splat), std::move(colour), world_origin_m, {}, uploads); !s)
    return s;
  uploads.step(std::numeric_limits<std::size_t>::max());
  commitStagedMaps();
  return Ok{};
}

Status TerrainMaterials::stageMaps(const Heightfield& field, SplatMap splat, MapTexels colour,
                                   glm::dvec2 world_origin_m, std::vector<std::uint8_t> holes,
                                   StagedUploads& uploads,
                                   std::vector<std::vector<std::uint32_t>> colour_levels) {
  const int w = field.width(), h = field.height();
  if (w != field_->width() || h != field_->height() || colour.size() != field.sampleCount() ||
      splat.layers0123.size() * sizeof(splat.layers0123[0]) != field.sampleCount() * 4 ||
      splat.layers4567.size() * sizeof(splat.layers4567[0]) != field.sampleCount() * 4)
    return Error{"terrain materials: the replacing field or maps are not of the terrain's size"};
  if (holes_ && holes.size() != field.sampleCount())
    return Error{fmt::format("terrain materials: the replacing hole mask has {} samples, the terrain {}",
                             holes.size(), field.sampleCount())};
  if (!holes_ && !holes.empty())
    return Error{"terrain materials: a hole mask for a terrain created without holes"};
  const int levels = mipLevels(w, h);
  if (!colour_levels.empty()) {
    bool sized = int(colour_levels.size()) == levels - 1;
    for (int l = 1; sized && l < levels; ++l)
      sized = colour_levels[std::size_t(l - 1)].size() ==
              std::size_t(std::max(1, w >> l)) * std::size_t(std::max(1, h >> l));
    if (!sized) return Error{"terrain materials: the colour map's mip levels are not of the terrain's sizes"};
  }
  reserveStaging();
  Staged& st = staged_;
  st.field = &field;
  st.origin = world_origin_m;
  st.splat = std::move(splat);
  st.colour = std::move(colour);
  st.colour_levels = std::move(colour_levels);
  st.holes = std::move(holes);
  uploads.add({st.splat0.id(), w, h, GL_RGBA, GL_UNSIGNED_BYTE, 4, st.splat.layers0123.data()});
  uploads.add({st.splat1.id(), w, h, GL_RGBA, GL_UNSIGNED_BYTE, 4, st.splat.layers4567.data()});
  uploads.add({st.colour_texture.id(), w, h, GL_RGBA, GL_UNSIGNED_BYTE, 4, st.colour.data(), 0,
               st.colour_levels.empty()});
  for (int l = 1; l < levels && !st.colour_levels.empty(); ++l)
    uploads.add({st.colour_texture.id(), std::max(1, w >> l), std::max(1, h >> l), GL_RGBA, GL_UNSIGNED_BYTE,
                 4, st.colour_levels[std::size_t(l - 1)].data(), l});
  if (holes_) uploads.add({st.holes_texture.id(), w, h, GL_RED, GL_UNSIGNED_BYTE, 1, st.holes.data()});
  return Ok{};
}

void TerrainMaterials::reserveStaging() {
  Staged& st = staged_;
  if (st.splat0) return;
  const int w = field_->width(), h = field_->height();  // the second set, same sizes and formats as the first
  st.splat0 = createTexture2D(GL_TEXTURE_2D, GL_RGBA8, w, h);
  st.splat1 = createTexture2D(GL_TEXTURE_2D, GL_RGBA8, w, h);
  st.colour_texture = createTexture2D(GL_TEXTURE_2D, GL_SRGB8_ALPHA8, w, h, mipLevels(w, h));
  if (holes_) st.holes_texture = createTexture2D(GL_TEXTURE_2D, GL_R8, w, h);
  gpu_bytes_ += field_->sampleCount() * (8 + 4 * 4 / 3 + (holes_ ? 1 : 0));
}

void TerrainMaterials::commitStagedMaps() {
  Staged& st = staged_;
  if (!st.field) return;
  field_ = st.field;
  st.field = nullptr;
  options_.worldOrigin_m = st.origin;  // the next update's Material block
  slopes_.reset();
  streamed_ = true;
  std::swap(splat_, st.splat);
  std::swap(colour_, st.colour);
  std::swap(splat0_, st.splat0);
  std::swap(splat1_, st.splat1);
  std::swap(colour_texture_, st.colour_texture);
  if (holes_) std::swap(holes_, st.holes_texture);
  st.holes.clear();
  st.colour_levels.clear();
  sky_visibility_.clear();
  normals_.clear();
  have_light_ = false;
}

void TerrainMaterials::ensureLayers() {
  if (layer_albedo_) return;
  const int n = layers_->size;
  const int levels = mipLevels(n, n);
  Texture albedo = createTexture(GL_TEXTURE_2D_ARRAY), normal = createTexture(GL_TEXTURE_2D_ARRAY);
  glTextureStorage3D(albedo.id(), levels, GL_SRGB8_ALPHA8, n, n, kMaterialLayers);
  glTextureStorage3D(normal.id(), levels, GL_RG8, n, n, kMaterialLayers);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 2);
  for (int l = 0; l < kMaterialLayers; ++l) {
    const MaterialLayerImages& img = layers_->layers[std::size_t(l)];
    glTextureSubImage3D(albedo.id(), 0, 0, 0, l, n, n, 1, GL_RGBA, GL_UNSIGNED_BYTE, img.albedoHeight.data());
    glTextureSubImage3D(normal.id(), 0, 0, 0, l, n, n, 1, GL_RG, GL_UNSIGNED_BYTE, img.normal.data());
  }
  glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
  glGenerateTextureMipmap(albedo.id());
  glGenerateTextureMipmap(normal.id());
  setTiledFiltering(albedo.id());
  setTiledFiltering(normal.id());
  layer_albedo_ = std::move(albedo);
  layer_normal_ = std::move(normal);
  gpu_bytes_ += std::size_t(n) * std::size_t(n) * kMaterialLayers * 6 * 4 / 3;
}

void TerrainMaterials::bakeLightMap(const TerrainMaterialsFrame& f, std::span<const float> sky_visibility) {
  if (normals_.empty()) {
    normals_.resize(field_->sampleCount());
    computeNormalMap(*field_, {}, normals_);
    light_.resize(field_->sampleCount());
  }
  // I_L and I_a as unit channels: R holds the sun's term, G the sky's; the shader colours them.
  LightMapParams p;
  p.sunDirection = f.sunDirection;
  p.sunColor = {1.0f, 0.0f, 0.0f};
  p.ambientColor = {0.0f, 1.0f, 0.0f};
  const std::span<const float> sun =
      f.sunVisibility.size() == field_->sampleCount() ? f.sunVisibility : std::span<const float>{};
  computeLightMap(normals_, sun, sky_visibility, p, light_);
  const int w = field_->width(), h = field_->height();
  if (!light_map_) {
    light_map_ = createTexture2D(GL_TEXTURE_2D, GL_RGBA8, w, h);
    gpu_bytes_ += field_->sampleCount() * 4;
  }
  glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
  glTextureSubImage2D(light_map_.id(), 0, 0, 0, w, h, GL_RGBA, GL_UNSIGNED_BYTE, light_.data());
  ++light_map_bakes_;
}

double TerrainMaterials::update(const TerrainMaterialsFrame& f) {
  const auto t0 = std::chrono::steady_clock::now();
  bool worked = false;
  if (f.mode == MaterialMode::Splat && !layer_albedo_) {
    ensureLayers();
    worked = true;
  }
  if (f.mode == MaterialMode::Detail && !detail_) {
    const int n = 256;
    const auto texels = synthesizeDetailTexture(n, options_.seed);
    detail_ = createTexture2D(GL_TEXTURE_2D, GL_R8, n, n, mipLevels(n, n));
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    glTextureSubImage2D(detail_.id(), 0, 0, 0, n, n, GL_RED, GL_UNSIGNED_BYTE, texels.data());
    glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
    glGenerateTextureMipmap(detail_.id());
    setTiledFiltering(detail_.id());
    gpu_bytes_ += std::size_t(n) * std::size_t(n) * 4 / 3;
    worked = true;
  }
  if (f.mode == MaterialMode::Splat && !detail_) {  // splat's macro variation reads the detail texture too
    TerrainMaterialsFrame detail = f;
    detail.mode = MaterialMode::Detail;
    detail.lighting = TerrainLightingModel::PerPixel;
    update(detail);
  }
  if (f.lighting == TerrainLightingModel::LightMap &&
      (!have_light_ || f.sunDirection != light_sun_ || f.sunVisibilityVersion != light_version_)) {
    bakeLightMap(f, sky_visibility_);
    have_light_ = true;
    light_sun_ = f.sunDirection;
    light_version_ = f.sunVisibilityVersion;
    worked = true;
  }

  MaterialBlock u{};
  // The texture coordinates at the field's world origin, reduced in doubles to 0..1 (the textures repeat).
  const auto uv_origin = [&](float repeats_per_m) {
    const glm::dvec2 t = options_.worldOrigin_m * double(repeats_per_m);
    return glm::vec2(t - glm::floor(t));
  };
  for (int l = 0; l < kMaterialLayers; ++l) {
    const float inv = 1.0f / layers_->tile_m[std::size_t(l)];
    u.layerTileInv[l / 4][l % 4] = inv;
    const glm::vec2 o = uv_origin(inv);
    u.layerUvOrigin[l / 2][2 * (l % 2)] = o.x;
    u.layerUvOrigin[l / 2][2 * (l % 2) + 1] = o.y;
  }
  u.mode = int(f.mode);
  u.lighting = int(f.lighting);
  u.splatNear_m = options_.splatNear_m;
  u.splatFar_m = std::max(options_.splatFar_m, options_.splatNear_m + 1.0f);
  u.detailTileInv = 1.0f / options_.detailTile_m;
  u.macroTileInv = 1.0f / 97.0f;
  u.detailUvOrigin = glm::vec4(uv_origin(u.detailTileInv), uv_origin(u.macroTileInv));
  {
    const glm::dvec2 cells = options_.worldOrigin_m / KRAJINA_SPLAT_SWITCH_CELL_M,
                     period(KRAJINA_SPLAT_SWITCH_PERIOD);  // splat.glsl's copySwitch
    u.switchOrigin = glm::vec4(glm::vec2(cells - period * glm::floor(cells / period)), 0.0f, 0.0f);
  }
  u.heightBlendDepth = 0.2f;
  u.biplanarBelow = kBiplanarBelow;
  glNamedBufferSubData(ubo_.id(), 0, sizeof(u), &u);
  mode_ = f.mode;
  if (f.mode == MaterialMode::Splat) {
    u.mode = int(MaterialMode::Texture);
    glNamedBufferSubData(far_ubo_.id(), 0, sizeof(u), &u);
  }
  return worked ? msSince(t0) : 0.0;
}

float TerrainMaterials::farFieldFrom_m() const {
  return mode_ == MaterialMode::Splat ? std::max(options_.splatFar_m, options_.splatNear_m + 1.0f)
                                      : std::numeric_limits<float>::infinity();
}

const SlopeBounds* TerrainMaterials::slopeBounds() {
  // A streamed terrain's windows go without: their bounds (20–25 ms at 2049²) would be made on the render
  // thread at every move.
  if (mode_ != MaterialMode::Splat || streamed_) return nullptr;
  if (!slopes_) slopes_.emplace(*field_);
  return &*slopes_;
}

void TerrainMaterials::addFarFieldInputs(Pass& pass) const {
  // Without the layer arrays and the detail texture, which the texture mode does not read: llvmpipe pays
  // for a bound texture's sampling in a branch not taken.
  addTextures(pass.uniforms(KRAJINA_UBO_MATERIAL, far_ubo_.id()), false);
}

void TerrainMaterials::addInputs(Pass& pass) const {
  addTextures(pass.uniforms(KRAJINA_UBO_MATERIAL, ubo_.id()), true);
}

void TerrainMaterials::addTextures(Pass& pass, bool layers) const {
  pass.read(KRAJINA_TEX_SPLAT0, splat0_.id())
      .read(KRAJINA_TEX_SPLAT1, splat1_.id())
      .read(KRAJINA_TEX_COLOUR_MAP, colour_texture_.id());
  if (holes_) pass.read(KRAJINA_TEX_HOLES, holes_.id());
  if (light_map_) pass.read(KRAJINA_TEX_LIGHT_MAP, light_map_.id());
  if (!layers) return;
  if (layer_albedo_)
    pass.read(KRAJINA_TEX_LAYER_ALBEDO, layer_albedo_.id())
        .read(KRAJINA_TEX_LAYER_NORMAL, layer_normal_.id());
  if (detail_) pass.read(KRAJINA_TEX_DETAIL, detail_.id());
}

std::size_t TerrainMaterials::gpuBytes() const {
  return gpu_bytes_ + 2 * sizeof(MaterialBlock);
}

}  // namespace krajina::gl
