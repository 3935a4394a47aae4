#pragma once
// The Guttman R-tree of the reference code (nushoin/Greg Douglas "RTree.h", docs/gmmap.md section
// 4): 8/4 entries per node, PickBranch by least growth of the bounding-sphere volume (ties: smaller
// volume), quadratic split (PickSeeds by most wasted volume, greedy ChoosePartition with the
// minimum fill), removal that moves a node's last entry into the freed slot, eliminates
// under-full nodes and reinserts their entries at their level, and collapses a one-child root.
// Search is depth-first in entry order with inclusive box overlap, so the order of results is a
// pure function of the tree.
//
// Nodes are records in a RecordStore (every node read and write is a store access).

#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "gleanmer/gmmap/counters.h"
#include "gleanmer/gmmap/math3.h"
#include "gleanmer/gmmap/record_store.h"

namespace gleanmer::gmmap {

// The search-visit counters have one count per possible node fill.
static_assert(RTreeCounters::kMaxVisitEntries == kNodeMaxEntries);

// Volume of the sphere circumscribing the box: (|hi - lo| / 2)^3 * V_unit
// (RTREE_USE_SPHERICAL_VOLUME).
inline float rtreeSphereVolume(const Box3& b) {
  constexpr float kUnitSphereVolume = 4.188790f;
  const Vec3 e = 0.5f * (b.hi - b.lo);
  const float radius = std::sqrt(dot(e, e));
  return radius * radius * radius * kUnitSphereVolume;
}

struct RTreeStats {
  std::uint64_t nodes = 0;
  std::uint64_t entries = 0;       // branch entries in all nodes (leaf + internal): 40 B each
  std::uint64_t leaf_entries = 0;  // data entries (Gaussians)
  int height = 0;                  // levels (a single leaf root = 1)
};

template <ByteStorage S>
class RTree {
 public:
  explicit RTree(RecordStore<S>& store, RTreeCounters* counters = nullptr)
      : store_(&store), c_(counters ? counters : &scratch_counters_) {}

  // Allocates an empty leaf root (the reference allocates its root on construction).
  void create() {
    root_ = store_->allocNode();
    Node n;
    n.level = 0;
    storeNode(root_, n);
  }
  void attach(Handle root) { root_ = root; }
  Handle root() const { return root_; }
  void setCounters(RTreeCounters* counters) { c_ = counters ? counters : &scratch_counters_; }
  RecordStore<S>& store() { return *store_; }

  void insert(const Box3& box, Handle data) {
    NodeEntry e;
    e.box = box;
    e.handle = data;
    c_->inserts += 1;
    insertAtLevel(e, 0);
  }

  // Removes the entry (box, data); the box must overlap the stored one. Returns false if absent.
  bool remove(const Box3& box, Handle data) {
    c_->removes += 1;
    std::vector<Handle> reinsert;
    RemoveResult r;
    if (!removeRec(box, data, root_, reinsert, r)) return false;
    // Reinsert the branches of eliminated nodes (the last eliminated, i.e. highest, first).
    for (std::size_t i = reinsert.size(); i-- > 0;) {
      const Node tmp = loadNode(reinsert[i]);
      for (int k = 0; k < tmp.count; ++k) {
        c_->reinserted_entries += 1;
        insertAtLevel(tmp.entries[k], tmp.level);
      }
      store_->freeNode(reinsert[i]);
    }
    // A redundant root (internal, one child) is eliminated once.
    const Node rn = loadNode(root_);
    if (rn.count == 1 && !rn.isLeaf()) {
      const Handle child = rn.entries[0].handle;
      store_->freeNode(root_);
      root_ = child;
      c_->root_collapses += 1;
    }
    return true;
  }

  // Calls visit(data_handle, entry_box) for every leaf entry whose box overlaps `box`, in
  // depth-first entry order.
  template <class Visit>
  void search(const Box3& box, Visit&& visit) {
    c_->searches += 1;
    searchRec(root_, box, visit);
  }

  // Union of the root's entry boxes; false for an empty tree.
  bool bounds(Box3& out) {
    const Node n = loadNode(root_);
    if (n.count == 0) return false;
    out = cover(n);
    return true;
  }

  // Frees every node (post-order); the tree is then unusable until create()/attach().
  void destroy() {
    if (root_ != kNullHandle) destroyRec(root_);
    root_ = kNullHandle;
  }

  // Inspection (not model work: backdoor reads, not counted). Every leaf entry in depth-first
  // order: visit(data_handle, entry_box).
  template <class Visit>
  void forEachLeaf(Visit&& visit) const {
    forEachRec(root_, visit);
  }
  // Inspection: union of the root's entries; false for an empty tree.
  bool inspectBounds(Box3& out) const {
    const Node n = store_->peekNode(root_);
    if (n.count == 0) return false;
    out = cover(n);
    return true;
  }

