#pragma once
// Calibration: at most one scale factor per corner, fitted on the `room` scenario only against
// the paper's Room figures (Fig. 8: 3.7 mW construction, 5.7 mW query) and applied unchanged to
// every other scenario, whose numbers are then predictions (docs/power.md "Calibration").
//
// The factor k multiplies the dynamic energy (actions and clock); leakage is left as the table
// gives it. The fit solves  target = (k * (dynamic + clock) + leakage) / T  for k.
// Factors live in a calibration file (power/tables/calibration.json) with their provenance
// (scene, target and its source, model power before the fit), never in code.
#include <filesystem>
#include <map>
#include <string>

#include "gleanmer/power/activity.h"
#include "gleanmer/power/energy_table.h"

namespace gleanmer::power {

struct CalibrationEntry {
  std::string corner;
  double factor = 1;
  std::string status = "uncalibrated";  // "uncalibrated" or "calibrated"
  std::string fitted_on;                // scenario of the fit ("room"), empty if uncalibrated
  double target_mw = 0;
  std::string target_source;
  double model_mw_before = 0;  // model power of the fitted run with k = 1 (0 if not fitted)
  std::string provenance;
};

class Calibration {
 public:
  std::map<std::string, CalibrationEntry> corners;

  static Calibration load(const std::filesystem::path& file);  // throws TableError
  void save(const std::filesystem::path& file) const;
  const CalibrationEntry* find(const std::string& corner) const;
  double factor(const std::string& corner) const;  // 1 when absent or uncalibrated
};

// How a run's power numbers relate to the calibration: "calibrated" (the run is the scene the
// factor was fitted on), "predicted" (factor fitted on another scene), "uncalibrated".
std::string calibrationStatus(const CalibrationEntry* entry, const std::string& scenario);

// A factor outside [kFactorPlausibleMin, kFactorPlausibleMax] says the tables miss energy of the
// corner (k above) or count some twice (k below): a model gap to report, not a calibration.
inline constexpr double kFactorPlausibleMin = 0.5;
inline constexpr double kFactorPlausibleMax = 2.0;

struct CalibrationFit {
  double factor = 1;
  double model_mw_before = 0;  // k = 1
  double model_mw_after = 0;   // with the fitted k (equals the target)
  double dynamic_mw = 0;       // actions + clock, k = 1
  double leakage_mw = 0;
};

// Fits k on one run (the room run's activity, including its elapsed cycles = simulated time).
// Throws std::invalid_argument when no positive k reaches the target (no dynamic energy, or
// leakage alone above the target).
CalibrationFit fitCalibration(const Activity& run, const EnergyTable& table, double target_mw);

// Fits and records the entry for the table's corner in `calibration`; a factor outside the
// plausible range is said in the entry's provenance.
CalibrationEntry calibrate(Calibration& calibration, const Activity& run, const EnergyTable& table,
                           const std::string& scenario, double target_mw,
                           const std::string& target_source);

std::filesystem::path defaultCalibrationFile();  // <defaultTablesDir()>/calibration.json

}  // namespace gleanmer::power
