// ROAM (Duchaineau et al. 1997; the thesis §2.1.1, §3.2.2): the bintree of diamonds, its two ways to adapt
// and the mesh it writes. The design, the τ guarantee and the memory per sample are in krajina/core/roam.h.
//
// Sections: [volumes] a diamond's bounding cylinder, priority and frustum class; [bintree] split with force
// split, merge; [rebuild] split-only from the segments; [queues] the split and merge queues on a wheel keyed
// by the eye's travel; [mesh] culling, geomorph, shared vertices; [method] build, select, AdaptModel.
#include <algorithm>
#include <array>
#include <bit>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <new>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif
#if defined(__linux__)
#include <sys/mman.h>
#endif

#include <fmt/format.h>

#include "krajina/core/cdlod.h"
#include "krajina/core/roam.h"
#include "krajina/core/rustic.h"
#include "lod_methods.h"

namespace krajina {
namespace {

// Disc radii in samples per h (roam.h): a child's disc lies inside each parent's with 0.02·h to spare, so
// float rounding cannot make a child's priority exceed its parent's. Square: r ≥ 1 + r_edge; edge: r ≥ 1/√2 +
// r_sq/2.
constexpr float kSquareRadius = 3.5f, kEdgeRadius = 2.48f;
constexpr std::uint32_t kNone = 0xFFFFFFFFu;
constexpr int kWheelBuckets = 4096;
enum class Cull : std::uint8_t { In, Out, Partial };

double msSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

int trailingZeros(int v, int if_zero) {
  return v == 0 ? if_zero : std::countr_zero(unsigned(v));
}

// A table of several MB that a walk reads at random (the rebuild's records): in 2 MB pages where the system
// gives them on request (Linux's transparent huge pages in madvise mode), so that its ~4 000 pages of 4 KB
// do not overflow the TLB and nearly every look at a record costs a page walk besides its cache miss.
// Smaller tables, and other systems, are allocated as usual. Default-initialising, like NoInit.
template <class T>
struct HugePages : RoamErrorMap::NoInit<T> {
  template <class U>
  struct rebind {
    using other = HugePages<U>;
  };
  static constexpr std::size_t kPage = std::size_t(2) << 20;
  HugePages() = default;
  template <class U>
  HugePages(const HugePages<U>&) {}
  static std::size_t rounded(std::size_t count) { return (count * sizeof(T) + kPage - 1) / kPage * kPage; }
  T* allocate(std::size_t count) {
    if (count * sizeof(T) < kPage || count > std::size_t(-1) / sizeof(T) / 2)
      return std::allocator<T>{}.allocate(count);
    void* p = std::aligned_alloc(kPage, rounded(count));
    if (!p) throw std::bad_alloc();
#if defined(__linux__) && defined(MADV_HUGEPAGE)
    madvise(p, rounded(count), MADV_HUGEPAGE);  // advice only: without it, 4 KB pages
#endif
    return static_cast<T*>(p);
  }
  void deallocate(T* p, std::size_t count) {
    if (count * sizeof(T) < kPage || count > std::size_t(-1) / sizeof(T) / 2)
      std::allocator<T>{}.deallocate(p, count);
    else
      std::free(p);
  }
};

}  // namespace

struct RoamLod::Impl {
  const Heightfield* field = nullptr;
  RoamErrorMap map;
  int n = 0, size = 0, width = 0;
  float spacing = 1.0f;
  int forcedDepth = 0;
  LodConfig::RoamMode mode = LodConfig::RoamMode::Queues;
  int target = 0;
  float morphFraction = 0.25f;
  // RUSTiC: the leaves are clusters of clusterDepth levels (0: ROAM's single triangles).
  int clusterDepth = 0;
  StaticMesh clusterShape;
  // The split flags, one bit per sample (128 KB at 1025²: they stay in the cache while the queues look at
  // a diamond's parents and children and the mesh writer at its leaves; in the 8 B entries beside the
  // bounds they were 8 MB of misses). The entries' split byte is not used.
  std::vector<std::uint64_t> splitBits;
  // Per sample: its index in the vertex list of the frame that last wrote it; valid only where that index
  // lies in this frame's list and holds this sample's x and z (Impl::written), so it is never reset.
  std::vector<std::uint32_t> vertexOf;
  std::vector<std::uint32_t> splitList;  // rebuild: what to clear next frame
  // The rebuild's walk reads, per diamond, its bounds, its height and its vertex in the frame's list: one
  // 16 B record with all three, per sample in the error map's order (three tables of several MB were three
  // cache misses a visit). The order is linear, so a hypotenuse's midpoint has the mean of its ends' indices.
  // `stamp`: the write that last gave the sample its vertex (so `vertex` is valid only where stamp is this
  // write's; the stamps are cleared when the counter wraps).
  struct WalkRecord {
    std::uint16_t error, low, high, stamp;
    float height;
    std::uint32_t vertex;
  };
  std::vector<WalkRecord, HugePages<WalkRecord>> walkRecords;
  std::uint16_t walkStamp = 0;
  int finestDepth = 0;  // 2n − 1, the finest diamonds'
  void buildWalkRecords() {
    finestDepth = 2 * n - 1;
    walkRecords.resize(map.entries.size());
    for (std::size_t k = 0; k < walkRecords.size(); ++k) {
      const RoamErrorMap::Entry& e = map.entries[k];
      walkRecords[k] = {e.error, e.low, e.high, 0, field->heights()[k], kNone};
    }
    walkStamp = 0;
  }
  std::uint64_t splitCount = 0;

  // The frame.
  glm::dvec3 eye{0.0};
  glm::vec3 eyeF{0.0f};      // eye in float: the priorities' distances
  float eyeMargin_m = 0.0f;  // what rounding can take off those distances (setEye)
  // x·spacing (|x| ≤ size) and the eye's x each round to within 2^-24 of their size, their difference to
  // within 2^-24 of its own: each axis errs ≤ 2^-23·(size·spacing + |eye|), the horizontal distance ≤ √2 of
  // that, and 2^-21·(size·spacing + max |eye x, z|) covers it with room. (The height difference, the squares
  // and the roots round as they did with a double eye, to within a few 2^-24 of the distance.)
  void setEye(const glm::dvec3& e) {
    eye = e;
    eyeF = glm::vec3(e);
    const double far = double(size) * double(spacing) + std::max(std::abs(e.x), std::abs(e.z));
    eyeMargin_m = float(std::ldexp(far, -21));
  }
  Frustum frustum;
  bool cull = false;
  float pixelsPerMetre = 1.0f;  // K
  float tau = 1.0f;             // the frame's threshold τ
  float splitAt = 1.0f;         // μτ
  float adaptedTau = -1.0f;     // AdaptModel's running τ
  std::uint64_t changes = 0, checks = 0;
  double adaptMs = 0.0, emitMs = 0.0;
  LodStats stats;

  // The queues.
  struct Entry {
    std::uint32_t id;
    std::uint8_t stamp;
  };
  bool queuesValid = false;
  float queuesK = 0.0f, queuesSplitAt = 0.0f;
  double odometer_m = 0.0, bucket_m = 1.0;
  std::int64_t lastBucket = 0;
  glm::dvec3 lastEye{0.0};
  std::vector<std::vector<Entry>> wheel;

  // A sample's slot in the per-sample tables (RoamErrorMap::index).
  std::uint32_t id(glm::ivec2 v) const { return std::uint32_t(map.index(v.x, v.y)); }
  glm::ivec2 coords(std::uint32_t v) const { return map.sampleOf(v); }
  bool isDiamond(glm::ivec2 v) const {
    return std::min(trailingZeros(v.x, n + 1), trailingZeros(v.y, n + 1)) < n;
  }

  // ---- [volumes] ----

  int depthOf(glm::ivec2 v) const {
    const int ci = trailingZeros(v.x, n + 1), cj = trailingZeros(v.y, n + 1), k = std::min(ci, cj);
    return 2 * (n - 1 - k) + (ci == cj ? 0 : 1);
  }
  bool forced(glm::ivec2 v) const { return depthOf(v) < forcedDepth; }

