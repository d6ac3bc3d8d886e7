#include "krajina/core/resource_cache.h"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <string>
#include <thread>
#include <vector>

namespace krajina {
namespace {

struct Texture {
  std::string name;
  int size = 0;
};

// Counts its calls; every call makes a Texture named after the key.
struct CountingLoader {
  std::atomic<int>* calls;
  std::string name;
  Result<Texture> operator()() const {
    ++*calls;
    return Texture{name, 256};
  }
};

TEST(ResourceCacheTest, SameKeyLoadsOnceAndShares) {
  ResourceCache cache;
  std::atomic<int> calls = 0;
  const ResourceKey key{"grass.png", ""};
  auto a = cache.acquire<Texture>(key, CountingLoader{&calls, "grass"});
  auto b = cache.acquire<Texture>(key, CountingLoader{&calls, "other"});
  ASSERT_TRUE(a.ok());
  ASSERT_TRUE(b.ok());
  EXPECT_EQ(calls, 1);
  EXPECT_EQ(a->get(), b->get());  // the very same object
  EXPECT_EQ((*b)->name, "grass");
  EXPECT_EQ(cache.loadCount(), 1u);
  EXPECT_EQ(cache.hitCount(), 1u);
  EXPECT_EQ(cache.liveCount(), 1u);
}

TEST(ResourceCacheTest, DifferentVariantLoadsSeparately) {
  ResourceCache cache;
  std::atomic<int> calls = 0;
  auto morning = cache.acquire<Texture>({"lightmap:alps", "sun=90,10"}, CountingLoader{&calls, "morning"});
  auto noon = cache.acquire<Texture>({"lightmap:alps", "sun=180,60"}, CountingLoader{&calls, "noon"});
  auto other_id = cache.acquire<Texture>({"lightmap:tatry", "sun=90,10"}, CountingLoader{&calls, "tatry"});
  ASSERT_TRUE(morning.ok() && noon.ok() && other_id.ok());
  EXPECT_EQ(calls, 3);
  EXPECT_NE(morning->get(), noon->get());
  EXPECT_EQ((*morning)->name, "morning");
  EXPECT_EQ((*noon)->name, "noon");
  EXPECT_EQ(cache.liveCount(), 3u);
  EXPECT_EQ(cache.hitCount(), 0u);
}

TEST(ResourceCacheTest, ReleasedWhenAllHoldersDrop) {
  ResourceCache cache;
  std::atomic<int> calls = 0;
  const ResourceKey key{"rock.png", "mip0"};
  {
    auto a = cache.acquire<Texture>(key, CountingLoader{&calls, "rock"});
    ASSERT_TRUE(a.ok());
    std::shared_ptr<const Texture> second_holder = *a;
    a = Error{"dropped"};  // first holder lets go; the second still holds it
    EXPECT_EQ(cache.liveCount(), 1u);
    auto again = cache.acquire<Texture>(key, CountingLoader{&calls, "rock"});
    ASSERT_TRUE(again.ok());
    EXPECT_EQ(calls, 1);
  }
  EXPECT_EQ(cache.liveCount(), 0u);
  auto fresh = cache.acquire<Texture>(key, CountingLoader{&calls, "rock"});
  ASSERT_TRUE(fresh.ok());
  EXPECT_EQ(calls, 2);  // nothing held it, so it was loaded again
  EXPECT_EQ(cache.loadCount(), 2u);
  EXPECT_EQ(cache.liveCount(), 1u);
}

TEST(ResourceCacheTest, FailedLoadIsNotCached) {
  ResourceCache cache;
  int calls = 0;
  const ResourceKey key{"missing.png", ""};
  auto failing = [&calls]() -> Result<Texture> {
    ++calls;
    return Error{"missing.png: no such file"};
  };
  auto first = cache.acquire<Texture>(key, failing);
  ASSERT_FALSE(first.ok());
  EXPECT_EQ(first.error().message, "missing.png: no such file");
  EXPECT_EQ(cache.liveCount(), 0u);
  auto second = cache.acquire<Texture>(key, failing);
  EXPECT_FALSE(second.ok());
  EXPECT_EQ(calls, 2);  // tried again, not served the old failure
  auto fixed = cache.acquire<Texture>(key, [&calls]() -> Result<Texture> {
    ++calls;
    return Texture{"found", 1};
  });
  ASSERT_TRUE(fixed.ok());
  EXPECT_EQ((*fixed)->name, "found");
  EXPECT_EQ(cache.failureCount(), 2u);
  EXPECT_EQ(cache.loadCount(), 1u);
}

TEST(ResourceCacheTest, OtherTypeForALiveKeyIsAnError) {
  ResourceCache cache;
  std::atomic<int> calls = 0;
  const ResourceKey key{"terrain", "region=0,0"};
  auto texture = cache.acquire<Texture>(key, CountingLoader{&calls, "t"});
  ASSERT_TRUE(texture.ok());
  auto as_int = cache.acquire<int>(key, []() -> Result<int> { return 3; });
  ASSERT_FALSE(as_int.ok());
  EXPECT_NE(as_int.error().message.find("'terrain' variant 'region=0,0'"), std::string::npos)
      << as_int.error().message;
  texture = Error{"dropped"};
  auto now_int = cache.acquire<int>(key, []() -> Result<int> { return 3; });  // nothing holds the texture now
  ASSERT_TRUE(now_int.ok());
  EXPECT_EQ(**now_int, 3);
}

TEST(ResourceCacheTest, HolderMayOutliveTheCache) {
  std::shared_ptr<const Texture> kept;
  {
    ResourceCache cache;
    std::atomic<int> calls = 0;
    auto t = cache.acquire<Texture>({"sky", ""}, CountingLoader{&calls, "sky"});
    ASSERT_TRUE(t.ok());
    kept = *t;
  }
  EXPECT_EQ(kept->name, "sky");
  kept.reset();  // the deleter finds no cache and only destroys the value
}

TEST(ResourceCacheTest, ConcurrentAcquireOfOneKeyLoadsOnce) {
  ResourceCache cache;
  std::atomic<int> calls = 0;
  const ResourceKey key{"heightmap.hgt", ""};
  // The sleep widens the window in which the second thread asks while the first is loading; the assertion is
  // on the count, which must hold however the threads are scheduled.
  auto slow = [&calls]() -> Result<Texture> {
    ++calls;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    return Texture{"hgt", 1201};
  };
  std::shared_ptr<const Texture> got[2];
  std::thread threads[2];
  for (int i = 0; i < 2; ++i) {
    threads[i] = std::thread([&, i] {
      auto r = cache.acquire<Texture>(key, slow);
      if (r.ok()) got[i] = *r;
    });
  }
  for (std::thread& t : threads) t.join();
  ASSERT_TRUE(got[0] && got[1]);
  EXPECT_EQ(calls, 1);
  EXPECT_EQ(got[0].get(), got[1].get());
  EXPECT_EQ(cache.loadCount(), 1u);
  EXPECT_EQ(cache.hitCount(), 1u);
}

TEST(ResourceCacheTest, LoaderMayAcquireOtherKeys) {
  ResourceCache cache;
  std::atomic<int> calls = 0;
  std::shared_ptr<const Texture> inner_held;
  auto outer = cache.acquire<Texture>({"material", ""}, [&]() -> Result<Texture> {
    auto inner = cache.acquire<Texture>({"albedo", ""}, CountingLoader{&calls, "albedo"});
    if (!inner.ok()) return inner.error();
    inner_held = *inner;
    return Texture{"material:" + (*inner)->name, 1};
  });
  ASSERT_TRUE(outer.ok());
  EXPECT_EQ((*outer)->name, "material:albedo");
  EXPECT_EQ(cache.liveCount(), 2u);
}

}  // namespace
}  // namespace krajina
