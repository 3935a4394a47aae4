#pragma once
// The global map: Gaussian records and the global R-tree in a RecordStore, plus the camera and
// parameters it was built with.

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include "gleanmer/gmmap/gaussian.h"
#include "gleanmer/gmmap/params.h"
#include "gleanmer/gmmap/record_store.h"
#include "gleanmer/gmmap/rtree.h"
#include "gleanmer/gmmap/types.h"

namespace gleanmer::gmmap {

// The published map-size metric (docs/gmmap.md section 4): 88 B per Gaussian + 40 B per R-tree
// branch entry (leaf and internal), plus what the map really occupies in the arena.
struct MapSize {
  std::uint64_t occupied = 0;
  std::uint64_t free = 0;
  std::uint64_t rtree_nodes = 0;
  std::uint64_t rtree_entries = 0;
  int rtree_height = 0;
  std::uint64_t metric_gaussian_bytes = 0;  // 88 * (occupied + free)
  std::uint64_t metric_rtree_bytes = 0;     // 40 * rtree_entries
  std::uint64_t metricBytes() const { return metric_gaussian_bytes + metric_rtree_bytes; }
  std::uint64_t arena_live_bytes = 0;  // header + live records in this number format
  std::uint64_t arena_high_water = 0;  // bytes up to the allocator's high-water mark
  std::uint32_t gaussian_record_bytes = 0;
  std::uint32_t node_record_bytes = 0;
};

inline constexpr std::uint64_t kMetricBytesPerGaussian = 88;
inline constexpr std::uint64_t kMetricBytesPerEntry = 40;

// Limits a loaded map's Gaussians must meet (docs/gmmap.md section 8), so that every query
// answer stays finite: with W <= kMaxGaussianWeight and every Cholesky diagonal >=
// kMinCholeskyDiagonal, the regression scale W / det L <= 1e12 / 1e-18 = 1e30 (float max 3.4e38).
inline constexpr float kMinCholeskyDiagonal = 1e-6f;  // m
inline constexpr float kMaxCholeskyEntry = 1e6f;      // m
inline constexpr float kMaxGaussianWeight = 1e12f;    // m of ray length (2^30 pixels x 1 km)
inline constexpr float kMaxCoordinate = 1e6f;         // m, |mean| per axis

// "" if g meets the limits above, else what is wrong.
inline std::string gaussianProblem(const Gaussian& g) {
  auto num = [](float v) {
    char b[32];
    std::snprintf(b, sizeof b, "%g", static_cast<double>(v));
    return std::string(b);
  };
  auto within = [](float v, float lim) { return std::isfinite(v) && std::fabs(v) <= lim; };
  if (!within(g.w, kMaxGaussianWeight) || g.w < 0.0f) {
    return "weight W = " + num(g.w) + " outside [0, 1e12]";
  }
  if (!within(g.mean.x, kMaxCoordinate) || !within(g.mean.y, kMaxCoordinate) ||
      !within(g.mean.z, kMaxCoordinate)) {
    return "mean not finite or beyond 1e6 m";
  }
  const Chol3& l = g.chol;
  for (float d : {l.l00, l.l11, l.l22}) {
    if (!(d >= kMinCholeskyDiagonal) || !within(d, kMaxCholeskyEntry)) {
      return "Cholesky diagonal " + num(d) + " outside [1e-6, 1e6] m";
    }
  }
  if (!within(l.l10, kMaxCholeskyEntry) || !within(l.l20, kMaxCholeskyEntry) ||
      !within(l.l21, kMaxCholeskyEntry)) {
    return "Cholesky off-diagonal not finite or beyond 1e6 m";
  }
  return "";
}

template <ByteStorage S>
class GaussianMap {
 public:
  // A new, empty map in `storage` (the number format is params.number_format).
  GaussianMap(S& storage, const CameraIntrinsics& k, const GmmapParams& p)
      : k_(k), p_(p), store_(storage, p.number_format), tree_(store_) {
    validateIntrinsics(k);
    validateParams(p);
    tree_.create();
    store_.setGlobalRoot(tree_.root());
    store_.writeHeader();
  }
  struct Attach {};
  // A map whose arena bytes are already in `storage` (map file loading): reads the header,
  // validates the tree (throws MapFileError with the problem) and counts the Gaussians.
  GaussianMap(S& storage, const CameraIntrinsics& k, const GmmapParams& p, Attach)
      : k_(k),
        p_(p),
        store_(storage, p.number_format, typename RecordStore<S>::Attach{}),
        tree_(store_) {
    tree_.attach(store_.globalRoot());
    const std::uint32_t hw = store_.highWaterBytes();
    if (hw < kArenaHeaderBytes || hw > storage.capacity() || hw % 4 != 0) {
      throw MapFileError("arena high-water mark " + std::to_string(hw) + " outside [16, " +
                         std::to_string(storage.capacity()) + "] or not a multiple of 4");
    }
    const std::uint64_t max_nodes = hw / store_.nodeSlot() + 1;
    const std::string err = tree_.validate(max_nodes);
    if (!err.empty()) throw MapFileError("R-tree: " + err);
    std::uint64_t occ = 0, fr = 0, nodes = 0;
    // Structure first (every record where it should be), then the values of the leaf Gaussians.
    ArenaClaims claims(hw);
    std::vector<Handle> leaves;
    claimTree(claims, store_.globalRoot(), leaves);
    claimFreeList(claims, store_.gaussianFreeHead(), store_.gaussianSlot(),
                  ArenaClaims::kFreeGaussian);
    claimFreeList(claims, store_.nodeFreeHead(), store_.nodeSlot(), ArenaClaims::kFreeNode);
    claims.checkCovered();
    for (const Handle h : leaves) {
      const Gaussian g = store_.peekGaussian(h);
      const std::string bad = gaussianProblem(g);
      if (!bad.empty()) ArenaClaims::fail("Gaussian " + bad, h);
      (g.is_free ? fr : occ) += 1;
    }
    nodes = tree_.stats().nodes;
    occupied_ = occ;
    free_ = fr;
    store_.setLiveCounts(occ + fr, nodes);
  }

