#include "gleanmer/power/energy_table.h"

#include <cstdio>
#include <cstdlib>
#include <set>
#include <sstream>

#include "gleanmer/power/area_model.h"
#include "gleanmer/power/datapath.h"
#include "gleanmer/power/table_error.h"

#ifndef GLEANMER_POWER_TABLES_DIR
#define GLEANMER_POWER_TABLES_DIR "power/tables"
#endif
#ifndef GLEANMER_INSTALLED_TABLES_FROM_BIN
#define GLEANMER_INSTALLED_TABLES_FROM_BIN "../share/gleanmer-vp/power/tables"
#endif

namespace gleanmer::power {

using json = nlohmann::json;
using namespace table_json;

const ActionEnergy* EnergyTable::findAction(const std::string& component,
                                            const std::string& action) const {
  auto it = actions_.find(Key{component, action});
  return it == actions_.end() ? nullptr : &it->second;
}

const StateEnergy* EnergyTable::findState(const std::string& component, PowerState state) const {
  auto it = states_.find({component, state});
  return it == states_.end() ? nullptr : &it->second;
}

bool EnergyTable::hasComponent(const std::string& component) const {
  for (const auto& [k, v] : actions_)
    if (k.component == component) return true;
  for (const auto& [k, v] : states_)
    if (k.first == component) return true;
  return false;
}

std::vector<std::string> EnergyTable::components() const {
  std::set<std::string> names;
  for (const auto& [k, v] : actions_)
    names.insert(k.component);
  for (const auto& [k, v] : states_)
    names.insert(k.first);
  return {names.begin(), names.end()};
}

void EnergyTable::setAction(ActionEnergy e) {
  Key k{e.component, e.action};
  actions_[k] = std::move(e);
}

void EnergyTable::setState(StateEnergy e) {
  auto k = std::make_pair(e.component, e.state);
  states_[k] = std::move(e);
}

double stillmakerBaas(const std::vector<double>& poly, double vdd) {
  return poly.at(0) * vdd * vdd + poly.at(1) * vdd + poly.at(2);
}

std::filesystem::path defaultTablesDir() {
  if (const char* env = std::getenv("GLEANMER_POWER_TABLES"); env && *env) return env;
  // An installed tool must not depend on the source tree it was built from.
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const std::filesystem::path installed = exe.parent_path() / GLEANMER_INSTALLED_TABLES_FROM_BIN;
    if (std::filesystem::is_directory(installed, ec)) return installed.lexically_normal();
  }
  return GLEANMER_POWER_TABLES_DIR;
}

std::filesystem::path defaultCornerFile(const std::string& corner) {
  return defaultTablesDir() / (corner + ".json");
}

namespace {

std::string fmtNum(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.4g", v);
  return buf;
}

std::vector<double> polynomial(const json& obj, const std::string& name, const std::string& file,
                               const std::string& key) {
  const json& v = member(obj, name, file, key);
  if (!v.is_array() || v.size() != 3 || !v[0].is_number() || !v[1].is_number() ||
      !v[2].is_number()) {
    throw TableError(file, key + "." + name, "expected [a, b, c] of a*V^2 + b*V + c");
  }
  return {v[0].get<double>(), v[1].get<double>(), v[2].get<double>()};
}

void readCorner(const json& j, const std::string& file, EnergyTable& t) {
  const json& c = member(j, "corner", file, "");
  t.corner.name = text(c, "name", file, "corner");
  if (!isValidName(t.corner.name)) throw TableError(file, "corner.name", "malformed name");
  t.corner.vdd_v = number(c, "vdd_v", file, "corner");
  t.corner.freq_hz = number(c, "freq_hz", file, "corner");
  t.corner.node_nm = number(c, "node_nm", file, "corner");
  t.corner.provenance = text(c, "provenance", file, "corner");
  if (t.corner.vdd_v <= 0) throw TableError(file, "corner.vdd_v", "must be > 0");
  if (t.corner.freq_hz <= 0) throw TableError(file, "corner.freq_hz", "must be > 0");
}

// The node and wire factors from the reference node of the actions file to the corner.
void readScaling(const json& j, const std::string& file, const DatapathLibrary& lib,
                 EnergyTable& t) {
  const json& sc = member(j, "scaling", file, "");
  if (text(sc, "rule", file, "scaling") != "stillmaker_baas_2017") {
    throw TableError(file, "scaling.rule", "only \"stillmaker_baas_2017\" is implemented");
  }
  const std::vector<double> ref = polynomial(sc, "reference_polynomial", file, "scaling");
  const std::vector<double> tgt = polynomial(sc, "target_polynomial", file, "scaling");
  const double ref_node = number(sc, "reference_node_nm", file, "scaling");
  if (ref_node != lib.referenceNodeNm()) {
    throw TableError(file, "scaling.reference_node_nm",
                     "does not match the actions file's reference node (" +
                         fmtNum(lib.referenceNodeNm()) + " nm)");
  }
  const double ref_e = stillmakerBaas(ref, lib.referenceVdd());
  const double tgt_e = stillmakerBaas(tgt, t.corner.vdd_v);
  if (ref_e <= 0 || tgt_e <= 0) {
    throw TableError(file, "scaling", "polynomial is not positive at the voltages used");
  }
  t.node_factor = tgt_e / ref_e;
  t.wire_factor = (t.corner.vdd_v / lib.referenceVdd()) * (t.corner.vdd_v / lib.referenceVdd());
  t.scaling_provenance = text(sc, "provenance", file, "scaling");
}

// Leakage and clock densities per mm2 (for the states given as "area").
struct AreaDensities {
  double logic_leak = 0;
  double sram_leak = 0;
  double clock = 0;
};

// One action's energy at the corner, with its derivation.
class ActionDerivation {
 public:
  ActionDerivation(const DatapathLibrary& lib, const Architecture& arch, const EnergyTable& t,
                   const std::filesystem::path& actions_file)
      : lib_(lib), arch_(arch), t_(t), actions_file_(actions_file) {
    scale_text_ = "x " + fmtNum(t.node_factor) + " (Stillmaker-Baas " +
                  fmtNum(lib.referenceNodeNm()) + " nm/" + fmtNum(lib.referenceVdd()) + " V -> " +
                  fmtNum(t.corner.node_nm) + " nm/" + fmtNum(t.corner.vdd_v) + " V)";
  }