  RTreeStats stats() const {
    RTreeStats s;
    if (root_ == kNullHandle) return s;
    statsRec(root_, 1, s);
    return s;
  }

  // Structural check: levels decrease by one, counts within [min, max] (root: >= 1 if internal),
  // every entry box of an internal node contains its child's cover, every handle is a slot of
  // the arena below the high-water mark. Returns "" if valid, else the first problem.
  std::string validate(std::uint64_t max_nodes) const {
    std::uint64_t visited = 0;
    if (root_ == kNullHandle) return "no root";
    return validateRec(root_, -1, true, nullptr, visited, max_nodes);
  }

 private:
  struct InsertResult {
    bool split = false;
    Handle new_node = kNullHandle;
    int level = 0;  // of the split nodes
    Box3 cover_self;
    Box3 cover_new;
  };
  struct RemoveResult {
    int count = 0;
    Box3 cover;
  };
  struct Partition {
    NodeEntry buf[kNodeMaxEntries + 1];
    int part[kNodeMaxEntries + 1];
    int total = kNodeMaxEntries + 1;
    int count[2] = {0, 0};
    Box3 cover[2];
    float area[2] = {0.0f, 0.0f};
    Box3 cover_split;
    float cover_split_area = 0.0f;
  };

  Node loadNode(Handle h) { return store_->loadNode(h); }
  void storeNode(Handle h, const Node& n) {
    store_->storeNode(h, n);
    c_->node_writes += 1;
  }

  static Box3 cover(const Node& n) {
    Box3 r = n.entries[0].box;
    for (int i = 1; i < n.count; ++i)
      r = boxUnion(r, n.entries[i].box);
    return r;
  }

  void insertAtLevel(const NodeEntry& e, int level) {
    InsertResult r = insertRec(e, root_, level);
    if (!r.split) return;
    // Grow the tree: a new root with the old root and the split-off node.
    const Handle new_root = store_->allocNode();
    Node nr;
    nr.level = r.level + 1;
    nr.count = 2;
    nr.entries[0] = {r.cover_self, root_};
    nr.entries[1] = {r.cover_new, r.new_node};
    storeNode(new_root, nr);
    root_ = new_root;
    c_->new_roots += 1;
  }

  InsertResult insertRec(const NodeEntry& branch, Handle nh, int level) {
    Node node = loadNode(nh);
    c_->insert_node_visits += 1;
    if (node.level > level) {
      const int idx = pickBranch(branch.box, node);
      const InsertResult r = insertRec(branch, node.entries[idx].handle, level);
      if (!r.split) {
        node.entries[idx].box = boxUnion(branch.box, node.entries[idx].box);
        storeNode(nh, node);
        return {};
      }
      node.entries[idx].box = r.cover_self;
      NodeEntry nb;
      nb.box = r.cover_new;
      nb.handle = r.new_node;
      return addBranch(nb, nh, node);
    }
    if (node.level == level) return addBranch(branch, nh, node);
    throw std::logic_error("R-tree: insertion below the requested level");
  }

  int pickBranch(const Box3& box, const Node& node) {
    bool first = true;
    float best_incr = -1.0f, best_area = 0.0f;
    int best = 0;
    for (int i = 0; i < node.count; ++i) {
      const Box3& cur = node.entries[i].box;
      const float area = rtreeSphereVolume(cur);
      const float incr = rtreeSphereVolume(boxUnion(box, cur)) - area;
      c_->pick_branch_evals += 1;
      if (incr < best_incr || first) {
        best = i;
        best_area = area;
        best_incr = incr;
        first = false;
      } else if (incr == best_incr && area < best_area) {
        best = i;
        best_area = area;
        best_incr = incr;
      }
    }
    return best;
  }

  InsertResult addBranch(const NodeEntry& branch, Handle nh, Node& node) {
    if (node.count < kNodeMaxEntries) {
      node.entries[node.count++] = branch;
      storeNode(nh, node);
      return {};
    }
    return split(branch, nh, node);
  }

  void classify(int idx, int group, Partition& pv) {
    pv.part[idx] = group;
    if (pv.count[group] == 0) {
      pv.cover[group] = pv.buf[idx].box;
    } else {
      pv.cover[group] = boxUnion(pv.buf[idx].box, pv.cover[group]);
    }
    pv.area[group] = rtreeSphereVolume(pv.cover[group]);
    c_->split_volume_evals += 1;
    pv.count[group] += 1;
  }

