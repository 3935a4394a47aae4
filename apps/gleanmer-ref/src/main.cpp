// gleanmer-ref: the golden GMMap model on its own (the paper's "Software" column). Builds a map
// from a scenario or a recorded sequence, then reports map size, accuracy (ROC-AUC), construction
// fps and query cps on this host, writes an occupancy cross-section PNG and optionally the map.
// docs/gmmap.md describes every option and output.

#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "accuracy.h"
#include "cross_section.h"
#include "gleanmer/apps/source_options_cli.h"
#include "gleanmer/gmmap/host.h"
#include "gleanmer/gmmap/map_file.h"
#include "gleanmer/gmmap/query_workload.h"
#include "gleanmer/scenarios/explored_waypoints.h"
#include "gleanmer/scenarios/frame_source.h"
#include "gleanmer/scenarios/input_error.h"
#include "gleanmer/scenarios/png_io.h"
#include "gleanmer/scenarios/source_options.h"

namespace gm = gleanmer::gmmap;
namespace gs = gleanmer::scenarios;
namespace gr = gleanmer::ref;
using json = nlohmann::ordered_json;
using Clock = std::chrono::steady_clock;

namespace {

constexpr int kExitError = 1;       // bad input, file or option value
constexpr int kExitBufferFull = 3;  // the map does not fit --capacity-kb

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
};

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
  if (!o.free_bases.empty()) p.free_bases = gm::freeBasesMethodFromString(o.free_bases);
  if (o.free_bases_rays > 0) p.free_bases_rays = o.free_bases_rays;
  if (!o.slope.empty()) p.slope = gm::slopeModeFromString(o.slope);
  if (o.slope_lag > 0) p.slope_lag_pixels = o.slope_lag;
  if (!o.number_format.empty()) p.number_format = gm::numberFormatFromString(o.number_format);
  if (o.query_batch > 0) p.query_batch = o.query_batch;
  gm::validateParams(p);
}