  // The disc radius of the diamonds of each depth (roam.h), in metres.
  float radius[64] = {};
  float radiusOf(glm::ivec2 v) const { return radius[depthOf(v)]; }
  // Distance from the eye to the diamond's cylinder (roam.h), from its entry in the error map.
  float lowOf(const RoamErrorMap::Entry& e) const {
    return map.heightBase_m + float(e.low) * map.heightQuantum_m;
  }
  float highOf(const RoamErrorMap::Entry& e) const {
    return map.heightBase_m + float(e.high) * map.heightQuantum_m;
  }
  // In float against the frame's float eye (eyeF), the disc widened by the frame's rounding margin
  // (setEye): the float differences err by less than the margin, so the distance is never more than the
  // exact one and p never less: the τ guarantee holds.
  [[gnu::always_inline]] float distance_m(glm::ivec2 v, float r, float low, float high) const {
    const float dx = float(v.x) * spacing - eyeF.x, dz = float(v.y) * spacing - eyeF.z;
    const float dxz = std::max(0.0f, std::sqrt(dx * dx + dz * dz) - (r + eyeMargin_m));
    const float dy = std::max({0.0f, low - eyeF.y, eyeF.y - high});
    return std::sqrt(dxz * dxz + dy * dy);
  }
  float distance_m(glm::ivec2 v, float r, const RoamErrorMap::Entry& e) const {
    return distance_m(v, r, lowOf(e), highOf(e));
  }
  float distance_m(glm::ivec2 v) const { return distance_m(v, radiusOf(v), map.entries[id(v)]); }
  // p > μτ, as K·e > μτ·d (the same expression in both modes, so they decide alike).
  bool splitsAt(float bound_m, float d) const { return pixelsPerMetre * bound_m > splitAt * d; }
  bool wantSplit(glm::ivec2 v) {
    ++checks;
    if (forced(v)) return true;
    return splitsAt(map.bound_m(v.x, v.y), distance_m(v));
  }
  float priorityPx(float bound_m, float d) const {
    const float e = pixelsPerMetre * bound_m;
    return d > 0.0f ? e / d : (e > 0.0f ? std::numeric_limits<float>::infinity() : 0.0f);
  }
  // The geomorph's t (roam.h) of a split diamond of the given bound and distance.
  [[gnu::always_inline]] float morphOf(float bound_m, float d) const {
    return std::clamp((priorityPx(bound_m, d) - splitAt) / (tau - splitAt), 0.0f, 1.0f);
  }
  // A split vertex's drawn height (roam.h): from its hypotenuse's mid-height to its own, exactly its own at
  // t = 1.
  static float morphedHeight(float mid, float height, float t) {
    return t >= 1.0f ? height : mid + t * (height - mid);
  }
  Cull classify(glm::ivec2 v, float radius_m, const RoamErrorMap::Entry& e) const {
    return classify(v, radius_m, e.low, e.high);
  }
  [[gnu::always_inline]] Cull classify(glm::ivec2 v, float radius_m, std::uint16_t low_q,
                                       std::uint16_t high_q) const {
    return classify(v, radius_m, map.heightBase_m + float(low_q) * map.heightQuantum_m,
                    map.heightBase_m + float(high_q) * map.heightQuantum_m);
  }
  // The same with the interval in metres (lowOf, highOf).
  [[gnu::always_inline]] Cull classify(glm::ivec2 v, float radius_m, float low, float high) const {
    const glm::vec3 c(float(double(v.x) * spacing - eye.x), 0.0f, float(double(v.y) * spacing - eye.z));
    const glm::vec3 lo(c.x - radius_m, low - float(eye.y), c.z - radius_m),
        hi(c.x + radius_m, high - float(eye.y), c.z + radius_m);
#if defined(__SSE2__)
    // The scalar loop below, four planes a step: the same products and sums in the same order per plane,
    // so the same classes bit for bit.
    const __m128 lx = _mm_set1_ps(lo.x), ly = _mm_set1_ps(lo.y), lz = _mm_set1_ps(lo.z),
                 hx = _mm_set1_ps(hi.x), hy = _mm_set1_ps(hi.y), hz = _mm_set1_ps(hi.z),
                 zero = _mm_setzero_ps();
    auto pick = [](__m128 mask, __m128 if_set, __m128 if_clear) {
      return _mm_or_ps(_mm_and_ps(mask, if_set), _mm_andnot_ps(mask, if_clear));
    };
    __m128 out = zero, partial = zero;
    for (int k = 0; k < 2; ++k) {
      const PlaneBlock& b = planeBlocks[k];
      const __m128 far = _mm_add_ps(
          _mm_add_ps(_mm_add_ps(_mm_mul_ps(b.x, pick(b.mx, hx, lx)), _mm_mul_ps(b.y, pick(b.my, hy, ly))),
                     _mm_mul_ps(b.z, pick(b.mz, hz, lz))),
          b.w);
      const __m128 near = _mm_add_ps(
          _mm_add_ps(_mm_add_ps(_mm_mul_ps(b.x, pick(b.mx, lx, hx)), _mm_mul_ps(b.y, pick(b.my, ly, hy))),
                     _mm_mul_ps(b.z, pick(b.mz, lz, hz))),
          b.w);
      out = _mm_or_ps(out, _mm_cmplt_ps(far, zero));
      partial = _mm_or_ps(partial, _mm_cmplt_ps(near, zero));
    }
    if (_mm_movemask_ps(out)) return Cull::Out;
    return _mm_movemask_ps(partial) ? Cull::Partial : Cull::In;
#else
    bool partial = false;
    for (const glm::vec4& p : frustum.planes) {
      const glm::vec3 far(p.x >= 0 ? hi.x : lo.x, p.y >= 0 ? hi.y : lo.y, p.z >= 0 ? hi.z : lo.z);
      if (p.x * far.x + p.y * far.y + p.z * far.z + p.w < 0.0f) return Cull::Out;
      const glm::vec3 near(p.x >= 0 ? lo.x : hi.x, p.y >= 0 ? lo.y : hi.y, p.z >= 0 ? lo.z : hi.z);
      if (p.x * near.x + p.y * near.y + p.z * near.z + p.w < 0.0f) partial = true;
    }
    return partial ? Cull::Partial : Cull::In;
#endif
  }
#if defined(__SSE2__)
  // The frustum's planes four at a time (classify): their components and the masks of p ≥ 0; the two
  // lanes past the sixth plane hold 0·x + 1 > 0, which never culls.
  struct PlaneBlock {
    __m128 x, y, z, w, mx, my, mz;
  };
  PlaneBlock planeBlocks[2];
  // Each plane's components and masks in all four lanes (outsideFine: four volumes a step).
  struct PlaneLanes {
    __m128 x, y, z, w, mx, my, mz;
  };
  PlaneLanes planeLanes[6];
#endif
  void setFrustum(const Frustum& f) {
    frustum = f;
#if defined(__SSE2__)
    for (int k = 0; k < 6; ++k) {
      const glm::vec4 p = f.planes[std::size_t(k)];
      auto mask = [](float c) {
        return _mm_castsi128_ps(_mm_set1_epi32(c >= 0 ? -1 : 0));
      };
      planeLanes[k] = {_mm_set1_ps(p.x), _mm_set1_ps(p.y), _mm_set1_ps(p.z), _mm_set1_ps(p.w),
                       mask(p.x),        mask(p.y),        mask(p.z)};
    }
    alignas(16) float c[7][8] = {};
    for (int k = 0; k < 8; ++k) {
      const glm::vec4 p = k < 6 ? f.planes[std::size_t(k)] : glm::vec4(0.0f, 0.0f, 0.0f, 1.0f);
      c[0][k] = p.x, c[1][k] = p.y, c[2][k] = p.z, c[3][k] = p.w;
      for (int a = 0; a < 3; ++a) {
        const std::uint32_t all = p[a] >= 0 ? 0xFFFFFFFFu : 0u;
        std::memcpy(&c[4 + a][k], &all, sizeof all);
      }
    }
    for (int k = 0; k < 2; ++k) {
      PlaneBlock& b = planeBlocks[k];
      b.x = _mm_load_ps(&c[0][4 * k]), b.y = _mm_load_ps(&c[1][4 * k]), b.z = _mm_load_ps(&c[2][4 * k]);
      b.w = _mm_load_ps(&c[3][4 * k]), b.mx = _mm_load_ps(&c[4][4 * k]), b.my = _mm_load_ps(&c[5][4 * k]);
      b.mz = _mm_load_ps(&c[6][4 * k]);
    }
#endif
  }

  // ---- [bintree] ----

  bool splitBit(std::uint32_t k) const {
    return (splitBits[k >> 6] >> (k & 63)) & 1u;
  }
  void setSplitBit(std::uint32_t k, bool on) {
    const std::uint64_t bit = std::uint64_t(1) << (k & 63);
    splitBits[k >> 6] = on ? splitBits[k >> 6] | bit : splitBits[k >> 6] & ~bit;
  }
  bool isSplit(glm::ivec2 v) const {
    return splitBit(id(v));
  }
  bool hasTriangle(const RoamDiamond& d) const {
    for (int a = 0; a < d.apexes; ++a)
      if (!isDiamond(d.apex[a]) || isSplit(d.apex[a])) return true;
    return false;
  }
  bool mergeable(const RoamDiamond& d) const {
    for (int c = 0; c < d.children; ++c)
      if (isSplit(d.child[c])) return false;
    return true;
  }
  // The force split: parents first, recursively (thesis Fig. 2.2–2.3). known_d: v's distance_m where the
  // caller has it (else < 0).
  void forceSplit(glm::ivec2 v, bool queues, float known_d = -1.0f) {
    if (isSplit(v)) return;
    const RoamDiamond d = roamDiamond(v.x, v.y, n);
    for (int a = 0; a < d.apexes; ++a)
      if (isDiamond(d.apex[a]) && !isSplit(d.apex[a])) forceSplit(d.apex[a], queues);
    if (isSplit(v)) return;  // a parent's split looked at v (queues) and split it
    setSplitBit(id(v), true);
    ++splitCount, ++changes;
    if (!queues) {
      splitList.push_back(id(v));
      return;
    }
    if (patching()) streamSplit(v, d);
    schedule(v, true, known_d);
    for (int c = 0; c < d.children; ++c) check(d.child[c]);
  }
  void merge(glm::ivec2 v, bool queues, float known_d = -1.0f) {
    setSplitBit(id(v), false);
    --splitCount, ++changes;
    if (!queues) return;
    const RoamDiamond d = roamDiamond(v.x, v.y, n);
    if (patching()) streamMerge(v, d);
    schedule(v, false, known_d);
    for (int a = 0; a < d.apexes; ++a)
      if (isDiamond(d.apex[a])) check(d.apex[a]);
  }

  // ---- [rebuild] ----

  void clearSplits() {
    for (const std::uint32_t v : splitList) setSplitBit(v, false);
    splitList.clear();
    splitCount = 0;
  }
  void refine(glm::ivec2 a, glm::ivec2 b0, glm::ivec2 b1, Cull cls) {
    const glm::ivec2 sum = b0 + b1;
    if ((sum.x | sum.y) & 1) return;  // a half cell: the finest triangle
    const glm::ivec2 c = sum / 2;
    if (cull && cls == Cull::Partial) cls = classify(c, radiusOf(c), map.entries[id(c)]);
    if (cls == Cull::Out && !forced(c)) return;  // forced diamonds split anywhere: the segments
    if (!isSplit(c)) {
      if (!wantSplit(c)) return;
      forceSplit(c, false);
    }
    refine(c, a, b0, cls);
    refine(c, b1, a, cls);
  }
  void roots(glm::ivec2 (&tri)[2][3]) const {
    tri[0][0] = {size, 0}, tri[0][1] = {0, 0}, tri[0][2] = {size, size};
    tri[1][0] = {0, size}, tri[1][1] = {size, size}, tri[1][2] = {0, 0};
  }

  // ---- [queues] ----

