#pragma once
// The report of one `gleanmer-vp run --out DIR` (docs/power.md "Reports"): the run
// summary and the activity of each phase turned into power::RunReport (throughput, power and
// energy per engine from the energy tables, area, map size and accuracy) and written as
// report.json, report.md and the SVG plots.
//
// Power: each phase's activity is evaluated at its own corner (construction: the
// power/tables/construction.json corner, 0.85 V / 125 MHz; query: query.json, 0.95 V / 250 MHz)
// with that corner's calibration factor from power/tables/calibration.json; leakage is charged
// over the phase's simulated time (its elapsed accelerator cycles) per power state from the
// engines' residency. Throughput is the accelerator's (summary.accel: frames / FRAME_CYCLES time,
// coordinates / START_QUERY..DONE time), in simulated time.
#include <filesystem>
#include <optional>
#include <string>

#include "gleanmer/platform/config.h"
#include "gleanmer/platform/run_summary.h"
#include "gleanmer/power/activity.h"
#include "gleanmer/power/run_report.h"
#include "gleanmer/report/svg.h"

namespace gleanmer::platform {

// What the engines did in each phase, in the power vocabulary (activity_*.json).
struct PhaseActivities {
  power::Activity construction;
  power::Activity query;
};

class Soc;

// "room" for the source "scenario room" (also "scenario path/to/x.json" -> "x"); empty for
// recorded sequences and --elf runs.
std::string scenarioName(const RunSummary& summary);

// Builds the report from the run's numbers alone (no SoC: testable without the kernel):
// throughput, per-frame times, engines' utilisation (notes), both phases through the energy
// model (a phase without elapsed cycles is absent), cache hit rates, bus, map size, area from the
// effective config, paper rows, versions and the effective config. Throws power::TableError on a
// bad table file, power::UnknownNameError on an activity name the tables do not define.
power::RunReport makeRunReport(const RunSummary& summary, const PhaseActivities& activities,
                               const Config& config);

// Map accuracy and the occupancy cross-section, computed by the golden gmmap::Regressor over the
// accelerator's map with untimed (backdoor) reads, so neither the cache state nor the counters
// of the run change.
struct MapInspectionOptions {
  int auc_frames = 10;     // evaluation frames, evenly spaced over the frames sent
  int auc_stride = 16;     // pixel stride of the ray labels (gleanmer-ref: 8; 16 keeps the
                           // report's cost near 1 s on city's 1.1 M labels)
  float spacing_m = 0.1f;  // sample spacing along a ray
  int cross_cells = 120;   // cells along the longer side of the map's bounds
};
struct MapInspection {
  std::optional<report::OccupancyGrid> cross_section;  // at the middle height of the map's bounds
  double cross_z_m = 0;
  power::AccuracyReport accuracy;  // ray labels only (exact labels: gleanmer-ref)
  int auc_frames = 0;
  std::string auc_error;  // why there is no AUC for a scenario run (e.g. its file is gone)
};
MapInspection inspectMap(Soc& soc, const RunSummary& summary,
                         const MapInspectionOptions& options = {});

// Writes report.json, report.md and the plots into dir (soc: after the run, for the map the
// accelerator built: ROC-AUC on the scenario's ray labels and cross_section.svg). Throws
// ConfigError if a file cannot be written.
void writeRunReport(const std::filesystem::path& dir, const RunSummary& summary,
                    const PhaseActivities& activities, const Config& config, Soc& soc);

}  // namespace gleanmer::platform
