// The far field of `--infinite` and `--tiles` (`--far-field LEVEL`, core/far_field.h, gl/far_field.h): a
// second window of the same tile source at a coarser level, `--far-field-tiles` of its tiles a side, with its
// own tile cache (exactly what the window and its prefetch ring need, beside --tile-cache-mib's), loaded and
// prepared in the background like the fine window (its CDLOD quadtree and colour map on its worker) and
// staged into the far field's second set of textures in the frames where the fine window uploads nothing.
// Per frame the coarse window's CDLOD selection loses the draws under the fine window (cullInsideHole) and
// the rest is drawn beyond it (the renderer's "terrain beyond the window" pass).
#pragma once

#include <memory>
#include <string>

#include "krajina/core/camera.h"
#include "krajina/core/tile_window.h"
#include "krajina/gl/far_field.h"
#include "krajina/gl/renderer.h"

namespace krajina::app {

class FarFieldStream {
 public:
  // Fills the coarse window around camera_world_xz (waits for its tiles). Throws UsageError when the
  // source has no such level, a tile fails, or the coarse window would not hold the fine one with a coarse
  // tile to spare on every side (fine_tiles + 2·2^level > tiles·2^level).
  // Its windows' prepare step (on its worker): their CDLOD quadtree (config) and, once attach() gave the
  // materials, their splat and colour maps; nothing else (no bakes: the far field is lit without them).
  static std::unique_ptr<FarFieldStream> create(std::shared_ptr<const TileSource> source, int level,
                                                int tiles, int fine_tiles, const LodConfig& config,
                                                glm::dvec2 camera_world_xz);
  ~FarFieldStream();

  // After the renderer is made: the far field's textures from the current coarse window (materials: the
  // renderer's options, anchored at the coarse window's origin; their rules colour the windows to come),
  // attached to the renderer.
  void attach(gl::Renderer& renderer, gl::TerrainMaterialsOptions materials);
  // Per frame, never waits: the coarse window's requests and moves; with may_upload, at most budget_bytes
  // of a staged coarse window. Returns the bytes uploaded.
  std::size_t update(glm::dvec2 camera_world_xz, std::size_t budget_bytes, bool may_upload);
  // The frame's far draws for the world camera, the fine window drawn at fine_origin_m with fine_field.
  void prepareFrame(const Camera& world_camera, glm::dvec2 fine_origin_m, const Heightfield& fine_field,
                    int width_px, int height_px, double error_px);

  // The nearest the camera comes to the coarse window's edge: (tiles/2 − 1) coarse tiles.
  double edge_m() const;
  std::uint64_t triangles() const { return list_.triangles; }
  const TileCache& cache() const { return *cache_; }
  const TileWindow& window() const { return *window_; }
  glm::dvec2 origin_m() const { return shown_.origin_m; }
  int level() const { return level_; }
  std::string describe() const;

 private:
  FarFieldStream() = default;
  void stage(WindowContents w);

  int level_ = 0;
  std::unique_ptr<TileCache> cache_;
  std::unique_ptr<TileWindow> window_;
  std::unique_ptr<gl::FarFieldTerrain> gpu_;
  struct Shared;  // what the worker's prepare step reads: the CDLOD config, the materials once attached
  std::shared_ptr<Shared> shared_;
  WindowContents shown_;
  std::optional<WindowContents> staged_, queued_;
  DrawList list_;
};

}  // namespace krajina::app