  std::int64_t bucketOf(double travel_m) const {
    return std::int64_t(std::floor(travel_m / bucket_m));
  }
  // Puts v on the wheel at the travel after which its decision may change: |d − K·e/μτ| (known_d: its
  // distance_m where the caller has it, else < 0). The entry waits in `pending` until the frame's
  // adaptation ends (placePending): a push into one of the wheel's 4096 lists is two cache misses (its
  // end and its storage), which a loop of nothing but pushes overlaps; and nothing put on the wheel this
  // frame is due before the next frame (it is due at the travel it was computed at or later, and the eye
  // does not move within a frame), so the frame's own looks at the wheel are the same.
  void schedule(glm::ivec2 v, bool is_split, float known_d = -1.0f) {
    if (forced(v)) return;
    const std::uint32_t k = id(v);
    RoamErrorMap::Entry& entry = map.entries[k];
    const float e = float(entry.error) * map.errorQuantum_m;  // map.bound_m
    if (e <= 0.0f) return;                                    // p = 0 at any distance
    const float critical = pixelsPerMetre * e / splitAt,
                d = known_d >= 0.0f ? known_d : distance_m(v, radiusOf(v), entry);
    const double slack = std::max(0.0, double(is_split ? critical - d : d - critical));
    const std::int64_t now = bucketOf(odometer_m);
    const std::int64_t due = std::min(now + kWheelBuckets - 1, bucketOf(odometer_m + slack));
    pending.push_back({std::uint32_t(due % kWheelBuckets), {k, ++entry.stamp}});
  }
  struct Pending {
    std::uint32_t bucket;
    Entry entry;
  };
  std::vector<Pending> pending;
  void placePending() {
    for (const Pending& p : pending) wheel[p.bucket].push_back(p.entry);
    pending.clear();
  }
  void check(glm::ivec2 v) {
    const RoamDiamond d = roamDiamond(v.x, v.y, n);
    const bool split = isSplit(v);
    // A split diamond with a split child is looked at again when its last split child merges, an unsplit
    // one without a triangle when a parent splits.
    if (split ? !mergeable(d) : !hasTriangle(d)) return;
    ++checks;  // wantSplit's, with its distance kept for the schedule
    bool want = forced(v);
    float dist = -1.0f;
    if (!want) {
      const RoamErrorMap::Entry& e = map.entries[id(v)];
      dist = distance_m(v, radius[d.depth], e);
      want = splitsAt(float(e.error) * map.errorQuantum_m, dist);
    }
    if (want == split)
      schedule(v, split, dist);
    else if (split)
      merge(v, true, dist);
    else
      forceSplit(v, true, dist);
  }
  // Every diamond in a queue gets its entry (after a rebuild).
  void enqueueAll(glm::ivec2 a, glm::ivec2 b0, glm::ivec2 b1) {
    const glm::ivec2 sum = b0 + b1;
    if ((sum.x | sum.y) & 1) return;
    const glm::ivec2 c = sum / 2;
    if (!isSplit(c)) {
      schedule(c, false);
      return;
    }
    if (mergeable(roamDiamond(c.x, c.y, n))) schedule(c, true);
    enqueueAll(c, a, b0);
    enqueueAll(c, b1, a);
  }
  // The split diamonds of the tree as it stands, into splitList (each once per triangle that reaches it).
  void collectSplits(glm::ivec2 a, glm::ivec2 b0, glm::ivec2 b1) {
    const glm::ivec2 sum = b0 + b1;
    if ((sum.x | sum.y) & 1) return;
    const glm::ivec2 c = sum / 2;
    if (!isSplit(c)) return;
    splitList.push_back(id(c));
    collectSplits(c, a, b0);
    collectSplits(c, b1, a);
  }
  void adaptQueues() {
    if (!queuesValid || pixelsPerMetre != queuesK || splitAt != queuesSplitAt) {
      // From scratch: clear what is split (a walk of the tree, not of the map), then rebuild and enqueue.
      splitList.clear();
      {
        glm::ivec2 tri[2][3];
        roots(tri);
        for (auto& t : tri) collectSplits(t[0], t[1], t[2]);
      }
      clearSplits();
      for (auto& bucket : wheel) bucket.clear();
      pending.clear();
      const bool was_cull = cull;
      cull = false;  // the queues adapt the whole map; culling happens as the mesh is written
      glm::ivec2 tri[2][3];
      roots(tri);
      for (auto& t : tri) refine(t[0], t[1], t[2], Cull::In);
      splitList.clear();
      cull = was_cull;
      odometer_m = 0.0;
      lastBucket = 0;
      if (streamOn) streamBuild();
      for (auto& t : tri) enqueueAll(t[0], t[1], t[2]);
      placePending();
      queuesValid = true, queuesK = pixelsPerMetre, queuesSplitAt = splitAt;
      lastEye = eye;
      return;
    }
    odometer_m += glm::length(eye - lastEye);
    lastEye = eye;
    const std::int64_t now = bucketOf(odometer_m);
    // From the last frame's bucket again: entries put there after it was processed.
    const std::int64_t from = std::max(lastBucket, now - kWheelBuckets + 1);
    std::vector<Entry> due;
    for (std::int64_t b = from; b <= now; ++b) {
      due.clear();
      std::swap(due, wheel[std::size_t(b % kWheelBuckets)]);
      // The entries' diamonds lie anywhere in the map's tables: start loading those a few entries on.
      constexpr std::size_t kAhead = 8;
      for (std::size_t q = 0; q < due.size(); ++q) {
#if defined(__GNUC__)
        if (q + kAhead < due.size()) {
          const std::uint32_t ahead = due[q + kAhead].id;
          __builtin_prefetch(&map.entries[ahead]);
          __builtin_prefetch(&splitBits[ahead >> 6]);
        }
#endif
        const Entry& e = due[q];
        if (map.entries[e.id].stamp == e.stamp) check(coords(e.id));
      }
    }
    placePending();
    lastBucket = now;
    if (streamDirty) {  // eight calm frames in a row: the stream comes back
      calmFrames = changes <= streamBudget() / 4 ? calmFrames + 1 : 0;
      if (calmFrames >= 8) streamBuild();
    }
  }

  // ---- [stream] the queues' mesh, kept from frame to frame ----
  // The queues patch it where they split or merge (each split replaces a diamond's one or two triangles by
  // their children, a merge puts them back). Its vertices carry their geomorph's attributes and are morphed
  // by the vertex shader (and its CPU twin, roamStreamHeight), so a vertex is written once, when its
  // diamond splits. Its triangles are kept per bucket, a triangle of depth bucketDepth (the segments, at
  // most 4096 a tree) and what lies under it, in pages that the bucket owns, so that culling is per bucket:
  // the frame's list is the visible buckets' pages, and a split or merge writes a few pages (MeshStream),
  // which is what a drawer copies.

