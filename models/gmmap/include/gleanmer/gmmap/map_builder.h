#pragma once
// Whole-frame map construction: FrameProcessor (Gaussian generation) then MapFusion (local trees,
// fusion, commit), in a RecordStore transaction so that a frame that does not fit the storage is
// rolled back completely.

#include <functional>

#include "gleanmer/gmmap/counters.h"
#include "gleanmer/gmmap/errors.h"
#include "gleanmer/gmmap/frame_processor.h"
#include "gleanmer/gmmap/gaussian_map.h"
#include "gleanmer/gmmap/map_fusion.h"

namespace gleanmer::gmmap {

// Stages of one frame, reported to an optional hook (for per-stage host timing in tools; the
// model itself never reads a clock).
enum class ConstructionStage {
  kGeneration,  // decode, SS, SF, occupied Gaussians, free bases (all rows)
  kFreeSpace,   // slab free-space Gaussians
  kLocalTrees,  // transform to world, records, local R-trees
  kFusion,      // frame box, global search, free and occupied passes
  kCommit,      // global R-tree update
  kDone,
};
const char* toString(ConstructionStage s);

struct FrameResult {
  std::size_t local_occupied = 0;  // local Gaussians of the frame (after transform)
  std::size_t local_free = 0;
  std::uint64_t map_occupied = 0;  // map counts after the frame
  std::uint64_t map_free = 0;
};

template <ByteStorage S>
class MapBuilder {
 public:
  explicit MapBuilder(GaussianMap<S>& map)
      : map_(&map), processor_(map.intrinsics(), map.params()), fusion_(map) {}

  // Integrates one frame. Throws InputError (bad frame or pose: map unchanged) or
  // BufferFullError (does not fit: the frame is rolled back, map unchanged).
  FrameResult integrate(const RawDepthImage& depth, const Pose& pose) { return run(depth, pose); }
  FrameResult integrate(const DepthImage& depth, const Pose& pose) { return run(depth, pose); }

  // The storage-dependent half of integrate(), for callers that run the generation stages
  // themselves (FrameProcessor per row, as the VP's engines do): transform, local trees, fusion
  // and commit of the frame's camera-frame Gaussians, in one transaction (BufferFullError rolls
  // the frame back). Counters go to lastFrame() and totals() like integrate().
  FrameResult fuseLocal(const FrameGaussians& local, const Pose& pose) {
    validatePose(pose, "pose");
    last_ = FrameCounters{};
    const StorageCounters before = map_->store().counters();
    FrameResult res = fuseStage(local, pose, before);
    last_.frames = 1;
    finishCounters(before);
    return res;
  }

  // Counters of the last integrate() call, and of all calls so far.
  const FrameCounters& lastFrame() const { return last_; }
  const FrameCounters& totals() const { return totals_; }

  void setStageHook(std::function<void(ConstructionStage)> hook) { hook_ = std::move(hook); }

  FrameProcessor& processor() { return processor_; }
  MapFusion<S>& fusion() { return fusion_; }
  GaussianMap<S>& map() { return *map_; }

 private:
  void stage(ConstructionStage s) {
    if (hook_) hook_(s);
  }

  // Transform -> local trees -> fusion -> commit in a transaction.
  FrameResult fuseStage(const FrameGaussians& local, const Pose& pose,
                        const StorageCounters& storage_before) {
    RecordStore<S>& st = map_->store();
    FrameResult res;
    stage(ConstructionStage::kLocalTrees);
    fusion_.transformToWorld(local, pose, world_, last_);
    res.local_occupied = world_.occupied.size();
    res.local_free = world_.free.size();
    if (!world_.occupied.empty() || !world_.free.empty()) {
      const std::uint64_t occ = map_->occupiedCount(), fr = map_->freeCount();
      st.begin();
      try {
        fusion_.buildLocalTrees(world_, last_);
        stage(ConstructionStage::kFusion);
        fusion_.fuse(last_);
        stage(ConstructionStage::kCommit);
        fusion_.commit(last_);
        st.commit();
      } catch (const BufferFullError&) {
        st.rollback();
        fusion_.abandon();
        map_->reattachRoot();
        map_->setCounts(occ, fr);
        last_.frames_rejected = 1;
        finishCounters(storage_before);
        stage(ConstructionStage::kDone);
        throw;
      }
    }
    stage(ConstructionStage::kDone);
    res.map_occupied = map_->occupiedCount();
    res.map_free = map_->freeCount();
    return res;
  }

  template <class Image>
  FrameResult run(const Image& depth, const Pose& pose) {
    last_ = FrameCounters{};
    const StorageCounters storage_before = map_->store().counters();
    FrameResult res;
    try {
      validatePose(pose, "pose");
      stage(ConstructionStage::kGeneration);
      processor_.generate(depth, local_, last_);
      stage(ConstructionStage::kFreeSpace);
      processor_.endFrame(local_, last_);
      res = fuseStage(local_, pose, storage_before);
    } catch (const InputError&) {
      stage(ConstructionStage::kDone);
      finishCounters(storage_before);
      throw;
    }
    last_.frames = 1;
    finishCounters(storage_before);
    return res;
  }

  void finishCounters(const StorageCounters& before) {
    const StorageCounters& now = map_->store().counters();
    // Per-frame storage counters = difference of the store's running counters.
    last_.storage = countsSince(now, before);
    totals_ += last_;
  }

  GaussianMap<S>* map_;
  FrameProcessor processor_;
  MapFusion<S> fusion_;
  FrameGaussians local_;
  FrameGaussians world_;
  FrameCounters last_;
  FrameCounters totals_;
  std::function<void(ConstructionStage)> hook_;
};

}  // namespace gleanmer::gmmap
