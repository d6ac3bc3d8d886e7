// clang-format off
// The splat cache's layout (a texture clipmap: Tanner, Migdal & Jones 1998, "The Clipmap: a virtual mipmap";
// the texture-space caches of procedural/adaptive virtual texturing): the result of texture splatting
// (gl/shaders/splat.glsl) kept in texture space around the camera, so the terrain's pixels read it back
// (4 bilinear fetches) instead of evaluating the layers (up to 12 fetches) every frame. Core only does the
// bookkeeping; gl/splat_cache.h fills and reads the textures.
//
// Levels: level ℓ ≥ 0 has texels of t_ℓ = t0·2^ℓ metres; world texel g = (gx, gz) of level ℓ covers
//   [g·t_ℓ, (g + 1)·t_ℓ) in the field's local metres (x, z), its centre at (g + 0.5)·t_ℓ.
// Windows: level ℓ holds the n × n texels [o_ℓ, o_ℓ + n)², o_ℓ = snap(floor(c/t_ℓ)) − n/2 for the camera's
//   ground position c, snap rounding down to a multiple of `snap` texels (so a move rewrites strips at least
//   `snap` wide, not a line per frame).
// Toroidal addressing: world texel g lives at texel address g mod n (n a power of two: g & (n − 1)), so a
//   move rewrites only the texels the new window brings in — at most 2 rectangles per move (an L-shape), all
//   n² when the move is n texels or more on either axis (splatCacheStaleRects); each rectangle is at most 4
//   pieces in address space (splatCacheToroidal).
// Slots: the GPU holds `slots` levels (a texture array's layers); level ℓ lives in slot ℓ mod slots, so the
//   active range [first, last] can slide with the camera's height and only the level it brings in is refilled.
//   first: the finest level whose texel is at most the nearest ground's pixel footprint (height above the
//   ground × the pixel's angle): a finer one would only be minified; last: at most first + slots − 1
//   (lastLevel: the first level whose half window reaches `reach_m`; gl::SplatCache asks it for the splat's
//   reach, its far field, and adds one level for grazing footprints there).
// Schedule: per frame, coarse levels first, at most `budget` texels (0: no limit): a level whose move fits what
//   is left of the budget moves (its stale rectangles are filled), one that does not lags where it is and
//   stays valid for the window it holds; a level whose move can never fit (larger than the whole budget), or
//   that was just assigned to its slot, is refilled whole, in rows, over as many frames as it takes, and is
//   not valid (not read) until its last row is filled. A refill the camera would outrun is not spent on: at
//   the camera's last move (texels of that level a frame) and the budget's rows a frame, a refill that would
//   end more than n/4 texels off the camera's window is not started this frame (a level that cannot keep up
//   with the camera stays invalid and the pixels read the coarser levels, rather than filling texels nobody
//   reads); one started goes on while it would end within n/2, else it starts again where the camera is.
// clang-format on
#pragma once

#include <cstddef>
#include <optional>
#include <vector>

#include <glm/vec2.hpp>

#include "krajina/core/result.h"

namespace krajina {

struct SplatCacheParams {
  int texels = 1024;                   // n, texels per level side: a power of two, 16..4096
  int slots = 9;                       // levels held at once (texture array layers), 1..16
  double finestTexel_m = 1.0 / 128.0;  // t0: level 0's texel, (0, 1000] metres
  int snap = 8;                        // windows move in steps of this many texels: a power of two, 1..n/4
};

// World texels [lo, hi) of one level (or, for a toroidal piece, texel addresses).
struct TexelRect {
  glm::ivec2 lo{0}, hi{0};
  std::size_t area() const {
    return hi.x > lo.x && hi.y > lo.y ? std::size_t(hi.x - lo.x) * std::size_t(hi.y - lo.y) : 0;
  }
};

// A part of a world rectangle that is contiguous in address space: address a holds world texel
// a − address.lo + world_lo.
struct ToroidalPiece {
  TexelRect address;
  glm::ivec2 world_lo{0};
};

class SplatCacheLayout {
 public:
  // Errors name the parameter and its allowed range.
  static Result<SplatCacheLayout> make(const SplatCacheParams& params);
  const SplatCacheParams& params() const { return p_; }
  int texels() const { return p_.texels; }
  int slots() const { return p_.slots; }
  double texel_m(int level) const;
  // Level `level`'s window's lower corner (world texels) for the camera's ground position (local metres).
  glm::ivec2 origin(int level, glm::dvec2 ground_m) const;
  // The finest active level for a camera `height_m` above the ground under it whose pixels subtend
  // `pixel_angle_rad` and whose steepest view ray points `steepest_down_rad` below the horizon: the nearest
  // visible ground (flat at the height under the camera) is seen at that angle, with a footprint of
  // height · angle / sin²(steepest) along its longer axis (at least 10°; at most 90°: straight down).
  int firstLevel(double height_m, double pixel_angle_rad,
                 double steepest_down_rad = 1.5707963267948966) const;
  // The same with hysteresis: `previous` (−1: none) stays while the footprint's fractional level lies within
  // `margin` levels of [previous, previous + 1), so a camera hovering at a level's boundary does not swap a
  // slot's level back and forth (each swap refills a whole level, n² texels).
  int firstLevel(double height_m, double pixel_angle_rad, double steepest_down_rad, int previous,
                 double margin) const;
  // The first level from `first` whose half window reaches `reach_m`, at most first + slots − 1.
  int lastLevel(int first, double reach_m) const;

 private:
  SplatCacheParams p_;
};

// The world texels of the window at `to` that the window at `from` did not hold (n × n windows): empty when
// they are equal, the whole window when they share nothing, else at most 2 rectangles.
void splatCacheStaleRects(int n, glm::ivec2 from, glm::ivec2 to, std::vector<TexelRect>& out);
// A world rectangle (at most n × n) cut where its addresses wrap: at most 4 pieces, appended.
void splatCacheToroidal(int n, const TexelRect& world, std::vector<ToroidalPiece>& out);

class SplatCacheSchedule {
 public:
  explicit SplatCacheSchedule(const SplatCacheLayout& layout);

  struct Slot {
    int level = -1;        // the level the slot holds (or is being refilled with); −1: none
    bool valid = false;    // its texels are the window at `origin`
    glm::ivec2 origin{0};  // the window held (valid) or being filled (refilling)
    int rowsFilled = 0;    // refilling: rows [0, rowsFilled) of the window are filled
  };
  // One rectangle of world texels of `level` to compute into slot `slot`.
  struct Fill {
    int level = 0;
    int slot = 0;
    TexelRect world;
  };

  // Plans this frame's fills for levels [first, last] (last − first < slots) around the camera's ground
  // position, coarse levels first, at most `budget` texels (0: no limit), appending them to `out` and
  // updating the slots as if they were done. Returns the texels planned.
  std::size_t plan(glm::dvec2 ground_m, int first, int last, std::size_t budget, std::vector<Fill>& out);
  // Forgets every slot (the terrain under the cache changed).
  void invalidate();
  const Slot& slot(int s) const { return slots_[std::size_t(s)]; }
  int slotOf(int level) const { return level % layout_.slots(); }
  const SplatCacheLayout& layout() const { return layout_; }

 private:
  SplatCacheLayout layout_;
  std::vector<Slot> slots_;
  std::optional<glm::dvec2> last_ground_;  // the camera's ground position at the last plan
};

}  // namespace krajina
