#pragma once
// EnergyTable: the Accelergy-style energy reference table of one operating corner, resolved for
// one architecture (docs/power.md "Energy tables").
//
// A corner file power/tables/<corner>.json gives the corner (Vdd, f, node), the scaling rule from
// the reference node of the recipes (Stillmaker & Baas 2017 polynomial for logic and SRAM,
// Vdd^2 for wires), the peripheral idle power (reported separately, never added to the chip's
// mW), the leakage and clock densities, one state row per component and power state, and
// optional per-action overrides (synthesis numbers, calibrated values) with their provenance.
// The per-action energies come from the recipes of the actions file it names (datapath.h).
//
// Every row of the resolved table has a provenance and, for derived rows, the derivation (the
// operations and accesses with their energies, and the scaling factor).
#include <filesystem>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "gleanmer/power/activity.h"
#include "gleanmer/power/architecture.h"

namespace gleanmer::power {

struct Corner {
  std::string name;  // also the clock-domain name of the activities it evaluates
  double vdd_v = 0;
  double freq_hz = 0;
  double node_nm = 0;
  std::string provenance;
};

struct ActionEnergy {
  std::string component;
  std::string action;
  std::string per;
  double pj = 0;            // at this corner, for this architecture
  double pj_reference = 0;  // at the recipes' reference node and voltage (0 for overrides)
  std::string provenance;
  std::string derivation;
};

struct StateEnergy {
  std::string component;
  PowerState state = PowerState::kActive;
  double leak_mw = 0;             // leakage power while in this state
  double clock_pj_per_cycle = 0;  // clock tree and register clocking per cycle in this state
  std::string provenance;
};

class EnergyTable {
 public:
  Corner corner;
  double peripheral_idle_mw = 0;
  std::string peripheral_provenance;
  double node_factor = 1;  // logic and SRAM energies: reference -> this corner
  double wire_factor = 1;  // wire energies: (Vdd / Vdd_ref)^2
  std::string scaling_provenance;
  std::string leakage_provenance;
  std::string clock_provenance;
  // Clock energy per cycle per mm2 of clocked logic at this corner (flip-flop clocking and the
  // clock tree), from the corner file's "clock" block.
  double clock_pj_per_cycle_per_logic_mm2 = 0;
  std::string source;                        // the corner file
  std::map<std::string, std::string> files;  // every file read -> FNV-1a 64 content hash
  Architecture architecture;

  const ActionEnergy* findAction(const std::string& component, const std::string& action) const;
  const StateEnergy* findState(const std::string& component, PowerState state) const;
  bool hasComponent(const std::string& component) const;
  std::vector<std::string> components() const;  // sorted
  const std::map<Key, ActionEnergy>& actions() const { return actions_; }
  const std::map<std::pair<std::string, PowerState>, StateEnergy>& states() const {
    return states_;
  }
  void setAction(ActionEnergy e);  // insert or replace (loading, what-if studies, tests)
  void setState(StateEnergy e);

 private:
  std::map<Key, ActionEnergy> actions_;
  std::map<std::pair<std::string, PowerState>, StateEnergy> states_;
};

// Loads a corner file and resolves it for the architecture. Throws TableError (one line naming
// the file and the key) on malformed input.
EnergyTable loadEnergyTable(const std::filesystem::path& corner_file, const Architecture& arch);

// Stillmaker & Baas energy polynomial a*V^2 + b*V + c.
double stillmakerBaas(const std::vector<double>& poly, double vdd);

// Folder of the shipped tables: $GLEANMER_POWER_TABLES if set; else, for an installed tool, the
// tables installed beside it (<bin>/../share/gleanmer-vp/power/tables); else power/tables in the
// source tree this library was built from.
std::filesystem::path defaultTablesDir();
std::filesystem::path defaultCornerFile(const std::string& corner);  // <dir>/<corner>.json

}  // namespace gleanmer::power
