#pragma once
// Fusion of a frame's local Gaussians into the global map (docs/gmmap.md section 1; the
// reference's insertGMMsIntoCurrentMap). Stages, each callable on its own:
//   transformToWorld  camera -> world, quantised to the number format
//   buildLocalTrees   one record per local Gaussian; local free and occupied R-trees
//   fuse              frame box -> global search -> free pass, then occupied pass
//   commit            local trees freed; fused existing Gaussians removed from the global tree
//                     (free, then occupied), every local Gaussian inserted (after each kind's
//                     removals)
// The caller (MapBuilder) wraps buildLocalTrees..commit in a RecordStore transaction.

#include <algorithm>
#include <stdexcept>
#include <vector>

#include "gleanmer/gmmap/counters.h"
#include "gleanmer/gmmap/frame_processor.h"
#include "gleanmer/gmmap/fusion_decision.h"
#include "gleanmer/gmmap/gaussian.h"
#include "gleanmer/gmmap/gaussian_map.h"
#include "gleanmer/gmmap/rtree.h"

namespace gleanmer::gmmap {

template <ByteStorage S>
class MapFusion {
 public:
  explicit MapFusion(GaussianMap<S>& map)
      : map_(&map), p_(map.params()), local_free_(map.store()), local_occ_(map.store()) {}

  // Camera -> world, then quantised. Gaussians without a factorisation are dropped (counted).
  void transformToWorld(const FrameGaussians& local, const Pose& pose, FrameGaussians& world,
                        FrameCounters& c) const {
    const RigidTransform t = toRigidTransform(pose);
    world.clear();
    auto convert = [&](const std::vector<Gaussian>& in, std::vector<Gaussian>& out) {
      out.reserve(in.size());
      for (const Gaussian& g : in) {
        Gaussian w;
        if (!transformGaussian(g, t, w, c.gaussians)) continue;
        quantizeGaussian(w, p_.number_format);
        out.push_back(w);
      }
    };
    convert(local.free, world.free);
    convert(local.occupied, world.occupied);
  }

  // Allocates and stores a record per Gaussian and builds the two local trees (free first).
  void buildLocalTrees(const FrameGaussians& world, FrameCounters& c) {
    local_free_.setCounters(&c.rtree_local);
    local_occ_.setCounters(&c.rtree_local);
    free_.clear();
    occ_.clear();
    local_free_.create();
    trees_live_ = true;
    addLocals(world.free, local_free_, free_);
    local_occ_.create();
    addLocals(world.occupied, local_occ_, occ_);
    c.fusion_free.local += free_.size();
    c.fusion_occupied.local += occ_.size();
  }

  // The frame box, the global search, and both passes.
  void fuse(FrameCounters& c) {
    RTree<S>& global = map_->tree();
    global.setCounters(&c.rtree_global);
    existing_free_.clear();
    existing_occ_.clear();
    Box3 fb, ob, frame;
    const bool has_free = local_free_.bounds(fb);
    const bool has_occ = local_occ_.bounds(ob);
    if (!has_free && !has_occ) return;
    frame = has_free && has_occ ? boxUnion(fb, ob) : (has_free ? fb : ob);
    RecordStore<S>& st = map_->store();
    global.search(frame, [&](Handle h, const Box3& box) {
      Existing e;
      e.handle = h;
      e.box = box;
      e.g = st.loadGaussian(h);
      (e.g.is_free ? existing_free_ : existing_occ_).push_back(e);
    });
    c.fusion_free.existing += existing_free_.size();
    c.fusion_occupied.existing += existing_occ_.size();
    pass(existing_free_, local_free_, free_, c.fusion_free, c);
    pass(existing_occ_, local_occ_, occ_, c.fusion_occupied, c);
  }

  void commit(FrameCounters& c) {
    RTree<S>& global = map_->tree();
    RecordStore<S>& st = map_->store();
    global.setCounters(&c.rtree_global);
    if (trees_live_) {
      local_free_.destroy();
      local_occ_.destroy();
      trees_live_ = false;
    }
    std::uint64_t occupied = map_->occupiedCount(), free = map_->freeCount();
    auto apply = [&](std::vector<Existing>& existing, std::vector<Local>& locals,
                     FusionCounters& fc, std::uint64_t& count) {
      for (const Existing& e : existing) {
        if (!e.fused) continue;
        if (!global.remove(e.box, e.handle)) {
          throw std::logic_error("map fusion: existing Gaussian missing from the global R-tree");
        }
        st.freeGaussian(e.handle);
        fc.existing_removed += 1;
        count -= 1;
      }
      for (const Local& l : locals) {
        if (!l.alive) continue;
        global.insert(l.box, l.handle);
        fc.inserted += 1;
        count += 1;
      }
    };
    apply(existing_free_, free_, c.fusion_free, free);
    apply(existing_occ_, occ_, c.fusion_occupied, occupied);
    st.setGlobalRoot(global.root());
    map_->setCounts(occupied, free);
    existing_free_.clear();
    existing_occ_.clear();
    free_.clear();
    occ_.clear();
  }

