#pragma once
// RunReport: everything one run reports (docs/power.md "Reports"), independent of where the
// numbers come from: gleanmer-vp fills it from the simulation, gleanmer-ref from the golden
// model (with host throughput and no power), the sweep's fake runner from its --set values.
//
// Writers (report_writer.h) turn it into report.json (format "gleanmer-run-report/1", every
// figure, the effective config, versions), report.md (tables in the paper's style) and SVG plots.
// Absent figures are std::nullopt, written as JSON null and "-" in Markdown.
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "gleanmer/power/activity.h"
#include "gleanmer/power/area_model.h"
#include "gleanmer/power/energy_model.h"

namespace gleanmer::power {

struct EngineLine {
  std::string component;
  double energy_uj = 0;
  double mw = 0;
  double percent = 0;  // of the phase's chip energy
  double dynamic_uj = 0;
  double clock_uj = 0;
  double leakage_uj = 0;
};

struct ActionLine {
  std::string component;
  std::string action;
  Count count = 0;
  double pj_each = 0;
  double energy_uj = 0;
  double percent = 0;
};

// Power of one phase at its corner.
struct PhaseReport {
  std::string corner;  // "construction" or "query"
  double vdd_v = 0;
  double freq_hz = 0;
  Count cycles = 0;
  double seconds = 0;
  double energy_uj = 0;  // chip energy of the phase (no peripheral)
  double total_mw = 0;
  double dynamic_mw = 0;
  double clock_mw = 0;
  double leakage_mw = 0;
  double peripheral_idle_mw = 0;                    // reported separately, never in total_mw
  std::string calibration_status = "uncalibrated";  // calibrated | predicted | uncalibrated
  double calibration_factor = 1;
  std::string calibration_source;
  std::vector<EngineLine> engines;  // vocabulary component order
  std::vector<ActionLine> actions;  // non-zero counts, (component, action) order
};

// Builds a phase report from an evaluated energy breakdown.
PhaseReport makePhaseReport(const EnergyBreakdown& energy, const std::string& calibration_status,
                            const std::string& calibration_source);

struct CacheReport {
  std::string phase;
  Count read_hits = 0;
  Count read_misses = 0;
  Count write_hits = 0;
  Count write_misses = 0;
  std::optional<double> readHitRate() const;
  std::optional<double> writeHitRate() const;
  std::optional<double> hitRate() const;
};
// From an activity's cache.read_hit/read_miss/write_hit/write_miss counts.
CacheReport cacheReportFromActivity(const Activity& activity);

struct BusReport {
  std::string phase;
  Count busy_cycles = 0;  // cycles the channels were occupied
  Count cycles = 0;       // phase length in bus cycles
  Count beats = 0;
  Count bursts = 0;
  std::optional<double> utilisation() const;
};

// One engine's residency in one phase (from the simulation's engine counters).
struct UtilisationLine {
  std::string component;
  std::string phase;
  Count busy = 0;
  Count stall_in = 0;
  Count stall_out = 0;
  Count idle = 0;
  double utilisation = 0;  // busy / phase cycles
};

struct MapReport {
  Count buffer_bytes = 0;  // bytes the map occupies in the global buffer
  Count gaussians_occupied = 0;
  Count gaussians_free = 0;
  Count rtree_entries = 0;
  // The golden model's metric: 88 B per Gaussian + 40 B per R-tree entry (docs/gmmap.md section 4).
  Count metricBytes() const {
    return 88 * (gaussians_occupied + gaussians_free) + 40 * rtree_entries;
  }
};

struct AccuracyReport {
  std::optional<double> auc_ray;    // ROC-AUC on GMMap's ray-sampled labels
  std::optional<double> auc_exact;  // ROC-AUC on exact scene occupancy
  Count ray_labels = 0;
  Count exact_labels = 0;
};

struct HostReport {
  std::optional<double> wall_seconds;
  std::optional<double> simulated_cycles_per_second;  // simulation speed
};

struct ThroughputReport {
  Count frames = 0;
  Count queries = 0;
  // Explicit throughput (e.g. host-measured by gleanmer-ref); when absent, reports derive it
  // from the phases' simulated time.
  std::optional<double> fps;
  std::optional<double> cps;
  // Frames in the whole sequence the scenario stands for (the paper's figures are for the
  // whole sequence); 0 when unknown.
  Count sequence_frames = 0;
};

struct AreaLine {
  std::string component;
  bool accelerator = false;
  double logic_mm2 = 0;
  double sram_kb = 0;
  double sram_mm2 = 0;
};

struct AreaReport {
  double total_mm2 = 0;
  double accelerator_mm2 = 0;
  double sram_kb = 0;
  double logic_mm2 = 0;
  double logic_gates = 0;  // NAND2 equivalents of logic_mm2
  std::vector<AreaLine> components;
};
AreaReport makeAreaReport(const AreaBreakdown& area);

// One figure beside the paper's (validation rows of report.md).
struct PaperRow {
  std::string metric;  // "construction power"
  std::string unit;    // "mW"
  double model = 0;
  double paper = 0;
  std::string status;  // calibrated | predicted | uncalibrated | measured
  double errorPercent() const { return paper != 0 ? 100.0 * (model - paper) / paper : 0; }
};

struct RunReport {
  std::string tool = "gleanmer-vp";
  std::string tool_version;
  std::string scenario;
  std::string label;  // free text, e.g. the sweep point name
  ThroughputReport throughput;
  std::optional<PhaseReport> construction;
  std::optional<PhaseReport> query;
  std::vector<CacheReport> caches;
  std::vector<BusReport> buses;
  std::vector<UtilisationLine> utilisation;  // written only when non-empty
  std::optional<MapReport> map;
  AccuracyReport accuracy;
  HostReport host;
  double frame_clock_hz = 125e6;
  std::vector<Count> frame_cycles;  // per-frame construction time in cycles
  std::optional<AreaReport> area;
  std::vector<PaperRow> paper;
  std::map<std::string, std::string> versions;
  nlohmann::ordered_json config = nlohmann::ordered_json::object();
  std::vector<std::string> notes;
  std::string cross_section_png;  // written by the golden model's tools; linked only