  ActionEnergy operator()(const ActionRecipe& r) const {
    ActionEnergy e;
    e.component = r.component;
    e.action = r.action;
    e.per = r.per;
    std::ostringstream d;
    double scaled_part = 0;  // reference-node energy that scales with node_factor
    double wire_part = 0;    // reference-voltage wire energy that scales with wire_factor
    if (r.pj) {
      scaled_part = *r.pj;
      d << "literal " << fmtNum(*r.pj) << " pJ";
      e.provenance = r.provenance;
    } else {
      derive(r, d, scaled_part, wire_part);
      e.provenance = "derived: recipe in " + actions_file_.filename().string() + " (" + r.note +
                     "); primitives and SRAM/wire rules as cited there (Horowitz ISSCC 2014, "
                     "45 nm), scaled to the corner by Stillmaker & Baas 2017";
    }
    e.pj_reference = scaled_part + wire_part;
    e.pj = scaled_part * t_.node_factor + wire_part * t_.wire_factor;
    d << " = " << fmtNum(e.pj) << " pJ";
    e.derivation = d.str();
    return e;
  }

 private:
  // A recipe's reference energy: primitives, SRAM accesses, then the wire.
  void derive(const ActionRecipe& r, std::ostringstream& d, double& scaled_part,
              double& wire_part) const {
    const OpCounts ops = lib_.expandAction(r, arch_);
    const char* sep = "";
    for (const auto& [op, n] : ops) {
      if (n == 0) continue;
      d << sep << fmtNum(n) << " " << op << " x " << fmtNum(lib_.primitives().at(op).pj);
      sep = " + ";
      scaled_part += n * lib_.primitives().at(op).pj;
    }
    for (const SramAccess& s : r.sram) {
      const double kb = arch_.bufferKb(s.buffer);
      const double bits = s.bits.resolve(arch_);
      const double n = s.count.resolve(arch_);
      const double each = lib_.sramPj(kb, bits);
      d << sep << fmtNum(n) << " x " << fmtNum(bits) << "b " << s.buffer << " (" << fmtNum(kb)
        << " KB) x " << fmtNum(each);
      sep = " + ";
      scaled_part += n * each;
    }
    if (r.wire) {
      const double bits = r.wire->bits.resolve(arch_);
      const double mm = r.wire->mm.resolve(arch_);
      wire_part = lib_.wirePj(bits, mm);
      d << sep << "wire " << fmtNum(bits) << " bits x " << fmtNum(mm)
        << " mm = " << fmtNum(wire_part);
    }
    d << " = " << fmtNum(scaled_part + wire_part) << " pJ @ " << fmtNum(lib_.referenceNodeNm())
      << " nm; logic/SRAM " << scale_text_;
    if (r.wire) d << ", wire x " << fmtNum(t_.wire_factor) << " (Vdd^2)";
  }