  // Triangle key → (bucket << 32 | its place in the bucket): open addressing, linear probing,
  // backward-shift deletion.
  struct TriangleTable {
    static constexpr std::uint64_t kEmpty = ~std::uint64_t(0);
    struct Slot {
      std::uint64_t key, value;  // side by side: a probe is one cache line
    };
    std::vector<Slot> slots;
    std::size_t count = 0;
    int shift = 60;
    void reset(std::size_t expected) {
      std::size_t capacity = 16;
      while (capacity < 2 * expected) capacity *= 2;
      slots.assign(capacity, {kEmpty, 0});
      count = 0;
      shift = 64 - std::countr_zero(capacity);
    }
    std::size_t home(std::uint64_t key) const { return std::size_t((key * 0x9E3779B97F4A7C15ull) >> shift); }
    std::size_t find(std::uint64_t key) const {
      const std::size_t mask = slots.size() - 1;
      std::size_t s = home(key);
      while (slots[s].key != key && slots[s].key != kEmpty) s = (s + 1) & mask;
      return s;
    }
    std::uint64_t* get(std::uint64_t key) {
      const std::size_t s = find(key);
      return slots[s].key == key ? &slots[s].value : nullptr;
    }
    void put(std::uint64_t key, std::uint64_t value) {
      if (2 * (count + 1) > slots.size()) {
        std::vector<Slot> old = std::move(slots);
        reset(old.size());
        for (const Slot& o : old)
          if (o.key != kEmpty) put(o.key, o.value);
      }
      const std::size_t s = find(key);
      if (slots[s].key == kEmpty) slots[s].key = key, ++count;
      slots[s].value = value;
    }
    void erase(std::uint64_t key) {
      const std::size_t mask = slots.size() - 1;
      std::size_t hole = find(key);
      if (slots[hole].key != key) return;
      --count;
      for (std::size_t k = (hole + 1) & mask; slots[k].key != kEmpty; k = (k + 1) & mask)
        if (((k - home(slots[k].key)) & mask) >= ((k - hole) & mask)) {  // its home is not in (hole, k]
          slots[hole] = slots[k];
          hole = k;
        }
      slots[hole].key = kEmpty;
    }
  };
  struct Bucket {
    glm::ivec2 centre;  // its triangle's diamond: culled with that diamond's cylinder
    int depth;
    // Its triangles, packed from the start of its pages (MeshStream::kTrianglePage each): triangle k at
    // place k % P of page pages[k / P].
    std::vector<std::uint32_t> pages;
    std::uint32_t count;
    // A fine bucket (depth fineDepth, while its triangle exists): its coarse bucket and its place in that
    // bucket's list; a coarse one: its fine buckets (at most 64: six levels).
    std::uint32_t parent, place;
    std::vector<std::uint32_t> fine;
    float low, high;  // its diamond's interval in metres (classify's)
    // A coarse bucket: its fine buckets' volumes in the order of `fine` (their centres' x·spacing and
    // z·spacing, the classify's doubles, and their intervals), so that culling them reads one short
    // array each instead of an error map entry per bucket and tests four at a time (outsideFine). Sized to
    // a multiple of four; the lanes past fine.size() are not looked at.
    std::vector<double> fineX, fineZ;
    std::vector<float> fineLow, fineHigh;
  };
  // A coarse bucket's fine buckets (Bucket::fineX…) of disc radius radius_m that are outside the frustum:
  // bit k for its k-th fine bucket where classify(…) == Cull::Out, from the same floats in the same order
  // (so the same answers bit for bit), four buckets a step; the bits past its fine.size() are 0.
  std::uint64_t outsideFine(const Bucket& b, float radius_m) const {
    const std::size_t count = b.fine.size();
    std::uint64_t out_bits = 0;
    const float eye_y = float(eye.y);
#if defined(__SSE2__)
    const __m128d ex = _mm_set1_pd(eye.x), ez = _mm_set1_pd(eye.z);
    const __m128 r = _mm_set1_ps(radius_m), ey = _mm_set1_ps(eye_y), zero = _mm_setzero_ps();
    auto pick = [](__m128 mask, __m128 if_set, __m128 if_clear) {
      return _mm_or_ps(_mm_and_ps(mask, if_set), _mm_andnot_ps(mask, if_clear));
    };
    for (std::size_t k = 0; k < count; k += 4) {
      // classify's c.x = float(x·spacing − eye.x) (and z), lo and hi.
      const __m128 cx = _mm_movelh_ps(_mm_cvtpd_ps(_mm_sub_pd(_mm_loadu_pd(&b.fineX[k]), ex)),
                                      _mm_cvtpd_ps(_mm_sub_pd(_mm_loadu_pd(&b.fineX[k + 2]), ex)));
      const __m128 cz = _mm_movelh_ps(_mm_cvtpd_ps(_mm_sub_pd(_mm_loadu_pd(&b.fineZ[k]), ez)),
                                      _mm_cvtpd_ps(_mm_sub_pd(_mm_loadu_pd(&b.fineZ[k + 2]), ez)));
      const __m128 lx = _mm_sub_ps(cx, r), hx = _mm_add_ps(cx, r), lz = _mm_sub_ps(cz, r),
                   hz = _mm_add_ps(cz, r), ly = _mm_sub_ps(_mm_loadu_ps(&b.fineLow[k]), ey),
                   hy = _mm_sub_ps(_mm_loadu_ps(&b.fineHigh[k]), ey);
      __m128 out = zero;
      for (const PlaneLanes& p : planeLanes) {
        const __m128 far = _mm_add_ps(
            _mm_add_ps(_mm_add_ps(_mm_mul_ps(p.x, pick(p.mx, hx, lx)), _mm_mul_ps(p.y, pick(p.my, hy, ly))),
                       _mm_mul_ps(p.z, pick(p.mz, hz, lz))),
            p.w);
        out = _mm_or_ps(out, _mm_cmplt_ps(far, zero));
      }
      out_bits |= std::uint64_t(_mm_movemask_ps(out)) << k;
    }
#else
    for (std::size_t k = 0; k < count; ++k) {
      const glm::vec3 c(float(b.fineX[k] - eye.x), 0.0f, float(b.fineZ[k] - eye.z));
      const glm::vec3 lo(c.x - radius_m, b.fineLow[k] - eye_y, c.z - radius_m),
          hi(c.x + radius_m, b.fineHigh[k] - eye_y, c.z + radius_m);
      for (const glm::vec4& p : frustum.planes) {
        const glm::vec3 far(p.x >= 0 ? hi.x : lo.x, p.y >= 0 ? hi.y : lo.y, p.z >= 0 ? hi.z : lo.z);
        if (p.x * far.x + p.y * far.y + p.z * far.z + p.w < 0.0f) {
          out_bits |= std::uint64_t(1) << k;
          break;
        }
      }
    }
#endif
    return count >= 64 ? out_bits : out_bits & ((std::uint64_t(1) << count) - 1);
  }
  static constexpr std::uint32_t kPage = MeshStream::kTrianglePage;
  bool streamOn = false;  // ROAM's queues (not the rebuild, not RUSTiC's clusters)
  // A frame with more changes than a sixteenth of the stream's triangles (a jump of the camera) stops
  // patching: a patch costs ~20 scattered loads, a triangle of the mesh walk about one, and writing the
  // stream again costs several walks. While frames jump, the mesh is walked from the split flags as before
  // the stream (writeAll); after eight calm frames (a quarter of that budget) the stream is written again.
  bool streamDirty = false;
  int calmFrames = 0;
  std::uint64_t streamBudget() const {
    return std::max<std::uint64_t>(256, triangles.count / 16);
  }
  bool patching() {
    if (!streamOn || streamDirty) return false;
    if (changes > streamBudget()) streamDirty = true;
    return !streamDirty;
  }
  int bucketDepth = 0;  // the coarse buckets', always there
  int fineDepth = -1;   // the fine buckets', made and dropped by splits and merges (-1: none)
  std::vector<std::uint32_t> coarse, freeBuckets;
  std::vector<Bucket> buckets;
  TriangleTable triangles;
  // The triangle pages (3·kPage indices and kPage keys each; unused places hold (0, 0, 0) and no key).
  std::vector<std::uint32_t> pageIndices, freePages;
  std::vector<std::uint64_t> pageKeys;
  // Bitsets over the pages: free (all degenerate), and drawn this frame (emitStream).
  std::vector<std::uint64_t> pageFreeBits, pageDrawnBits;
  static void setBit(std::vector<std::uint64_t>& bits, std::size_t k, bool on) {
    if (k / 64 >= bits.size()) bits.resize(k / 64 + 1, 0);
    const std::uint64_t bit = std::uint64_t(1) << (k & 63);
    bits[k / 64] = on ? bits[k / 64] | bit : bits[k / 64] & ~bit;
  }
  // Per vertex slot: its geomorph's attributes (MeshStream: the vertex shader's input) and its sample.
  std::vector<StreamVertex> streamVerts;
  std::vector<std::uint32_t> slotSample, freeVertices;
  std::vector<std::uint32_t> streamVertex;  // per sample: its slot while it is a vertex, else kNone
  // The stream's generation (MeshStream) and this frame's number in it; the pages written since the last
  // select (marked so that a page is listed once).
  std::uint64_t streamGeneration = 0, streamFrame = 0;
  std::vector<std::uint8_t> vertexPageMark, indexPageMark;
  std::vector<std::uint32_t> vertexPagesWritten, indexPagesWritten;
  static void markPage(std::vector<std::uint8_t>& marks, std::vector<std::uint32_t>& list, std::size_t page) {
    if (page >= marks.size()) marks.resize(page + 1, 0);
    if (marks[page]) return;
    marks[page] = 1;
    list.push_back(std::uint32_t(page));
  }
  void startFrameMarks() {
    for (const std::uint32_t p : vertexPagesWritten) vertexPageMark[p] = 0;
    for (const std::uint32_t p : indexPagesWritten) indexPageMark[p] = 0;
    vertexPagesWritten.clear(), indexPagesWritten.clear();
  }