  GaussianMap(const GaussianMap&) = delete;

  GaussianMap& operator=(const GaussianMap&) = delete;

  const CameraIntrinsics& intrinsics() const { return k_; }
  const GmmapParams& params() const { return p_; }
  NumberFormat format() const { return p_.number_format; }
  RecordStore<S>& store() { return store_; }
  const RecordStore<S>& store() const { return store_; }
  RTree<S>& tree() { return tree_; }
  const RTree<S>& tree() const { return tree_; }

  std::uint64_t occupiedCount() const { return occupied_; }
  std::uint64_t freeCount() const { return free_; }
  void setCounts(std::uint64_t occupied, std::uint64_t free) {
    occupied_ = occupied;
    free_ = free;
  }
  // After a rollback: the tree root comes back from the store's registers.
  void reattachRoot() { tree_.attach(store_.globalRoot()); }

  // Inspection below (bounds, size, forEachGaussian): backdoor reads (peek), not model work:
  // neither counted nor timed by a storage policy.
  // Bounds of all Gaussian boxes; false if the map is empty.
  bool bounds(Box3& out) const { return tree_.inspectBounds(out); }

  MapSize size() const {
    const RTreeStats st = tree_.stats();
    MapSize m;
    m.occupied = occupied_;
    m.free = free_;
    m.rtree_nodes = st.nodes;
    m.rtree_entries = st.entries;
    m.rtree_height = st.height;
    m.metric_gaussian_bytes = kMetricBytesPerGaussian * (occupied_ + free_);
    m.metric_rtree_bytes = kMetricBytesPerEntry * st.entries;
    m.arena_live_bytes = store_.liveBytes();
    m.arena_high_water = store_.highWaterBytes();
    m.gaussian_record_bytes = gaussianRecordBytes(format());
    m.node_record_bytes = nodeRecordBytes(format());
    return m;
  }

  // Visits every Gaussian in R-tree order: visit(handle, box, gaussian).
  template <class Visit>
  void forEachGaussian(Visit&& visit) const {
    tree_.forEachLeaf([&](Handle h, const Box3& b) { visit(h, b, store_.peekGaussian(h)); });
  }

