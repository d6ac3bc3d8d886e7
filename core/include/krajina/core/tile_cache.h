// A memory-capped cache of terrain tiles (core/tiles.h) loaded by background threads: the frame asks for the
// tiles it wants (nearest the camera first) and takes what is resident, and never waits for a load.
//
//   request(wanted)  the tiles wanted now, most important first; replaces the last list. The loaders take
//                    the first wanted tile that is neither resident, loading nor failed.
//   find(key)        the tile if resident (and now the most recently used), else null: never blocks on a load
//   memory           resident tiles plus the loads in flight never exceed capacityBytes (each tile counted by
//                    its heights' bytes; the bookkeeping adds ~150 B per tile). A loader evicts the least
//                    recently used tiles to make room before it loads; the wanted list is cut to what the cap
//                    holds, so the wanted tiles never evict each other round and round. A tile handed out by
//                    find() lives on in its holder after eviction (shared_ptr): the cap is the cache's own.
//   failures         a failed load is remembered with its error and not retried; failure(key) tells it.
#pragma once

#include <condition_variable>
#include <cstdint>
#include <list>
#include <memory>
#include <mutex>
#include <optional>
#include <span>
#include <string>
#include <thread>
#include <unordered_map>
#include <unordered_set>
#include <vector>

#include "krajina/core/result.h"
#include "krajina/core/tiles.h"

namespace krajina {

struct TileCacheOptions {
  std::size_t capacityBytes = std::size_t(256) << 20;
  int threads = 1;  // loader threads
};

struct TileCacheStats {
  std::size_t residentTiles = 0;
  std::size_t residentBytes = 0;
  std::size_t peakBytes = 0;  // the most resident + in-flight bytes ever held
  std::uint64_t loaded = 0, evicted = 0, failed = 0;
  std::size_t wanted = 0;  // the current wanted list's length, after the cut to the cap
};

class TileCache {
 public:
  // Errors: threads outside [1, 64]; a cap that holds fewer tiles than threads + 1 (each loader reserves one
  // tile, and one must stay resident).
  static Result<std::unique_ptr<TileCache>> create(std::shared_ptr<const TileSource> source,
                                                   const TileCacheOptions& options);
  ~TileCache();  // stops the loaders (a load in progress finishes first)
  TileCache(const TileCache&) = delete;
  TileCache& operator=(const TileCache&) = delete;

  const TileSource& source() const { return *source_; }
  const TileLayout& layout() const { return source_->layout(); }
  std::size_t capacityBytes() const { return options_.capacityBytes; }
  // How many tiles of the source's layout the cap holds.
  std::size_t capacityTiles() const { return options_.capacityBytes / layout().tileBytes(); }

  // The wanted tiles, most important first (duplicates ignored); cut to capacityTiles(). Resident wanted
  // tiles become the most recently used, the first of the list the most recent of all.
  void request(std::span<const TileKey> wanted);
  std::shared_ptr<const Tile> find(const TileKey& key);
  bool resident(const TileKey& key) const;
  // The error of a failed load of key, if it failed.
  std::optional<std::string> failure(const TileKey& key) const;
  // Blocks until no wanted tile is left to load (each resident or failed): start-up and tests.
  void waitUntilIdle();

  TileCacheStats stats() const;
  std::vector<TileKey> lruOrder() const;  // resident tiles, least recently used first (tests)

 private:
  TileCache(std::shared_ptr<const TileSource> source, const TileCacheOptions& options);
  void loaderLoop();
  // Under the lock: the next wanted tile to load, or none.
  std::optional<TileKey> nextToLoad() const;
  void touch(const TileKey& key);    // under the lock: resident key → most recently used
  void evictFor(std::size_t bytes);  // under the lock

  struct Entry {
    std::shared_ptr<const Tile> tile;
    std::list<TileKey>::iterator lru;  // into lru_ (front: most recent)
  };

  std::shared_ptr<const TileSource> source_;
  TileCacheOptions options_;
  mutable std::mutex mutex_;
  std::condition_variable work_, idle_;
  std::unordered_map<TileKey, Entry, TileKeyHash> resident_;
  std::list<TileKey> lru_;
  std::vector<TileKey> wanted_;
  std::unordered_set<TileKey, TileKeyHash> loading_;
  std::unordered_map<TileKey, std::string, TileKeyHash> failed_;
  std::size_t resident_bytes_ = 0, loading_bytes_ = 0, peak_bytes_ = 0;
  std::uint64_t loaded_ = 0, evicted_ = 0;
  bool stop_ = false;
  std::vector<std::thread> loaders_;
};

}  // namespace krajina