  // Derived figures: explicit value, else from the phases.
  std::optional<double> fps() const;
  std::optional<double> cps() const;
  std::optional<double> energyPerFrameUj() const;
  std::optional<double> energyPerQueryNj() const;
};

// The paper's Fig. 8 figures for the built-in scenes (room -> Room, city -> Soulcity,
// forest -> Gascola), for PaperRow lines. Empty for other scenarios.
struct PaperFigures {
  std::string scene;  // the paper's name
  double fps = 0;
  double construction_mw = 0;
  double cps = 0;
  double query_mw = 0;
  double map_kb = 0;
  double accuracy = 0;  // 0.96 = 96 %
};
std::optional<PaperFigures> paperFigures(const std::string& scenario);
// Adds the rows for which both the report and the paper have a figure.
void addPaperRows(RunReport& report);
// The sentence the paper comparison carries when the run covered fewer frames than the
// sequence the paper's figures are for (empty otherwise): the map grows and the averages move
// over the rest of the sequence.
std::string paperCaveat(const RunReport& report);

// Records the content hash of every table file the energy table was read from
// (versions["power.<file name>"] = FNV-1a 64 hex), so a report names the exact tables.
void addTableVersions(RunReport& report, const EnergyTable& table);

// The project version (CMake's PROJECT_VERSION), e.g. "0.1.0".
const char* projectVersion();

nlohmann::ordered_json toJson(const RunReport& report);
// Throws std::invalid_argument naming the key on a malformed report.
RunReport runReportFromJson(const nlohmann::json& json);

}  // namespace gleanmer::power