 private:
  // Which record owns each 4-byte word of [0, high-water): every record start is a multiple of
  // 4 (the header and all slot sizes are), so a word map finds a handle reached twice, a handle
  // into the middle or into another kind of record, and bytes no record accounts for.
  class ArenaClaims {
   public:
    enum Kind : std::uint8_t { kNone, kNode, kGaussian, kFreeGaussian, kFreeNode };
    explicit ArenaClaims(std::uint32_t high_water) : words_(high_water / 4, 0) {
      for (std::uint32_t i = 0; i < kArenaHeaderBytes / 4 && i < words_.size(); ++i)
        words_[i] = kStart | kNone;
    }
    void claim(Handle h, std::uint32_t slot, Kind k) {
      if (h % 4 != 0 || h < kArenaHeaderBytes ||
          static_cast<std::uint64_t>(h) + slot > 4ull * words_.size()) {
        fail(std::string(name(k)) + " handle misaligned or outside the arena", h);
      }
      const std::uint32_t first = h / 4, last = (h + slot) / 4;
      for (std::uint32_t i = first; i < last; ++i) {
        const std::uint8_t o = words_[i];
        if (o == 0) continue;
        const Kind other = static_cast<Kind>(o & 7);
        if (i == first && (o & kStart) && other == k) fail(twice(k), h);
        if (i == first && (o & kStart)) {
          fail(std::string(name(k)) + " handle lands on " + name(other), h);
        }
        fail(std::string(name(k)) + " overlaps a " + name(other) + " (misaligned handle)", h);
      }
      for (std::uint32_t i = first; i < last; ++i)
        words_[i] = static_cast<std::uint8_t>(k | (i == first ? kStart : 0));
    }
    // Every allocated slot is live or on its free list: bytes owned by no record mean a record
    // the tree lost or a handle moved off its slot.
    void checkCovered() const {
      for (std::uint32_t i = 0; i < words_.size(); ++i) {
        if (words_[i] == 0)
          fail("arena bytes owned by no record (lost or misaligned record)", 4 * i);
      }
    }
    [[noreturn]] static void fail(const std::string& what, std::uint32_t offset) {
      throw MapFileError(what + " (record " + std::to_string(offset) + ")");
    }

   private:
    static constexpr std::uint8_t kStart = 8;
    static const char* name(Kind k) {
      switch (k) {
        case kNode:
          return "R-tree node";
        case kGaussian:
          return "leaf Gaussian";
        case kFreeGaussian:
          return "free-list Gaussian record";
        case kFreeNode:
          return "free-list node record";
        default:
          return "arena header";
      }
    }
    static std::string twice(Kind k) {
      switch (k) {
        case kNode:
          return "R-tree node reached twice from the root (not a tree)";
        case kGaussian:
          return "Gaussian handle in two leaf entries (duplicate handle)";
        default:
          return std::string(name(k)) + " reached twice (free list has a cycle)";
      }
    }
    std::vector<std::uint8_t> words_;
  };

  // Walks the tree (already level- and count-checked by RTree::validate, so the depth is bounded
  // by the root's level) claiming each node and leaf Gaussian; collects the leaf handles.
  void claimTree(ArenaClaims& claims, Handle nh, std::vector<Handle>& leaves) {
    claims.claim(nh, store_.nodeSlot(), ArenaClaims::kNode);
    const Node node = store_.peekNode(nh);
    for (int i = 0; i < node.count; ++i) {
      const Handle h = node.entries[i].handle;
      if (!node.isLeaf()) {
        claimTree(claims, h, leaves);
        continue;
      }
      claims.claim(h, store_.gaussianSlot(), ArenaClaims::kGaussian);
      leaves.push_back(h);
    }
  }

  void claimFreeList(ArenaClaims& claims, Handle head, std::uint32_t slot,
                     typename ArenaClaims::Kind k) {
    for (Handle h = head; h != kNullHandle;) {
      claims.claim(h, slot, k);  // a cycle reaches a claimed record: bounded
      std::uint32_t next;
      store_.storage().peek(h, &next, 4);
      h = next;
    }
  }

  CameraIntrinsics k_;
  GmmapParams p_;
  RecordStore<S> store_;
  RTree<S> tree_;
  std::uint64_t occupied_ = 0;
  std::uint64_t free_ = 0;
};

}  // namespace gleanmer::gmmap
