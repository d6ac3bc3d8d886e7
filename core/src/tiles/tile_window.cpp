// The resident window (tile_window.h).
#include "krajina/core/tile_window.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <vector>

#include <fmt/format.h>

#include "krajina/core/tile_bakes.h"
#include "tiles/background_priority.h"

namespace krajina {

Result<std::unique_ptr<TileWindow>> TileWindow::create(TileCache& cache, const TileWindowOptions& o,
                                                       Prepare prepare) {
  if (o.tiles < 2 || o.tiles > 64)
    return Error{fmt::format("tile window: {} tiles per side: must be in [2, 64]", o.tiles)};
  if (o.prefetch < 0 || o.prefetch > 16)
    return Error{fmt::format("tile window: {} prefetch rings: must be in [0, 16]", o.prefetch)};
  if (o.level < 0 || o.level >= cache.layout().levels)
    return Error{fmt::format("tile window: level {}: the source has levels 0..{}", o.level,
                             cache.layout().levels - 1)};
  const std::size_t side = std::size_t(o.tiles + 2 * o.prefetch);
  if (cache.capacityTiles() < side * side) {
    return Error{fmt::format(
        "tile window: {}×{} tiles and {} prefetch rings need {} tiles ({:.1f} MiB); the cache holds {} "
        "({:.1f} MiB)",
        o.tiles, o.tiles, o.prefetch, side * side,
        double(side * side * cache.layout().tileBytes()) / 1048576.0, cache.capacityTiles(),
        double(cache.capacityBytes()) / 1048576.0)};
  }
  return std::unique_ptr<TileWindow>(new TileWindow(cache, o, std::move(prepare)));
}

TileWindow::TileWindow(TileCache& cache, const TileWindowOptions& o, Prepare prepare)
    : cache_(cache), options_(o), prepare_(std::move(prepare)) {}

TileWindow::~TileWindow() {
  waitForPending();
}

TileKey TileWindow::firstTileFor(glm::dvec2 camera) const {
  const double extent = tileExtent_m();
  TileKey first{std::int64_t(std::floor(camera.x / extent)) - options_.tiles / 2,
                std::int64_t(std::floor(camera.y / extent)) - options_.tiles / 2, options_.level};
  // A finite world: the window stays over it (at its west / north edge when the world is narrower).
  if (const auto c = cache_.source().coverage(options_.level)) {
    first.x = std::max(c->x0, std::min(first.x, c->x1 - options_.tiles));
    first.z = std::max(c->z0, std::min(first.z, c->z1 - options_.tiles));
  }
  return first;
}

void TileWindow::requestAround(glm::dvec2 camera, const TileKey& first) {
  const double extent = tileExtent_m();
  const int p = options_.prefetch, n = options_.tiles;
  const auto coverage = cache_.source().coverage(options_.level);
  std::vector<std::pair<double, TileKey>> keys;
  keys.reserve(std::size_t(n + 2 * p) * std::size_t(n + 2 * p));
  for (std::int64_t z = first.z - p; z < first.z + n + p; ++z) {
    for (std::int64_t x = first.x - p; x < first.x + n + p; ++x) {
      const double dx = (double(x) + 0.5) * extent - camera.x, dz = (double(z) + 0.5) * extent - camera.y;
      // The window's own tiles before the prefetch rings, each group nearest first.
      const bool inside = x >= first.x && x < first.x + n && z >= first.z && z < first.z + n;
      if (!inside && coverage && !coverage->contains({x, z, options_.level})) continue;
      keys.push_back({(inside ? 0.0 : 1e300) + std::hypot(dx, dz), {x, z, options_.level}});
    }
  }
  std::sort(keys.begin(), keys.end());
  std::vector<TileKey> wanted;
  wanted.reserve(keys.size());
  for (const auto& k : keys) wanted.push_back(k.second);
  cache_.request(wanted);
}

bool TileWindow::allResident(const TileKey& first) const {
  for (std::int64_t z = first.z; z < first.z + options_.tiles; ++z)
    for (std::int64_t x = first.x; x < first.x + options_.tiles; ++x)
      if (!cache_.resident({x, z, first.level})) return false;
  return true;
}

Result<WindowContents> TileWindow::make(const TileKey& first) const {
  const int n = options_.tiles, s = cache_.layout().samples;
  std::vector<std::shared_ptr<const Tile>> tiles(std::size_t(n) * std::size_t(n));
  for (int tz = 0; tz < n; ++tz) {
    for (int tx = 0; tx < n; ++tx) {
      const TileKey key{first.x + tx, first.z + tz, first.level};
      auto tile = cache_.find(key);
      if (!tile) return Error{fmt::format("tile window: {} is not resident", describe(key))};
      tiles[std::size_t(tz) * std::size_t(n) + std::size_t(tx)] = std::move(tile);
    }
  }
  // A window that spans a finite world's whole width (or height) ends at its last sample there (the tiles
  // beyond hold only its edge repeated); such a window never moves along that axis, so every window of the
  // world has one size. A window narrower than the world keeps its full size (at the world's far edge it
  // holds some edge samples repeated).
  int width = samplesPerSide(), height = samplesPerSide();
  if (const auto c = cache_.source().coverage(first.level); c && c->samplesX > 0 && c->samplesZ > 0) {
    if (c->x1 - c->x0 <= n) width = int(std::clamp<std::int64_t>(c->samplesX, 2, width));
    if (c->z1 - c->z0 <= n) height = int(std::clamp<std::int64_t>(c->samplesZ, 2, height));
  }
  auto field = std::make_shared<Heightfield>(width, height, float(cache_.layout().spacingAt(first.level)));
  // Neighbours share their edge samples (equal by the source's contract); each tile writes its own.
  for (int tz = 0; tz < n; ++tz) {
    for (int tx = 0; tx < n; ++tx) {
      const Tile& t = *tiles[std::size_t(tz) * std::size_t(n) + std::size_t(tx)];
      const int i0 = tx * (s - 1), count = std::min(s, width - i0);
      for (int j = 0; j < s && tz * (s - 1) + j < height && count > 0; ++j)
        std::memcpy(&field->at(i0, tz * (s - 1) + j), t.row(j) + t.border,
                    std::size_t(count) * sizeof(float));
    }
  }
  field->updateRange();
  WindowContents w;
  if (cache_.layout().voidMasks) {
    auto voids = std::make_shared<std::vector<std::uint8_t>>(field->sampleCount(), std::uint8_t(0));
    for (int tz = 0; tz < n; ++tz) {
      for (int tx = 0; tx < n; ++tx) {
        const Tile& t = *tiles[std::size_t(tz) * std::size_t(n) + std::size_t(tx)];
        if (t.voids.size() != t.heights.size())
          return Error{fmt::format("tile window: {} has no void mask", describe(t.key))};
        const int i0 = tx * (s - 1), count = std::min(s, width - i0);
        for (int j = 0; j < s && tz * (s - 1) + j < height && count > 0; ++j) {
          const std::uint8_t* src =
              t.voids.data() + std::size_t(j + t.border) * std::size_t(t.stride()) + std::size_t(t.border);
          std::uint8_t* dst =
              voids->data() + std::size_t(tz * (s - 1) + j) * std::size_t(width) + std::size_t(i0);
          for (int i = 0; i < count; ++i) dst[i] = src[i] ? 255 : 0;
        }
      }
    }
    w.voids = std::move(voids);
  }
  if (cache_.layout().skyVisibility) {
    auto sky = std::make_shared<std::vector<float>>(field->sampleCount(), 1.0f);
    for (int tz = 0; tz < n; ++tz) {
      for (int tx = 0; tx < n; ++tx) {
        const Tile& t = *tiles[std::size_t(tz) * std::size_t(n) + std::size_t(tx)];
        if (t.skyVisibility.size() != std::size_t(s) * std::size_t(s))
          return Error{fmt::format("tile window: {} has no sky visibility", describe(t.key))};
        const int i0 = tx * (s - 1), count = std::min(s, width - i0);
        for (int j = 0; j < s && tz * (s - 1) + j < height && count > 0; ++j) {
          const std::uint16_t* src = t.skyVisibility.data() + std::size_t(j) * std::size_t(s);
          float* dst = sky->data() + std::size_t(tz * (s - 1) + j) * std::size_t(width) + std::size_t(i0);
          for (int i = 0; i < count; ++i) dst[i] = skyVisibilityValue(src[i]);
        }
      }
    }
    w.skyVisibility = std::move(sky);
  }
  const double extent = tileExtent_m();
  w.origin_m = {double(first.x) * extent, double(first.z) * extent};
  w.first = first;
  w.field = std::move(field);
  if (prepare_) {
    auto prepared = prepare_(w);
    if (!prepared) return prepared.error();
    w.prepared = std::move(*prepared);
  }
  return w;
}

void TileWindow::waitForPending() {
  if (pending_) pending_->wait();
}

bool TileWindow::update(glm::dvec2 camera) {
  const TileKey want = firstTileFor(camera);
  requestAround(camera, want);
  if (pending_) {
    if (pending_->wait_for(std::chrono::seconds(0)) != std::future_status::ready) return false;
    Result<WindowContents> next = pending_->get();
    pending_.reset();
    if (!next) {
      last_error_ = next.error().message;
      return false;
    }
    current_ = std::move(*next);
    ++shifts_;
    return true;
  }
  if (!current_.field || want == current_.first || !allResident(want)) return false;
  pending_ = std::async(std::launch::async, [this, want] {
    tiles::lowerThisThreadsPriority();
    return make(want);
  });
  return false;
}

Status TileWindow::fill(glm::dvec2 camera) {
  waitForPending();
  pending_.reset();
  const TileKey want = firstTileFor(camera);
  requestAround(camera, want);
  cache_.waitUntilIdle();
  for (std::int64_t z = want.z; z < want.z + options_.tiles; ++z) {
    for (std::int64_t x = want.x; x < want.x + options_.tiles; ++x) {
      if (auto error = cache_.failure({x, z, options_.level})) return Error{*error};
    }
  }
  auto contents = make(want);
  if (!contents) return contents.error();
  current_ = std::move(*contents);
  return Ok{};
}

}  // namespace krajina
