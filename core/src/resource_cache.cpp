// The type-erased half of ResourceCache: the table of entries, the in-flight protocol and the deleter that
// erases an entry when its last holder lets go.
#include "krajina/core/resource_cache.h"

#include <fmt/format.h>

#include <cassert>
#include <condition_variable>
#include <cstdint>
#include <map>
#include <mutex>

namespace krajina {

struct ResourceCache::State {
  struct Entry {
    std::type_index type;
    std::weak_ptr<const void> value;  // empty while loading; expired between the last release and the erase
    std::uint64_t generation = 0;     // tells a deleter whether the entry is still the one it created
    bool loading = false;             // one caller is running the loader; others wait on `finished`
  };

  std::mutex mutex;
  std::condition_variable finished;  // a load ended, well or not
  std::map<ResourceKey, Entry> entries;
  std::uint64_t next_generation = 1;
  std::size_t loads = 0;
  std::size_t failures = 0;
  std::size_t hits = 0;
};

// Destroys the value, then erases its entry unless a newer load has taken the key over meanwhile.
struct ResourceCache::EraseOnRelease {
  std::weak_ptr<State> state;
  ResourceKey key;
  std::uint64_t generation;
  void (*destroy)(const void*);

  void operator()(const void* value) const {
    destroy(value);  // outside the lock: a resource may hold (and so release) other resources
    if (const auto s = state.lock()) {
      const std::lock_guard lock(s->mutex);
      const auto it = s->entries.find(key);
      if (it != s->entries.end() && it->second.generation == generation) s->entries.erase(it);
    }
  }
};

namespace {

Error typeMismatch(const ResourceKey& key, std::type_index cached, std::type_index asked) {
  return Error{fmt::format("resource '{}' variant '{}': held as type {}, asked for as type {}", key.id,
                           key.variant, cached.name(), asked.name())};
}

}  // namespace

ResourceCache::ResourceCache() : state_(std::make_shared<State>()) {}
ResourceCache::~ResourceCache() = default;

Result<std::shared_ptr<const void>> ResourceCache::acquireErased(const ResourceKey& key, std::type_index type,
                                                                 const LoadFn& load) {
  State& s = *state_;
  std::unique_lock lock(s.mutex);
  std::uint64_t generation = 0;
  for (;;) {
    const auto it = s.entries.find(key);
    if (it == s.entries.end()) {
      generation = s.next_generation++;
      s.entries.emplace(key, State::Entry{type, {}, generation, true});
      break;
    }
    State::Entry& entry = it->second;
    if (entry.loading) {
      if (entry.type != type) return typeMismatch(key, entry.type, type);
      s.finished.wait(lock);
      continue;  // loaded (a hit), or failed and erased (load it ourselves)
    }
    if (std::shared_ptr<const void> live = entry.value.lock()) {
      if (entry.type != type) return typeMismatch(key, entry.type, type);
      ++s.hits;
      return live;
    }
    // Expired, its deleter not yet run: take the entry over; the stale deleter sees another generation.
    generation = s.next_generation++;
    entry = State::Entry{type, {}, generation, true};
    break;
  }

  lock.unlock();
  Result<OwnedValue> made = load();
  lock.lock();

  // Only this caller changes an entry while it is loading, and deleters skip other generations.
  const auto it = s.entries.find(key);
  assert(it != s.entries.end() && it->second.generation == generation && it->second.loading);
  if (!made.ok()) {
    s.entries.erase(it);
    ++s.failures;
    s.finished.notify_all();
    return made.error();
  }
  OwnedValue owned = std::move(made).value();
  std::shared_ptr<const void> value(owned.get(),
                                    EraseOnRelease{state_, key, generation, owned.get_deleter()});
  owned.release();  // NOLINT(bugprone-unused-return-value): value owns it now
  it->second.value = value;
  it->second.loading = false;
  ++s.loads;
  s.finished.notify_all();
  return value;
}

std::size_t ResourceCache::liveCount() const {
  const std::lock_guard lock(state_->mutex);
  std::size_t live = 0;
  for (const auto& [key, entry] : state_->entries) live += !entry.loading && !entry.value.expired() ? 1 : 0;
  return live;
}

std::size_t ResourceCache::loadCount() const {
  const std::lock_guard lock(state_->mutex);
  return state_->loads;
}

std::size_t ResourceCache::failureCount() const {
  const std::lock_guard lock(state_->mutex);
  return state_->failures;
}

std::size_t ResourceCache::hitCount() const {
  const std::lock_guard lock(state_->mutex);
  return state_->hits;
}

}  // namespace krajina