  // After a rollback the local trees' nodes are gone with the rest of the frame.
  void abandon() {
    trees_live_ = false;
    existing_free_.clear();
    existing_occ_.clear();
    free_.clear();
    occ_.clear();
  }

 private:
  struct Local {
    Handle handle = kNullHandle;
    Box3 box;
    bool alive = true;
  };
  struct Existing {
    Handle handle = kNullHandle;
    Box3 box;
    Gaussian g;
    bool fused = false;
  };
  struct Candidate {
    Handle handle;
    Box3 box;
  };

  void addLocals(const std::vector<Gaussian>& gs, RTree<S>& tree, std::vector<Local>& list) {
    RecordStore<S>& st = map_->store();
    for (const Gaussian& g : gs) {
      Local l;
      l.handle = st.allocGaussian();
      st.storeGaussian(l.handle, g);
      l.box = gaussianBox(g, p_.gau_bd_scale, p_.number_format);
      tree.insert(l.box, l.handle);
      list.push_back(l);
    }
  }

  Local& localOf(std::vector<Local>& list, Handle h) {
    for (Local& l : list) {
      if (l.alive && l.handle == h) return l;
    }
    throw std::logic_error("map fusion: local Gaussian not in the frame list");
  }

  void pass(std::vector<Existing>& existing, RTree<S>& tree, std::vector<Local>& locals,
            FusionCounters& fc, FrameCounters& c) {
    RecordStore<S>& st = map_->store();
    for (Existing& e : existing) {
      cands_.clear();
      tree.search(e.box, [&](Handle h, const Box3& b) { cands_.push_back({h, b}); });
      fc.local_searches += 1;
      Handle f_handle = kNullHandle;
      Gaussian f_g;
      Box3 f_box;
      for (const Candidate& cand : cands_) {
        const Gaussian cg = st.loadGaussian(cand.handle);
        fc.candidates += 1;
        FusionDecisionInputs in;
        Gaussian fused;
        bool ok;
        fc.moment_matches += 1;
        if (f_handle == kNullHandle) {
          ok = fuseGaussians(cg, e.g, fused, c.gaussians);
          in.n = &cg;
          in.n_box = cand.box;
          in.e = &e.g;
          in.e_box = e.box;
        } else {
          ok = fuseGaussians(f_g, cg, fused, c.gaussians);
          in.n = &f_g;
          in.n_box = f_box;
          in.e = &cg;
          in.e_box = cand.box;
        }
        if (!ok) continue;
        quantizeGaussian(fused, p_.number_format);
        in.f = &fused;
        in.f_box = gaussianBox(fused, p_.gau_bd_scale, p_.number_format);
        if (!acceptFusion(in, p_, fc, c.hellinger)) continue;
        fc.accepted += 1;
        if (!tree.remove(cand.box, cand.handle)) {
          throw std::logic_error("map fusion: candidate missing from the local R-tree");
        }
        if (f_handle == kNullHandle) {
          // The fused Gaussian takes the candidate's record and place in the frame list.
          f_handle = cand.handle;
        } else {
          localOf(locals, cand.handle).alive = false;
          st.freeGaussian(cand.handle);
        }
        st.storeGaussian(f_handle, fused);
        f_g = fused;
        f_box = in.f_box;
        localOf(locals, f_handle).box = f_box;
      }
      if (f_handle != kNullHandle) {
        e.fused = true;
        tree.insert(f_box, f_handle);
      }
    }
  }

  GaussianMap<S>* map_;
  GmmapParams p_;
  RTree<S> local_free_;
  RTree<S> local_occ_;
  bool trees_live_ = false;
  std::vector<Local> free_;
  std::vector<Local> occ_;
  std::vector<Existing> existing_free_;
  std::vector<Existing> existing_occ_;
  std::vector<Candidate> cands_;
};

}  // namespace gleanmer::gmmap