  InsertResult split(const NodeEntry& branch, Handle nh, Node& node) {
    c_->splits += 1;
    Partition pv;
    for (int i = 0; i < kNodeMaxEntries; ++i)
      pv.buf[i] = node.entries[i];
    pv.buf[kNodeMaxEntries] = branch;
    pv.cover_split = pv.buf[0].box;
    for (int i = 1; i < pv.total; ++i)
      pv.cover_split = boxUnion(pv.cover_split, pv.buf[i].box);
    pv.cover_split_area = rtreeSphereVolume(pv.cover_split);
    for (int i = 0; i < pv.total; ++i)
      pv.part[i] = -1;

    // PickSeeds: the pair that wastes the most volume.
    float area[kNodeMaxEntries + 1];
    for (int i = 0; i < pv.total; ++i)
      area[i] = rtreeSphereVolume(pv.buf[i].box);
    c_->split_volume_evals += static_cast<Count>(pv.total);
    float worst = -pv.cover_split_area - 1.0f;
    int seed0 = 0, seed1 = 0;
    for (int a = 0; a < pv.total - 1; ++a) {
      for (int b = a + 1; b < pv.total; ++b) {
        const float waste =
            rtreeSphereVolume(boxUnion(pv.buf[a].box, pv.buf[b].box)) - area[a] - area[b];
        c_->split_volume_evals += 1;
        if (waste > worst) {
          worst = waste;
          seed0 = a;
          seed1 = b;
        }
      }
    }
    classify(seed0, 0, pv);
    classify(seed1, 1, pv);

    // ChoosePartition: the entry with the largest growth difference goes first.
    const int min_fill = kNodeMinEntries;
    while (pv.count[0] + pv.count[1] < pv.total && pv.count[0] < pv.total - min_fill &&
           pv.count[1] < pv.total - min_fill) {
      float biggest = -1.0f;
      int chosen = 0, better = 0;
      for (int i = 0; i < pv.total; ++i) {
        if (pv.part[i] != -1) continue;
        const float g0 = rtreeSphereVolume(boxUnion(pv.buf[i].box, pv.cover[0])) - pv.area[0];
        const float g1 = rtreeSphereVolume(boxUnion(pv.buf[i].box, pv.cover[1])) - pv.area[1];
        c_->split_volume_evals += 2;
        float diff = g1 - g0;
        int group;
        if (diff >= 0.0f) {
          group = 0;
        } else {
          group = 1;
          diff = -diff;
        }
        if (diff > biggest) {
          biggest = diff;
          chosen = i;
          better = group;
        } else if (diff == biggest && pv.count[group] < pv.count[better]) {
          chosen = i;
          better = group;
        }
      }
      classify(chosen, better, pv);
    }
    if (pv.count[0] + pv.count[1] < pv.total) {
      const int group = pv.count[0] >= pv.total - min_fill ? 1 : 0;
      for (int i = 0; i < pv.total; ++i) {
        if (pv.part[i] == -1) classify(i, group, pv);
      }
    }

    const Handle other = store_->allocNode();
    Node a, b;
    a.level = node.level;
    b.level = node.level;
    for (int i = 0; i < pv.total; ++i) {
      Node& t = pv.part[i] == 0 ? a : b;
      t.entries[t.count++] = pv.buf[i];
    }
    storeNode(nh, a);
    storeNode(other, b);
    node = a;
    InsertResult r;
    r.split = true;
    r.new_node = other;
    r.level = node.level;
    r.cover_self = cover(a);
    r.cover_new = cover(b);
    return r;
  }

  static void disconnect(Node& n, int idx) {
    n.entries[idx] = n.entries[n.count - 1];
    n.count -= 1;
  }

  bool removeRec(const Box3& box, Handle data, Handle nh, std::vector<Handle>& reinsert,
                 RemoveResult& out) {
    Node node = loadNode(nh);
    c_->remove_node_visits += 1;
    if (!node.isLeaf()) {
      for (int i = 0; i < node.count; ++i) {
        c_->remove_entry_tests += 1;
        if (!boxesIntersect(box, node.entries[i].box)) continue;
        RemoveResult child;
        if (!removeRec(box, data, node.entries[i].handle, reinsert, child)) continue;
        if (child.count >= kNodeMinEntries) {
          node.entries[i].box = child.cover;
        } else {
          reinsert.push_back(node.entries[i].handle);
          c_->eliminated_nodes += 1;
          disconnect(node, i);
        }
        storeNode(nh, node);
        out.count = node.count;
        if (node.count > 0) out.cover = cover(node);
        return true;
      }
      return false;
    }
    for (int i = 0; i < node.count; ++i) {
      c_->remove_entry_tests += 1;
      if (node.entries[i].handle != data) continue;
      disconnect(node, i);
      storeNode(nh, node);
      out.count = node.count;
      if (node.count > 0) out.cover = cover(node);
      return true;
    }
    return false;
  }

