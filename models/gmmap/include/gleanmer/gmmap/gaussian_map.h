#pragma once
// The global map: Gaussian records and the global R-tree in a RecordStore, plus the camera and
// parameters it was built with.

#include <cmath>
#include <cstdint>
#include <string>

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
    if (hw < kArenaHeaderBytes || hw > storage.capacity()) {
      throw MapFileError("arena high-water mark " + std::to_string(hw) + " outside [16, " +
                         std::to_string(storage.capacity()) + "]");
    }
    const std::uint64_t max_nodes = hw / store_.nodeSlot() + 1;
    const std::string err = tree_.validate(max_nodes);
    if (!err.empty()) throw MapFileError("R-tree: " + err);
    std::uint64_t occ = 0, fr = 0, nodes = 0;
    tree_.forEachLeaf([&](Handle h, const Box3&) {
      const Gaussian g = store_.peekGaussian(h);
      const Chol3& l = g.chol;
      const bool ok = std::isfinite(g.w) && g.w >= 0.0f && std::isfinite(g.mean.x) &&
                      std::isfinite(g.mean.y) && std::isfinite(g.mean.z) && l.l00 > 0.0f &&
                      l.l11 > 0.0f && l.l22 > 0.0f && std::isfinite(l.l00 * l.l11 * l.l22) &&
                      std::isfinite(l.l10) && std::isfinite(l.l20) && std::isfinite(l.l21);
      if (!ok) throw MapFileError("Gaussian record at offset " + std::to_string(h) + " is invalid");
      (g.is_free ? fr : occ) += 1;
    });
    checkFreeList(store_.gaussianFreeHead(), store_.gaussianSlot(), "Gaussian");
    checkFreeList(store_.nodeFreeHead(), store_.nodeSlot(), "node");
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
  void checkFreeList(Handle head, std::uint32_t slot, const char* kind) {
    std::uint64_t steps = 0;
    const std::uint64_t limit = store_.highWaterBytes() / slot + 1;
    for (Handle h = head; h != kNullHandle;) {
      if (h < kArenaHeaderBytes || static_cast<std::uint64_t>(h) + slot > store_.highWaterBytes() ||
          ++steps > limit) {
        throw MapFileError(std::string(kind) + " free list is corrupt at offset " +
                           std::to_string(h));
      }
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
