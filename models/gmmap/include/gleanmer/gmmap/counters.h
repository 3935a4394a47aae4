#pragma once
// Instrumentation counters: plain uint64 counts of the units of work of each stage, which the VP
// turns into cycles and energy. Counting never changes results: no kernel reads a counter.
//
// Every struct has operator+= so per-frame counters can be accumulated into run totals, and a
// forEach(visitor) that lists every field as (name, value) for reports, both from its fields().

#include <cstdint>

namespace gleanmer::gmmap {

using Count = std::uint64_t;

// Field-wise operations over a counters struct's field list (C::fields(f) calls f(name, &C::x)
// for every field): the list is written once, for reports, sums and differences alike.
template <class C, class F>
void forEachCount(const C& c, F&& f) {
  C::fields([&](const char* name, Count C::*m) { f(name, c.*m); });
}
template <class C>
C& addCounts(C& a, const C& b) {
  C::fields([&](const char*, Count C::*m) { a.*m += b.*m; });
  return a;
}
// now - before, field by field (the counts of what happened in between).
template <class C>
C countsSince(const C& now, const C& before) {
  C d;
  C::fields([&](const char*, Count C::*m) { d.*m = now.*m - before.*m; });
  return d;
}

// Depth decoder + back-projection (per pixel).
struct DecodeCounters {
  Count rows = 0;
  Count pixels = 0;        // pixels read
  Count valid_pixels = 0;  // back-projected points handed to SS
  Count invalid_zero = 0;  // 0 / <= 0 depth (no return)
  Count invalid_nan = 0;   // NaN (float input only)
  Count invalid_far = 0;   // beyond max_depth
  template <class F>
  static void fields(F&& f) {
    using C = DecodeCounters;
    f("rows", &C::rows), f("pixels", &C::pixels), f("valid_pixels", &C::valid_pixels);
    f("invalid_zero", &C::invalid_zero), f("invalid_nan", &C::invalid_nan);
    f("invalid_far", &C::invalid_far);
  }
  template <class F>
  void forEach(F&& f) const {
    forEachCount(*this, f);
  }
  DecodeCounters& operator+=(const DecodeCounters& o) { return addCounts(*this, o); }
};

// Scanline segmentation (per valid pixel, per queued segment).
struct SegmentationCounters {
  Count rows = 0;
  Count points = 0;              // valid points processed
  Count candidate_checks = 0;    // queued segments examined (gap + width gate)
  Count stage1_tests = 0;        // |dz|, |dx| threshold tests (N <= ncheck_t)
  Count stage2_tests = 0;        // line-prediction tests (N > ncheck_t): one slope division
  Count accepts = 0;             // points added to an existing segment
  Count segments_created = 0;    // new segments started
  Count segments_evicted = 0;    // pushed out of the beta-queue
  Count segments_emitted = 0;    // N > sparse_t, handed to SF
  Count segments_discarded = 0;  // N <= sparse_t
  Count basis_updates = 0;       // per-pixel free-basis accumulations (pixel-rays method)
  template <class F>
  static void fields(F&& f) {
    using C = SegmentationCounters;
    f("rows", &C::rows), f("points", &C::points), f("candidate_checks", &C::candidate_checks);
    f("stage1_tests", &C::stage1_tests), f("stage2_tests", &C::stage2_tests);
    f("accepts", &C::accepts), f("segments_created", &C::segments_created);
    f("segments_evicted", &C::segments_evicted), f("segments_emitted", &C::segments_emitted);
    f("segments_discarded", &C::segments_discarded), f("basis_updates", &C::basis_updates);
  }
  template <class F>
  void forEach(F&& f) const {
    forEachCount(*this, f);
  }
  SegmentationCounters& operator+=(const SegmentationCounters& o) { return addCounts(*this, o); }
};

// Segment fusion (per row, per segment, per incomplete cluster compared).
struct SegmentFusionCounters {
  Count rows = 0;
  Count segments_in = 0;
  Count overlap_tests = 0;   // segment x cluster column-overlap computations
  Count merge_tests = 0;     // segments with an overlapping cluster (plane/parallel tests)
  Count onplane_single = 0;  // on-plane test against a single-line cluster
  Count onplane_plane = 0;   // on-plane test with the cluster normal (cross product)
  Count merges = 0;
  Count new_clusters = 0;        // segments that start a cluster
  Count clusters_completed = 0;  // clusters that left the incomplete list
  Count clusters_kept = 0;       // N >= num_pixels_t or NumLines >= num_line_t
  Count clusters_pruned = 0;
  Count max_incomplete = 0;  // largest incomplete list seen (a maximum, not a sum)
  template <class F>
  static void fields(F&& f) {
    using C = SegmentFusionCounters;
    f("rows", &C::rows), f("segments_in", &C::segments_in), f("overlap_tests", &C::overlap_tests);
    f("merge_tests", &C::merge_tests), f("onplane_single", &C::onplane_single);
    f("onplane_plane", &C::onplane_plane), f("merges", &C::merges);
    f("new_clusters", &C::new_clusters), f("clusters_completed", &C::clusters_completed);
    f("clusters_kept", &C::clusters_kept), f("clusters_pruned", &C::clusters_pruned);
    f("max_incomplete", &C::max_incomplete);
  }
  template <class F>
  void forEach(F&& f) const {
    forEachCount(*this, f);
  }
  SegmentFusionCounters& operator+=(const SegmentFusionCounters& o) {
    const Count most = max_incomplete > o.max_incomplete ? max_incomplete : o.max_incomplete;
    addCounts(*this, o);
    max_incomplete = most;  // a maximum, not a sum
    return *this;
  }
};

// Gaussian creation (occupied from clusters, free from slab moments) and transforms.
struct GaussianCounters {
  Count occupied_created = 0;
  Count free_created = 0;
  Count free_pruned_weight = 0;    // free Gaussians below W >= num_pixels_t * d0
  Count cholesky = 0;              // factorisations (creation, transform, fusion, tests)
  Count cholesky_regularized = 0;  // factorisations that needed the 1e-5*I loop
  Count regularization_steps = 0;  // total retries
  Count dropped_degenerate = 0;    // Gaussians dropped: no factorisation after all retries
  Count transformed = 0;           // camera -> world transforms
  template <class F>
  static void fields(F&& f) {
    using C = GaussianCounters;
    f("occupied_created", &C::occupied_created), f("free_created", &C::free_created);
    f("free_pruned_weight", &C::free_pruned_weight), f("cholesky", &C::cholesky);
    f("cholesky_regularized", &C::cholesky_regularized);
    f("regularization_steps", &C::regularization_steps);
    f("dropped_degenerate", &C::dropped_degenerate), f("transformed", &C::transformed);
  }
  template <class F>
  void forEach(F&& f) const {
    forEachCount(*this, f);
  }
  GaussianCounters& operator+=(const GaussianCounters& o) { return addCounts(*this, o); }
};

// Free Gaussian bases and slab free-space Gaussians.
struct FreeSpaceCounters {
  Count bases = 0;           // one per kept occupied cluster
  Count rays_sampled = 0;    // representative rays (occupied-gaussians method)
  Count rays_discarded = 0;  // sampled endpoints with z <= 0
  Count slabs_processed = 0;
  Count slab_moments = 0;          // closed-form slab moment evaluations of a basis
  Count seed_passes = 0;           // neighbour-collection passes over a slab bucket
  Count box_tests = 0;             // seed x basis box intersection tests
  Count candidates = 0;            // moment-sum candidates formed
  Count candidates_oversized = 0;  // skipped: box side > min_gau_len * fusion_max_scale
  Count unconditional_merges = 0;  // slab nearer than every surface of the frame
  Count hellinger_tests = 0;       // unscented tests {seed, neighbour} vs candidate
  Count merges = 0;                // merges after a passed test
  Count free_gaussians = 0;        // final merged bases that give a slab Gaussian (before pruning)
  template <class F>
  static void fields(F&& f) {
    using C = FreeSpaceCounters;
    f("bases", &C::bases), f("rays_sampled", &C::rays_sampled);
    f("rays_discarded", &C::rays_discarded), f("slabs_processed", &C::slabs_processed);
    f("slab_moments", &C::slab_moments), f("seed_passes", &C::seed_passes);
    f("box_tests", &C::box_tests), f("candidates", &C::candidates);
    f("candidates_oversized", &C::candidates_oversized);
    f("unconditional_merges", &C::unconditional_merges), f("hellinger_tests", &C::hellinger_tests);
    f("merges", &C::merges), f("free_gaussians", &C::free_gaussians);
  }
  template <class F>
  void forEach(F&& f) const {
    forEachCount(*this, f);
  }
  FreeSpaceCounters& operator+=(const FreeSpaceCounters& o) { return addCounts(*this, o); }
};

// Hellinger arithmetic (shared by free-space merging and map fusion).
struct HellingerCounters {
  Count unscented_tests = 0;
  Count sigma_points = 0;       // sigma points generated (6 per component)
  Count point_evaluations = 0;  // sigma point x component Gaussian evaluations (solve + exp)
  Count closed_form_tests = 0;
  Count eigen_decompositions = 0;
  template <class F>
  static void fields(F&& f) {
    using C = HellingerCounters;
    f("unscented_tests", &C::unscented_tests), f("sigma_points", &C::sigma_points);
    f("point_evaluations", &C::point_evaluations), f("closed_form_tests", &C::closed_form_tests);
    f("eigen_decompositions", &C::eigen_decompositions);
  }
  template <class F>
  void forEach(F&& f) const {
    forEachCount(*this, f);
  }
  HellingerCounters& operator+=(const HellingerCounters& o) { return addCounts(*this, o); }
};

// Fusion of the frame's local Gaussians into the global map (one pass: free or occupied).
struct FusionCounters {
  Count existing = 0;        // existing Gaussians of this kind inside the frame box
  Count local = 0;           // local Gaussians of this kind
  Count local_searches = 0;  // local-tree searches with an existing Gaussian's box
  Count candidates = 0;      // (existing, local) candidate pairs examined
  Count moment_matches = 0;  // fused candidates computed
  Count large_tests = 0;     // closed-form test (fused box side > max_bbox_len)
  Count unscented_tests = 0;
  Count fallback_tests = 0;    // occupied: eigen/normal-similarity retry
  Count accepted = 0;          // merges
  Count existing_removed = 0;  // existing Gaussians replaced by a fused one
  Count inserted = 0;          // local Gaussians inserted into the global map
  template <class F>
  static void fields(F&& f) {
    using C = FusionCounters;
    f("existing", &C::existing), f("local", &C::local), f("local_searches", &C::local_searches);
    f("candidates", &C::candidates), f("moment_matches", &C::moment_matches);
    f("large_tests", &C::large_tests), f("unscented_tests", &C::unscented_tests);
    f("fallback_tests", &C::fallback_tests), f("accepted", &C::accepted);
    f("existing_removed", &C::existing_removed), f("inserted", &C::inserted);
  }
  template <class F>
  void forEach(F&& f) const {
    forEachCount(*this, f);
  }
  FusionCounters& operator+=(const FusionCounters& o) { return addCounts(*this, o); }
};

// R-tree operations (one struct per tree role: global map, local trees).
struct RTreeCounters {
  Count searches = 0;
  Count search_node_visits = 0;  // nodes read by searches
  Count search_entry_tests = 0;  // entry-box overlap tests in searches
  Count search_results = 0;      // leaf entries returned
  Count inserts = 0;             // entries inserted (data and reinserted subtrees)
  Count insert_node_visits = 0;  // nodes read on insertion paths
  Count pick_branch_evals = 0;   // candidate branches whose volume growth was computed
  Count splits = 0;              // quadratic node splits
  Count split_volume_evals = 0;  // sphere volumes computed in PickSeeds/ChoosePartition
  Count new_roots = 0;
  Count removes = 0;
  Count remove_node_visits = 0;
  Count remove_entry_tests = 0;
  Count eliminated_nodes = 0;    // under-full nodes removed on the way up
  Count reinserted_entries = 0;  // entries of eliminated nodes inserted again
  Count root_collapses = 0;
  Count node_writes = 0;  // node records written
  // Search visits by the entries the visited node held (1..8, the node fan-out): a datapath that
  // tests L entries per cycle needs ceil(entries / L) cycles per visit, which the total
  // search_entry_tests cannot give.
  Count search_visits_1_entry = 0;
  Count search_visits_2_entries = 0;
  Count search_visits_3_entries = 0;
  Count search_visits_4_entries = 0;
  Count search_visits_5_entries = 0;
  Count search_visits_6_entries = 0;
  Count search_visits_7_entries = 0;
  Count search_visits_8_entries = 0;
  static constexpr int kMaxVisitEntries = 8;
  // The search_visits_*_entries counter of a node of `entries` entries (1..kMaxVisitEntries).
  static Count RTreeCounters::*searchVisitsWith(int entries) {
    static constexpr Count RTreeCounters::*kByEntries[kMaxVisitEntries] = {
        &RTreeCounters::search_visits_1_entry,   &RTreeCounters::search_visits_2_entries,
        &RTreeCounters::search_visits_3_entries, &RTreeCounters::search_visits_4_entries,
        &RTreeCounters::search_visits_5_entries, &RTreeCounters::search_visits_6_entries,
        &RTreeCounters::search_visits_7_entries, &RTreeCounters::search_visits_8_entries};
    return kByEntries[entries - 1];
  }
  template <class F>
  static void fields(F&& f) {
    using C = RTreeCounters;
    f("searches", &C::searches), f("search_node_visits", &C::search_node_visits);
    f("search_entry_tests", &C::search_entry_tests), f("search_results", &C::search_results);
    f("inserts", &C::inserts), f("insert_node_visits", &C::insert_node_visits);
    f("pick_branch_evals", &C::pick_branch_evals), f("splits", &C::splits);
    f("split_volume_evals", &C::split_volume_evals), f("new_roots", &C::new_roots);
    f("removes", &C::removes), f("remove_node_visits", &C::remove_node_visits);
    f("remove_entry_tests", &C::remove_entry_tests), f("eliminated_nodes", &C::eliminated_nodes);
    f("reinserted_entries", &C::reinserted_entries), f("root_collapses", &C::root_collapses);
    f("node_writes", &C::node_writes);
    f("search_visits_1_entry", &C::search_visits_1_entry);
    f("search_visits_2_entries", &C::search_visits_2_entries);
    f("search_visits_3_entries", &C::search_visits_3_entries);
    f("search_visits_4_entries", &C::search_visits_4_entries);
    f("search_visits_5_entries", &C::search_visits_5_entries);
    f("search_visits_6_entries", &C::search_visits_6_entries);
    f("search_visits_7_entries", &C::search_visits_7_entries);
    f("search_visits_8_entries", &C::search_visits_8_entries);
  }
  template <class F>
  void forEach(F&& f) const {
    forEachCount(*this, f);
  }
  RTreeCounters& operator+=(const RTreeCounters& o) { return addCounts(*this, o); }
};

// Record store (the global buffer): every record access the kernels make.
struct StorageCounters {
  Count gaussian_loads = 0;
  Count gaussian_stores = 0;
  Count node_loads = 0;
  Count node_stores = 0;
  Count gaussian_allocs = 0;
  Count gaussian_frees = 0;
  Count node_allocs = 0;
  Count node_frees = 0;
  Count freelist_reads = 0;   // 4-byte next-pointer reads when popping a free list
  Count freelist_writes = 0;  // 4-byte next-pointer writes when pushing a free list
  Count header_writes = 0;    // allocator/root registers written back to the arena header
  Count bytes_read = 0;
  Count bytes_written = 0;
  template <class F>
  static void fields(F&& f) {
    using C = StorageCounters;
    f("gaussian_loads", &C::gaussian_loads), f("gaussian_stores", &C::gaussian_stores);
    f("node_loads", &C::node_loads), f("node_stores", &C::node_stores);
    f("gaussian_allocs", &C::gaussian_allocs), f("gaussian_frees", &C::gaussian_frees);
    f("node_allocs", &C::node_allocs), f("node_frees", &C::node_frees);
    f("freelist_reads", &C::freelist_reads), f("freelist_writes", &C::freelist_writes);
    f("header_writes", &C::header_writes), f("bytes_read", &C::bytes_read);
    f("bytes_written", &C::bytes_written);
  }
  template <class F>
  void forEach(F&& f) const {
    forEachCount(*this, f);
  }
  StorageCounters& operator+=(const StorageCounters& o) { return addCounts(*this, o); }
};

// Gaussian-mixture regression (queries).
struct QueryCounters {
  Count coordinates = 0;           // query coordinates answered
  Count batches = 0;               // R-tree searches (one per batch; batch of 1 = single query)
  Count gaussians_fetched = 0;     // Gaussian records loaded (once per batch and Gaussian)
  Count gating_tests = 0;          // (Gaussian, coordinate) box-containment tests
  Count evaluations = 0;           // (Gaussian, coordinate) weight evaluations (solve + exp)
  Count occupied_evaluations = 0;  // ... of which occupied Gaussians
  template <class F>
  static void fields(F&& f) {
    using C = QueryCounters;
    f("coordinates", &C::coordinates), f("batches", &C::batches);
    f("gaussians_fetched", &C::gaussians_fetched), f("gating_tests", &C::gating_tests);
    f("evaluations", &C::evaluations), f("occupied_evaluations", &C::occupied_evaluations);
  }
  template <class F>
  void forEach(F&& f) const {
    forEachCount(*this, f);
  }
  QueryCounters& operator+=(const QueryCounters& o) { return addCounts(*this, o); }
};

// Everything one frame of construction did.
struct FrameCounters {
  DecodeCounters decode;
  SegmentationCounters ss;
  SegmentFusionCounters sf;
  GaussianCounters gaussians;
  FreeSpaceCounters free_space;
  HellingerCounters hellinger;
  FusionCounters fusion_free;
  FusionCounters fusion_occupied;
  RTreeCounters rtree_local;
  RTreeCounters rtree_global;
  StorageCounters storage;
  Count frames = 0;
  Count frames_rejected = 0;  // frames rolled back (buffer full)

  FrameCounters& operator+=(const FrameCounters& o) {
    decode += o.decode, ss += o.ss, sf += o.sf, gaussians += o.gaussians;
    free_space += o.free_space, hellinger += o.hellinger;
    fusion_free += o.fusion_free, fusion_occupied += o.fusion_occupied;
    rtree_local += o.rtree_local, rtree_global += o.rtree_global, storage += o.storage;
    frames += o.frames, frames_rejected += o.frames_rejected;
    return *this;
  }
  // Visits (group, struct) pairs, e.g. for JSON reports.
  template <class F>
  void forEachGroup(F&& f) const {
    f("decode", decode), f("ss", ss), f("sf", sf), f("gaussians", gaussians);
    f("free_space", free_space), f("hellinger", hellinger), f("fusion_free", fusion_free);
    f("fusion_occupied", fusion_occupied), f("rtree_local", rtree_local);
    f("rtree_global", rtree_global), f("storage", storage);
  }
};

}  // namespace gleanmer::gmmap