  std::uint64_t triangleKey(glm::ivec2 a, glm::ivec2 b0, glm::ivec2 b1) const {
    const glm::ivec2 sum = b0 + b1, to_apex = 2 * a - sum;
    const std::uint64_t side = to_apex.x > 0 || (to_apex.x == 0 && to_apex.y > 0);
    return ((std::uint64_t(sum.y) * std::uint64_t(2 * size + 1) + std::uint64_t(sum.x)) << 1) | side;
  }
  // A triangle's vertex slots, in the order it was added (apex, b0, b1): a split or merge reads its
  // corners' slots there rather than in streamVertex (a look per corner in a table of several MB).
  using Tri = std::array<std::uint32_t, 3>;
  // The place of a bucket's k-th triangle in the pages (triangles, not indices).
  std::size_t placeOf(const Bucket& b, std::uint32_t k) const {
    return std::size_t(b.pages[k / kPage]) * kPage + k % kPage;
  }
  // `where`: a triangle's value in the table (bucket << 32 | its number in the bucket).
  std::size_t placeOf(std::uint64_t where) const {
    return placeOf(buckets[std::uint32_t(where >> 32)], std::uint32_t(where));
  }
  void writeTriangle(std::size_t place, std::uint64_t key, const Tri& t) {
    pageKeys[place] = key;
    std::copy(t.begin(), t.end(), pageIndices.begin() + 3 * std::ptrdiff_t(place));
    markPage(indexPageMark, indexPagesWritten, place / kPage);
  }
  void addTriangle(std::uint64_t key, const Tri& t, std::uint32_t bucket) {
    Bucket& b = buckets[bucket];
    if (b.count % kPage == 0) {  // a new page, all degenerate
      std::uint32_t page = popFree(freePages);
      if (page != kNone) setBit(pageFreeBits, page, false);
      if (page == kNone) {
        page = std::uint32_t(pageKeys.size() / kPage);
        pageKeys.resize(pageKeys.size() + kPage), pageIndices.resize(pageIndices.size() + 3 * kPage, 0);
      }
      b.pages.push_back(page);
    }
    triangles.put(key, (std::uint64_t(bucket) << 32) | b.count);
    writeTriangle(placeOf(b, b.count++), key, t);
  }
  void addTriangle(glm::ivec2 a, glm::ivec2 b0, glm::ivec2 b1, std::uint32_t bucket) {
    addTriangle(triangleKey(a, b0, b1), {streamVertex[id(a)], streamVertex[id(b0)], streamVertex[id(b1)]},
                bucket);
  }
  Tri slotsAt(std::uint64_t where) const {
    const std::uint32_t* const t = &pageIndices[3 * placeOf(where)];
    return {t[0], t[1], t[2]};
  }
  // Triangle `key` (slots t) takes the place of triangle `old` (at `where`), which leaves.
  void replaceTriangle(std::uint64_t old, std::uint64_t where, std::uint64_t key, const Tri& t) {
    triangles.erase(old);
    writeTriangle(placeOf(where), key, t);
    triangles.put(key, where);
  }
  // The bucket's last triangle takes the place of triangle `key` (at `where`); its place becomes degenerate,
  // and a page left empty is freed.
  void removeTriangle(std::uint64_t key, std::uint64_t where) {
    const auto bucket = std::uint32_t(where >> 32), at = std::uint32_t(where);
    Bucket& b = buckets[bucket];
    const std::uint32_t last = b.count - 1;
    const std::size_t last_place = placeOf(b, last);
    if (at != last) {
      const std::uint32_t* const t = &pageIndices[3 * last_place];
      const std::uint64_t moved = pageKeys[last_place];
      writeTriangle(placeOf(b, at), moved, {t[0], t[1], t[2]});
      *triangles.get(moved) = where;
    }
    writeTriangle(last_place, 0, {0, 0, 0});
    if (--b.count % kPage == 0) {
      freePages.push_back(b.pages.back());
      setBit(pageFreeBits, b.pages.back(), true);
      b.pages.pop_back();
    }
    triangles.erase(key);
  }
  // The last of a free list, taken off it (kNone when it is empty).
  static std::uint32_t popFree(std::vector<std::uint32_t>& list) {
    if (list.empty()) return kNone;
    const std::uint32_t last = list.back();
    list.pop_back();
    return last;
  }
  // The vertex of a split diamond (d, its geometry) or a corner: its geomorph's attributes, from which the
  // vertex shader computes the height the rebuild's writer computes on the CPU (roamStreamHeight).
  void addVertex(glm::ivec2 v, const RoamDiamond* d) {
    std::uint32_t slot = popFree(freeVertices);
    if (slot == kNone) {
      slot = std::uint32_t(streamVerts.size());
      streamVerts.emplace_back(), slotSample.push_back(0);
    }
    const float h = field->at(v.x, v.y);
    StreamVertex& sv = streamVerts[slot];
    sv.a = {float(v.x) * spacing, h, float(v.y) * spacing, h};
    sv.b = glm::vec4(0.0f);
    if (d) {
      const RoamErrorMap::Entry& e = map.entries[id(v)];
      sv.b = {float(e.error) * map.errorQuantum_m, radiusOf(v), lowOf(e), highOf(e)};
      // Forced diamonds (and every diamond without a geomorph) are drawn at their height: mid = height.
      if (morphFraction > 0.0f && !forced(v))
        sv.a.w = 0.5f * (field->at(d->end[0].x, d->end[0].y) + field->at(d->end[1].x, d->end[1].y));
    }
    slotSample[slot] = id(v);
    streamVertex[id(v)] = slot;
    markPage(vertexPageMark, vertexPagesWritten, slot / MeshStream::kVertexPage);
  }
  // A free slot is used by no triangle; it keeps its attributes until it is given again.
  void removeVertex(glm::ivec2 v) {
    freeVertices.push_back(streamVertex[id(v)]);
    streamVertex[id(v)] = kNone;
  }
  // The ends of d's hypotenuse in the order of the triangle with apex a (the walk's winding).
  static void ordered(const RoamDiamond& d, glm::ivec2 a, glm::ivec2& b0, glm::ivec2& b1) {
    b0 = d.end[0], b1 = d.end[1];
    const glm::ivec2 u = b0 - a, w = b1 - a;
    if (u.x * w.y - u.y * w.x > 0) std::swap(b0, b1);
  }
  std::uint32_t newBucket(glm::ivec2 centre, int depth, std::uint32_t parent) {
    std::uint32_t b = popFree(freeBuckets);
    if (b == kNone) {
      b = std::uint32_t(buckets.size());
      buckets.emplace_back();
    }
    Bucket& k = buckets[b];
    k.centre = centre, k.depth = depth, k.parent = parent, k.place = 0, k.count = 0;
    k.pages.clear(), k.fine.clear();
    k.fineX.clear(), k.fineZ.clear(), k.fineLow.clear(), k.fineHigh.clear();
    const RoamErrorMap::Entry& e = map.entries[id(centre)];
    k.low = lowOf(e), k.high = highOf(e);
    if (parent == kNone) {
      coarse.push_back(b);
    } else {
      Bucket& p = buckets[parent];
      k.place = std::uint32_t(p.fine.size());
      p.fine.push_back(b);
      if (p.fineX.size() < p.fine.size()) {
        const std::size_t lanes = (p.fine.size() + 3) / 4 * 4;
        p.fineX.resize(lanes, 0.0), p.fineZ.resize(lanes, 0.0);
        p.fineLow.resize(lanes, 0.0f), p.fineHigh.resize(lanes, 0.0f);
      }
      setFineVolume(p, k.place, k);
    }
    return b;
  }
  void setFineVolume(Bucket& coarse_bucket, std::uint32_t place, const Bucket& fine_bucket) const {
    coarse_bucket.fineX[place] = double(fine_bucket.centre.x) * spacing;
    coarse_bucket.fineZ[place] = double(fine_bucket.centre.y) * spacing;
    coarse_bucket.fineLow[place] = fine_bucket.low, coarse_bucket.fineHigh[place] = fine_bucket.high;
  }
  void dropBucket(std::uint32_t b) {  // an empty fine bucket (its pages are free)
    const Bucket& k = buckets[b];
    Bucket& p = buckets[k.parent];
    std::vector<std::uint32_t>& list = p.fine;
    list[k.place] = list.back(), buckets[list[k.place]].place = k.place;
    list.pop_back();
    if (k.place < list.size()) setFineVolume(p, k.place, buckets[list[k.place]]);
    freeBuckets.push_back(b);
  }
  void streamSplit(glm::ivec2 c, const RoamDiamond& d) {
    addVertex(c, &d);
    const std::uint32_t sc = streamVertex[id(c)];
    const bool fine = depthOf(c) + 1 == fineDepth;  // its children start fine buckets
    for (int k = 0; k < d.apexes; ++k) {
      const glm::ivec2 a = d.apex[k];
      glm::ivec2 b0, b1;
      ordered(d, a, b0, b1);
      const std::uint64_t old = triangleKey(a, b0, b1), where = *triangles.get(old);
      const Tri t = slotsAt(where);  // a, b0, b1
      const std::uint64_t k0 = triangleKey(c, a, b0), k1 = triangleKey(c, b1, a);
      if (fine) {
        const auto parent = std::uint32_t(where >> 32);
        removeTriangle(old, where);
        addTriangle(k0, {sc, t[0], t[1]}, newBucket((a + b0) / 2, fineDepth, parent));
        addTriangle(k1, {sc, t[2], t[0]}, newBucket((b1 + a) / 2, fineDepth, parent));
      } else {
        replaceTriangle(old, where, k0, {sc, t[0], t[1]});
        addTriangle(k1, {sc, t[2], t[0]}, std::uint32_t(where >> 32));
      }
    }
  }
  void streamMerge(glm::ivec2 c, const RoamDiamond& d) {
    const bool fine = depthOf(c) + 1 == fineDepth;  // its children's fine buckets go
    for (int k = 0; k < d.apexes; ++k) {
      const glm::ivec2 a = d.apex[k];
      glm::ivec2 b0, b1;
      ordered(d, a, b0, b1);
      const std::uint64_t k0 = triangleKey(c, a, b0), k1 = triangleKey(c, b1, a),
                          key = triangleKey(a, b0, b1);
      const std::uint64_t w0 = *triangles.get(k0), w1 = *triangles.get(k1);
      const Tri t0 = slotsAt(w0), t1 = slotsAt(w1);  // c, a, b0 and c, b1, a
      const Tri parent_tri{t0[1], t0[2], t1[1]};
      if (fine) {
        const auto f0 = std::uint32_t(w0 >> 32), f1 = std::uint32_t(w1 >> 32);
        const std::uint32_t parent = buckets[f0].parent;
        removeTriangle(k0, w0);
        removeTriangle(k1, w1);  // alone in its own bucket: w1 still holds
        dropBucket(f0);
        dropBucket(f1);
        addTriangle(key, parent_tri, parent);
      } else {
        replaceTriangle(k0, w0, key, parent_tri);
        removeTriangle(k1, *triangles.get(k1));
      }
    }
    removeVertex(c);
  }
  void streamWalk(glm::ivec2 a, glm::ivec2 b0, glm::ivec2 b1, int depth, std::uint32_t bucket) {
    const glm::ivec2 sum = b0 + b1;
    if (depth == bucketDepth)
      bucket = newBucket(sum / 2, depth, kNone);
    else if (depth == fineDepth)
      bucket = newBucket(sum / 2, depth, bucket);
    if (((sum.x | sum.y) & 1) || !isSplit(sum / 2)) {
      addTriangle(a, b0, b1, bucket);
      return;
    }
    const glm::ivec2 c = sum / 2;
    if (streamVertex[id(c)] == kNone) {
      const RoamDiamond d = roamDiamond(c.x, c.y, n);
      addVertex(c, &d);
    }
    streamWalk(c, a, b0, depth + 1, bucket);
    streamWalk(c, b1, a, depth + 1, bucket);
  }
  // The stream of the split flags as they stand (after the queues adapt from scratch): a new generation.
  void streamBuild() {
    for (std::size_t s = 0; s < streamVerts.size(); ++s) streamVertex[slotSample[s]] = kNone;
    streamVerts.clear(), slotSample.clear(), freeVertices.clear();
    buckets.clear(), coarse.clear(), freeBuckets.clear();
    pageIndices.clear(), pageKeys.clear(), freePages.clear(), pageFreeBits.clear();
    triangles.reset(std::size_t(splitCount) * 2 + 16);
    streamDirty = false, calmFrames = 0;
    ++streamGeneration, streamFrame = 0;
    for (const glm::ivec2 corner :
         {glm::ivec2(0, 0), glm::ivec2(size, 0), glm::ivec2(0, size), glm::ivec2(size, size)})
      addVertex(corner, nullptr);
    glm::ivec2 tri[2][3];
    roots(tri);
    for (auto& t : tri) streamWalk(t[0], t[1], t[2], 0, kNone);
  }
  // The frame's list: the stream (spans into it), its pages written this frame, the geomorph's uniforms,
  // and the visible buckets' pages as runs in the pages' order: a run is a longest stretch of pages each
  // visible or free (a free page is all degenerate), from a visible page to a visible page. Fewer draws
  // than one run per bucket: the buckets' pages interleave once splits and merges have reused free pages.
  void emitStream(DrawList& out) {
    MeshStream& s = out.stream;
    s.generation = streamGeneration, s.frame = ++streamFrame;
    s.vertices = streamVerts, s.indices = pageIndices;
    if (streamFrame > 1) s.vertexPages = vertexPagesWritten, s.indexPages = indexPagesWritten;
    s.morph = {eyeF, pixelsPerMetre, tau, morphFraction > 0.0f ? splitAt : tau, eyeMargin_m};
    std::uint64_t drawn = 0;
    const std::size_t pages = pageKeys.size() / kPage, words = (pages + 63) / 64;
    pageDrawnBits.assign(words, 0);
    pageFreeBits.resize(words, 0);
    auto take = [&](const Bucket& b) {
      drawn += b.count;
      for (const std::uint32_t p : b.pages) pageDrawnBits[p / 64] |= std::uint64_t(1) << (p & 63);
    };
    for (const std::uint32_t k : coarse) {
      const Bucket& b = buckets[k];
      const Cull cls = cull ? classify(b.centre, radius[b.depth], b.low, b.high) : Cull::In;
      if (cls == Cull::Out) continue;
      take(b);
      // Its fine buckets (all inside its volume: an IN bucket's are IN) that are not outside.
      const std::uint64_t outside =
          cls == Cull::Partial && !b.fine.empty() ? outsideFine(b, radius[fineDepth]) : 0;
      for (std::size_t f = 0; f < b.fine.size(); ++f)
        if (!((outside >> f) & 1)) take(buckets[b.fine[f]]);
    }
    // Runs: from each drawn page on over drawn or free pages, up to the last drawn page before a page that
    // is neither (a blocker) or the end: found a word of 64 pages at a time.
    auto next = [&](std::size_t from, bool blockers) {  // the first drawn page (or blocker) ≥ from
      for (std::size_t w = from / 64; w < words; ++w) {
        std::uint64_t bits = blockers ? ~(pageDrawnBits[w] | pageFreeBits[w]) : pageDrawnBits[w];
        if (w == from / 64) bits &= ~std::uint64_t(0) << (from % 64);
        if (bits) return std::min(pages, w * 64 + std::size_t(std::countr_zero(bits)));
      }
      return pages;
    };
    auto lastDrawnBefore = [&](std::size_t end) {  // the last drawn page < end (there is one)
      for (std::size_t w = (end - 1) / 64;; --w) {
        std::uint64_t bits = pageDrawnBits[w];
        if (w == (end - 1) / 64 && end % 64 != 0) bits &= (std::uint64_t(1) << (end % 64)) - 1;
        if (bits) return w * 64 + 63 - std::size_t(std::countl_zero(bits));
      }
    };
    for (std::size_t first = next(0, false); first < pages;) {
      const std::size_t blocker = next(first + 1, true), last = lastDrawnBefore(blocker);
      out.ranges.push_back(
          {std::uint32_t(first * 3 * kPage), std::uint32_t((last + 1 - first) * 3 * kPage), 0, 0, 0.0f});
      first = blocker < pages ? next(blocker + 1, false) : pages;
    }
    out.triangles = drawn;
    out.vertices = streamVerts.size() - freeVertices.size();
  }

