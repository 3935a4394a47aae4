// writeRunReport: the run summary and each phase's activity through the power library (energy
// tables at each phase's corner, calibration, area model) into power::RunReport, plus the map's
// accuracy and cross-section from the golden regressor over the accelerator's map
// (docs/power.md "Reports from gleanmer-vp run").
#include "gleanmer/platform/run_report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "gleanmer/accel/accelerator.h"
#include "gleanmer/cache/cached_map.h"
#include "gleanmer/gmmap/roc_auc.h"
#include "gleanmer/platform/power_architecture.h"
#include "gleanmer/platform/soc.h"
#include "gleanmer/power/area_model.h"
#include "gleanmer/power/calibration.h"
#include "gleanmer/power/datapath.h"
#include "gleanmer/power/energy_model.h"
#include "gleanmer/power/energy_table.h"
#include "gleanmer/power/report_writer.h"
#include "gleanmer/power/vocabulary.h"
#include "gleanmer/report/svg.h"
#include "gleanmer/scenarios/ray_labels.h"
#include "gleanmer/scenarios/source_options.h"

namespace gleanmer::platform {

namespace {

// A phase took part in the run if it has simulated time.
bool hasPhase(const power::Activity& a) {
  return a.elapsedCycles() > 0;
}

power::PhaseReport phaseReport(const power::Activity& activity, const power::Architecture& arch,
                               const power::Calibration& calibration, const std::string& scenario,
                               power::RunReport& report) {
  const std::string corner = activity.domain();
  const power::EnergyTable table = power::loadEnergyTable(power::defaultCornerFile(corner), arch);
  const power::EnergyBreakdown e =
      power::evaluateEnergy(activity, table, calibration.factor(corner));
  power::addTableVersions(report, table);
  return power::makePhaseReport(e, power::calibrationStatus(calibration.find(corner), scenario),
                                power::defaultCalibrationFile().filename().string());
}

}  // namespace

std::string scenarioName(const RunSummary& summary) {
  const std::string prefix = "scenario ";
  if (summary.source.rfind(prefix, 0) != 0) return "";
  const std::string name = summary.source.substr(prefix.size());
  const std::filesystem::path p(name);
  return p.extension() == ".json" ? p.stem().string() : name;
}

power::RunReport makeRunReport(const RunSummary& s, const PhaseActivities& acts,
                               const Config& config) {
  power::RunReport r;
  r.tool = "gleanmer-vp";
  r.tool_version = power::projectVersion();
  r.scenario = scenarioName(s);
  const AccelSummary& a = s.accel;

  // Throughput in simulated time, as the accelerator measured it.
  r.throughput.frames = a.frames_done;
  r.throughput.queries = a.query_coordinates;
  if (a.construction_fps > 0) r.throughput.fps = a.construction_fps;
  if (a.query_cps > 0) r.throughput.cps = a.query_cps;
  r.frame_clock_hz = a.construction_hz > 0 ? a.construction_hz : s.construction_hz;
  for (const FrameSummary& f : s.frames)
    if (f.error == 0) r.frame_cycles.push_back(f.cycles);

  // Power per phase, each at its own corner.
  const power::Architecture arch = architectureOf(SocConfig::fromConfig(config));
  const power::Calibration calibration = power::Calibration::load(power::defaultCalibrationFile());
  if (hasPhase(acts.construction)) {
    r.construction = phaseReport(acts.construction, arch, calibration, r.scenario, r);
  }
  if (hasPhase(acts.query)) r.query = phaseReport(acts.query, arch, calibration, r.scenario, r);
  {
    // The calibration is part of the numbers: name its file's content like the tables'.
    std::ifstream in(power::defaultCalibrationFile(), std::ios::binary);
    std::ostringstream bytes;
    bytes << in.rdbuf();
    r.versions["power.calibration.json"] = power::table_json::fnv1aHex(bytes.str());
  }

  // Gaussian cache per phase; per phase the accelerator's memory port: busy = cycles the
  // Gaussian management engine's accesses to the global buffer took (its AXI traffic), beats
  // and bursts from the activity; "soc": the SoC bus's two channels over the whole run.
  for (const power::Activity* act : {&acts.construction, &acts.query}) {
    if (!hasPhase(*act)) continue;
    r.caches.push_back(power::cacheReportFromActivity(*act));
    power::BusReport b;
    b.phase = act->domain();
    b.cycles = act->elapsedCycles();
    b.busy_cycles =
        act == &acts.construction ? a.gm_memory_cycles_construction : a.gm_memory_cycles_query;
    b.beats = act->count(power::vocab::kInterconnectReadBeat) +
              act->count(power::vocab::kInterconnectWriteBeat);
    b.bursts = act->count(power::vocab::kInterconnectBurst);
    r.buses.push_back(b);
  }
  power::BusReport soc_bus;
  soc_bus.phase = "soc";
  soc_bus.busy_cycles = s.bus_read_busy_cycles + s.bus_write_busy_cycles;
  soc_bus.cycles = 2 * s.soc_cycles;  // read and write channels
  soc_bus.bursts = s.bus_transactions;
  r.buses.push_back(soc_bus);

  for (const EngineSummary& e : a.engines) {
    r.utilisation.push_back({e.name, e.phase, e.busy_cycles, e.stall_in_cycles, e.stall_out_cycles,
                             e.idle_cycles, e.utilisation});
  }

  if (a.occupied + a.free > 0 || a.map_high_water_bytes > 0) {
    r.map = power::MapReport{a.map_high_water_bytes, a.occupied, a.free, a.rtree_entries};
  }

  r.area = power::makeAreaReport(
      power::AreaModel::load(power::defaultTablesDir() / "area.json").evaluate(arch));

  r.host.wall_seconds = s.host_seconds;
  if (s.host_seconds > 0) {
    r.host.simulated_cycles_per_second = static_cast<double>(s.soc_cycles) / s.host_seconds;
  }

  r.versions["gleanmer-vp"] = power::projectVersion();
  r.versions["firmware"] = std::filesystem::path(s.firmware).filename().string();
  r.versions["accelerator"] = a.options;
  r.config = nlohmann::ordered_json(config.toJson());
  // The paper's figures are for a whole sequence: the report says when the run covered less.
  if (power::paperFigures(r.scenario)) {
    r.throughput.sequence_frames = static_cast<power::Count>(std::max(s.frames_in_sequence, 0));
  }
  power::addPaperRows(r);

  r.notes.push_back("source: " + (s.source.empty() ? std::string("--elf only") : s.source) + "; " +
                    std::to_string(s.frames_sent) + " frames sent, " +
                    std::to_string(a.frames_done) + " done");
  r.notes.push_back(
      "fps = frames / (sum of FRAME_CYCLES / construction clock), cps = coordinates / (START_QUERY "
      "..DONE cycles / query clock), both in simulated time; power = phase energy / phase "
      "simulated time (the accelerator's elapsed cycles of the phase)");
  if (!r.query) r.notes.push_back("no query phase: query power and cps are absent");
  if (s.exit_code != 0) {
    r.notes.push_back("the run ended with exit code " + std::to_string(s.exit_code) + " (" +
                      s.stop_reason + "): the figures cover what ran");
  }
  return r;
}

MapInspection inspectMap(Soc& soc, const RunSummary& summary, const MapInspectionOptions& o) {
  MapInspection out;
  accel::GaussianManagementEngine& gm = soc.accelerator().gm();
  if (!gm.hasMap()) return out;
  cache::CachedMap& map = gm.map();
  cache::CachedStorage& storage = gm.storage();
  // Backdoor reads: the cache's state and counters stay as the run left them.
  const bool was_untimed = storage.untimed();
  storage.setUntimed(true);
  struct Restore {
    cache::CachedStorage& s;
    cache::CachedMap& m;
    bool untimed;
    ~Restore() {
      s.setUntimed(untimed);
      m.tree().setCounters(nullptr);  // the regressor below set its own; engines set theirs
    }
  } restore{storage, map, was_untimed};
  const int batch = std::max(1, map.params().query_batch);

  gmmap::Box3 bounds;
  if (map.bounds(bounds)) {
    cache::CachedRegressor reg(map);
    const float z = 0.5f * (bounds.lo.z + bounds.hi.z);
    const float wx = bounds.hi.x - bounds.lo.x, wy = bounds.hi.y - bounds.lo.y;
    const float cell = std::max(wx, wy) / static_cast<float>(std::max(1, o.cross_cells));
    if (cell > 0) {
      report::OccupancyGrid g;
      g.columns = std::max(1, static_cast<int>(std::ceil(wx / cell)));
      g.rows = std::max(1, static_cast<int>(std::ceil(wy / cell)));
      g.x_min = bounds.lo.x;
      g.x_max = bounds.lo.x + cell * static_cast<float>(g.columns);
      g.y_max = bounds.hi.y;
      g.y_min = bounds.hi.y - cell * static_cast<float>(g.rows);
      std::vector<gmmap::Vec3> xs;
      xs.reserve(static_cast<std::size_t>(g.rows) * static_cast<std::size_t>(g.columns));
      for (int r = 0; r < g.rows; ++r) {
        for (int c = 0; c < g.columns; ++c) {
          xs.push_back({bounds.lo.x + (static_cast<float>(c) + 0.5f) * cell,
                        bounds.hi.y - (static_cast<float>(r) + 0.5f) * cell, z});
        }
      }
      std::vector<gmmap::Occupancy> occ(xs.size());
      reg.queryAll(xs, batch, occ);
      g.values.reserve(occ.size());
      for (const gmmap::Occupancy& v : occ)
        g.values.push_back(static_cast<double>(v.occupancy));
      char title[96];
      std::snprintf(title, sizeof title, "Occupancy cross-section at z = %.2f m",
                    static_cast<double>(z));
      g.title = title;
      out.cross_section = std::move(g);
      out.cross_z_m = z;
    }
  }

  // ROC-AUC on GMMap's ray labels of the scenario's frames (scenarios::sampleRayLabels, the
  // labels gleanmer-ref uses), over the frames the run sent.
  const std::string scene = scenarioName(summary);
  if (!scene.empty() && summary.frames_sent > 0 && o.auc_frames > 0) {
    scenarios::SourceOptions so;
    so.scenario = summary.source.substr(std::string("scenario ").size());
    so.frames = summary.frames_sent;
    std::unique_ptr<scenarios::FrameSource> src;
    try {
      src = scenarios::openSource(so);
    } catch (const std::exception& e) {
      // The run itself is fine: report it without the accuracy rather than fail it.
      out.auc_error =
          "the scenario could not be reopened for the ROC-AUC: " + std::string(e.what());
      return out;
    }
    const int n = std::min(src->frameCount(), summary.frames_sent);
    std::vector<int> frames;
    const int wanted = std::min(n, o.auc_frames);
    for (int i = 0; i < wanted; ++i) {
      const int idx = wanted == 1
                          ? n - 1
                          : static_cast<int>((static_cast<long long>(i) * (n - 1)) / (wanted - 1));
      if (frames.empty() || frames.back() != idx) frames.push_back(idx);
    }
    std::vector<gmmap::Vec3> xs;
    std::vector<bool> labels;
    for (int i : frames) {
      for (const scenarios::LabelledPoint& lp :
           scenarios::sampleRayLabels(src->frame(i), src->intrinsics(), src->params().max_depth,
                                      o.auc_stride, o.spacing_m)) {
        xs.push_back({lp.p.x(), lp.p.y(), lp.p.z()});
        labels.push_back(lp.occupied);
      }
    }
    if (!xs.empty()) {
      cache::CachedRegressor reg(map);
      std::vector<gmmap::Occupancy> occ(xs.size());
      reg.queryAll(xs, batch, occ);
      std::vector<gmmap::ScoredLabel> scored(xs.size());
      for (std::size_t i = 0; i < xs.size(); ++i)
        scored[i] = {occ[i].occupancy, labels[i]};
      const double auc = gmmap::rocAuc(scored);
      if (std::isfinite(auc)) out.accuracy.auc_ray = auc;
      out.accuracy.ray_labels = xs.size();
      out.auc_frames = static_cast<int>(frames.size());
    }
  }
  return out;
}

void writeRunReport(const std::filesystem::path& dir, const RunSummary& summary,
                    const PhaseActivities& activities, const Config& config, Soc& soc) {
  try {
    power::RunReport r = makeRunReport(summary, activities, config);
    const MapInspectionOptions o;
    const MapInspection m = inspectMap(soc, summary, o);
    r.accuracy = m.accuracy;
    if (!m.auc_error.empty()) r.notes.push_back(m.auc_error);
    if (m.accuracy.auc_ray) {
      r.notes.push_back("ROC-AUC on GMMap's ray labels of " + std::to_string(m.auc_frames) +
                        " frames (pixel stride " + std::to_string(o.auc_stride) +
                        "), queried with the golden regressor over the accelerator's map");
      r.paper.clear();
      power::addPaperRows(r);  // again: now with the accuracy row
    }
    std::filesystem::create_directories(dir);
    if (m.cross_section) {
      power::writeTextFile(dir / "cross_section.svg", report::occupancyGridSvg(*m.cross_section));
      r.cross_section_png = "cross_section.svg";
    }
    power::writeReport(r, dir);
  } catch (const ConfigError&) {
    throw;
  } catch (const std::exception& e) {
    throw ConfigError(dir.string() + ": run report: " + e.what());
  }
}

}  // namespace gleanmer::platform
