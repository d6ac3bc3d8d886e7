// `--infinite` (render, view, bench flight): the built-in generator as an endless tiled world
// (core/procedural_tiles.h), and `--tiles`: a heightmap larger than memory (a GDAL raster, mosaic VRT or
// directory of .hgt tiles; core/gdal_tiles.h), streamed through the tile cache into a resident window around
// the camera (core/tile_window.h). The camera lives in world coordinates (doubles, without bound); the
// renderer and the LOD method see the current window's field, whose sample (0, 0) is at the window's origin:
// toLocal() moves the camera into it. When the window moves, its CDLOD quadtree and the materials' splat and
// colour maps are made on the window's worker thread; the frame only uploads (Renderer::replaceTerrain).
//
// Under --tiles the world's coordinates are the whole-loaded map's (sample (i, j) of the raster at
// (i·spacing, j·spacing)), so --camera means the same with and without --tiles, and the window stays over the
// raster. Only CDLOD streams: its drawer reads the heights from the texture, so a new window is a new texture
// and quadtree. The other methods draw a static mesh of the whole map (or, for the rings, bake for minutes)
// and refuse --infinite. Ambient occlusion is baked per tile by the loaders, over the tile and a border of
// kSkyVisibilityBorder samples (core/tile_bakes.h), and assembled into each window; exact shadows are swept
// over the whole window on its worker for the sun of the last frame (casters beyond the window's edge are
// missed), the GPU shadow map renders the window. There is no hydraulic erosion (tiles are eroded alone or
// not at all; procedural_tiles.h).
#pragma once

#include <memory>
#include <optional>
#include <string>

#include <glm/vec3.hpp>

#include "app.h"
#include "far_field_stream.h"
#include "krajina/core/tile_window.h"
#include "krajina/gl/renderer.h"
#include "render_common.h"
#include "scene_options.h"

namespace krajina::app {

struct InfiniteOptions {
  bool enabled = false;  // --infinite
  bool tiles = false;    // --tiles: the heightmap path streamed
  bool streams() const { return enabled || tiles; }
  bool start_at_flight = false;  // no --camera: the window starts at flightStart() (bench flight)
  int tile_samples = 129;        // --tile-size
  int window_tiles = 16;         // --window-tiles
  double cache_mib = 128;        // --tile-cache-mib
  int loader_threads = 1;        // --tile-threads
  double upload_mib = 4;         // --tile-upload-mib: a window move's uploads per frame; 0: all in one frame
  // Not a flag: the scene's ambient occlusion (--no-ao, [lighting]); on, each tile's sky visibility is baked
  // by the loaders with a border of kSkyVisibilityBorder samples (core/tile_bakes.h).
  bool ambient_occlusion = true;
  int far_field = 3;        // --far-field: the coarse window's level (0: none; far_field_stream.h)
  int far_field_tiles = 8;  // --far-field-tiles: its tiles per side
};
// The neighbours' samples each tile's sky visibility bake sees beyond the tile's edges (core/tile_bakes.h).
inline constexpr int kSkyVisibilityBorder = 64;
void addInfiniteOptions(CLI::App& cmd, InfiniteOptions& opt);

class InfiniteTerrain {
 public:
  // --infinite: the world's tiles from the terrain options' seed, spacing and height range; --tiles: the
  // heightmap's (its spacing, height scale, --nodata-height and --nodata hole apply: with hole each window
  // carries its void mask, drawn as holes by the renderer's KRAJINA_HOLES programs). The window filled around
  // `camera_world` (waits for its tiles; none: the world's origin, or the raster's centre). The method is
  // cdlod (--method naming another is a UsageError, the settings' method is not read); UsageError for bad
  // options, for a heightmap path with --infinite, for none with --tiles and for a raster that cannot be
  // streamed (the source's error: file and what was wrong).
  static std::unique_ptr<InfiniteTerrain> create(AppContext& app, const TerrainOptions& terrain,
                                                 const MethodOptions& method, const InfiniteOptions& options,
                                                 std::optional<glm::dvec2> camera_world_xz);
  ~InfiniteTerrain();

