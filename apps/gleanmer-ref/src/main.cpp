// gleanmer-ref: the golden GMMap model on its own (the paper's "Software" column). Builds a map
// from a scenario or a recorded sequence, then reports map size, accuracy (ROC-AUC), construction
// fps and query cps on this host, writes an occupancy cross-section PNG and optionally the map.
// docs/gmmap.md describes every option and output.

#include <fmt/format.h>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "accuracy.h"
#include "cross_section.h"
#include "gleanmer/apps/bad_input.h"
#include "gleanmer/apps/source_options_cli.h"
#include "gleanmer/baselines/octomap_baseline.h"
#include "gleanmer/gmmap/depth_decoder.h"
#include "gleanmer/gmmap/param_overrides.h"
#include "gleanmer/gmmap/host.h"
#include "gleanmer/gmmap/map_file.h"
#include "gleanmer/gmmap/query_workload.h"
#include "gleanmer/output_file/output_file.h"
#include "gleanmer/scenarios/explored_waypoints.h"
#include "gleanmer/scenarios/frame_source.h"
#include "gleanmer/scenarios/input_error.h"
#include "gleanmer/scenarios/png_io.h"
#include "gleanmer/scenarios/source_options.h"
#include "gleanmer/scenarios/tum.h"

namespace gm = gleanmer::gmmap;
namespace gs = gleanmer::scenarios;
namespace gr = gleanmer::ref;
namespace gb = gleanmer::baselines;
namespace of = gleanmer::output_file;
using json = nlohmann::ordered_json;
using Clock = std::chrono::steady_clock;