  template <class Visit>
  void searchRec(Handle nh, const Box3& box, Visit& visit) {
    const Node node = loadNode(nh);
    c_->search_node_visits += 1;
    c_->search_entry_tests += static_cast<Count>(node.count);
    if (node.count > 0) c_->*RTreeCounters::searchVisitsWith(node.count) += 1;
    if (!node.isLeaf()) {
      for (int i = 0; i < node.count; ++i) {
        if (boxesIntersect(box, node.entries[i].box)) searchRec(node.entries[i].handle, box, visit);
      }
      return;
    }
    for (int i = 0; i < node.count; ++i) {
      if (boxesIntersect(box, node.entries[i].box)) {
        c_->search_results += 1;
        visit(node.entries[i].handle, node.entries[i].box);
      }
    }
  }

  void destroyRec(Handle nh) {
    const Node node = loadNode(nh);
    if (!node.isLeaf()) {
      for (int i = 0; i < node.count; ++i)
        destroyRec(node.entries[i].handle);
    }
    store_->freeNode(nh);
  }

  template <class Visit>
  void forEachRec(Handle nh, Visit& visit) const {
    const Node node = store_->peekNode(nh);
    if (!node.isLeaf()) {
      for (int i = 0; i < node.count; ++i)
        forEachRec(node.entries[i].handle, visit);
      return;
    }
    for (int i = 0; i < node.count; ++i)
      visit(node.entries[i].handle, node.entries[i].box);
  }

  void statsRec(Handle nh, int depth, RTreeStats& s) const {
    const Node node = store_->peekNode(nh);
    s.nodes += 1;
    s.entries += static_cast<std::uint64_t>(node.count);
    if (depth > s.height) s.height = depth;
    if (node.isLeaf()) {
      s.leaf_entries += static_cast<std::uint64_t>(node.count);
      return;
    }
    for (int i = 0; i < node.count; ++i)
      statsRec(node.entries[i].handle, depth + 1, s);
  }

  bool handleOk(Handle h, std::uint32_t slot) const {
    return h >= kArenaHeaderBytes &&
           static_cast<std::uint64_t>(h) + slot <= store_->highWaterBytes();
  }

  std::string validateRec(Handle nh, int expected_level, bool is_root, const Box3* parent_box,
                          std::uint64_t& visited, std::uint64_t max_nodes) const {
    if (!handleOk(nh, store_->nodeSlot()))
      return "node handle " + std::to_string(nh) + " out of range";
    if (++visited > max_nodes) return "more nodes reachable than allocated (cycle?)";
    std::uint8_t raw[2];
    store_->storage().peek(nh, raw, 2);
    if (raw[0] > kNodeMaxEntries)
      return "node " + std::to_string(nh) + " has count " + std::to_string(raw[0]);
    const Node node = store_->peekNode(nh);
    if (expected_level >= 0 && node.level != expected_level) {
      return "node " + std::to_string(nh) + " at level " + std::to_string(node.level) +
             ", expected " + std::to_string(expected_level);
    }
    if (node.level > 32)
      return "node " + std::to_string(nh) + " level " + std::to_string(node.level);
    if (!is_root && node.count < kNodeMinEntries) {
      return "node " + std::to_string(nh) + " is under-full (" + std::to_string(node.count) +
             " entries)";
    }
    if (is_root && !node.isLeaf() && node.count < 1) return "internal root without entries";
    if (parent_box && node.count > 0) {
      const Box3 c = cover(node);
      const Box3& p = *parent_box;
      if (!(p.lo.x <= c.lo.x && p.lo.y <= c.lo.y && p.lo.z <= c.lo.z && p.hi.x >= c.hi.x &&
            p.hi.y >= c.hi.y && p.hi.z >= c.hi.z)) {
        return "entry box does not cover child node " + std::to_string(nh);
      }
    }
    for (int i = 0; i < node.count; ++i) {
      const NodeEntry& e = node.entries[i];
      if (!(e.box.lo.x <= e.box.hi.x && e.box.lo.y <= e.box.hi.y && e.box.lo.z <= e.box.hi.z)) {
        return "node " + std::to_string(nh) + " entry " + std::to_string(i) +
               " has an empty or NaN box";
      }
      if (node.isLeaf()) {
        if (!handleOk(e.handle, store_->gaussianSlot())) {
          return "Gaussian handle " + std::to_string(e.handle) + " out of range";
        }
      } else {
        std::string err = validateRec(e.handle, node.level - 1, false, &e.box, visited, max_nodes);
        if (!err.empty()) return err;
      }
    }
    return "";
  }

  RecordStore<S>* store_;
  RTreeCounters* c_;
  RTreeCounters scratch_counters_;
  Handle root_ = kNullHandle;
};

}  // namespace gleanmer::gmmap