  // The current window as a prepared terrain (field, CDLOD, τ): what a renderer is created from.
  const PreparedTerrain& prepared() const { return prepared_; }
  // The drawn window's origin (a newer window may be uploading: it is drawn from the frame its last slice
  // is uploaded in).
  glm::dvec2 origin_m() const { return shown_.origin_m; }
  Camera toLocal(Camera world) const;
  // The terrain's height under a world position, from the resident window (clamped to it).
  float heightAt(glm::dvec2 world_xz) const;
  // The renderer's options for the streamed terrain: the window's AO from its tiles (InfiniteOptions::
  // ambient_occlusion), materials' rules fixed by the height range.
  gl::RendererOptions rendererOptions(AppContext& app, const ResolvedScene& scene) const;
  // Where `--camera` puts the start (x, z), if it does.
  static std::optional<glm::dvec2> startXZ(const CameraOptions& camera);
  // The start camera in world coordinates: --camera, --yaw, --pitch, --fov, else under --infinite 400 m
  // above the ground at the origin looking east, 15° down, and under --tiles the first view
  // (core/first_view.h) of the window around the raster's centre.
  Camera startCamera(const AppContext& app, const CameraOptions& camera) const;
  // The frame's settings the streamed terrain fixes after applyScene (its shadows and AO are the scene's;
  // AO only where the tiles were baked: InfiniteOptions::ambient_occlusion; the far field has neither);
  // without --fog (or the settings' density) the fog hides the drawn terrain's edge: 20 % of the light left
  // at the nearest edge the camera can have, (tiles/2 − 1) tile extents away — the far field's coarse
  // window's with one (5.2e-5 per m for the default 8 × 10.24 km at level 3), else the fine window's
  // (1.8e-4 per m for the default 16 × 1.28 km).
  // A raster the window holds whole (--tiles) has no window edge to hide: applyScene's fog stays.
  void adjustFrame(const ResolvedScene& scene, gl::FrameSettings& fs) const;
  // After the renderer is made: its layer set colours the windows prepared from now on, and its second set
  // of textures (the next window's: Renderer::reserveStaging) is made now, not at the first move.
  void attach(gl::Renderer& renderer);
  // The far field's part of attach() alone (a single render needs no second set of textures for the fine
  // window): its textures from the current coarse window, attached to the renderer. Nothing without one.
  void attachFarField(gl::Renderer& renderer);
  // Before each frame's render, after update(): the far field's draws for the world camera (nothing without
  // a far field).
  void prepareFrame(const Camera& world_camera, int width_px, int height_px);

  // Per frame, never waits for a load: requests tiles; when the next window is ready, stages it in the
  // renderer (Renderer::stageTerrain) and uploads at most --tile-upload-mib of it per call; the frame whose
  // call uploads its last slice draws it: the LOD method is swapped and update returns true (the window
  // moved). Until then the old window is drawn. A window made while another uploads waits for it (a newer
  // one replaces it). Throws InternalError if the renderer refuses a window.
  bool update(glm::dvec3 camera_world, gl::Renderer& renderer);
  // The bytes the last update() uploaded (Renderer::uploadStaged's), 0 when none.
  std::size_t lastUploadBytes() const { return last_upload_bytes_; }

  // The straight flight's start (bench flight --path straight): the origin 20 % of the height range above
  // the highest possible peak (--infinite), or half a window in from the raster's west edge (at most its
  // middle) on its middle row, 15 % of its relief above its highest sample (--tiles).
  glm::dvec3 flightStart() const;
  // The raster's extent in metres (--tiles); none for the endless world.
  std::optional<glm::dvec2> worldExtent_m() const { return world_extent_m_; }

  const TileCache& cache() const { return *cache_; }
  // The far field (--far-field), if drawn: none with --far-field 0, for a raster the window holds whole, and
  // with --nodata hole (its coarse tiles carry no void masks).
  const FarFieldStream* farField() const { return far_.get(); }
  const TileWindow& window() const { return *window_; }
  std::string describe() const;

 private:
  InfiniteTerrain() = default;
  void fillAt(glm::dvec2 world_xz);  // fills the window around a world position (waits)
  void stage(WindowContents w, gl::Renderer& renderer);
  struct Impl;
  std::shared_ptr<Impl> impl_;
  std::unique_ptr<TileCache> cache_;
  std::unique_ptr<TileWindow> window_;
  std::unique_ptr<FarFieldStream> far_;  // after window_: destroyed first
  PreparedTerrain prepared_;
  WindowContents shown_;                  // the window drawn
  std::optional<WindowContents> staged_;  // the window uploading (held: the renderer reads its field)
  std::optional<WindowContents> queued_;  // a window made while staged_ uploads
  std::size_t upload_budget_bytes_ = 0;   // per update(); SIZE_MAX for --tile-upload-mib 0
  std::size_t last_upload_bytes_ = 0;
  float min_height_m_ = 0.0f, max_height_m_ = 0.0f;  // the world's (--infinite: 0 .. the height range)
  std::optional<glm::dvec2> world_extent_m_;
  double window_extent_m_ = 0.0;        // --tiles: the window's side in metres
  std::optional<double> latitude_deg_;  // --tiles: a georeferenced raster's (the materials' lines)
  bool raster_fits_ = false;            // --tiles: the window holds the whole raster
  bool ambient_occlusion_ = false;      // the tiles carry their sky visibility
};

}  // namespace krajina::app