  const DatapathLibrary& lib_;
  const Architecture& arch_;
  const EnergyTable& t_;
  const std::filesystem::path& actions_file_;
  std::string scale_text_;
};

void applyOverrides(const json& j, const std::string& file, EnergyTable& t) {
  if (!j.contains("overrides")) return;
  const json& ov = j.at("overrides");
  if (!ov.is_array()) throw TableError(file, "overrides", "expected an array");
  for (std::size_t i = 0; i < ov.size(); ++i) {
    const std::string key = "overrides[" + std::to_string(i) + "]";
    const std::string comp = text(ov[i], "component", file, key);
    const std::string act = text(ov[i], "action", file, key);
    const ActionEnergy* old = t.findAction(comp, act);
    if (!old) {
      throw TableError(file, key, "no action " + comp + "." + act + " in the actions file");
    }
    ActionEnergy e = *old;
    e.pj = number(ov[i], "pj", file, key);
    e.pj_reference = 0;
    e.provenance = text(ov[i], "provenance", file, key);
    e.derivation = "override in " + file + " (recipe would give " + fmtNum(old->pj) + " pJ)";
    t.setAction(std::move(e));
  }
}

// One row of "states": leakage and clock energy, literal or from the component's area.
StateEnergy readState(const json& s, const std::string& key, const std::string& file,
                      const EnergyTable& t, const AreaBreakdown& area,
                      const std::filesystem::path& area_file, const AreaDensities& density) {
  StateEnergy e;
  e.component = text(s, "component", file, key);
  const std::string state = text(s, "state", file, key);
  try {
    e.state = parsePowerState(state);
  } catch (const std::invalid_argument& ex) {
    throw TableError(file, key + ".state", ex.what());
  }
  const std::string skey = "states." + e.component + "." + state;
  if (t.findState(e.component, e.state)) throw TableError(file, skey, "duplicate");
  const ComponentArea* ca = area.find(e.component);
  auto resolve = [&](const char* name, double per_mm2, bool logic_only) -> double {
    const json& v = member(s, name, file, skey);
    if (v.is_number()) return v.get<double>();
    if (v.is_string() && v.get<std::string>() == "area") {
      if (!ca) {
        throw TableError(file, skey + "." + name,
                         "\"area\" but " + area_file.string() + " has no component " + e.component);
      }
      return logic_only ? ca->logic_mm2 * per_mm2
                        : ca->logic_mm2 * per_mm2 + ca->sram_mm2 * density.sram_leak;
    }
    throw TableError(file, skey + "." + name, "expected a number or \"area\"");
  };
  e.leak_mw = resolve("leak_mw", density.logic_leak, false);
  e.clock_pj_per_cycle = resolve("clock_pj_per_cycle", density.clock, true);
  e.provenance = optionalText(s, "provenance", file, skey);
  if (e.provenance.empty()) {
    e.provenance = "leakage: " + t.leakage_provenance + "; clock: " + t.clock_provenance;
  }
  return e;
}

// The "clock" block: a literal density ("pj_per_cycle_per_logic_mm2"), or the density derived
// from the flip-flops of the logic: register_area_share of a mm2 of logic is flip-flops of the
// area table's "dff" cell, clocked_share of them take the clock in a cycle the clock runs, and
// each costs flip_flop_fj (its clock pin, its internal clock buffers and its share of the clock
// tree) at the actions file's reference node and voltage, scaled to the corner like the logic.
// Every derived parameter is checked against its plausible range.
double readClock(const json& ck, const std::string& file, const AreaModel& area_model,
                 EnergyTable& t) {
  t.clock_provenance = text(ck, "provenance", file, "clock");
  if (ck.contains("pj_per_cycle_per_logic_mm2")) {
    t.clock_pj_per_cycle_per_logic_mm2 = number(ck, "pj_per_cycle_per_logic_mm2", file, "clock");
    if (t.clock_pj_per_cycle_per_logic_mm2 < 0)
      throw TableError(file, "clock.pj_per_cycle_per_logic_mm2", "must be >= 0");
    return t.clock_pj_per_cycle_per_logic_mm2;
  }
  const json& plausible = member(ck, "plausible", file, "clock");
  auto param = [&](const char* name) {
    const double v = number(ck, name, file, "clock");
    const std::string key = std::string("clock.plausible.") + name;
    const json& r = member(plausible, name, file, "clock.plausible");
    if (!r.is_array() || r.size() != 2 || !r[0].is_number() || !r[1].is_number() ||
        r[0].get<double>() > r[1].get<double>()) {
      throw TableError(file, key, "expected [low, high]");
    }
    if (v < r[0].get<double>() || v > r[1].get<double>()) {
      throw TableError(file, std::string("clock.") + name,
                       fmtNum(v) + " is outside its plausible range [" +
                           fmtNum(r[0].get<double>()) + ", " + fmtNum(r[1].get<double>()) + "]");
    }
    return v;
  };
  const double ff_fj = param("flip_flop_fj");
  const double share = param("register_area_share");
  const double clocked = param("clocked_share");
  const double dff_mm2 = area_model.cellMm2("dff");
  if (dff_mm2 <= 0) throw TableError(area_model.source(), "units_um2.dff", "must be > 0");
  const double ff_pj = ff_fj * 1e-3 * t.node_factor;
  const double per_mm2 = share / dff_mm2 * clocked * ff_pj;
  t.clock_pj_per_cycle_per_logic_mm2 = per_mm2;
  t.clock_provenance += "; derived: " + fmtNum(share) + " of the logic area in flip-flops of " +
                        fmtNum(dff_mm2 * 1e6) + " um2 = " + fmtNum(share / dff_mm2) + " per mm2, " +
                        fmtNum(clocked) + " of them clocked, " + fmtNum(ff_fj) +
                        " fJ each at the reference node x " + fmtNum(t.node_factor) + " = " +
                        fmtNum(per_mm2) + " pJ per cycle per mm2";
  return per_mm2;
}

// Accelerator-level clock gating: an accelerator engine's registers take the clock in every
// cycle of the phase, busy or not, so its idle state costs the clock of its active state.
void clockWholePhase(const AreaBreakdown& area, EnergyTable& t) {
  for (const ComponentArea& c : area.components) {
    if (!c.accelerator) continue;
    const StateEnergy* active = t.findState(c.component, PowerState::kActive);
    const StateEnergy* idle = t.findState(c.component, PowerState::kIdle);
    if (!active || !idle) continue;
    StateEnergy e = *idle;
    e.clock_pj_per_cycle = active->clock_pj_per_cycle;
    e.provenance +=
        "; the accelerator's clock runs through the whole phase "
        "(power.arch.clock_gating = accelerator): the active state's clock";
    t.setState(std::move(e));
  }
}

// Every component with actions needs both power states, so leakage is never silently 0.
void checkStatesComplete(const EnergyTable& t, const std::string& file) {
  for (const std::string& comp : t.components()) {
    for (PowerState st : {PowerState::kActive, PowerState::kIdle}) {
      if (!t.findState(comp, st)) {
        throw TableError(file, "states", "missing row for " + comp + " " + powerStateName(st));
      }
    }
  }
}

}  // namespace

