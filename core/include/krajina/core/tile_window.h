// The resident window of an infinite (or larger than memory) tiled terrain: a square of tiles around the
// camera, assembled into one Heightfield that every LOD method, the renderer and the bakes take as they take
// a loaded map. The world's coordinates are doubles; each window's field has its own origin (its sample
// (0, 0) at origin_m), so everything downstream keeps working in small float coordinates near the camera.
//
//   update(camera)  every frame, never waits: requests the window's tiles and a prefetch ring around it from
//                   the cache, nearest the camera first. When the camera has left the current window's centre
//                   tile and every tile of the window centred on it is resident, a worker thread assembles
//                   that window into a new field and runs the caller's prepare step on it (build a LOD
//                   method, the materials' maps: whatever must not cost the frame); a later update() finds it
//                   done and makes it current (returns true). Until then the current window stays: the camera
//                   still has half a window of terrain around it.
//   fill(camera)    start-up: centres the window on the camera, waits for its tiles and prepares it on the
//                   calling thread.
#pragma once

#include <cstdint>
#include <functional>
#include <future>
#include <memory>
#include <optional>
#include <vector>

#include <glm/vec2.hpp>

#include "krajina/core/heightfield.h"
#include "krajina/core/result.h"
#include "krajina/core/tile_cache.h"

namespace krajina {

struct TileWindowOptions {
  int tiles = 8;     // tiles per side of the window: (tiles·(samples−1) + 1)² samples
  int prefetch = 2;  // rings of tiles requested around the window, so a move finds them resident
  int level = 0;
};

struct WindowContents {
  std::shared_ptr<const Heightfield> field;
  glm::dvec2 origin_m{0.0};        // world x, z of the field's sample (0, 0)
  TileKey first;                   // the window's north-west tile
  std::shared_ptr<void> prepared;  // what the prepare step made for this window (the caller's type)
  // With TileLayout::voidMasks: one byte per field sample, row-major, 255 where the source had no data, 0
  // elsewhere (the renderer's hole texels as they are: TerrainMaterialsOptions::holes); else null.
  std::shared_ptr<const std::vector<std::uint8_t>> voids;
  // With TileLayout::skyVisibility: the tiles' sky visibility (core/tile_bakes.h) per field sample,
  // row-major, in [0, 1] (the renderer's texels as they are); else null.
  std::shared_ptr<const std::vector<float>> skyVisibility;
};

class TileWindow {
 public:
  // Runs on the worker (and in fill on the caller's thread) for each new window; an Error drops the window.
  using Prepare = std::function<Result<std::shared_ptr<void>>(const WindowContents&)>;

  // Errors: tiles outside [2, 64]; prefetch outside [0, 16]; a level the layout has not; a cache whose cap
  // holds fewer tiles than the window and its prefetch rings.
  static Result<std::unique_ptr<TileWindow>> create(TileCache& cache, const TileWindowOptions& options,
                                                    Prepare prepare = {});
  ~TileWindow();  // waits for a window being prepared

  const WindowContents& current() const { return current_; }
  double tileExtent_m() const { return cache_.layout().tileExtent_m(options_.level); }
  // The window's samples per side; a window spanning a finite world is cut at its last sample (coverage()).
  int samplesPerSide() const { return options_.tiles * (cache_.layout().samples - 1) + 1; }
  std::uint64_t shifts() const { return shifts_; }  // times the window moved (not counting fill)
  // The last prepare error (a window dropped), if any.
  const std::optional<std::string>& lastError() const { return last_error_; }

  // Returns true when the current window changed this call.
  bool update(glm::dvec2 camera_xz_m);
  // Blocks until a window being prepared is done (tests, headless renders); the next update() takes it.
  void waitForPending();
  // Errors: a tile of the window failed to load (its error), the prepare step's.
  Status fill(glm::dvec2 camera_xz_m);

 private:
  TileWindow(TileCache& cache, const TileWindowOptions& options, Prepare prepare);
  TileKey firstTileFor(glm::dvec2 camera_xz_m) const;
  void requestAround(glm::dvec2 camera_xz_m, const TileKey& first);
  bool allResident(const TileKey& first) const;
  // The window from `first`; an Error when a tile is not resident (evicted meanwhile) or prepare failed.
  Result<WindowContents> make(const TileKey& first) const;

  TileCache& cache_;
  TileWindowOptions options_;
  Prepare prepare_;
  WindowContents current_;
  std::optional<std::future<Result<WindowContents>>> pending_;
  std::optional<std::string> last_error_;
  std::uint64_t shifts_ = 0;
};

}  // namespace krajina