int run(const Options& o) {
  std::unique_ptr<gs::FrameSource> src;
  const bool explored_queries = o.query_mode == "explored" && o.queries > 0;
  const bool need_source = o.load_map.empty() || !o.no_accuracy || explored_queries;
  if (need_source) src = gs::openSource(o.source);

  gm::HostByteStorage storage(o.capacity_kb * 1024u);
  std::unique_ptr<gm::HostMap> map;
  json report;
  report["tool"] = "gleanmer-ref";
  report["source"] = need_source ? gs::describeSource(o.source) : std::string("(none)");

  // --- Construction (or load) ---
  int frames_done = 0, frames_skipped = 0;
  double build_s = 0.0;
  std::map<std::string, double> stage_s;
  gm::FrameCounters totals;
  if (!o.load_map.empty()) {
    map = gm::loadMap(o.load_map, storage);
    spdlog::info("loaded {} ({} occupied, {} free Gaussians)", o.load_map, map->occupiedCount(),
                 map->freeCount());
    report["loaded_map"] = o.load_map;
  } else {
    gm::GmmapParams p = src->params();
    applyOptions(o, p);
    map = std::make_unique<gm::HostMap>(storage, src->intrinsics(), p);
    gm::HostMapBuilder builder(*map);
    Clock::time_point stage_start;
    gm::ConstructionStage current = gm::ConstructionStage::kDone;
    builder.setStageHook([&](gm::ConstructionStage s) {
      const Clock::time_point now = Clock::now();
      if (current != gm::ConstructionStage::kDone)
        stage_s[gm::toString(current)] += seconds(now - stage_start);
      current = s;
      stage_start = now;
    });
    const int n = src->frameCount();
    spdlog::info("building {} frames of {} (free bases {}{}, {} slope, {})", n,
                 report["source"].get<std::string>(), gm::toString(p.free_bases),
                 p.free_bases == gm::FreeBasesMethod::kOccupiedGaussians
                     ? " K=" + std::to_string(p.free_bases_rays)
                     : "",
                 gm::toString(p.slope), gm::toString(p.number_format));
    for (int i = 0; i < n; ++i) {
      const gs::Frame f = src->frame(i);  // rendering / loading is not timed
      const Clock::time_point t0 = Clock::now();
      try {
        builder.integrate(f.depth, f.pose);
      } catch (const gm::InputError& e) {
        current = gm::ConstructionStage::kDone;
        if (!o.skip_bad_frames)
          throw gm::InputError("frame " + std::to_string(i) + ": " + e.what());
        spdlog::warn("frame {} skipped: {}", i, e.what());
        ++frames_skipped;
        continue;
      } catch (const gm::BufferFullError& e) {
        throw gm::BufferFullError("frame " + std::to_string(i) + ": " + e.what(),
                                  e.requestedBytes(), e.capacityBytes());
      }
      build_s += seconds(Clock::now() - t0);
      ++frames_done;
      if ((i + 1) % 100 == 0)
        spdlog::debug("frame {}/{}: {} occupied, {} free", i + 1, n, map->occupiedCount(),
                      map->freeCount());
    }
    totals = builder.totals();
  }

  // --- Map size ---
  const gm::MapSize ms = map->size();
  const gm::GmmapParams& p = map->params();
  report["frames"] = frames_done;
  report["frames_skipped"] = frames_skipped;
  report["camera"] = {{"width", map->intrinsics().width}, {"height", map->intrinsics().height},
                      {"fx", map->intrinsics().fx},       {"fy", map->intrinsics().fy},
                      {"cx", map->intrinsics().cx},       {"cy", map->intrinsics().cy}};
  report["params"] = paramsJson(p);
  report["map"] = {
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
        {"capacity_bytes", storage.capacity()}}},
      {"records",
       {{"float32", recordsJson(gm::NumberFormat::kFloat32)},
        {"float19", recordsJson(gm::NumberFormat::kFloat19)},
        {"float19_gaussian_reduction",
         1.0 - static_cast<double>(gm::gaussianRecordBytes(gm::NumberFormat::kFloat19)) /
                   gm::gaussianRecordBytes(gm::NumberFormat::kFloat32)}}},
      {"live_record_bytes",
       {{"float32", arenaBytesIn(ms, gm::NumberFormat::kFloat32)},
        {"float19", arenaBytesIn(ms, gm::NumberFormat::kFloat19)}}}};
  // Box overlap: the summed volume of the stored boxes of each kind over the volume of the map's
  // bounds, i.e. how many Gaussians a point drawn uniformly in the bounds lies in on average (the
  // evaluations a query there makes). Inspection only (peek, not counted).
  {
    gm::Box3 b;
    if (map->bounds(b)) {
      const auto vol = [](const gm::Box3& x) {
        return static_cast<double>(x.hi.x - x.lo.x) * static_cast<double>(x.hi.y - x.lo.y) *
               static_cast<double>(x.hi.z - x.lo.z);
      };
      double v_occ = 0.0, v_free = 0.0;
      map->forEachGaussian([&](gm::Handle, const gm::Box3& box, const gm::Gaussian& g) {
        (g.is_free ? v_free : v_occ) += vol(box);
      });
      const double vb = vol(b);
      report["map"]["box_overlap"] = {{"bounds_m3", vb},
                                      {"occupied_box_m3", v_occ},
                                      {"free_box_m3", v_free},
                                      {"occupied_per_point", vb > 0.0 ? v_occ / vb : 0.0},
                                      {"free_per_point", vb > 0.0 ? v_free / vb : 0.0}};
    }
  }

  // --- Accuracy ---
  if (!o.no_accuracy && src) {
    const std::vector<int> ev = gr::evaluationFrames(src->frameCount(), o.accuracy.frames);
    const gr::LabelSet ray = gr::rayLabels(*src, ev, o.accuracy);
    const gr::AucResult ra = gr::evaluateAuc(*map, ray, p.query_batch);
    json acc = {
        {"frames", ev},
        {"pixel_stride", o.accuracy.pixel_stride},
        {"spacing_m", o.accuracy.spacing_m},
        {"ray_labels", {{"auc", num(ra.auc)}, {"labels", ra.labels}, {"occupied", ra.positives}}}};
    const gr::LabelSet exact = gr::exactLabels(*src, ev, o.accuracy);
    if (!exact.points.empty()) {
      const gr::AucResult ea = gr::evaluateAuc(*map, exact, p.query_batch);
      acc["exact_labels"] = {
          {"auc", num(ea.auc)}, {"labels", ea.labels}, {"occupied", ea.positives}};
    } else {
      acc["exact_labels"] = nullptr;
    }
    report["accuracy"] = acc;
  }

  // --- Speed ---
  json speed;
  if (frames_done > 0) {
    speed["construction_fps"] = frames_done / build_s;
    speed["construction_s"] = build_s;
    json st = json::object();
    for (const auto& [name, s] : stage_s)
      st[name] = 1000.0 * s / frames_done;
    speed["stage_ms_per_frame"] = st;
  }
  gm::Box3 bounds;
  const bool has_bounds = map->bounds(bounds);
  if (has_bounds && o.queries > 0) {
    const gm::TrajectoryQueryParams qp{o.query_seed, o.query_step, o.query_max_leg,
                                       o.query_nearest};
    std::vector<gm::Vec3> qs;
    json workload;
    if (explored_queries) {
      // Navigation-like: paths between points on observed rays (decision 0106).
      gs::WaypointSampling ws;
      ws.frames = o.query_waypoint_frames;
      ws.volume_uniform = o.query_fraction == "volume";
      ws.max_depth = p.max_depth;
      const std::vector<gm::Vec3> waypoints =
          gs::sampleExploredWaypoints(*src, o.query_waypoints, o.query_seed, ws);
      qs = gm::trajectoryQueries(waypoints, o.queries, qp);
      workload = {{"mode", "explored"},
                  {"waypoints", waypoints.size()},
                  {"waypoint_frames", o.query_waypoint_frames},
                  {"max_leg_m", o.query_max_leg},
                  {"nearest", o.query_nearest},
                  {"nearest_k", o.query_nearest == 0 ? gm::prmStarNeighbours(waypoints.size())
                                                     : o.query_nearest},
                  {"fraction", o.query_fraction}};
    } else {
      qs = gm::trajectoryQueries(bounds, o.queries, qp);
      workload = {{"mode", "box"}};
    }
    std::vector<gm::Occupancy> out(qs.size());
    gm::HostRegressor rb(*map), r1(*map);
    const Clock::time_point t0 = Clock::now();
    rb.queryAll(qs, p.query_batch, out);
    const double tb = seconds(Clock::now() - t0);
    const Clock::time_point t1 = Clock::now();
    r1.queryAll(qs, 1, out);
    const double ts = seconds(Clock::now() - t1);
    // Untimed: which coordinates no Gaussian covers (the unexplored prior alone), and the
    // planner's classes (occupancy < 0.2 free, > 0.8 occupied; spec section 7).
    // Evaluations per coordinate by the planner's class (free < 0.2 <= uncertain <= 0.8 <
    // occupied), and how many coordinates see more than 4 Gaussians: where the work is.
    gm::HostRegressor rc(*map);
    std::size_t unexplored = 0, free_n = 0, occupied_n = 0, over4 = 0;
    double evals_free = 0.0, evals_occupied = 0.0, evals_uncertain = 0.0;
    for (const gm::Vec3& x : qs) {
      const gm::Count before = rc.counters().evaluations;
      const gm::Occupancy occ = rc.query(x);
      const auto e = static_cast<double>(rc.counters().evaluations - before);
      if (e == 0.0) ++unexplored;
      if (e > 4.0) ++over4;
      if (occ.occupancy < 0.2f) {
        ++free_n;
        evals_free += e;
      } else if (occ.occupancy > 0.8f) {
        ++occupied_n;
        evals_occupied += e;
      } else {
        evals_uncertain += e;
      }
    }
    const double n = static_cast<double>(qs.size());
    const auto per = [](double sum, std::size_t k) {
      return k > 0 ? sum / static_cast<double>(k) : 0.0;
    };
    const std::size_t batches = (qs.size() + static_cast<std::size_t>(p.query_batch) - 1) /
                                static_cast<std::size_t>(p.query_batch);
    speed["query"] = {
        {"workload", workload},
        {"coordinates", qs.size()},
        {"step_m", o.query_step},
        {"seed", o.query_seed},
        {"batch", p.query_batch},
        {"cps_batch", n / tb},
        {"cps_single", n / ts},
        {"evaluations_per_coordinate", static_cast<double>(rb.counters().evaluations) / n},
        {"gaussians_fetched_per_coordinate_batch",
         static_cast<double>(rb.counters().gaussians_fetched) / n},
        {"gaussians_fetched_per_coordinate_single",
         static_cast<double>(r1.counters().gaussians_fetched) / n},
        {"node_visits_per_coordinate_batch",
         static_cast<double>(rb.rtreeCounters().search_node_visits) / n},
        {"node_visits_per_coordinate_single",
         static_cast<double>(r1.rtreeCounters().search_node_visits) / n},
        {"gaussians_fetched_per_batch",
         static_cast<double>(rb.counters().gaussians_fetched) / static_cast<double>(batches)},
        {"evaluations_per_coordinate_by_class",
         {{"free", per(evals_free, free_n)},
          {"occupied", per(evals_occupied, occupied_n)},
          {"uncertain", per(evals_uncertain, qs.size() - free_n - occupied_n)}}},
        {"share_over_4_evaluations", static_cast<double>(over4) / n},
        {"unexplored_share", static_cast<double>(unexplored) / n},
        {"free_share", static_cast<double>(free_n) / n},
        {"occupied_share", static_cast<double>(occupied_n) / n}};
  }
  report["speed"] = speed;

  // --- Counters ---
  if (frames_done > 0) {
    json cj = json::object();
    totals.forEachGroup(
        [&](const char* name, const auto& group) { cj[name] = countersJson(group); });
    report["counters"] = cj;
  }

  // --- Outputs ---
  json outputs = json::object();
  if (!o.out_dir.empty()) std::filesystem::create_directories(o.out_dir);
  if (has_bounds && !o.out_dir.empty()) {
    const float z = o.cross_z ? *o.cross_z : 0.5f * (bounds.lo.z + bounds.hi.z);
    const std::string png = (std::filesystem::path(o.out_dir) / "cross_section.png").string();
    const float longer = std::max(bounds.hi.x - bounds.lo.x, bounds.hi.y - bounds.lo.y);
    const float res =
        o.cross_resolution > 0.0f ? o.cross_resolution : std::max(0.005f, longer / 800.0f);
    const gr::CrossSection cs = gr::renderCrossSection(*map, bounds, z, res, p.query_batch);
    gs::writePngRgb8(png, cs.width, cs.height, cs.rgb);
    outputs["cross_section"] = {{"png", png},
                                {"z_m", z},
                                {"resolution_m", cs.resolution_m},
                                {"width", cs.width},
                                {"height", cs.height},
                                {"x_range", {bounds.lo.x, bounds.hi.x}},
                                {"y_range", {bounds.lo.y, bounds.hi.y}},
                                {"pixels_occupied", cs.occupied_pixels},
                                {"pixels_free", cs.free_pixels},
                                {"pixels_unexplored", cs.unexplored_pixels}};
  }
  if (!o.save_map.empty()) {
    gm::saveMap(*map, o.save_map);
    outputs["map_file"] = o.save_map;
  }
  report["outputs"] = outputs;
  if (!o.out_dir.empty()) {
    const std::string path = (std::filesystem::path(o.out_dir) / "report.json").string();
    std::ofstream f(path);
    f << report.dump(2) << "\n";
    if (!f) throw gm::InputError(path + ": cannot write the report");
  }

  // --- Print ---
  if (o.json_stdout) {
    std::cout << report.dump(2) << "\n";
    return 0;
  }
  auto kb = [](std::uint64_t b) { return static_cast<double>(b) / 1024.0; };
  std::printf("gleanmer-ref  %s  (%s, %s, %s slope, %s)\n",
              report["source"].get<std::string>().c_str(), gm::toString(p.free_bases),
              gm::toString(p.number_format), gm::toString(p.slope),
              ("batch " + std::to_string(p.query_batch)).c_str());
  std::printf("  frames            %d (%d skipped)\n", frames_done, frames_skipped);
  std::printf(
      "  Gaussians         %llu occupied, %llu free; R-tree %llu entries, %llu nodes, height %d\n",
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
  if (report.contains("accuracy")) {
    const json& a = report["accuracy"];
    std::printf(
        "  ROC-AUC           %.4f ray labels (%zu)",
        a["ray_labels"]["auc"].is_null() ? std::nan("") : a["ray_labels"]["auc"].get<double>(),
        a["ray_labels"]["labels"].get<std::size_t>());
    if (!a["exact_labels"].is_null()) {
      std::printf(", %.4f exact labels (%zu)",
                  a["exact_labels"]["auc"].is_null() ? std::nan("")
                                                     : a["exact_labels"]["auc"].get<double>(),
                  a["exact_labels"]["labels"].get<std::size_t>());
    }
    std::printf("\n");
  }
  if (speed.contains("construction_fps")) {
    std::printf("  construction      %.1f fps (", speed["construction_fps"].get<double>());
    bool first = true;
    for (const auto& [name, v] : speed["stage_ms_per_frame"].items()) {
      std::printf("%s%s %.3f", first ? "" : ", ", name.c_str(), v.get<double>());
      first = false;
    }
    std::printf(" ms/frame)\n");
  }
  if (speed.contains("query")) {
    const json& q = speed["query"];
    std::printf(
        "  query             %s workload: %.0f cps batch %d, %.0f cps single; %.2f "
        "evaluations/coordinate, node visits/coordinate %.2f batch %.2f single, %.1f %% "
        "unexplored\n",
        q["workload"]["mode"].get<std::string>().c_str(), q["cps_batch"].get<double>(),
        p.query_batch, q["cps_single"].get<double>(), q["evaluations_per_coordinate"].get<double>(),
        q["node_visits_per_coordinate_batch"].get<double>(),
        q["node_visits_per_coordinate_single"].get<double>(),
        100.0 * q["unexplored_share"].get<double>());
  }
  if (outputs.contains("cross_section")) {
    std::printf("  cross-section     %s (z = %.2f m)\n",
                outputs["cross_section"]["png"].get<std::string>().c_str(),
                outputs["cross_section"]["z_m"].get<double>());
  }
  if (outputs.contains("map_file")) std::printf("  map file          %s\n", o.save_map.c_str());
  return 0;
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
                 "Free Gaussian bases: pixel-rays (GMMap) or occupied-gaussians (Gleanmer)")
      ->check(CLI::IsMember({"pixel-rays", "occupied-gaussians"}));
  app.add_option("--free-bases-rays", o.free_bases_rays,
                 "K representative rays per occupied Gaussian (1, 6 or 7)")
      ->check(CLI::IsMember({1, 6, 7}));
  app.add_option("--slope", o.slope,
                 "SS stage-2 slope: exact, or approximate (value from --slope-lag pixels earlier)")
      ->check(CLI::IsMember({"exact", "approximate"}));
  app.add_option("--slope-lag", o.slope_lag,
                 "Pixels (cycles) of the approximate slope's lag (default 4)")
      ->check(CLI::Range(1, 16));
  app.add_option("--number-format", o.number_format,
                 "Stored Gaussian fields: float32 or float19 (covariance stays float32)")
      ->check(CLI::IsMember({"float32", "float19"}));
  app.add_option("--query-batch", o.query_batch,
                 "Coordinates per batch query (1 = one at a time; default 16)")
      ->check(CLI::Range(1, 1024));
  app.add_option("--capacity-kb", o.capacity_kb,
                 "Map storage capacity in KiB (the chip's global buffer: 512)")
      ->check(CLI::Range(1u, 4u * 1024u * 1024u - 1u))
      ->capture_default_str();
  app.add_option("--out", o.out_dir, "Output folder: report.json and cross_section.png");
  app.add_option("--save-map", o.save_map, "Write the map to this file");
  app.add_option("--load-map", o.load_map,
                 "Load a map file instead of building one (the source is then used for the "
                 "accuracy labels only)");
  app.add_option("--cross-section-z", o.cross_z,
                 "Height (world z, metres) of the cross-section PNG (default: middle of the map)");
  app.add_option("--cross-section-resolution", o.cross_resolution,
                 "Metres per cross-section pixel (default: the map's longer side / 800)")
      ->check(CLI::Range(0.005, 10.0));
  app.add_option("--queries", o.queries,
                 "Trajectory query coordinates for the throughput measurement (0 = none)")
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
  app.add_option("--log-level", o.log_level, "trace|debug|info|warn|error|off")
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error", "off"}))
      ->capture_default_str();
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  spdlog::set_level(spdlog::level::from_str(o.log_level));
  spdlog::set_pattern("gleanmer-ref: %l: %v");
  if (o.json_stdout && o.log_level == "info") spdlog::set_level(spdlog::level::warn);
  try {
    return run(o);
  } catch (const gm::BufferFullError& e) {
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
  } catch (const std::exception& e) {
    std::fprintf(stderr, "gleanmer-ref: internal error: %s\n", e.what());
    return 4;
  }
}