EnergyTable loadEnergyTable(const std::filesystem::path& path, const Architecture& arch) {
  const std::string file = path.string();
  const json j = parseFile(path);
  if (text(j, "format", file, "") != "gleanmer-power-corner/1") {
    throw TableError(file, "format", "expected \"gleanmer-power-corner/1\"");
  }
  EnergyTable t;
  t.source = file;
  t.architecture = arch;
  t.files[file] = fileHash(path);
  readCorner(j, file, t);

  const std::filesystem::path dir = path.parent_path();
  const std::filesystem::path actions_file = dir / text(j, "actions_file", file, "");
  const std::filesystem::path area_file = dir / text(j, "area_file", file, "");
  const DatapathLibrary lib = DatapathLibrary::load(actions_file);
  const AreaModel area_model = AreaModel::load(area_file);
  t.files[actions_file.string()] = fileHash(actions_file);
  t.files[area_file.string()] = fileHash(area_file);
  const AreaBreakdown area = area_model.evaluate(arch);
  readScaling(j, file, lib, t);

  const json& pi = member(j, "peripheral_idle", file, "");
  t.peripheral_idle_mw = number(pi, "mw", file, "peripheral_idle");
  t.peripheral_provenance = text(pi, "provenance", file, "peripheral_idle");
  AreaDensities density;
  const json& lk = member(j, "leakage", file, "");
  density.logic_leak = number(lk, "logic_mw_per_mm2", file, "leakage");
  density.sram_leak = number(lk, "sram_mw_per_mm2", file, "leakage");
  t.leakage_provenance = text(lk, "provenance", file, "leakage");
  density.clock = readClock(member(j, "clock", file, ""), file, area_model, t);

  const ActionDerivation derive(lib, arch, t, actions_file);
  for (const ActionRecipe& r : lib.actions())
    t.setAction(derive(r));
  applyOverrides(j, file, t);

  const json& states = member(j, "states", file, "");
  if (!states.is_array()) throw TableError(file, "states", "expected an array");
  for (std::size_t i = 0; i < states.size(); ++i) {
    const std::string key = "states[" + std::to_string(i) + "]";
    t.setState(readState(states[i], key, file, t, area, area_file, density));
  }
  checkStatesComplete(t, file);
  if (arch.clock_gating == ClockGating::kAccelerator) clockWholePhase(area, t);
  return t;
}

}  // namespace gleanmer::power
