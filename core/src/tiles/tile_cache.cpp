// The tile cache (tile_cache.h).
#include "krajina/core/tile_cache.h"

#include <algorithm>

#include <fmt/format.h>

#include "tiles/background_priority.h"

namespace krajina {

Result<std::unique_ptr<TileCache>> TileCache::create(std::shared_ptr<const TileSource> source,
                                                     const TileCacheOptions& options) {
  if (!source) return Error{"tile cache: no tile source"};
  if (Status s = validate(source->layout()); !s) return s.error();
  if (options.threads < 1 || options.threads > 64)
    return Error{fmt::format("tile cache: {} loader threads: must be in [1, 64]", options.threads)};
  const std::size_t tile = source->layout().tileBytes();
  const std::size_t need = tile * std::size_t(options.threads + 1);
  if (options.capacityBytes < need) {
    return Error{fmt::format(
        "tile cache: a cap of {:.2f} MiB holds {} tiles of {:.2f} MiB; {} loader threads need at least {} "
        "({:.2f} MiB)",
        double(options.capacityBytes) / 1048576.0, options.capacityBytes / tile, double(tile) / 1048576.0,
        options.threads, options.threads + 1, double(need) / 1048576.0)};
  }
  return std::unique_ptr<TileCache>(new TileCache(std::move(source), options));
}

TileCache::TileCache(std::shared_ptr<const TileSource> source, const TileCacheOptions& options)
    : source_(std::move(source)), options_(options) {
  for (int t = 0; t < options_.threads; ++t) loaders_.emplace_back([this] { loaderLoop(); });
}

TileCache::~TileCache() {
  {
    const std::lock_guard lock(mutex_);
    stop_ = true;
  }
  work_.notify_all();
  for (std::thread& t : loaders_) t.join();
}

void TileCache::touch(const TileKey& key) {
  auto it = resident_.find(key);
  if (it == resident_.end()) return;
  lru_.splice(lru_.begin(), lru_, it->second.lru);
}

void TileCache::request(std::span<const TileKey> wanted) {
  {
    const std::lock_guard lock(mutex_);
    wanted_.clear();
    std::unordered_set<TileKey, TileKeyHash> seen;
    const std::size_t cap = capacityTiles();
    for (const TileKey& k : wanted) {
      if (wanted_.size() >= cap) break;
      if (seen.insert(k).second) wanted_.push_back(k);
    }
    // The most important last, so it ends up the most recently used.
    for (auto it = wanted_.rbegin(); it != wanted_.rend(); ++it) touch(*it);
  }
  work_.notify_all();
}

std::shared_ptr<const Tile> TileCache::find(const TileKey& key) {
  const std::lock_guard lock(mutex_);
  auto it = resident_.find(key);
  if (it == resident_.end()) return nullptr;
  lru_.splice(lru_.begin(), lru_, it->second.lru);
  return it->second.tile;
}

bool TileCache::resident(const TileKey& key) const {
  const std::lock_guard lock(mutex_);
  return resident_.contains(key);
}

std::optional<std::string> TileCache::failure(const TileKey& key) const {
  const std::lock_guard lock(mutex_);
  auto it = failed_.find(key);
  if (it == failed_.end()) return std::nullopt;
  return it->second;
}

std::optional<TileKey> TileCache::nextToLoad() const {
  for (const TileKey& k : wanted_)
    if (!resident_.contains(k) && !loading_.contains(k) && !failed_.contains(k)) return k;
  return std::nullopt;
}

void TileCache::waitUntilIdle() {
  std::unique_lock lock(mutex_);
  idle_.wait(lock, [this] { return stop_ || (loading_.empty() && !nextToLoad()); });
}

void TileCache::evictFor(std::size_t bytes) {
  while (!lru_.empty() && resident_bytes_ + loading_bytes_ + bytes > options_.capacityBytes) {
    const TileKey victim = lru_.back();
    lru_.pop_back();
    auto it = resident_.find(victim);
    resident_bytes_ -= it->second.tile->bytes();
    resident_.erase(it);
    ++evicted_;
  }
}

void TileCache::loaderLoop() {
  tiles::lowerThisThreadsPriority();
  std::unique_lock lock(mutex_);
  for (;;) {
    std::optional<TileKey> key;
    work_.wait(lock, [&] {
      if (stop_) return true;
      key = nextToLoad();
      return key.has_value();
    });
    if (stop_) return;
    const std::size_t bytes = layout().tileBytes();
    evictFor(bytes);
    if (resident_bytes_ + loading_bytes_ + bytes > options_.capacityBytes) {
      // Every byte is in flight on the other loaders (create() keeps room for one more): wait for one.
      idle_.wait(lock,
                 [&] { return stop_ || resident_bytes_ + loading_bytes_ + bytes <= options_.capacityBytes; });
      continue;
    }
    loading_.insert(*key);
    loading_bytes_ += bytes;
    peak_bytes_ = std::max(peak_bytes_, resident_bytes_ + loading_bytes_);

    lock.unlock();
    Result<Tile> loaded = source_->load(*key);
    std::string error;
    if (loaded && loaded->bytes() != bytes)
      error = fmt::format("{}: {}: {} bytes, the layout's tiles have {}", source_->name(), describe(*key),
                          loaded->bytes(), bytes);
    else if (!loaded)
      error = loaded.error().message;
    auto tile = error.empty() ? std::make_shared<const Tile>(std::move(*loaded)) : nullptr;
    lock.lock();

    loading_.erase(*key);
    loading_bytes_ -= bytes;
    if (tile) {
      lru_.push_front(*key);
      resident_.emplace(*key, Entry{std::move(tile), lru_.begin()});
      resident_bytes_ += bytes;
      ++loaded_;
    } else {
      failed_.emplace(*key, std::move(error));
    }
    idle_.notify_all();
  }
}

TileCacheStats TileCache::stats() const {
  const std::lock_guard lock(mutex_);
  TileCacheStats s;
  s.residentTiles = resident_.size();
  s.residentBytes = resident_bytes_;
  s.peakBytes = peak_bytes_;
  s.loaded = loaded_;
  s.evicted = evicted_;
  s.failed = failed_.size();
  s.wanted = wanted_.size();
  return s;
}

std::vector<TileKey> TileCache::lruOrder() const {
  const std::lock_guard lock(mutex_);
  return {lru_.rbegin(), lru_.rend()};
}

}  // namespace krajina
