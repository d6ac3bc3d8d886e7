// The splat cache on the GPU (core/splat_cache.h's layout and schedule): texture splatting's result kept in
// a texture clipmap around the camera, so the terrain's pixels read 4 bilinear texels (splat_cache.glsl)
// instead of evaluating up to 12 layer reads each (splat.glsl). --splat-cache on|off.
//
//   albedo   GL_TEXTURE_2D_ARRAY, RGBA8, n × n × slots, GL_REPEAT (toroidal), bilinear, no mips (the levels
//            are the mips): the square root of the splat's linear albedo, the macro variation in it (a
//            gamma-2 encoding, squared where read: its step is within 1.45× of sRGB's down to a linear 0.003,
//            finer below 0.0015; filtered in that encoding, so a bilinear read between contrasting texels
//            is a little darker than sRGB's linear filtering)
//   tilt     the same format: the layers' normal tilt (view independent), (tilt · 127 + 127) / 255, so that
//            no tilt is a whole byte (127)
//            Both are plain 8-bit unorm formats, which llvmpipe filters in its fast 8-bit path (sRGB and
//            RGB10_A2 take its float path): the near pass 0.89–0.98× and the fill 0.87–0.94× by CPU.
//   fill     its own pass per slot with texels to fill ("splat cache fill"): splat_cache_fill.frag into the
//            slot's layers through a scissor per toroidal piece, reading what the terrain's splat reads
//            (TerrainMaterials' inputs, the heights)
//
// Per frame (update): the active levels from the camera's height above the ground under it and the frame's
// pixel angle (SplatCacheLayout::firstLevel, then every slot), the schedule's fills for this frame within the
// budget (coarse levels first), then the SplatCache block (uniform_blocks.h) that says which levels are valid
// where (a level that is not valid gets the next valid coarser one's entry, so its pixels read that one). The
// cache is in the field's local metres: a new field (a streamed window's move) invalidates it.
// Memory: slots · n² · 8 bytes (72 MiB at the default n = 1024, 9 slots).
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include <glm/vec3.hpp>

#include "krajina/core/heightfield.h"
#include "krajina/core/result.h"
#include "krajina/core/splat_cache.h"
#include "krajina/gl/objects.h"
#include "krajina/gl/pass.h"

namespace krajina::gl {

class TerrainLighting;
class TerrainMaterials;

struct SplatCacheFrame {
  glm::dvec3 camera_m{0.0};                      // the field's local metres
  double pixelAngle_rad = 0.0;                   // one pixel of the frame, vertically
  double steepestDown_rad = 1.5707963267948966;  // the frame's steepest view ray below the horizon
  std::size_t budget_texels = 0;  // at most this many texels filled this frame; 0: every level filled now
};

struct SplatCacheStats {
  std::size_t lastTexels = 0;   // filled by the last update
  std::size_t totalTexels = 0;  // since creation
  int lastFills = 0;            // scissored draws of the last update
  int firstLevel = 0;           // the last update's finest active level
  int validLevels = 0;          // active levels valid after the last update
  double lastCpu_ms = 0.0;  // the last update's CPU time (issuing the fill; its rasterisation is the GPU's)
};

class SplatCache {
 public:
  // blend_texels: a level fades into the next over this many texels inside its window's edge; lod_bias: added
  // to the fractional level the footprint gives (negative: finer; the cache's bilinear read blurs by about
  // half a level beside the direct splat's single trilinear read). Errors: bad parameters
  // (SplatCacheLayout::make), a fill program that does not build.
  static Result<std::unique_ptr<SplatCache>> create(const SplatCacheParams& params, float blend_texels = 8.0f,
                                                    float lod_bias = -0.5f);
  // Fills this frame's texels (runs the fill passes offscreen; the bound framebuffer and viewport stay) and
  // writes the block. materials must have made its layers (TerrainMaterials::update in splat). Returns the
  // number of fill passes run.
  int update(const SplatCacheFrame& frame, const Heightfield& field, const TerrainLighting& lighting,
             const TerrainMaterials& materials);
  // The arrays and the block, for the terrain passes of the KRAJINA_SPLAT_CACHE programs.
  void addInputs(Pass& pass) const;
  // Forgets every level (the field under the cache changed).
  void invalidate() { schedule_.invalidate(); }
  std::size_t gpuBytes() const;
  const SplatCacheStats& stats() const { return stats_; }
  const SplatCacheSchedule& schedule() const { return schedule_; }
  const SplatCacheLayout& layout() const { return schedule_.layout(); }
  // Tests: slot s's texels by address, row-major, RGBA8 bytes as GL reads them (albedo: the square root of
  // the linear albedo; tilt: tilt · 127 + 127).
  std::vector<std::uint32_t> readSlot(int slot, bool tilt) const;

 private:
  explicit SplatCache(const SplatCacheLayout& layout) : schedule_(layout) {}
  SplatCacheSchedule schedule_;
  float blend_texels_ = 8.0f;
  float lod_bias_ = -0.5f;
  int first_level_ = -1;  // the last update's finest level (−1: none yet), kept by the hysteresis
  Texture albedo_, tilt_;
  Framebuffer fbo_;
  Program program_;
  Buffer ubo_;
  VertexArray vao_;
  SplatCacheStats stats_;
  std::vector<SplatCacheSchedule::Fill> fills_;
  std::vector<ToroidalPiece> pieces_;
  std::vector<float> piece_texel_m_;  // each piece's level's texel
};

}  // namespace krajina::gl
