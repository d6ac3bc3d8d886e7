// Bakes per tile (tile_bakes.h).
#include "krajina/core/tile_bakes.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <vector>

#include <fmt/format.h>

#include "krajina/core/heightfield.h"
#include "krajina/core/sky_visibility.h"

namespace krajina {
namespace {

class SkyVisibilityTiles : public TileSource {
 public:
  SkyVisibilityTiles(std::shared_ptr<const TileSource> inner, const TileSkyVisibilityOptions& o)
      : inner_(std::move(inner)), o_(o), layout_(inner_->layout()) {
    layout_.border = o.keepBorder;
    layout_.skyVisibility = true;
  }

  const TileLayout& layout() const override { return layout_; }
  std::string name() const override { return inner_->name(); }
  std::optional<TileRange> coverage(int level) const override { return inner_->coverage(level); }

  Result<Tile> load(const TileKey& key) const override {
    auto loaded = inner_->load(key);
    if (!loaded) return loaded.error();
    const Tile& in = *loaded;
    const int s = in.samples, B = in.border, stride = in.stride();
    // The patch [px0, px1) × [pz0, pz1) of the stored samples: all of them, or the world's part of them.
    int px0 = 0, px1 = stride, pz0 = 0, pz1 = stride;
    if (const auto c = inner_->coverage(key.level); c && c->samplesX > 0 && c->samplesZ > 0) {
      // Stored sample p of this tile is world sample (key − first tile)·(s − 1) − B + p.
      const std::int64_t wx = (key.x - c->x0) * (s - 1) - B, wz = (key.z - c->z0) * (s - 1) - B;
      px0 = int(std::clamp<std::int64_t>(-wx, 0, stride));
      px1 = int(std::clamp<std::int64_t>(c->samplesX - wx, 0, stride));
      pz0 = int(std::clamp<std::int64_t>(-wz, 0, stride));
      pz1 = int(std::clamp<std::int64_t>(c->samplesZ - wz, 0, stride));
    }
    Tile out;
    out.key = in.key;
    out.samples = s;
    out.border = o_.keepBorder;
    out.skyVisibility.assign(std::size_t(s) * std::size_t(s), std::uint16_t(65535));
    const int pw = px1 - px0, ph = pz1 - pz0;
    if (pw >= 2 && ph >= 2) {
      Heightfield patch(pw, ph, float(inner_->layout().spacingAt(key.level)));
      for (int j = 0; j < ph; ++j)
        std::memcpy(&patch.at(0, j), in.heights.data() + std::size_t(pz0 + j) * std::size_t(stride) + px0,
                    std::size_t(pw) * sizeof(float));
      std::vector<float> sky(patch.sampleCount());
      computeSkyVisibility(patch, {o_.directions, 1}, sky);
      for (int j = 0; j < s; ++j) {
        const int pj = j + B - pz0;
        if (pj < 0 || pj >= ph) continue;
        for (int i = 0; i < s; ++i) {
          const int pi = i + B - px0;
          if (pi < 0 || pi >= pw) continue;
          const float v = std::clamp(sky[std::size_t(pj) * std::size_t(pw) + std::size_t(pi)], 0.0f, 1.0f);
          out.skyVisibility[std::size_t(j) * std::size_t(s) + std::size_t(i)] =
              std::uint16_t(std::lround(v * 65535.0f));
        }
      }
    }
    // The kept border: the inner tile's samples from B − keepBorder on.
    const int keep = o_.keepBorder, ks = s + 2 * keep, off = B - keep;
    out.heights.resize(std::size_t(ks) * std::size_t(ks));
    for (int j = 0; j < ks; ++j)
      std::memcpy(out.heights.data() + std::size_t(j) * std::size_t(ks),
                  in.heights.data() + std::size_t(j + off) * std::size_t(stride) + std::size_t(off),
                  std::size_t(ks) * sizeof(float));
    if (!in.voids.empty()) {
      out.voids.resize(out.heights.size());
      for (int j = 0; j < ks; ++j)
        std::memcpy(out.voids.data() + std::size_t(j) * std::size_t(ks),
                    in.voids.data() + std::size_t(j + off) * std::size_t(stride) + std::size_t(off),
                    std::size_t(ks));
    }
    out.minHeight = in.minHeight;
    out.maxHeight = in.maxHeight;
    return out;
  }

 private:
  std::shared_ptr<const TileSource> inner_;
  TileSkyVisibilityOptions o_;
  TileLayout layout_;
};

}  // namespace

Result<std::shared_ptr<const TileSource>> withSkyVisibility(std::shared_ptr<const TileSource> inner,
                                                            const TileSkyVisibilityOptions& o) {
  if (!inner) return Error{"tile sky visibility: no source"};
  const TileLayout& l = inner->layout();
  if (l.border != o.border)
    return Error{fmt::format("tile sky visibility: {} has a border of {} samples; the bake's is {}",
                             inner->name(), l.border, o.border)};
  if (o.keepBorder < 0 || o.keepBorder > o.border)
    return Error{
        fmt::format("tile sky visibility: kept border {}: must be in [0, {}]", o.keepBorder, o.border)};
  if (o.directions != 8 && o.directions != 16)
    return Error{fmt::format("tile sky visibility: {} directions: must be 8 or 16", o.directions)};
  if (l.skyVisibility) return Error{fmt::format("tile sky visibility: {} carries it already", inner->name())};
  return std::shared_ptr<const TileSource>(std::make_shared<SkyVisibilityTiles>(std::move(inner), o));
}

}  // namespace krajina
