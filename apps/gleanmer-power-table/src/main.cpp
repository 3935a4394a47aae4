// gleanmer-power-table: prints the resolved energy table of a corner, the area breakdown and
// the Fig. 7c area steps for an architecture (docs/power.md). Used to inspect the tables after
// plugging in new numbers, and to generate the tables quoted in docs/power.md.
//   gleanmer-power-table [--corner construction|query] [--set key=value]... [--area] [--fig7c]
//                        [--tables DIR] [--derivation]
//   gleanmer-power-table --fit ACTIVITY.json --scenario room [--corner C] [--set ...]
//                        [--calibration FILE] [--write]
// --fit fits the corner's calibration factor on a room run's activity (Activity JSON, see
// activity.h) against the calibration file's target (the paper's Room figure) and, with --write,
// stores it in the calibration file with its provenance. Only `room` may be fitted.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <fstream>
#include <iostream>
#include <sstream>
#include <systemc>

#include "gleanmer/config/json_reader.h"
#include "gleanmer/platform/exit_codes.h"
#include "gleanmer/platform/power_architecture.h"
#include "gleanmer/power/area_model.h"
#include "gleanmer/power/calibration.h"
#include "gleanmer/power/energy_model.h"
#include "gleanmer/power/energy_table.h"

using namespace gleanmer::power;