  // ---- [mesh] ----

  // The list being written: while it is written, its vectors are longer than what is used (`vertices`,
  // `indices`) so that a vertex or a triangle is a plain store (push_back, out of line in the recursion,
  // was a sixth of the walk's instructions); finish() cuts them to what was written.
  struct Writer {
    DrawList* list = nullptr;
    TriangleMesh* mesh = nullptr;  // instead of list: no morph, no culling
    bool morphs = false;           // list, and a morph band
    std::size_t first = 0;         // this write's first vertex in positions
    std::vector<glm::vec3>* positions = nullptr;
    std::vector<std::uint32_t>* indexList = nullptr;
    std::size_t vertices = 0, indices = 0;
    // overwrite: the vectors' elements are written from the start, as they stand (the rebuild's list, which
    // select() does not empty: what the last frame left is written over rather than zeroed again).
    void begin(float morph_fraction, bool overwrite = false) {
      positions = list ? &list->positions : &mesh->positions;
      indexList = list ? &list->indices : &mesh->indices;
      morphs = list && morph_fraction > 0.0f;
      first = vertices = overwrite ? 0 : positions->size();
      indices = overwrite ? 0 : indexList->size();
    }
    // The vectors grow a chunk at a time (zeroed by resize, then written while still in the cache).
    static constexpr std::size_t kChunk = 4096;
    [[gnu::always_inline]] std::uint32_t addVertex(const glm::vec3& p) {
      if (vertices == positions->size()) positions->resize(vertices + kChunk);
      (*positions)[vertices] = p;
      return std::uint32_t(vertices++);
    }
    [[gnu::always_inline]] void addTriangle(std::uint32_t a, std::uint32_t b0, std::uint32_t b1) {
      if (indices + 3 > indexList->size()) indexList->resize(indices + 3 * kChunk);
      std::uint32_t* const t = indexList->data() + indices;
      t[0] = a, t[1] = b0, t[2] = b1;
      indices += 3;
    }
    void finish() {
      positions->resize(vertices);
      indexList->resize(indices);
    }
  };
  // v's index in this write's vertex list, or kNone. A sample's position is written only once per write,
  // and always as the same floats, so an index from vertexOf that holds v's x and z is v's.
  [[gnu::always_inline]] std::uint32_t written(glm::ivec2 v, const Writer& w) const {
    const std::uint32_t slot = vertexOf[id(v)];
    if (slot == kNone || slot < w.first || slot >= w.vertices) return kNone;
    const glm::vec3& p = (*w.positions)[slot];
    return p.x == float(v.x) * spacing && p.z == float(v.y) * spacing ? slot : kNone;
  }
  std::uint32_t vertex(glm::ivec2 v, float y, Writer& w) {
    const std::uint32_t known = written(v, w);
    if (known != kNone) return known;
    const std::uint32_t slot = w.addVertex({float(v.x) * spacing, y, float(v.y) * spacing});
    vertexOf[id(v)] = slot;
    return slot;
  }
  // What both mesh writers do first at the triangle of depth `depth` with hypotenuse b0–b1: c = its
  // midpoint, the diamond that would split it (depth `depth` too; none for a half cell), classified against
  // the frustum while cls is partial, and whether it is split. kByPriority (the rebuild): split when it
  // wants to (p > μτ or a segment): {p > μτ} is closed under parents (roam.h), so deciding every triangle
  // on its own gives the conforming mesh the force splits would, with no split flags to set, clear or read;
  // else the split flags (the queues, and the tests' forceSplit/merge). t: the geomorph of a split c.
  // (ROAM's rebuild has its own walk, rebuildWrite, with the same decisions; this one's kByPriority is
  // RUSTiC's.)
  enum class Visit { Culled, Leaf, Split };
  template <bool kByPriority>
  [[gnu::always_inline]] Visit visit(glm::ivec2 b0, glm::ivec2 b1, int depth, bool morphs, Cull& cls,
                                     glm::ivec2& c, float& t) {
    const glm::ivec2 sum = b0 + b1;
    if ((sum.x | sum.y) & 1) return Visit::Leaf;
    c = sum / 2;
    const std::uint32_t k = id(c);
    // The flags' path looks at the entry only to classify or to morph a split diamond.
    if (!kByPriority && cls != Cull::Partial && !splitBit(k)) return Visit::Leaf;
    const RoamErrorMap::Entry& e = map.entries[k];
    const float r = radius[depth];
    if (cls == Cull::Partial) {
      cls = classify(c, r, e);
      if (cls == Cull::Out) return Visit::Culled;
    }
    const bool is_forced = depth < forcedDepth;
    if (kByPriority) {
      if (is_forced) {
        t = 1.0f;
        return Visit::Split;
      }
      ++checks;
      const float bound = float(e.error) * map.errorQuantum_m, d = distance_m(c, r, e);
      if (!splitsAt(bound, d)) return Visit::Leaf;
      ++changes;
      t = morphs ? morphOf(bound, d) : 1.0f;
      return Visit::Split;
    }
    if (!splitBit(k)) return Visit::Leaf;
    t = morphs && !is_forced ? morphOf(float(e.error) * map.errorQuantum_m, distance_m(c, r, e)) : 1.0f;
    return Visit::Split;
  }
  // sum: twice a diamond's centre (odd: a half cell, no diamond).
  void prefetchDiamond(glm::ivec2 sum) const {
#if defined(__GNUC__)
    if ((sum.x | sum.y) & 1) return;
    const std::size_t k = map.index(sum.x / 2, sum.y / 2);
    __builtin_prefetch(&map.entries[k]);
    __builtin_prefetch(&splitBits[k >> 6]);
    if (!vertexOf.empty()) __builtin_prefetch(&vertexOf[k]);
    __builtin_prefetch(&field->heights()[k]);
#else
    (void)sum;
#endif
  }
  // A corner of a triangle being written: its sample, drawn height y, true height hgt, and its index in the
  // frame's list, shared down the recursion: the slot belongs to the caller (kNone until a triangle under
  // it first writes the vertex), so only the first use in a subtree looks in vertexOf (which the subtree on
  // the diamond's other side then finds) — the thesis's index passing.
  struct Corner {
    glm::ivec2 p;
    float y, hgt;
    std::uint32_t* slot;
  };
  // The mesh of the split flags.
  void write(const Corner& a, const Corner& b0, const Corner& b1, int depth, Cull cls, Writer& w) {
    glm::ivec2 c{0};
    float t = 1.0f;
    switch (visit<false>(b0.p, b1.p, depth, w.morphs, cls, c, t)) {
      case Visit::Culled:
        return;
      case Visit::Split: {
        // The children's diamonds are the next looks: start loading them (their entries, vertex slots and
        // heights lie anywhere in tables of several MB; the traversal is bound by these misses), and their
        // children's, which the first child's walk reaches before the second child is looked at.
        prefetchDiamond(a.p + b0.p);
        prefetchDiamond(b1.p + a.p);
        prefetchDiamond(c + a.p), prefetchDiamond(b0.p + c), prefetchDiamond(b1.p + c);
        // The diamond's other triangle may have written c already (its children's apex): reuse its height.
        const std::uint32_t ic = written(c, w);
        const float hc = field->at(c.x, c.y);
        float yc;
        if (ic != kNone)
          yc = (*w.positions)[ic].y;
        else if (w.list) {
          const float mid = 0.5f * (b0.hgt + b1.hgt);  // the stream's Morph::mid: the same floats
          yc = morphedHeight(mid, hc, t);
        } else {
          yc = hc;
        }
        std::uint32_t slot = ic;
        const Corner mid{c, yc, hc, &slot};
        write(mid, a, b0, depth + 1, cls, w);
        write(mid, b1, a, depth + 1, cls, w);
        return;
      }
      case Visit::Leaf:
        break;
    }
    for (const Corner* v : {&a, &b0, &b1})
      if (*v->slot == kNone) *v->slot = vertex(v->p, v->y, w);
    w.addTriangle(*a.slot, *b0.slot, *b1.slot);
  }
  // The rebuild's walk (ROAM, a list): visit<true>'s decisions, the stream's floats, from the walk records
  // (WalkRecord: one look a visit, a sample's vertex found by its stamp). A corner carries its record's
  // index.
  struct WalkCorner {
    glm::ivec2 p;
    std::uint32_t record;
    float y, hgt;
    std::uint32_t* slot;
  };
  [[gnu::always_inline]] void prefetchWalk(std::uint32_t i0, std::uint32_t i1) const {
#if defined(__GNUC__)
    // (For a half cell, whose ends' sum is odd, the mean is a record in the table all the same.)
    __builtin_prefetch(&walkRecords[(i0 + i1) >> 1]);
#else
    (void)i0, (void)i1;
#endif
  }
  [[gnu::always_inline]] std::uint32_t walkVertex(const WalkCorner& v, Writer& w) {
    WalkRecord& r = walkRecords[v.record];
    if (r.stamp == walkStamp) return r.vertex;
    r.stamp = walkStamp;
    return r.vertex = w.addVertex({float(v.p.x) * spacing, v.y, float(v.p.y) * spacing});
  }
  // reach: a lower bound on the computed distance of every diamond this triangle holds (its parent's
  // distance less the rounding margin; 0 if unknown): a diamond with K·e ≤ μτ·reach cannot split, and is
  // told so without its own distance (the same decision: roam.h's discs nest with 0.02·h to spare, the
  // intervals nest, and the float distances err by less than the margin). ceil: an upper bound on the
  // same distances (ceilingBelow: its parent's distance plus its parent's cylinder's width and height and
  // the rounding; ∞ if unknown): a diamond with K·e > μτ·ceil splits, and with K·e ≥ τ·ceil (rounded up) its
  // t is 1 (p ≥ τ), so it is told both without its own distance (the same decision and the same t: each
  // product rounds monotonically), and its children keep this reach and ceil.
  // kPartial: the triangle's parent was partly inside the frustum (culling on), so it is classified; else
  // it is inside (an IN triangle's descendants are IN). kMorphs: w.morphs.
  template <bool kPartial, bool kMorphs>
  void rebuildWrite(const WalkCorner& a, const WalkCorner& b0, const WalkCorner& b1, int depth, float reach,
                    float ceil, Writer& w) {
    const glm::ivec2 sum = b0.p + b1.p;
    if (!((sum.x | sum.y) & 1)) {
      const glm::ivec2 c(sum.x >> 1, sum.y >> 1);
      const std::uint32_t k = (b0.record + b1.record) >> 1;
      const WalkRecord& r = walkRecords[k];
      const float rad = radius[depth];
      bool split = true;
      float t = 1.0f;
      std::uint32_t ic = kNone;
      Cull cls = Cull::In;
      if (kPartial) {
        cls = classify(c, rad, r.low, r.high);
        if (cls == Cull::Out) return;
      }
      if (depth >= forcedDepth) {
        if (r.stamp == walkStamp) {  // its other triangle split it and wrote its vertex
          ic = r.vertex;
          ++changes;
          reach = 0.0f;
          ceil = kFar;
        } else {
          ++checks;
          const float bound = float(r.error) * map.errorQuantum_m, e = pixelsPerMetre * bound;
          if (e > splitAt * ceil && (!kMorphs || e >= tau * ceil * (1.0f + 0x1p-22f))) {
            ++changes;  // p > μτ (and p ≥ τ: t = 1) at every distance up to ceil
          } else {
            split = e > splitAt * reach;
            if (split) {
              const float low = map.heightBase_m + float(r.low) * map.heightQuantum_m,
                          high = map.heightBase_m + float(r.high) * map.heightQuantum_m;
              const float d = distance_m(c, rad, low, high);
              split = e > splitAt * d;  // splitsAt(bound, d)
              if (split) {
                ++changes;
                // morphOf(bound, d), without its division where p ≥ τ (e ≥ τ·d, τ·d rounded up): t = 1
                if (kMorphs && e < tau * d * (1.0f + 0x1p-22f)) t = morphOf(bound, d);
                reach = std::max(0.0f, d * (1.0f - 0x1p-20f) - eyeMargin_m);
                ceil = ceilingBelow(d, rad, low, high);
              }
            }
          }
        }
      }
      if (split) {
        prefetchWalk(b1.record, a.record);
        prefetchWalk(k, a.record), prefetchWalk(b0.record, k), prefetchWalk(b1.record, k);
        const float hc = r.height;
        const float yc = ic != kNone ? (*w.positions)[ic].y : morphedHeight(0.5f * (b0.hgt + b1.hgt), hc, t);
        const WalkCorner mid{c, k, yc, hc, &ic};
        if (depth == finestDepth) {  // the children are half cells, leaves without a look
          walkLeaf(mid, a, b0, w);
          walkLeaf(mid, b1, a, w);
          return;
        }
        if (kPartial && cls == Cull::Partial) {
          rebuildWrite<true, kMorphs>(mid, a, b0, depth + 1, reach, ceil, w);
          rebuildWrite<true, kMorphs>(mid, b1, a, depth + 1, reach, ceil, w);
        } else {
          rebuildWrite<false, kMorphs>(mid, a, b0, depth + 1, reach, ceil, w);
          rebuildWrite<false, kMorphs>(mid, b1, a, depth + 1, reach, ceil, w);
        }
        return;
      }
    }
    walkLeaf(a, b0, b1, w);
  }
  static constexpr float kFar = std::numeric_limits<float>::infinity();
  // An upper bound on the computed distance (distance_m) of every diamond below a diamond of computed
  // distance d, disc radius rad and interval [low, high]: their cylinders lie in its cylinder, so their
  // exact distances are at most its exact distance plus its width 2·rad and height; its exact distance is
  // at most d plus what rounding took off (< 2 margins, the eye's height's rounding and a few 2^-24 of d:
  // 8 margins and 2^-20 of d cover it), and each computed distance is at most its exact one (setEye).
  float ceilingBelow(float d, float rad, float low, float high) const {
    return (d * (1.0f + 0x1p-20f) + 8.0f * eyeMargin_m + 2.0f * rad + (high - low)) * (1.0f + 0x1p-20f);
  }
  [[gnu::always_inline]] void walkLeaf(const WalkCorner& a, const WalkCorner& b0, const WalkCorner& b1,
                                       Writer& w) {
    for (const WalkCorner* v : {&a, &b0, &b1})
      if (*v->slot == kNone) *v->slot = walkVertex(*v, w);
    w.addTriangle(*a.slot, *b0.slot, *b1.slot);
  }
  void rebuildAll(Cull cls, Writer& w) {
    if (++walkStamp == 0) {  // the counter wrapped: no stamp may look like this write's
      for (WalkRecord& r : walkRecords) r.stamp = 0;
      walkStamp = 1;
    }
    w.begin(morphFraction, /*overwrite=*/true);
    glm::ivec2 tri[2][3];
    roots(tri);
    for (auto& t : tri) {
      std::uint32_t slot[3] = {kNone, kNone, kNone};
      WalkCorner corner[3];
      for (int k = 0; k < 3; ++k) {
        const std::uint32_t i = id(t[k]);
        corner[k] = {t[k], i, walkRecords[i].height, walkRecords[i].height, &slot[k]};
      }
      const bool partial = cls == Cull::Partial;
      if (partial && w.morphs)
        rebuildWrite<true, true>(corner[0], corner[1], corner[2], 0, 0.0f, kFar, w);
      else if (partial)
        rebuildWrite<true, false>(corner[0], corner[1], corner[2], 0, 0.0f, kFar, w);
      else if (w.morphs)
        rebuildWrite<false, true>(corner[0], corner[1], corner[2], 0, 0.0f, kFar, w);
      else
        rebuildWrite<false, false>(corner[0], corner[1], corner[2], 0, 0.0f, kFar, w);
    }
    w.finish();
  }
  // RUSTiC: every leaf triangle (a; b0, b1) of depth `depth` as a cluster.
  template <bool kByPriority>
  void writeClusters(glm::ivec2 a, glm::ivec2 b0, glm::ivec2 b1, std::uint32_t depth, Cull cls,
                     std::vector<ClusterInstance>& out) {
    glm::ivec2 c{0};
    float t = 1.0f;
    switch (visit<kByPriority>(b0, b1, int(depth), false, cls, c, t)) {
      case Visit::Culled:
        return;
      case Visit::Split:
        writeClusters<kByPriority>(c, a, b0, depth + 1, cls, out);
        writeClusters<kByPriority>(c, b1, a, depth + 1, cls, out);
        return;
      case Visit::Leaf:
        out.push_back({a, b0, b1, depth});
    }
  }
  template <bool kByPriority>
  void writeAllClusters(Cull cls, std::vector<ClusterInstance>& out) {
    glm::ivec2 tri[2][3];
    roots(tri);
    for (auto& t : tri) writeClusters<kByPriority>(t[0], t[1], t[2], 0, cls, out);
  }
  void writeAll(Cull cls, Writer& w) {
    if (vertexOf.empty()) vertexOf.assign(map.entries.size(), kNone);
    w.begin(morphFraction);
    glm::ivec2 tri[2][3];
    roots(tri);
    for (auto& t : tri) {
      std::uint32_t slot[3] = {kNone, kNone, kNone};  // the corners: found through vertexOf
      Corner corner[3];
      for (int k = 0; k < 3; ++k) {
        const float h = field->at(t[k].x, t[k].y);
        corner[k] = {t[k], h, h, &slot[k]};
      }
      write(corner[0], corner[1], corner[2], 0, cls, w);
    }
    w.finish();
  }
};

// ---- [method] ----

float roamStreamHeight(const StreamVertex& v, const StreamMorph& u) {
  // Impl::distance_m, priorityPx, morphOf and morphedHeight, the same floats in the same order.
  const float dx = v.a.x - u.eye.x, dz = v.a.z - u.eye.z;
  const float dxz = std::max(0.0f, std::sqrt(dx * dx + dz * dz) - (v.b.y + u.margin_m));
  const float dy = std::max({0.0f, v.b.z - u.eye.y, u.eye.y - v.b.w});
  const float d = std::sqrt(dxz * dxz + dy * dy);
  const float e = u.pixelsPerMetre * v.b.x;
  const float p = d > 0.0f ? e / d : (e > 0.0f ? std::numeric_limits<float>::infinity() : 0.0f);
  const float t = u.tau > u.splitAt ? std::clamp((p - u.splitAt) / (u.tau - u.splitAt), 0.0f, 1.0f) : 1.0f;
  return t >= 1.0f ? v.a.y : v.a.w + t * (v.a.y - v.a.w);
}

RoamLod::RoamLod(bool clusters) : impl_(std::make_unique<Impl>()), clusters_(clusters) {}
RoamLod::~RoamLod() = default;

Status RoamLod::build(const Heightfield& field, const LodConfig& config) {
  const auto t0 = std::chrono::steady_clock::now();
  Result<RoamErrorMap> map = buildRoamErrorMap(field);
  if (!map) return map.error();
  const int size = map->size - 1;
  if (config.roamSegments < 1 || config.roamSegments > size ||
      !std::has_single_bit(unsigned(config.roamSegments)))
    return Error{fmt::format(
        "roam: --roam-segments {} is not a power of two between 1 and {} (the map's quads a side)",
        config.roamSegments, size)};
  if (!(config.roamMorphFraction >= 0.0f && config.roamMorphFraction <= 0.9f))
    return Error{fmt::format("roam: the morph fraction {} is outside [0, 0.9]", config.roamMorphFraction)};
  if (config.roamTriangleTarget < 0)
    return Error{fmt::format("roam: the triangle target {} is negative", config.roamTriangleTarget)};
  const int forced_depth = 2 * std::countr_zero(unsigned(config.roamSegments));
  const int cluster_depth = clusters_ ? config.rusticClusterDepth : 0;
  if (clusters_ && (cluster_depth < 2 || cluster_depth > 10 || cluster_depth % 2 != 0 ||
                    forced_depth + cluster_depth > 2 * map->levels))
    return Error{fmt::format(
        "rustic: --rustic-cluster {} is not an even depth between 2 and {} (10 at most; {} segments leave "
        "{} bintree levels on this {}x{} map)",
        cluster_depth, std::min(10, (2 * map->levels - forced_depth) / 2 * 2), config.roamSegments,
        2 * map->levels - forced_depth, map->size, map->size)};
  if (clusters_) raiseToClusterErrors(*map, field, cluster_depth);
  Impl& m = *impl_;
  m = Impl{};
  m.field = &field;
  m.map = std::move(map).value();
  m.n = m.map.levels, m.size = size, m.width = m.map.size;
  m.spacing = field.spacing();
  m.forcedDepth = forced_depth;
  m.mode = config.roamMode;
  m.target = config.roamTriangleTarget;
  // RUSTiC swaps whole clusters: no geomorph (rustic.h), so it splits at τ.
  m.morphFraction = clusters_ ? 0.0f : config.roamMorphFraction;
  m.clusterDepth = cluster_depth;
  // The rebuild's walk keeps its vertices in its records; its vertexOf is made only if the flags' writer
  // runs (writeMesh, for tests).
  if (clusters_)
    m.clusterShape = rusticClusterShape(cluster_depth);
  else if (m.mode == LodConfig::RoamMode::Rebuild)
    m.buildWalkRecords();
  else
    m.vertexOf.assign(m.map.entries.size(), kNone);
  m.streamOn = !clusters_ && m.mode == LodConfig::RoamMode::Queues;
  if (m.streamOn) m.streamVertex.assign(m.map.entries.size(), kNone);
  m.bucketDepth = std::min({m.forcedDepth, 2 * m.n - 1, 12});
  m.fineDepth = std::min(m.bucketDepth + 6, 2 * m.n - 1);
  if (m.fineDepth <= m.bucketDepth) m.fineDepth = -1;
  for (int depth = 0; depth < 2 * m.n && depth < 64; ++depth) {
    const int k = m.n - 1 - depth / 2;  // h = 2^k; even depths are squares
    m.radius[depth] = (depth % 2 == 0 ? kSquareRadius : kEdgeRadius) * float(1 << k) * m.spacing;
  }
  m.splitBits.assign((m.map.entries.size() + 63) / 64, 0);
  m.wheel.assign(kWheelBuckets, {});
  m.bucket_m = double(m.spacing) / 4.0;
  m.stats.buildMs = msSince(t0);
  m.stats.meshBytes = m.map.bytes() + (m.vertexOf.size() + m.streamVertex.size()) * sizeof(std::uint32_t) +
                      m.walkRecords.size() * sizeof(Impl::WalkRecord) +
                      m.splitBits.size() * sizeof(std::uint64_t) + m.clusterShape.bytes();
  return Ok{};
}

void RoamLod::select(const View& view, float error_px, DrawList& out) {
  Impl& m = *impl_;
  const bool rebuild = m.mode == LodConfig::RoamMode::Rebuild;
  {
    // ROAM's rebuild writes its mesh over the list's vectors as they stand (Writer::begin): kept, not
    // emptied, so that their elements need not be zeroed again as they grow back (2 % of the frame).
    std::vector<glm::vec3> positions;
    std::vector<std::uint32_t> indices;
    const bool keep = rebuild && !clusters_ && m.field;
    if (keep) positions.swap(out.positions), indices.swap(out.indices);
    out.clear();
    if (keep) positions.swap(out.positions), indices.swap(out.indices);
  }
  if (!m.field) return;
  const auto t0 = std::chrono::steady_clock::now();
  m.setEye(view.position_m);
  m.setFrustum(view.frustumRelative);
  m.cull = view.cull;
  m.pixelsPerMetre = cdlodPixelsPerMetre(view);
  if (m.target > 0) {
    if (m.adaptedTau <= 0.0f) m.adaptedTau = std::max(error_px, 0.05f);
    m.tau = m.adaptedTau;
  } else {
    m.tau = std::max(error_px, 1e-3f);
  }
  m.splitAt = m.tau * (1.0f - m.morphFraction);
  m.changes = m.checks = 0;
  // The rebuild decides each triangle as the mesh is written (Impl::visit): its adaptation and its mesh
  // are one pass, timed as the mesh.
  if (rebuild) {
    m.queuesValid = false;
    m.clearSplits();  // what the tests' forceSplit left (nothing, usually)
  } else {
    if (m.streamOn) m.startFrameMarks();
    m.adaptQueues();
  }
  m.adaptMs = msSince(t0);
  const auto t1 = std::chrono::steady_clock::now();
  const Cull cls = m.cull ? Cull::Partial : Cull::In;
  if (clusters_) {
    if (rebuild)
      m.writeAllClusters<true>(cls, out.clusters);
    else
      m.writeAllClusters<false>(cls, out.clusters);
    out.triangles = out.clusters.size() * (m.clusterShape.indices.size() / 3);
    out.vertices = out.clusters.size() * m.clusterShape.positions.size();
  } else {
    if (m.streamOn && !m.streamDirty) {
      m.emitStream(out);
    } else {
      Impl::Writer w{&out, nullptr};
      if (rebuild)
        m.rebuildAll(cls, w);
      else
        m.writeAll(cls, w);
      out.vertices = out.positions.size();
      out.triangles = out.indices.size() / 3;
    }
  }
  if (rebuild) m.splitCount = m.changes;
  m.emitMs = msSince(t1);
  if (m.target > 0) {
    // AdaptModel: τ follows the triangle count, in steps of 2^(1/32) so that it settles.
    const double ratio =
        std::clamp(double(std::max<std::uint64_t>(out.triangles, 1)) / double(m.target), 0.25, 4.0);
    const double next = std::clamp(double(m.tau) * std::sqrt(ratio), 0.05, 1000.0);
    m.adaptedTau = float(std::exp2(std::round(32.0 * std::log2(next)) / 32.0));
  }
  m.stats.triangles = out.triangles;
  m.stats.vertices = out.vertices;
  m.stats.lastSelectMs = msSince(t0);
}

LodStats RoamLod::stats() const {
  return impl_->stats;
}
const RoamErrorMap& RoamLod::errorMap() const {
  return impl_->map;
}
float RoamLod::lastThresholdPx() const {
  return impl_->tau;
}
double RoamLod::lastAdaptMs() const {
  return impl_->adaptMs;
}
double RoamLod::lastEmitMs() const {
  return impl_->emitMs;
}
std::uint64_t RoamLod::lastChanges() const {
  return impl_->changes;
}
std::uint64_t RoamLod::lastChecks() const {
  return impl_->checks;
}
std::uint64_t RoamLod::splitDiamonds() const {
  return impl_->splitCount;
}
bool RoamLod::isSplit(int i, int j) const {
  return impl_->isDiamond({i, j}) && impl_->isSplit({i, j});
}
void RoamLod::forceSplit(int i, int j) {
  if (!impl_->field || !impl_->isDiamond({i, j})) return;
  impl_->queuesValid = false;
  impl_->forceSplit({i, j}, false);
}
bool RoamLod::merge(int i, int j) {
  Impl& m = *impl_;
  if (!m.field || !m.isDiamond({i, j}) || !m.isSplit({i, j}) || !m.mergeable(roamDiamond(i, j, m.n)))
    return false;
  m.queuesValid = false;
  m.merge({i, j}, false);
  return true;
}
void RoamLod::writeMesh(TriangleMesh& out) const {
  Impl& m = *impl_;
  if (!m.field) return;
  if (clusters_) {
    std::vector<ClusterInstance> clusters;
    m.writeAllClusters<false>(Cull::In, clusters);
    expandClusters(*m.field, m.clusterShape, int(drawParameter()), clusters, out);
    return;
  }
  Impl::Writer w{nullptr, &out};
  m.writeAll(Cull::In, w);
}
const StaticMesh* RoamLod::staticMesh() const {
  return clusters_ ? &impl_->clusterShape : nullptr;
}
std::uint32_t RoamLod::drawParameter() const {
  return clusters_ ? 1u << (impl_->clusterDepth / 2) : 0u;
}
void RoamLod::drawnTriangles(const View& view, const DrawList& list, TriangleMesh& out) const {
  if (!clusters_ && list.stream.generation != 0) {
    // The stream's visible pages, each vertex morphed once (roamStreamHeight: terrain_dynamic.vert's
    // twin); the pages' degenerate padding draws nothing and is left out.
    const MeshStream& s = list.stream;
    std::vector<std::uint32_t> remap(s.vertices.size(), kNone);
    for (const DrawRange& r : list.ranges)
      for (std::uint32_t k = r.firstIndex; k < r.firstIndex + r.indexCount; k += 3) {
        const std::uint32_t* const t = &s.indices[k];
        if (t[0] == t[1] && t[1] == t[2]) continue;
        for (int c = 0; c < 3; ++c) {
          std::uint32_t& v = remap[t[c]];
          if (v == kNone) {
            const StreamVertex& sv = s.vertices[t[c]];
            v = std::uint32_t(out.positions.size());
            out.positions.push_back({sv.a.x, roamStreamHeight(sv, s.morph), sv.a.z});
          }
          out.indices.push_back(v);
        }
      }
    return;
  }
  if (!clusters_) return LodMethod::drawnTriangles(view, list, out);
  if (impl_->field)
    expandClusters(*impl_->field, impl_->clusterShape, int(drawParameter()), list.clusters, out);
}

std::unique_ptr<LodMethod> makeRoamLod() {
  return std::make_unique<RoamLod>();
}
std::unique_ptr<LodMethod> makeRusticLod() {
  return std::make_unique<RoamLod>(/*clusters=*/true);
}

}  // namespace krajina