namespace {

constexpr int kExitError = gleanmer::apps::kExitBadInput;  // bad input, file or option value
// The map does not fit --capacity-kb, or an OctoMap baseline outgrew --octomap-max-nodes.
constexpr int kExitBufferFull = 3;

struct Options {
  gs::SourceOptions source;
  std::string free_bases;  // empty = the source's params
  int free_bases_rays = 0;
  std::string slope;
  int slope_lag = 0;
  std::string number_format;
  int query_batch = 0;
  std::uint32_t capacity_kb = 65536;
  std::string out_dir;
  std::string save_map;
  std::string load_map;
  std::optional<float> cross_z;
  float cross_resolution = 0.0f;  // 0 = longer side of the map / 800
  std::size_t queries = 200000;
  std::uint64_t query_seed = 1;
  float query_step = 0.1f;
  std::string query_mode = "explored";  // explored (waypoints on observed rays) | box
  std::size_t query_waypoints = 512;
  int query_waypoint_frames = 32;
  float query_max_leg = 0.0f;
  std::string query_fraction = "volume";  // volume (uniform in the view cone) | distance
  std::uint32_t query_nearest = gleanmer::gmmap::TrajectoryQueryParams{}.nearest;
  gr::AccuracyOptions accuracy;
  bool no_accuracy = false;
  bool json_stdout = false;
  bool skip_bad_frames = false;
  std::string log_level = "info";
  // The OctoMap baseline (--baseline octomap): one octree per resolution.
  bool octomap = false;
  std::vector<double> octomap_resolutions;
  std::size_t octomap_max_nodes = gb::kDefaultOctomapMaxNodes;
};

// --resolution: comma-separated voxel edges in metres. Throws gm::InputError with a one-line
// reason for an empty item, a non-number, a value <= 0, an absurd one (< 1 mm or > 10 m) or one
// below the baseline's minimum.
std::vector<double> parseResolutions(const std::string& text) {
  std::vector<double> out;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = text.find(',', start);
    const std::string item =
        text.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    const std::string what = "--resolution '" + item + "'";
    std::size_t used = 0;
    double v = 0.0;
    try {
      v = std::stod(item, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (item.empty() || used != item.size() || !std::isfinite(v))
      throw gm::InputError(what + ": not a number (metres, e.g. 0.05 or 0.05,0.10)");
    if (!(v > 0.0)) throw gm::InputError(what + ": the resolution must be > 0 m");
    if (v < 0.001 || v > 10.0)
      throw gm::InputError(what + ": absurd voxel edge (accepted: " +
                           fmt::format("{}", gb::kMinOctomapResolution) + " to " +
                           fmt::format("{}", gb::kMaxOctomapResolution) + " m)");
    if (v < gb::kMinOctomapResolution)
      throw gm::InputError(what + ": below the baseline's minimum of " +
                           fmt::format("{}", gb::kMinOctomapResolution) +
                           " m (one frame's free-space update alone would take gigabytes)");
    out.push_back(v);
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return out;
}

double seconds(Clock::duration d) {
  return std::chrono::duration<double>(d).count();
}

json num(double v) {
  return std::isfinite(v) ? json(v) : json(nullptr);
}

json paramsJson(const gm::GmmapParams& p) {
  return {{"max_depth", p.max_depth},
          {"adaptive_thresh_scale", p.adaptive_thresh_scale},
          {"noise_floor", p.noise_floor},
          {"noise_thresh", p.noise_thresh},
          {"line_t", p.line_t},
          {"occ_x_t", p.occ_x_t},
          {"ncheck_t", p.ncheck_t},
          {"max_incomplete_clusters", p.max_incomplete_clusters},
          {"sparse_t", p.sparse_t},
          {"angle_t", p.angle_t},
          {"num_line_t", p.num_line_t},
          {"num_pixels_t", p.num_pixels_t},
          {"hell_thresh_squard_free", p.hell_thresh_squard_free},
          {"hell_thresh_squard_obs_scale", p.hell_thresh_squard_obs_scale},
          {"hell_thresh_squard_oversized_gau", p.hell_thresh_squard_oversized_gau},
          {"hell_thresh_squard_min", p.hell_thresh_squard_min},
          {"hell_thresh_squard_occ_cap", p.hell_thresh_squard_occ_cap},
          {"min_gau_len", p.min_gau_len},
          {"frame_max_scale", p.frame_max_scale},
          {"fusion_max_scale", p.fusion_max_scale},
          {"gau_bd_scale", p.gau_bd_scale},
          {"unexplored_evidence", p.unexplored_evidence},
          {"unexplored_variance", p.unexplored_variance},
          {"free_space_dist_scale", p.free_space_dist_scale},
          {"free_bases", gm::toString(p.free_bases)},
          {"free_bases_rays", p.free_bases_rays},
          {"slope", gm::toString(p.slope)},
          {"slope_lag_pixels", p.slope_lag_pixels},
          {"number_format", gm::toString(p.number_format)},
          {"query_batch", p.query_batch}};
}

template <class C>
json countersJson(const C& c) {
  json j = json::object();
  c.forEach([&](const char* name, gm::Count v) { j[name] = v; });
  return j;
}

json recordsJson(gm::NumberFormat f) {
  return {{"gaussian_record_bytes", gm::gaussianRecordBytes(f)},
          {"gaussian_slot_bytes", gm::gaussianSlotBytes(f)},
          {"node_bytes", gm::nodeRecordBytes(f)}};
}

// Arena bytes of the map's records in a number format (header + live records).
std::uint64_t arenaBytesIn(const gm::MapSize& m, gm::NumberFormat f) {
  return gm::kArenaHeaderBytes + (m.occupied + m.free) * gm::gaussianSlotBytes(f) +
         m.rtree_nodes * gm::nodeRecordBytes(f);
}

void applyOptions(const Options& o, gm::GmmapParams& p) {
  gm::applyOverrides(
      {o.free_bases, o.free_bases_rays, o.slope, o.slope_lag, o.number_format, o.query_batch}, p);
}

// One run of the tool as named steps, in the order their results enter the report (its key
// order is the output format): set up (source, storage), construct (build or load the map),
// measure (map size, accuracy, speed, counters), report (files, then the table or the JSON).
class RefRun {
 public:
  explicit RefRun(const Options& o)
      : o_(o),
        explored_queries_(o.query_mode == "explored" && o.queries > 0),
        need_source_(o.load_map.empty() || !o.no_accuracy || explored_queries_),
        storage_(o.capacity_kb * 1024u) {}

  int run() {
    checkOutputPaths();
    setUp();
    construct();
    describeMap();
    measureAccuracy();
    measureSpeed();
    measureBaselines();
    addCounters();
    writeOutputs();
    if (o_.json_stdout) {
      std::cout << report_.dump(2) << "\n";
      return 0;
    }
    printTable();
    return 0;
  }

 private:
  // Untimed classification of the query coordinates: which ones no Gaussian covers (the
  // unexplored prior alone), the planner's classes (occupancy < 0.2 free, > 0.8 occupied;
  // docs/gmmap.md section 7), evaluations per coordinate by class and how many coordinates see more
  // than 4 Gaussians: where the work is.
  struct QueryClasses {
    std::size_t unexplored = 0, free_n = 0, occupied_n = 0, over4 = 0;
    double evals_free = 0.0, evals_occupied = 0.0, evals_uncertain = 0.0;
  };

  void setUp() {
    if (need_source_) src_ = gs::openSource(o_.source);
    report_["tool"] = "gleanmer-ref";
    report_["source"] = need_source_ ? gs::describeSource(o_.source) : std::string("(none)");
  }

  void construct() {
    if (!o_.load_map.empty()) {
      map_ = gm::loadMap(o_.load_map, storage_);
      spdlog::info("loaded {} ({} occupied, {} free Gaussians)", o_.load_map, map_->occupiedCount(),
                   map_->freeCount());
      report_["loaded_map"] = o_.load_map;
    } else {
      buildMap();
    }
  }

  void buildMap() {
    gm::GmmapParams p = src_->params();
    applyOptions(o_, p);
    map_ = std::make_unique<gm::HostMap>(storage_, src_->intrinsics(), p);
    for (const double r : o_.octomap_resolutions) {
      octomaps_.push_back({std::make_unique<gb::OctomapBaseline>(r, src_->intrinsics(), p.max_depth,
                                                                 o_.octomap_max_nodes),
                           0.0, 0, 0});
    }
    gm::HostMapBuilder builder(*map_);
    Clock::time_point stage_start;
    gm::ConstructionStage current = gm::ConstructionStage::kDone;
    builder.setStageHook([&](gm::ConstructionStage s) {
      const Clock::time_point now = Clock::now();
      if (current != gm::ConstructionStage::kDone)
        stage_s_[gm::toString(current)] += seconds(now - stage_start);
      current = s;
      stage_start = now;
    });
    const int n = src_->frameCount();
    spdlog::info("building {} frames of {} (free bases {}{}, {} slope, {})", n,
                 report_["source"].get<std::string>(), gm::toString(p.free_bases),
                 p.free_bases == gm::FreeBasesMethod::kOccupiedGaussians
                     ? " K=" + std::to_string(p.free_bases_rays)
                     : "",
                 gm::toString(p.slope), gm::toString(p.number_format));
    for (int i = 0; i < n; ++i) {
      if (!integrateFrame(builder, i)) {
        current = gm::ConstructionStage::kDone;
        continue;
      }
      if ((i + 1) % 100 == 0)
        spdlog::debug("frame {}/{}: {} occupied, {} free", i + 1, n, map_->occupiedCount(),
                      map_->freeCount());
    }
    totals_ = builder.totals();
  }

  // Integrates frame i (rendering / loading is not timed); false if it was skipped as bad input.
  // A frame without a valid depth pixel is valid input that adds nothing to the map (a warning),
  // as in gleanmer-vp, whose accelerator decodes it to no points (docs/scenarios.md).
  bool integrateFrame(gm::HostMapBuilder& builder, int i) {
    const gs::Frame f = src_->frame(i);
    if (!gm::hasValidPixel(f.depth, map_->params().max_depth)) {
      spdlog::warn(
          "frame {}: no valid depth pixel (all {} pixels are 0 or beyond max_depth {} m); "
          "it adds nothing to the map",
          i, f.depth.units.size(), map_->params().max_depth);
      ++frames_done_;
      return true;
    }
    const Clock::time_point t0 = Clock::now();
    try {
      builder.integrate(f.depth, f.pose);
    } catch (const gm::InputError& e) {
      if (!o_.skip_bad_frames) throw gm::InputError("frame " + std::to_string(i) + ": " + e.what());
      spdlog::warn("frame {} skipped: {}", i, e.what());
      ++frames_skipped_;
      return false;
    } catch (const gm::BufferFullError& e) {
      throw gm::BufferFullError("frame " + std::to_string(i) + ": " + e.what(), e.requestedBytes(),
                                e.capacityBytes());
    }
    build_s_ += seconds(Clock::now() - t0);
    ++frames_done_;
    integrateBaselines(f, i);
    return true;
  }

  // The frame GMMap just integrated, into every OctoMap baseline (timed apart from GMMap).
  void integrateBaselines(const gs::Frame& f, int i) {
    for (Octomap& b : octomaps_) {
      const Clock::time_point t0 = Clock::now();
      try {
        b.points += b.map->integrate(f.depth, f.pose);
      } catch (const gb::NodeBudgetError& e) {
        throw gb::NodeBudgetError("frame " + std::to_string(i) + ": " + e.what() +
                                  " (use a coarser --resolution or raise --octomap-max-nodes)");
      }
      b.build_s += seconds(Clock::now() - t0);
      ++b.frames;
    }
  }

  void describeMap() {
    ms_ = map_->size();
    const gm::MapSize& ms = ms_;
    const gm::GmmapParams& p = map_->params();
    const auto& cam = map_->intrinsics();
    report_["frames"] = frames_done_;
    report_["frames_skipped"] = frames_skipped_;
    report_["camera"] = {{"width", cam.width}, {"height", cam.height}, {"fx", cam.fx},
                         {"fy", cam.fy},       {"cx", cam.cx},         {"cy", cam.cy}};
    report_["params"] = paramsJson(p);
    report_["map"] = {
        {"occupied_gaussians", ms.occupied},
        {"free_gaussians", ms.free},
        {"rtree_nodes", ms.rtree_nodes},
        {"rtree_entries", ms.rtree_entries},
        {"rtree_height", ms.rtree_height},
        {"metric",
         {{"gaussian_bytes", ms.metric_gaussian_bytes},
          {"rtree_bytes", ms.metric_rtree_bytes},
          {"total_bytes", ms.metricBytes()},
          {"total_kb", static_cast<double>(ms.metricBytes()) / 1024.0},
          {"definition", "88 B per Gaussian + 40 B per R-tree branch entry (reference code)"}}},
        {"arena",
         {{"number_format", gm::toString(p.number_format)},
          {"live_bytes", ms.arena_live_bytes},
          {"high_water_bytes", ms.arena_high_water},
          {"capacity_bytes", storage_.capacity()}}},
        {"records",
         {{"float32", recordsJson(gm::NumberFormat::kFloat32)},
          {"float19", recordsJson(gm::NumberFormat::kFloat19)},
          {"float19_gaussian_reduction",
           1.0 - static_cast<double>(gm::gaussianRecordBytes(gm::NumberFormat::kFloat19)) /
                     gm::gaussianRecordBytes(gm::NumberFormat::kFloat32)}}},
        {"live_record_bytes",
         {{"float32", arenaBytesIn(ms, gm::NumberFormat::kFloat32)},
          {"float19", arenaBytesIn(ms, gm::NumberFormat::kFloat19)}}}};
    addBoxOverlap();
  }

  // Box overlap: the summed volume of the stored boxes of each kind over the volume of the map's
  // bounds, i.e. how many Gaussians a point drawn uniformly in the bounds lies in on average (the
  // evaluations a query there makes). Inspection only (peek, not counted).
  void addBoxOverlap() {
    gm::Box3 b;
    if (!map_->bounds(b)) return;
    const auto vol = [](const gm::Box3& x) {
      return static_cast<double>(x.hi.x - x.lo.x) * static_cast<double>(x.hi.y - x.lo.y) *
             static_cast<double>(x.hi.z - x.lo.z);
    };
    double v_occ = 0.0, v_free = 0.0;
    map_->forEachGaussian([&](gm::Handle, const gm::Box3& box, const gm::Gaussian& g) {
      (g.is_free ? v_free : v_occ) += vol(box);
    });
    const double vb = vol(b);
    report_["map"]["box_overlap"] = {{"bounds_m3", vb},
                                     {"occupied_box_m3", v_occ},
                                     {"free_box_m3", v_free},
                                     {"occupied_per_point", vb > 0.0 ? v_occ / vb : 0.0},
                                     {"free_per_point", vb > 0.0 ? v_free / vb : 0.0}};
  }

  static json aucJson(const gr::AucResult& r) {
    return {{"auc", num(r.auc)}, {"labels", r.labels}, {"occupied", r.positives}};
  }

  void measureAccuracy() {
    if (o_.no_accuracy || !src_) return;
    const int batch = map_->params().query_batch;
    const std::vector<int> ev = gr::evaluationFrames(src_->frameCount(), o_.accuracy.frames);
    ray_labels_ = gr::rayLabels(*src_, ev, o_.accuracy);
    const gr::LabelSet& ray = ray_labels_;
    json acc = {{"frames", ev},
                {"pixel_stride", o_.accuracy.pixel_stride},
                {"spacing_m", o_.accuracy.spacing_m},
                {"ray_labels", aucJson(gr::evaluateAuc(*map_, ray, batch))}};
    exact_labels_ = gr::exactLabels(*src_, ev, o_.accuracy);
    const gr::LabelSet& exact = exact_labels_;
    acc["exact_labels"] =
        exact.points.empty() ? json(nullptr) : aucJson(gr::evaluateAuc(*map_, exact, batch));
    // A recorded source with a scene is a TUM export of a scenario: say whose scene it is.
    if (!exact.points.empty() && !o_.source.tum_dir.empty())
      acc["exact_labels"]["geometry"] = exportGeometry();
    report_["accuracy"] = acc;
  }

  // The scenario an exported TUM sequence's gleanmer.json names, whose scene gives its exact
  // labels (also logged).
  std::string exportGeometry() const {
    const std::string g = "scenario " + gs::tumSequenceScenario(o_.source.tum_dir) + " (named by " +
                          (std::filesystem::path(o_.source.tum_dir) / "gleanmer.json").string() +
                          ")";
    spdlog::info("exact labels: the geometry of {}", g);
    return g;
  }

  void measureSpeed() {
    if (frames_done_ > 0) {
      speed_["construction_fps"] = frames_done_ / build_s_;
      speed_["construction_s"] = build_s_;
      json st = json::object();
      for (const auto& [name, s] : stage_s_)
        st[name] = 1000.0 * s / frames_done_;
      speed_["stage_ms_per_frame"] = st;
    }
    has_bounds_ = map_->bounds(bounds_);
    if (has_bounds_ && o_.queries > 0) measureQueries();
    report_["speed"] = speed_;
  }

  // The query coordinates and the description of their workload.
  std::vector<gm::Vec3> queryWorkload(json& workload) const {
    const gm::TrajectoryQueryParams qp{o_.query_seed, o_.query_step, o_.query_max_leg,
                                       o_.query_nearest};
    if (!explored_queries_) {
      workload = {{"mode", "box"}};
      return gm::trajectoryQueries(bounds_, o_.queries, qp);
    }
    // Navigation-like: paths between points on observed rays (decision 0024).
    gs::WaypointSampling ws;
    ws.frames = o_.query_waypoint_frames;
    ws.volume_uniform = o_.query_fraction == "volume";
    ws.max_depth = map_->params().max_depth;
    const std::vector<gm::Vec3> waypoints =
        gs::sampleExploredWaypoints(*src_, o_.query_waypoints, o_.query_seed, ws);
    workload = {{"mode", "explored"},
                {"waypoints", waypoints.size()},
                {"waypoint_frames", o_.query_waypoint_frames},
                {"max_leg_m", o_.query_max_leg},
                {"nearest", o_.query_nearest},
                {"nearest_k", o_.query_nearest == 0 ? gm::prmStarNeighbours(waypoints.size())
                                                    : o_.query_nearest},
                {"fraction", o_.query_fraction}};
    return gm::trajectoryQueries(waypoints, o_.queries, qp);
  }

  QueryClasses classifyQueries(const std::vector<gm::Vec3>& qs) const {
    gm::HostRegressor rc(*map_);
    QueryClasses c;
    for (const gm::Vec3& x : qs) {
      const gm::Count before = rc.counters().evaluations;
      const gm::Occupancy occ = rc.query(x);
      const auto e = static_cast<double>(rc.counters().evaluations - before);
      if (e == 0.0) ++c.unexplored;
      if (e > 4.0) ++c.over4;
      if (occ.occupancy < 0.2f) {
        ++c.free_n;
        c.evals_free += e;
      } else if (occ.occupancy > 0.8f) {
        ++c.occupied_n;
        c.evals_occupied += e;
      } else {
        c.evals_uncertain += e;
      }
    }
    return c;
  }

  void measureQueries() {
    const int batch = map_->params().query_batch;
    json workload;
    query_coords_ = queryWorkload(workload);
    const std::vector<gm::Vec3>& qs = query_coords_;
    std::vector<gm::Occupancy> out(qs.size());
    gm::HostRegressor rb(*map_), r1(*map_);
    const Clock::time_point t0 = Clock::now();
    rb.queryAll(qs, batch, out);
    const double tb = seconds(Clock::now() - t0);
    const Clock::time_point t1 = Clock::now();
    r1.queryAll(qs, 1, out);
    const double ts = seconds(Clock::now() - t1);
    const QueryClasses c = classifyQueries(qs);
    const double n = static_cast<double>(qs.size());
    const auto per = [](double sum, std::size_t k) {
      return k > 0 ? sum / static_cast<double>(k) : 0.0;
    };
    const auto share = [n](std::size_t k) { return static_cast<double>(k) / n; };
    const auto perCoordinate = [n](gm::Count k) { return static_cast<double>(k) / n; };
    const std::size_t batches =
        (qs.size() + static_cast<std::size_t>(batch) - 1) / static_cast<std::size_t>(batch);
    speed_["query"] = {
        {"workload", workload},
        {"coordinates", qs.size()},
        {"step_m", o_.query_step},
        {"seed", o_.query_seed},
        {"batch", batch},
        {"cps_batch", n / tb},
        {"cps_single", n / ts},
        {"evaluations_per_coordinate", perCoordinate(rb.counters().evaluations)},
        {"gaussians_fetched_per_coordinate_batch", perCoordinate(rb.counters().gaussians_fetched)},
        {"gaussians_fetched_per_coordinate_single", perCoordinate(r1.counters().gaussians_fetched)},
        {"node_visits_per_coordinate_batch", perCoordinate(rb.rtreeCounters().search_node_visits)},
        {"node_visits_per_coordinate_single", perCoordinate(r1.rtreeCounters().search_node_visits)},
        {"gaussians_fetched_per_batch",
         static_cast<double>(rb.counters().gaussians_fetched) / static_cast<double>(batches)},
        {"evaluations_per_coordinate_by_class",
         {{"free", per(c.evals_free, c.free_n)},
          {"occupied", per(c.evals_occupied, c.occupied_n)},
          {"uncertain", per(c.evals_uncertain, qs.size() - c.free_n - c.occupied_n)}}},
        {"share_over_4_evaluations", share(c.over4)},
        {"unexplored_share", share(c.unexplored)},
        {"free_share", share(c.free_n)},
        {"occupied_share", share(c.occupied_n)}};
  }

  // The OctoMap baselines beside GMMap: the same labelled points for ROC-AUC and the same query
  // coordinates for queries/s (one coordinate at a time: OctoMap has no batch query).
  void measureBaselines() {
    if (octomaps_.empty()) return;
    const gb::OctomapSensorModel sm = octomaps_.front().map->sensorModel();
    const double gmmap_metric = static_cast<double>(ms_.metricBytes());
    const double gmmap_float32 =
        static_cast<double>(arenaBytesIn(ms_, gm::NumberFormat::kFloat32));
    json maps = json::array();
    for (Octomap& b : octomaps_) {
      const gb::OctomapBaseline& m = *b.map;
      const auto mem = static_cast<double>(m.memoryUsageBytes());
      const auto bt = static_cast<double>(m.binaryFileBytes());
      const auto ot = static_cast<double>(m.fullFileBytes());
      json j = {{"resolution_m", m.resolution()},
                {"frames", b.frames},
                {"points_inserted", b.points},
                {"map",
                 {{"nodes", m.nodes()},
                  {"leaf_nodes", m.leafNodes()},
                  {"memory_usage_bytes", m.memoryUsageBytes()},
                  {"bt_bytes", static_cast<std::uint64_t>(bt)},
                  {"ot_bytes", static_cast<std::uint64_t>(ot)}}},
                {"over_gmmap",
                 {{"memory_usage_over_metric", num(mem / gmmap_metric)},
                  {"bt_over_metric", num(bt / gmmap_metric)},
                  {"ot_over_metric", num(ot / gmmap_metric)},
                  {"memory_usage_over_float32_records", num(mem / gmmap_float32)},
                  {"bt_over_float32_records", num(bt / gmmap_float32)}}}};
      json speed = json::object();
      if (b.frames > 0 && b.build_s > 0.0) {
        speed["construction_fps"] = b.frames / b.build_s;
        speed["construction_s"] = b.build_s;
      }
      if (!query_coords_.empty()) {
        std::vector<float> occ(query_coords_.size());
        const Clock::time_point t0 = Clock::now();
        const std::size_t unknown = m.queryAll(query_coords_, occ);
        const double t = seconds(Clock::now() - t0);
        const double n = static_cast<double>(query_coords_.size());
        speed["query"] = {{"coordinates", query_coords_.size()},
                          {"cps_single", n / t},
                          {"unknown_share", static_cast<double>(unknown) / n}};
      }
      j["speed"] = speed;
      if (report_.contains("accuracy")) {
        const auto auc = [&](const gr::LabelSet& labels) {
          std::vector<float> occ(labels.points.size());
          m.queryAll(labels.points, occ);
          return aucJson(gr::scoreAuc(labels, occ));
        };
        j["accuracy"] = {
            {"ray_labels", auc(ray_labels_)},
            {"exact_labels", exact_labels_.points.empty() ? json(nullptr) : auc(exact_labels_)}};
      }
      maps.push_back(j);
    }
    report_["octomap_baseline"] = {
        {"octomap_version", gb::OctomapBaseline::octomapVersion()},
        {"insertion",
         "insertPointCloud of every pixel GMMap keeps (0 < depth <= max_depth), back-projected "
         "with the same intrinsics and pose, from the camera centre, no max range, no "
         "discretisation, lazy_eval off"},
        {"sensor_model",
         {{"prob_hit", sm.prob_hit},
          {"prob_miss", sm.prob_miss},
          {"clamping_min", sm.clamping_min},
          {"clamping_max", sm.clamping_max},
          {"occupancy_threshold", sm.occupancy_threshold}}},
        {"unknown_occupancy", 0.5},
        {"max_nodes", o_.octomap_max_nodes},
        {"maps", maps}};
  }

  void addCounters() {
    if (frames_done_ == 0) return;
    json cj = json::object();
    totals_.forEachGroup(
        [&](const char* name, const auto& group) { cj[name] = countersJson(group); });
    report_["counters"] = cj;
  }

  // Bad output paths are refused before the map is built, not after.
  void checkOutputPaths() const {
    if (!o_.out_dir.empty()) {
      if (const std::string p = of::outputFolderProblem(o_.out_dir); !p.empty())
        throw gm::InputError("--out " + o_.out_dir + ": " + p);
    }
    if (!o_.save_map.empty()) {
      if (const std::string p = of::outputFileProblem(o_.save_map, o_.out_dir); !p.empty())
        throw gm::InputError("--save-map " + o_.save_map + ": " + p);
    }
  }

  void writeOutputs() {
    if (!o_.out_dir.empty()) std::filesystem::create_directories(o_.out_dir);
    if (has_bounds_ && !o_.out_dir.empty()) writeCrossSection();
    if (!o_.save_map.empty()) {
      gm::saveMap(*map_, o_.save_map);
      outputs_["map_file"] = o_.save_map;
    }
    report_["outputs"] = outputs_;
    if (o_.out_dir.empty()) return;
    of::OutputFile::writeFile((std::filesystem::path(o_.out_dir) / "report.json").string(),
                              report_.dump(2) + "\n");
  }

  void writeCrossSection() {
    const gm::Box3& b = bounds_;
    const float z = o_.cross_z ? *o_.cross_z : 0.5f * (b.lo.z + b.hi.z);
    const std::string png = (std::filesystem::path(o_.out_dir) / "cross_section.png").string();
    const float longer = std::max(b.hi.x - b.lo.x, b.hi.y - b.lo.y);
    const float res =
        o_.cross_resolution > 0.0f ? o_.cross_resolution : std::max(0.005f, longer / 800.0f);
    const gr::CrossSection cs =
        gr::renderCrossSection(*map_, b, z, res, map_->params().query_batch);
    gs::writePngRgb8(png, cs.width, cs.height, cs.rgb);
    outputs_["cross_section"] = {{"png", png},
                                 {"z_m", z},
                                 {"resolution_m", cs.resolution_m},
                                 {"width", cs.width},
                                 {"height", cs.height},
                                 {"x_range", {b.lo.x, b.hi.x}},
                                 {"y_range", {b.lo.y, b.hi.y}},
                                 {"pixels_occupied", cs.occupied_pixels},
                                 {"pixels_free", cs.free_pixels},
                                 {"pixels_unexplored", cs.unexplored_pixels}};
  }

  void printTable() const {
    printMap();
    if (report_.contains("accuracy")) printAccuracy(report_["accuracy"]);
    printSpeed();
    if (outputs_.contains("cross_section")) {
      std::printf("  cross-section     %s (z = %.2f m)\n",
                  outputs_["cross_section"]["png"].get<std::string>().c_str(),
                  outputs_["cross_section"]["z_m"].get<double>());
    }
    if (outputs_.contains("map_file")) std::printf("  map file          %s\n", o_.save_map.c_str());
    if (report_.contains("octomap_baseline")) printBaselines(report_["octomap_baseline"]);
  }

  // GMMap and one column per OctoMap resolution.
  void printBaselines(const json& ob) const {
    const json& sm = ob["sensor_model"];
    std::printf(
        "OctoMap baseline  OctoMap %s, default sensor model (hit %.2f, miss %.2f, clamping %.4f "
        "to %.4f, threshold %.2f); unknown space scores 0.5, as GMMap's unexplored prior\n",
        ob["octomap_version"].get<std::string>().c_str(), sm["prob_hit"].get<double>(),
        sm["prob_miss"].get<double>(), sm["clamping_min"].get<double>(),
        sm["clamping_max"].get<double>(), sm["occupancy_threshold"].get<double>());
    const json& maps = ob["maps"];
    const auto row = [&](const char* name, const std::string& gmmap, auto cell) {
      std::printf("  %-22s %18s", name, gmmap.c_str());
      for (const json& m : maps)
        std::printf(" %18s", cell(m).c_str());
      std::printf("\n");
    };
    const auto f = [](const json& v, const char* format) {
      return v.is_number() ? fmt::format(fmt::runtime(format), v.get<double>()) : std::string("-");
    };
    const auto at = [](const json& j, std::initializer_list<const char*> path) {
      const json* p = &j;
      for (const char* k : path) {
        if (!p->is_object() || !p->contains(k)) return json(nullptr);
        p = &(*p)[k];
      }
      return *p;
    };
    std::printf("  %-22s %18s", "", "GMMap");
    for (const json& m : maps)
      std::printf(" %18s", fmt::format("OctoMap {:.3g} m", m["resolution_m"].get<double>()).c_str());
    std::printf("\n");
    const double metric_kb = static_cast<double>(ms_.metricBytes()) / 1024.0;
    row("map KB (metric/memory)", fmt::format("{:.2f}", metric_kb), [&](const json& m) {
      return fmt::format("{:.2f}", m["map"]["memory_usage_bytes"].get<double>() / 1024.0);
    });
    row("file KB (float32/.bt)",
        fmt::format("{:.2f}",
                    static_cast<double>(arenaBytesIn(ms_, gm::NumberFormat::kFloat32)) / 1024.0),
        [&](const json& m) {
          return fmt::format("{:.2f}", m["map"]["bt_bytes"].get<double>() / 1024.0);
        });
    row("file KB (.ot)", "-", [&](const json& m) {
      return fmt::format("{:.2f}", m["map"]["ot_bytes"].get<double>() / 1024.0);
    });
    row("memory / GMMap metric", "1", [&](const json& m) {
      return f(m["over_gmmap"]["memory_usage_over_metric"], "{:.1f}x");
    });
    row(".bt / GMMap metric", "-",
        [&](const json& m) { return f(m["over_gmmap"]["bt_over_metric"], "{:.2f}x"); });
    row(".ot / GMMap metric", "-",
        [&](const json& m) { return f(m["over_gmmap"]["ot_over_metric"], "{:.1f}x"); });
    row("construction fps", f(at(speed_, {"construction_fps"}), "{:.1f}"),
        [&](const json& m) { return f(at(m, {"speed", "construction_fps"}), "{:.1f}"); });
    row("queries/s (single)", f(at(speed_, {"query", "cps_single"}), "{:.0f}"),
        [&](const json& m) { return f(at(m, {"speed", "query", "cps_single"}), "{:.0f}"); });
    row("ROC-AUC ray labels", f(at(report_, {"accuracy", "ray_labels", "auc"}), "{:.4f}"),
        [&](const json& m) { return f(at(m, {"accuracy", "ray_labels", "auc"}), "{:.4f}"); });
    row("ROC-AUC exact labels", f(at(report_, {"accuracy", "exact_labels", "auc"}), "{:.4f}"),
        [&](const json& m) { return f(at(m, {"accuracy", "exact_labels", "auc"}), "{:.4f}"); });
  }

  void printMap() const {
    const gm::MapSize& ms = ms_;
    const gm::GmmapParams& p = map_->params();
    auto kb = [](std::uint64_t b) { return static_cast<double>(b) / 1024.0; };
    std::printf("gleanmer-ref  %s  (%s, %s, %s slope, %s)\n",
                report_["source"].get<std::string>().c_str(), gm::toString(p.free_bases),
                gm::toString(p.number_format), gm::toString(p.slope),
                ("batch " + std::to_string(p.query_batch)).c_str());
    std::printf("  frames            %d (%d skipped)\n", frames_done_, frames_skipped_);
    std::printf(
        "  Gaussians         %llu occupied, %llu free; R-tree %llu entries, %llu nodes, height "
        "%d\n",
        static_cast<unsigned long long>(ms.occupied), static_cast<unsigned long long>(ms.free),
        static_cast<unsigned long long>(ms.rtree_entries),
        static_cast<unsigned long long>(ms.rtree_nodes), ms.rtree_height);
    std::printf(
        "  map size          %.2f KB (88 B/Gaussian + 40 B/entry); records of this map: "
        "%.2f KB float32, %.2f KB float19 (arena %s, high-water %.2f KB)\n",
        kb(ms.metricBytes()), kb(arenaBytesIn(ms, gm::NumberFormat::kFloat32)),
        kb(arenaBytesIn(ms, gm::NumberFormat::kFloat19)), gm::toString(p.number_format),
        kb(ms.arena_high_water));
    std::printf("  records           Gaussian %u B float32 / %u B float19; node %u B / %u B\n",
                gm::gaussianRecordBytes(gm::NumberFormat::kFloat32),
                gm::gaussianRecordBytes(gm::NumberFormat::kFloat19),
                gm::nodeRecordBytes(gm::NumberFormat::kFloat32),
                gm::nodeRecordBytes(gm::NumberFormat::kFloat19));
  }

  void printAccuracy(const json& a) const {
    const auto auc = [](const json& labels) {
      return labels["auc"].is_null() ? std::nan("") : labels["auc"].get<double>();
    };
    std::printf("  ROC-AUC           %.4f ray labels (%zu)", auc(a["ray_labels"]),
                a["ray_labels"]["labels"].get<std::size_t>());
    if (!a["exact_labels"].is_null()) {
      std::printf(", %.4f exact labels (%zu", auc(a["exact_labels"]),
                  a["exact_labels"]["labels"].get<std::size_t>());
      if (!o_.source.tum_dir.empty())
        std::printf("; geometry of %s", a["exact_labels"]["geometry"].get<std::string>().c_str());
      std::printf(")");
    }
    std::printf("\n");
  }

  void printSpeed() const {
    if (speed_.contains("construction_fps")) {
      std::printf("  construction      %.1f fps (", speed_["construction_fps"].get<double>());
      bool first = true;
      for (const auto& [name, v] : speed_["stage_ms_per_frame"].items()) {
        std::printf("%s%s %.3f", first ? "" : ", ", name.c_str(), v.get<double>());
        first = false;
      }
      std::printf(" ms/frame)\n");
    }
    if (!speed_.contains("query")) return;
    const json& q = speed_["query"];
    std::printf(
        "  query             %s workload: %.0f cps batch %d, %.0f cps single; %.2f "
        "evaluations/coordinate, node visits/coordinate %.2f batch %.2f single, %.1f %% "
        "unexplored\n",
        q["workload"]["mode"].get<std::string>().c_str(), q["cps_batch"].get<double>(),
        map_->params().query_batch, q["cps_single"].get<double>(),
        q["evaluations_per_coordinate"].get<double>(),
        q["node_visits_per_coordinate_batch"].get<double>(),
        q["node_visits_per_coordinate_single"].get<double>(),
        100.0 * q["unexplored_share"].get<double>());
  }

  const Options& o_;
  const bool explored_queries_;
  const bool need_source_;
  std::unique_ptr<gs::FrameSource> src_;
  gm::HostByteStorage storage_;
  std::unique_ptr<gm::HostMap> map_;
  gm::MapSize ms_;
  json report_;
  json speed_;
  json outputs_ = json::object();
  // Construction.
  int frames_done_ = 0;
  int frames_skipped_ = 0;
  double build_s_ = 0.0;
  std::map<std::string, double> stage_s_;
  gm::FrameCounters totals_;
  // The map's bounds (queries, cross-section).
  gm::Box3 bounds_;
  bool has_bounds_ = false;
  // What the baselines are scored and timed on: GMMap's labels and query coordinates.
  gr::LabelSet ray_labels_, exact_labels_;
  std::vector<gm::Vec3> query_coords_;
  struct Octomap {
    std::unique_ptr<gb::OctomapBaseline> map;
    double build_s = 0.0;
    std::size_t points = 0;
    int frames = 0;
  };
  std::vector<Octomap> octomaps_;
};

// The --help default of an option that overrides a GMMap parameter: the source's parameters, and
// the value every preset gives it (a scenario file's gmmap overrides may set another).
template <class Field>
std::string presetDefault(Field field) {
  std::set<std::string> values;
  for (const char* preset : {"tum", "soulcity", "gascola"})
    values.insert(field(gm::presetByName(preset)));
  std::string v;
  for (const auto& x : values)
    v += (v.empty() ? "" : "|") + x;
  return "default: the source's parameters, " + v +
         (values.size() == 1 ? " in every preset" : " by preset");
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "gleanmer-ref: the golden GMMap software model. Builds a map from a scenario or a "
      "recorded sequence and reports map size, ROC-AUC, construction fps and query cps on "
      "this host (docs/gmmap.md)."};
  Options o;
  gleanmer::apps::addSourceOptions(app, o.source);
  app.add_option("--free-bases", o.free_bases,
                 "Free Gaussian bases: pixel-rays (GMMap) or occupied-gaussians (Gleanmer) (" +
                     presetDefault([](const gm::GmmapParams& p) {
                       return std::string(gm::toString(p.free_bases));
                     }) +
                     ")")
      ->check(CLI::IsMember({"pixel-rays", "occupied-gaussians"}));
  app.add_option("--free-bases-rays", o.free_bases_rays,
                 "K representative rays per occupied Gaussian (1, 6 or 7) (" +
                     presetDefault([](const gm::GmmapParams& p) {
                       return std::to_string(p.free_bases_rays);
                     }) +
                     ")")
      ->check(CLI::IsMember({1, 6, 7}));
  app.add_option("--slope", o.slope,
                 "SS stage-2 slope: exact, or approximate (value from --slope-lag pixels earlier) "
                 "(" +
                     presetDefault([](const gm::GmmapParams& p) {
                       return std::string(gm::toString(p.slope));
                     }) +
                     ")")
      ->check(CLI::IsMember({"exact", "approximate"}));
  app.add_option("--slope-lag", o.slope_lag,
                 "Pixels (cycles) of the approximate slope's lag (" +
                     presetDefault([](const gm::GmmapParams& p) {
                       return std::to_string(p.slope_lag_pixels);
                     }) +
                     ")")
      ->check(CLI::Range(1, 16));
  app.add_option("--number-format", o.number_format,
                 "Stored Gaussian fields: float32 or float19 (covariance stays float32) (" +
                     presetDefault([](const gm::GmmapParams& p) {
                       return std::string(gm::toString(p.number_format));
                     }) +
                     ")")
      ->check(CLI::IsMember({"float32", "float19"}));
  app.add_option(
         "--query-batch", o.query_batch,
         "Coordinates per batch query (1 = one at a time) (" +
             presetDefault([](const gm::GmmapParams& p) { return std::to_string(p.query_batch); }) +
             ")")
      ->check(CLI::Range(1, 1024));
  app.add_option("--capacity-kb", o.capacity_kb,
                 "Map storage capacity in KiB (the chip's global buffer: 512)")
      ->check(CLI::Range(1u, 4u * 1024u * 1024u - 1u))
      ->capture_default_str();
  app.add_option("--out", o.out_dir,
                 "Output folder: report.json and cross_section.png (default: none, no files)");
  app.add_option("--save-map", o.save_map, "Write the map to this file (default: none)");
  app.add_option("--load-map", o.load_map,
                 "Load a map file instead of building one (the source is then used for the "
                 "accuracy labels only) (default: none, the map is built)");
  app.add_option("--cross-section-z", o.cross_z,
                 "Height (world z, metres) of the cross-section PNG (default: middle of the map)");
  app.add_option("--cross-section-resolution", o.cross_resolution,
                 "Metres per cross-section pixel (default: the map's longer side / 800)")
      ->check(CLI::Range(0.005, 10.0));
  app.add_option("--queries", o.queries,
                 "Trajectory query coordinates for the throughput measurement (0 = none; at "
                 "most 10000000, 12 bytes each)")
      ->check(CLI::Range(std::size_t{0}, gm::kMaxQueryCoordinates))
      ->capture_default_str();
  app.add_option("--query-seed", o.query_seed, "Seed of the trajectory query workload")
      ->capture_default_str();
  app.add_option("--query-mode", o.query_mode,
                 "Query paths: explored (between waypoints on observed rays of the source, "
                 "navigation-like) or box (between uniform points of the map's bounding box)")
      ->check(CLI::IsMember({"explored", "box"}))
      ->capture_default_str();
  app.add_option("--query-waypoints", o.query_waypoints,
                 "Explored mode: waypoint candidates sampled on observed rays")
      ->check(CLI::Range(std::size_t{1}, std::size_t{1000000}))
      ->capture_default_str();
  app.add_option("--query-waypoint-frames", o.query_waypoint_frames,
                 "Explored mode: frames the waypoints are drawn from")
      ->check(CLI::Range(1, 100000))
      ->capture_default_str();
  app.add_option(
         "--query-max-leg", o.query_max_leg,
         "Explored mode: prefer next waypoints within this distance (m; 0 = off: --query-nearest)")
      ->check(CLI::Range(0.0, 1e6))
      ->capture_default_str();
  app.add_option("--query-fraction", o.query_fraction,
                 "Explored mode: where waypoints lie along their rays: volume (uniform in the "
                 "observed view cone) or distance (uniform along the ray, crowded at the camera)")
      ->check(CLI::IsMember({"volume", "distance"}))
      ->capture_default_str();
  app.add_option("--query-nearest", o.query_nearest,
                 "Explored mode without --query-max-leg: the next waypoint is one of the K nearest "
                 "candidates (a roadmap's edges; 0 = PRM*'s k = ceil(e 4/3 ln n); K >= "
                 "--query-waypoints - 1: any candidate)")
      ->check(CLI::Range(0u, 4294967295u))
      ->capture_default_str();
  app.add_option("--query-step", o.query_step, "Spacing of successive query coordinates (m)")
      ->check(CLI::Range(0.001, 100.0))
      ->capture_default_str();
  app.add_option("--auc-frames", o.accuracy.frames, "Evaluation frames for ROC-AUC, evenly spaced")
      ->check(CLI::Range(1, 100000))
      ->capture_default_str();
  app.add_option("--auc-stride", o.accuracy.pixel_stride, "Pixel stride of the labelled rays")
      ->check(CLI::Range(1, 1024))
      ->capture_default_str();
  app.add_flag("--no-accuracy", o.no_accuracy, "Skip the ROC-AUC evaluation");
  app.add_flag("--json", o.json_stdout, "Print the JSON report instead of the table");
  app.add_flag("--skip-bad-frames", o.skip_bad_frames,
               "Warn and skip frames that are bad input (empty, bad pose) instead of failing");
  std::string baseline_name;
  CLI::Option* baseline =
      app.add_option("--baseline", baseline_name,
                     "Also build a comparison map from the same frames and poses and report it "
                     "beside GMMap (table and --json): octomap (OctoMap's occupancy octree, its "
                     "default sensor model; scored on the same labels and query coordinates, unknown "
                     "space as 0.5; default: none)")
          ->check(CLI::IsMember({"octomap"}))
          ->excludes(app.get_option("--load-map"));
  std::string resolutions = "0.05";
  app.add_option("--resolution", resolutions,
                 fmt::format("With --baseline octomap: voxel edges in metres, comma-separated, one "
                             "octree each (e.g. 0.05,0.10; {} to {} m)",
                             gb::kMinOctomapResolution, gb::kMaxOctomapResolution))
      ->needs(baseline)
      ->capture_default_str();
  app.add_option("--octomap-max-nodes", o.octomap_max_nodes,
                 "With --baseline octomap: stop with an error (exit 3) when an octree holds more "
                 "nodes than this (about 28 B of memoryUsage each)")
      ->check(CLI::Range(std::size_t{1}, std::size_t{1} << 40))
      ->needs(baseline)
      ->capture_default_str();
  app.add_option("--log-level", o.log_level, "trace|debug|info|warn|error|off")
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error", "off"}))
      ->capture_default_str();
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return gleanmer::apps::exitForParseError(app, e);
  }
  for (const char* name : {"--out", "--save-map"}) {
    const CLI::Option* opt = app.get_option(name);
    if (opt->count() > 0 && opt->as<std::string>().empty()) {
      std::fprintf(stderr, "gleanmer-ref: error: %s: the path is empty\n", name);
      return kExitError;
    }
  }
  o.octomap = baseline_name == "octomap";
  if (o.octomap) {
    try {
      o.octomap_resolutions = parseResolutions(resolutions);
    } catch (const gm::InputError& e) {
      std::fprintf(stderr, "gleanmer-ref: error: %s\n", e.what());
      return kExitError;
    }
  }
  // Log lines go to stderr: stdout carries the table or, with --json, the JSON document alone.
  spdlog::set_default_logger(spdlog::stderr_color_mt("gleanmer-ref"));
  spdlog::set_level(spdlog::level::from_str(o.log_level));
  spdlog::set_pattern("gleanmer-ref: %l: %v");
  if (o.json_stdout && o.log_level == "info") spdlog::set_level(spdlog::level::warn);
  try {
    return RefRun(o).run();
  } catch (const gm::BufferFullError& e) {
    std::fprintf(stderr, "gleanmer-ref: error: %s\n", e.what());
    return kExitBufferFull;
  } catch (const gb::NodeBudgetError& e) {
    std::fprintf(stderr, "gleanmer-ref: error: %s\n", e.what());
    return kExitBufferFull;
  } catch (const gm::InputError& e) {
    std::fprintf(stderr, "gleanmer-ref: error: %s\n", e.what());
    return kExitError;
  } catch (const gm::MapFileError& e) {
    std::fprintf(stderr, "gleanmer-ref: error: %s\n", e.what());
    return kExitError;
  } catch (const gs::InputError& e) {
    std::fprintf(stderr, "gleanmer-ref: error: %s\n", e.what());
    return kExitError;
  } catch (const of::OutputFileError& e) {
    std::fprintf(stderr, "gleanmer-ref: error: %s\n", e.what());
    return kExitError;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "gleanmer-ref: internal error: %s\n", e.what());
    return 4;
  }
}