int sc_main(int argc, char** argv) {
  CLI::App app{"Print the resolved energy table, area breakdown and Fig. 7c steps"};
  std::string corner = "construction";
  std::vector<std::string> sets;
  std::string tables;
  bool area = false;
  bool fig7c = false;
  bool derivation = false;
  app.add_option("--corner", corner, "corner file name in the tables folder");
  app.add_option("--set", sets, "architecture knob key=value (e.g. accel.cache.size_kb=22)");
  app.add_option("--tables", tables,
                 "tables folder (default: " + gleanmer::power::defaultTablesDir().string() + ")");
  app.add_flag("--area", area, "print the area breakdown instead of the energy table");
  app.add_flag("--fig7c", fig7c, "print the cumulative area steps of the paper's Fig. 7c");
  app.add_flag("--derivation", derivation, "add the derivation of every action energy");
  std::string fit, scenario, calibration_file;
  bool write = false;
  app.add_option("--fit", fit, "fit the corner's calibration factor on this activity JSON file");
  app.add_option("--scenario", scenario, "scenario of the --fit run (must be room)");
  app.add_option("--calibration", calibration_file, "calibration file (default: the shipped one)");
  app.add_flag("--write", write, "with --fit: store the factor in the calibration file");
  std::string config_file;
  app.add_option("--config", config_file,
                 "architecture from a run's configuration: a config JSON file, or a report.json "
                 "(its effective config); --set overrides it");
  std::string run_note;
  app.add_option("--run", run_note,
                 "with --fit: how the activity file was produced (the gleanmer-vp command, the "
                 "commit), recorded in the provenance");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : gleanmer::platform::kExitBadInput;
  }
  try {
    const Architecture arch = gleanmer::platform::architectureOfConfig(config_file, sets);
    const std::filesystem::path dir =
        tables.empty() ? defaultTablesDir() : std::filesystem::path(tables);
    if (!fit.empty()) {
      if (scenario != "room") {
        throw std::invalid_argument(
            "--fit: calibration is fitted on the room scenario only (got '" + scenario + "')");
      }
      const Activity run = activityFromJson(gleanmer::config::readJsonFile(fit, "activity file"));
      const EnergyTable t = loadEnergyTable(dir / (corner + ".json"), arch);
      const std::filesystem::path cal_path = calibration_file.empty()
                                                 ? dir / "calibration.json"
                                                 : std::filesystem::path(calibration_file);
      Calibration cal = Calibration::load(cal_path);
      const CalibrationEntry* old = cal.find(corner);
      if (!old) throw std::invalid_argument(cal_path.string() + " has no corner " + corner);
      const double target = old->target_mw;
      const std::string source = old->target_source;
      CalibrationEntry e = calibrate(cal, run, t, scenario, target, source);
      {
        // "calibrated on room, <date>, <command>; <fit details>"
        const std::time_t now = std::time(nullptr);
        char date[16];
        std::strftime(date, sizeof date, "%Y-%m-%d", std::gmtime(&now));
        std::string cmd = "gleanmer-power-table";
        for (int i = 1; i < argc; ++i)
          cmd += std::string(" ") + argv[i];
        e.provenance = "calibrated on " + scenario + ", " + date + ", " +
                       (run_note.empty() ? std::string() : run_note + " then ") + cmd + "; " +
                       e.provenance;
        cal.corners[e.corner] = e;
      }
      std::printf("%s: model %.4f mW before, target %.4f mW (%s): factor %.6g\n", corner.c_str(),
                  e.model_mw_before, target, source.c_str(), e.factor);
      if (e.factor < kFactorPlausibleMin || e.factor > kFactorPlausibleMax) {
        std::fprintf(stderr,
                     "gleanmer-power-table: warning: factor %.6g is outside its plausible range "
                     "%g-%g: the tables %s at the %s corner (a model gap, not a calibration)\n",
                     e.factor, kFactorPlausibleMin, kFactorPlausibleMax,
                     e.factor > kFactorPlausibleMax ? "miss energy" : "count energy twice",
                     corner.c_str());
      }
      if (write) {
        cal.save(cal_path);
        std::printf("written to %s\n", cal_path.string().c_str());
      }
      return 0;
    }
    if (area || fig7c) {
      const AreaModel model = AreaModel::load(dir / "area.json");
      if (area) {
        const AreaBreakdown b = model.evaluate(arch);
        std::printf(
            "| component | logic mm2 | SRAM KB | SRAM mm2 | total mm2 |\n|---|---|---|---|---|\n");
        for (const ComponentArea& c : b.components) {
          std::printf("| %s%s | %.4f | %.2f | %.4f | %.4f |\n", c.component.c_str(),
                      c.accelerator ? " (accel)" : "", c.logic_mm2, c.sram_kb, c.sram_mm2,
                      c.totalMm2());
        }
        std::printf("| total | %.4f | %.2f | %.4f | %.4f |\n", b.logic_mm2, b.sram_kb, b.sram_mm2,
                    b.total_mm2);
        std::printf("\naccelerator: %.4f mm2\n", b.accelerator_mm2);
      }
      if (fig7c) {
        std::printf("| step | accelerator mm2 | cumulative reduction |\n|---|---|---|\n");
        for (const AreaStep& s : model.fig7cSteps(arch)) {
          std::printf("| %s | %.4f | %.1f%% |\n", s.label.c_str(), s.area.accelerator_mm2,
                      -100 * s.reduction);
        }
      }
      return 0;
    }
    const EnergyTable t = loadEnergyTable(dir / (corner + ".json"), arch);
    std::printf("corner %s: %.2f V, %.0f MHz, %g nm; node factor %.4f, wire factor %.4f\n",
                t.corner.name.c_str(), t.corner.vdd_v, t.corner.freq_hz / 1e6, t.corner.node_nm,
                t.node_factor, t.wire_factor);
    std::printf("peripheral idle %.1f mW (reported separately)\n\n", t.peripheral_idle_mw);
    std::printf("| component | action | pJ | pJ @45nm | per |\n|---|---|---|---|---|\n");
    for (const auto& [k, e] : t.actions()) {
      std::printf("| %s | %s | %.3f | %.2f | %s |\n", k.component.c_str(), k.action.c_str(), e.pj,
                  e.pj_reference, e.per.c_str());
      if (derivation) std::printf("|  |  |  |  | %s |\n", e.derivation.c_str());
    }
    std::printf("\n| component | state | leakage mW | clock pJ/cycle |\n|---|---|---|---|\n");
    for (const auto& [k, s] : t.states()) {
      std::printf("| %s | %s | %.5f | %.4f |\n", k.first.c_str(), powerStateName(k.second),
                  s.leak_mw, s.clock_pj_per_cycle);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "gleanmer-power-table: %s\n", e.what());
    return gleanmer::platform::kExitBadInput;
  }
  return 0;
}

// The configuration is read with the platform's types, which link SystemC, whose library calls
// sc_main: main is SystemC's elaboration, without its banner.
int main(int argc, char* argv[]) {
  setenv("SC_COPYRIGHT_MESSAGE", "DISABLE", /*overwrite=*/0);
  return sc_core::sc_elab_and_sim(argc, argv);
}
