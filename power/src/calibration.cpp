#include "gleanmer/power/calibration.h"

#include <sstream>
#include <stdexcept>

#include "gleanmer/output_file/output_file.h"
#include "gleanmer/power/datapath.h"
#include "gleanmer/power/energy_model.h"
#include "gleanmer/power/json_fields.h"
#include "gleanmer/power/table_error.h"

namespace gleanmer::power {

using json = nlohmann::json;
using namespace table_json;

// The corner's name is its key in "corners".
GLEANMER_ORDERED_JSON_FIELDS(CalibrationEntry, factor, status, fitted_on, target_mw, target_source,
                             model_mw_before, provenance)

Calibration Calibration::load(const std::filesystem::path& path) {
  const std::string file = path.string();
  const json j = parseFile(path);
  if (text(j, "format", file, "") != "gleanmer-power-calibration/1") {
    throw TableError(file, "format", "expected \"gleanmer-power-calibration/1\"");
  }
  Calibration cal;
  const json& corners = member(j, "corners", file, "");
  if (!corners.is_object()) throw TableError(file, "corners", "expected an object");
  for (const auto& [name, c] : corners.items()) {
    const std::string key = "corners." + name;
    CalibrationEntry e;
    e.corner = name;
    e.factor = number(c, "factor", file, key);
    e.status = text(c, "status", file, key);
    if (e.status != "uncalibrated" && e.status != "calibrated") {
      throw TableError(file, key + ".status", "expected \"uncalibrated\" or \"calibrated\"");
    }
    if (!(e.factor > 0)) throw TableError(file, key + ".factor", "must be > 0");
    if (e.status == "uncalibrated" && e.factor != 1.0) {
      throw TableError(file, key + ".factor", "an uncalibrated corner has factor 1");
    }
    e.fitted_on = optionalText(c, "fitted_on", file, key);
    if (e.status == "calibrated" && e.fitted_on.empty()) {
      throw TableError(file, key + ".fitted_on", "a calibrated corner names its scene");
    }
    e.target_mw = number(c, "target_mw", file, key);
    e.target_source = text(c, "target_source", file, key);
    if (c.contains("model_mw_before")) e.model_mw_before = number(c, "model_mw_before", file, key);
    e.provenance = text(c, "provenance", file, key);
    cal.corners[name] = e;
  }
  return cal;
}

void Calibration::save(const std::filesystem::path& path) const {
  nlohmann::ordered_json j;
  j["format"] = "gleanmer-power-calibration/1";
  j["corners"] = nlohmann::ordered_json::object();
  for (const auto& [name, e] : corners) {
    j["corners"][name] = e;
  }
  output_file::OutputFile::writeFile(path.string(), j.dump(2) + "\n");
}

const CalibrationEntry* Calibration::find(const std::string& corner) const {
  auto it = corners.find(corner);
  return it == corners.end() ? nullptr : &it->second;
}

double Calibration::factor(const std::string& corner) const {
  const CalibrationEntry* e = find(corner);
  return e && e->status == "calibrated" ? e->factor : 1.0;
}

std::string calibrationStatus(const CalibrationEntry* e, const std::string& scenario) {
  if (!e || e->status != "calibrated") return "uncalibrated";
  return e->fitted_on == scenario ? "calibrated" : "predicted";
}

CalibrationFit fitCalibration(const Activity& run, const EnergyTable& table, double target_mw) {
  const EnergyBreakdown b = evaluateEnergy(run, table, 1.0);
  if (b.seconds <= 0) throw std::invalid_argument("calibration run has no simulated time");
  CalibrationFit f;
  f.dynamic_mw = (b.dynamic_pj + b.clock_pj) * 1e-12 / b.seconds * 1e3;
  f.leakage_mw = b.leakage_pj * 1e-12 / b.seconds * 1e3;
  f.model_mw_before = b.averageMw();
  if (f.dynamic_mw <= 0) throw std::invalid_argument("calibration run has no dynamic energy");
  if (target_mw <= f.leakage_mw) {
    std::ostringstream os;
    os << "target " << target_mw << " mW is not above the leakage alone (" << f.leakage_mw
       << " mW): no positive factor fits";
    throw std::invalid_argument(os.str());
  }
  f.factor = (target_mw - f.leakage_mw) / f.dynamic_mw;
  f.model_mw_after = f.factor * f.dynamic_mw + f.leakage_mw;
  return f;
}

CalibrationEntry calibrate(Calibration& calibration, const Activity& run, const EnergyTable& table,
                           const std::string& scenario, double target_mw,
                           const std::string& target_source) {
  const CalibrationFit f = fitCalibration(run, table, target_mw);
  CalibrationEntry e;
  e.corner = table.corner.name;
  e.factor = f.factor;
  e.status = "calibrated";
  e.fitted_on = scenario;
  e.target_mw = target_mw;
  e.target_source = target_source;
  e.model_mw_before = f.model_mw_before;
  std::ostringstream os;
  os << "fitted on " << scenario << ": model " << f.model_mw_before << " mW (dynamic "
     << f.dynamic_mw << " + leakage " << f.leakage_mw
     << ") before, factor on the dynamic energy of actions and clock";
  if (f.factor < kFactorPlausibleMin || f.factor > kFactorPlausibleMax) {
    os << "; the factor is outside its plausible range " << kFactorPlausibleMin << "-"
       << kFactorPlausibleMax << ": the tables "
       << (f.factor > kFactorPlausibleMax ? "miss energy" : "count energy twice")
       << " at this corner (a model gap)";
  }
  e.provenance = os.str();
  calibration.corners[e.corner] = e;
  return e;
}

std::filesystem::path defaultCalibrationFile() {
  return defaultTablesDir() / "calibration.json";
}

}  // namespace gleanmer::power
