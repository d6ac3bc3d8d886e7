// The resource cache (SPEC §4, after the thesis's resource manager): loads or generates each resource once,
// keyed by an identifier plus a variant (the same heightmap cut to another region, a light map for another
// sun direction), shares it while anyone holds it and drops it when nothing does.
//
// - Reference counting is the holders' std::shared_ptr<const T>; the cache keeps only a weak reference, so an
//   entry lives exactly as long as some holder does. When the last holder drops, the entry is erased and the
//   next acquire() calls the loader again. Holders may outlive the cache.
// - A loader (or generator) is any callable returning Result<T>. A failed load is not cached: the Error goes
// to
//   the caller, and the next acquire() of that key tries again.
// - Thread-safe. Loaders run outside the lock, so different keys load in parallel; concurrent acquire() calls
//   of one key call the loader once: the others wait for it and share the result (if it fails, each waiter
//   retries with its own loader, since failures are not cached). A loader may acquire other keys, but not its
//   own key (that waits for itself forever).
// - Type-safe: a key is bound to the type it was first loaded as while it is alive or loading; acquiring it
// as
//   another type returns an Error (a programmer error in practice, but an Error is testable and costs
//   nothing).
#pragma once

#include <compare>
#include <cstddef>
#include <functional>
#include <memory>
#include <string>
#include <type_traits>
#include <typeindex>
#include <typeinfo>
#include <utility>

#include "krajina/core/result.h"

namespace krajina {

struct ResourceKey {
  std::string id;       // what it is: a file path, "generator:1025:seed=1", "lightmap:alps"
  std::string variant;  // which version of it: a region, a sun direction; empty for the only one
  auto operator<=>(const ResourceKey&) const = default;
};

class ResourceCache {
 public:
  ResourceCache();
  ~ResourceCache();  // precondition: no acquire() in progress on another thread
  ResourceCache(const ResourceCache&) = delete;
  ResourceCache& operator=(const ResourceCache&) = delete;

  // Returns the live T for key, or calls make() (a callable returning Result<T>) and caches what it returns.
  template <class T, class Make>
  Result<std::shared_ptr<const T>> acquire(const ResourceKey& key, Make&& make) {
    static_assert(std::is_invocable_r_v<Result<T>, Make&>, "make must be callable as Result<T>()");
    const LoadFn load = [&make]() -> Result<OwnedValue> {
      Result<T> made = std::invoke(make);
      if (!made.ok()) return made.error();
      return OwnedValue(new T(std::move(made).value()),
                        [](const void* p) { delete static_cast<const T*>(p); });
    };
    Result<std::shared_ptr<const void>> erased = acquireErased(key, typeid(T), load);
    if (!erased.ok()) return erased.error();
    return std::static_pointer_cast<const T>(std::move(erased).value());
  }

  std::size_t liveCount() const;     // entries someone holds now
  std::size_t loadCount() const;     // loader calls that succeeded
  std::size_t failureCount() const;  // loader calls that returned an Error
  std::size_t hitCount() const;      // acquire() calls served by an entry that was live or being loaded

 private:
  struct State;           // the entries and counters, defined in resource_cache.cpp
  struct EraseOnRelease;  // the deleter of handed-out values
  using OwnedValue = std::unique_ptr<const void, void (*)(const void*)>;
  using LoadFn = std::function<Result<OwnedValue>()>;

  Result<std::shared_ptr<const void>> acquireErased(const ResourceKey& key, std::type_index type,
                                                    const LoadFn& load);

  // Shared with the deleters of the handed-out pointers, so that a holder outliving the cache is safe.
  std::shared_ptr<State> state_;
};

}  // namespace krajina
