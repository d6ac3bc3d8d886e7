// The far field's stream (far_field_stream.h).
#include "far_field_stream.h"

#include <algorithm>
#include <cmath>
#include <mutex>
#include <optional>

#include <fmt/format.h>

#include "app.h"
#include "krajina/core/far_field.h"
#include "window_maps.h"  // kMaxWindowSamples

namespace krajina::app {
namespace {

// What the far field's prepare step makes on its worker.
struct FarWindow {
  std::shared_ptr<CdlodLod> method;
  SplatMap splat;
  MapTexels colour;
  std::vector<std::vector<std::uint32_t>> colour_levels;
  bool has_maps = false;
};

}  // namespace

struct FarFieldStream::Shared {
  LodConfig config;
  std::mutex mutex;
  std::optional<MaterialRules> rules;              // set by attach()
  std::shared_ptr<const MaterialLayerSet> layers;  // set by attach()
};

FarFieldStream::~FarFieldStream() {
  window_.reset();  // its worker first: it reads the cache
}

std::unique_ptr<FarFieldStream> FarFieldStream::create(std::shared_ptr<const TileSource> source, int level,
                                                       int tiles, int fine_tiles, const LodConfig& config,
                                                       glm::dvec2 camera) {
  const int r = 1 << level;
  if (fine_tiles + 2 * r > tiles * r)
    throw UsageError(fmt::format(
        "--far-field {}: its window of {} tiles at level {} spans {} fine tiles, which must exceed the fine "
        "window's {} by a coarse tile ({} fine tiles) on each side; raise --far-field-tiles or the level",
        level, tiles, level, tiles * r, fine_tiles, r));
  if (const std::int64_t side = std::int64_t(tiles) * (source->layout().samples - 1) + 1;
      side > kMaxWindowSamples)
    throw UsageError(
        fmt::format("--far-field-tiles {} of {}² samples: a far window of {}² samples; at most {}²", tiles,
                    source->layout().samples, side, kMaxWindowSamples));
  if (level >= source->layout().levels)
    throw UsageError(
        fmt::format("--far-field {}: the tile source has levels 0..{}", level, source->layout().levels - 1));
  std::unique_ptr<FarFieldStream> f(new FarFieldStream());
  f->level_ = level;
  f->shared_ = std::make_shared<Shared>();
  f->shared_->config = config;
  const std::shared_ptr<Shared> shared = f->shared_;
  TileWindow::Prepare prepare = [shared](const WindowContents& w) -> Result<std::shared_ptr<void>> {
    auto out = std::make_shared<FarWindow>();
    out->method = std::make_shared<CdlodLod>();
    if (Status s = out->method->build(*w.field, shared->config); !s) return s.error();
    std::optional<MaterialRules> rules;
    std::shared_ptr<const MaterialLayerSet> layers;
    {
      const std::lock_guard lock(shared->mutex);
      rules = shared->rules;
      layers = shared->layers;
    }
    if (rules && layers) {
      makeWindowMaps(*out, *w.field, *rules, *layers, w.origin_m);
    }
    return std::shared_ptr<void>(std::move(out));
  };
  TileWindowOptions wo;
  wo.tiles = tiles;
  wo.prefetch = 1;
  wo.level = level;
  TileCacheOptions co;  // the window and its prefetch ring, and a tile for the loader to load into
  co.capacityBytes = std::size_t((tiles + 2) * (tiles + 2) + 2) * source->layout().tileBytes();
  auto cache = TileCache::create(std::move(source), co);
  if (!cache) throw UsageError("--far-field: " + cache.error().message);
  f->cache_ = std::move(*cache);
  auto window = TileWindow::create(*f->cache_, wo, std::move(prepare));
  if (!window) throw UsageError("--far-field-tiles: " + window.error().message);
  f->window_ = std::move(*window);
  if (Status s = f->window_->fill(camera); !s) throw UsageError(s.error().message);
  f->shown_ = f->window_->current();
  return f;
}

void FarFieldStream::attach(gl::Renderer& renderer, gl::TerrainMaterialsOptions materials) {
  auto prepared = std::static_pointer_cast<FarWindow>(shown_.prepared);
  materials.holes = nullptr;
  materials.worldOrigin_m = shown_.origin_m;
  materials.layers = renderer.materials().layers();
  {
    const std::lock_guard lock(shared_->mutex);
    shared_->layers = materials.layers;
    shared_->rules =
        materials.rules.value_or(rulesForRelief(shown_.field->minHeight(), shown_.field->maxHeight()));
  }
  auto made = gl::FarFieldTerrain::create(*shown_.field, *prepared->method, materials);
  if (!made) throw InternalError("--far-field: " + made.error().message);
  gpu_ = std::move(*made);
  gpu_->reserveStaging();
  renderer.setFarField(gpu_.get());
}

void FarFieldStream::stage(WindowContents w) {
  auto p = std::static_pointer_cast<FarWindow>(w.prepared);
  if (!p->has_maps) {  // prepared before attach(): made here, once
    makeWindowMaps(*p, *w.field, *shared_->rules, *shared_->layers, w.origin_m);
  }
  if (Status s = gpu_->stage(*w.field, std::move(p->splat), std::move(p->colour), w.origin_m,
                             std::move(p->colour_levels));
      !s)
    throw InternalError("--far-field: " + s.error().message);
  staged_ = std::move(w);
}

std::size_t FarFieldStream::update(glm::dvec2 camera, std::size_t budget, bool may_upload) {
  if (!gpu_) return 0;
  if (window_->update(camera)) {
    if (staged_)
      queued_ = window_->current();
    else
      stage(window_->current());
  }
  if (!staged_ || !may_upload) return 0;
  const std::size_t before = gpu_->stagedBytesLeft();
  const bool done = gpu_->uploadStaged(budget);
  const std::size_t uploaded = before - gpu_->stagedBytesLeft();
  if (done) {
    shown_ = std::move(*staged_);
    staged_.reset();
    if (queued_) {
      stage(std::move(*queued_));
      queued_.reset();
    }
  }
  return uploaded;
}

void FarFieldStream::prepareFrame(const Camera& world_camera, glm::dvec2 fine_origin, const Heightfield& fine,
                                  int w, int h, double error_px) {
  if (!gpu_) return;
  Camera local = world_camera;
  local.position_m.x -= shown_.origin_m.x;
  local.position_m.z -= shown_.origin_m.y;
  auto prepared = std::static_pointer_cast<FarWindow>(shown_.prepared);
  prepared->method->select(View::fromCamera(local, w, h), float(error_px), list_);
  const glm::vec2 offset = glm::vec2(fine_origin - shown_.origin_m);
  const FarFieldHole hole{offset, offset + glm::vec2(fine.extentX(), fine.extentZ())};
  const float spacing = shown_.field->spacing();
  cullInsideHole(list_, hole, 2.0f * spacing, *prepared->method);
  const FarFieldDrop drop = farFieldDrop(spacing, error_px, world_camera.fovY_deg, h);
  glm::vec3 eye(world_camera.position_m);
  eye.x = float(world_camera.position_m.x - fine_origin.x);
  eye.z = float(world_camera.position_m.z - fine_origin.y);
  gpu_->setFrame(list_, offset, hole, drop, eye);
}

double FarFieldStream::edge_m() const {
  const int tiles = window_->samplesPerSide() / (cache_->layout().samples - 1);
  return std::max(1.0, double(tiles) / 2.0 - 1.0) * window_->tileExtent_m();
}

std::string FarFieldStream::describe() const {
  const int tiles = window_->samplesPerSide() / (cache_->layout().samples - 1);
  return fmt::format(
      "far field level {} ({} m a sample), window {}×{} tiles ({:.1f} km), its cache cap {:.1f} MiB", level_,
      cache_->layout().spacingAt(level_), tiles, tiles, double(tiles) * window_->tileExtent_m() / 1000.0,
      double(cache_->capacityBytes()) / 1048576.0);
}

}  // namespace krajina::app
