#include "gleanmer/power/area_model.h"

#include <algorithm>
#include <set>

#include "gleanmer/power/table_error.h"

namespace gleanmer::power {

using json = nlohmann::json;
using namespace table_json;

const ComponentArea* AreaBreakdown::find(const std::string& component) const {
  for (const ComponentArea& c : components)
    if (c.component == component) return &c;
  return nullptr;
}

namespace {

double resolveUnit(const std::string& name, const json& defs, const std::string& file,
                   std::map<std::string, double>& done, std::set<std::string>& stack) {
  if (auto it = done.find(name); it != done.end()) return it->second;
  const std::string key = "units_um2." + name;
  if (!defs.contains(name)) throw TableError(file, key, "unknown unit");
  if (stack.count(name)) throw TableError(file, key, "um2_of cycle");
  stack.insert(name);
  const json& def = defs.at(name);
  double um2 = 0;
  const bool has_v = def.is_object() && def.contains("um2");
  const bool has_of = def.is_object() && def.contains("um2_of");
  if (has_v == has_of) throw TableError(file, key, "needs exactly one of um2, um2_of");
  if (has_v) {
    um2 = number(def, "um2", file, key);
  } else {
    const json& of = def.at("um2_of");
    if (!of.is_object() || of.empty())
      throw TableError(file, key + ".um2_of", "expected an object");
    for (const auto& [other, factor] : of.items()) {
      if (!factor.is_number())
        throw TableError(file, key + ".um2_of." + other, "expected a number");
      um2 += factor.get<double>() * resolveUnit(other, defs, file, done, stack);
    }
  }
  if (um2 < 0) throw TableError(file, key, "negative area");
  stack.erase(name);
  done[name] = um2;
  return um2;
}

// A row's "when": every key an Architecture::toJson key or a structure key (a configuration key
// with a dot that Architecture::structure holds at evaluation), every value a string.
std::map<std::string, std::string> conditions(const json& row, const std::string& file,
                                              const std::string& key) {
  std::map<std::string, std::string> out;
  if (!row.contains("when")) return out;
  const json& w = row.at("when");
  if (!w.is_object()) throw TableError(file, key + ".when", "expected an object");
  const nlohmann::ordered_json knobs = Architecture{}.toJson();
  for (const auto& [wk, wv] : w.items()) {
    if (!wv.is_string()) throw TableError(file, key + ".when." + wk, "expected a string");
    if (!knobs.contains(wk) && wk.find('.') == std::string::npos) {
      throw TableError(file, key + ".when." + wk, "unknown architecture key");
    }
    out[wk] = wv.get<std::string>();
  }
  return out;
}

// Whether `key` has `value` in `arch`: an Architecture::toJson knob by its text, a structure
// key by its number ("true"/"false" for flags, stored as 1/0).
bool conditionHolds(const std::string& key, const std::string& value,
                    const nlohmann::ordered_json& knobs, const Architecture& arch,
                    const std::string& file, const std::string& component) {
  if (knobs.contains(key)) {
    const auto& v = knobs.at(key);
    return (v.is_string() ? v.get<std::string>() : v.dump()) == value;
  }
  const auto it = arch.structure.find(key);
  if (it == arch.structure.end()) {
    throw TableError(file, "components." + component,
                     "unknown structure key '" + key + "' in a condition");
  }
  if (value == "true") return it->second != 0;
  if (value == "false") return it->second == 0;
  const json number = json::parse(value, nullptr, false);
  if (!number.is_number()) {
    throw TableError(file, "components." + component,
                     "condition on '" + key + "': expected true, false or a number");
  }
  return number.get<double>() == it->second;
}

}  // namespace

AreaModel AreaModel::load(const std::filesystem::path& path) {
  const std::string file = path.string();
  const json j = parseFile(path);
  if (text(j, "format", file, "") != "gleanmer-power-area/1") {
    throw TableError(file, "format", "expected \"gleanmer-power-area/1\"");
  }
  const std::filesystem::path actions = path.parent_path() / text(j, "actions_file", file, "");
  AreaModel m;
  m.library_ = DatapathLibrary::load(actions);
  m.source_ = file;

  const json& ls = member(j, "logic_scaling", file, "");
  m.logic_factor_ = number(ls, "factor", file, "logic_scaling");
  m.provenance_["logic_scaling"] = text(ls, "provenance", file, "logic_scaling");
  const json& ov = member(j, "logic_overhead", file, "");
  m.logic_overhead_ = number(ov, "factor", file, "logic_overhead");
  m.provenance_["logic_overhead"] = text(ov, "provenance", file, "logic_overhead");
  const json& sram = member(j, "sram", file, "");
  m.sram_mm2_per_kb_ = number(sram, "mm2_per_kb", file, "sram");
  m.provenance_["sram"] = text(sram, "provenance", file, "sram");

  const json& units = member(j, "units_um2", file, "");
  if (!units.is_object()) throw TableError(file, "units_um2", "expected an object");
  std::map<std::string, double> done;
  for (const auto& [name, def] : units.items()) {
    std::set<std::string> stack;
    m.unit_um2_[name] = resolveUnit(name, units, file, done, stack);
    m.provenance_["unit:" + name] = text(def, "provenance", file, "units_um2." + name);
  }

  const json& acc = member(j, "accelerator", file, "");
  if (!acc.is_array()) throw TableError(file, "accelerator", "expected an array of components");
  for (const json& c : acc) {
    if (!c.is_string()) throw TableError(file, "accelerator", "expected component names");
    m.accelerator_.push_back(c.get<std::string>());
  }

  const json& comps = member(j, "components", file, "");
  if (!comps.is_array()) throw TableError(file, "components", "expected an array");
  const auto& buffer_names = Architecture::bufferNames();
  for (std::size_t i = 0; i < comps.size(); ++i) {
    const json& c = comps[i];
    ComponentDef d;
    d.name = text(c, "component", file, "components[" + std::to_string(i) + "]");
    const std::string key = "components." + d.name;
    m.provenance_["component:" + d.name] = text(c, "provenance", file, key);
    if (c.contains("logic_mm2")) d.logic_mm2 = number(c, "logic_mm2", file, key);
    if (c.contains("datapaths")) {
      const json& dps = c.at("datapaths");
      if (!dps.is_array()) throw TableError(file, key + ".datapaths", "expected an array");
      for (std::size_t k = 0; k < dps.size(); ++k) {
        const std::string dkey = key + ".datapaths[" + std::to_string(k) + "]";
        DatapathRef r;
        r.action = text(dps[k], "action", file, dkey);
        if (!m.library_.findAction(d.name, r.action)) {
          throw TableError(file, dkey + ".action",
                           "no recipe " + d.name + "." + r.action + " in " + actions.string());
        }
        if (dps[k].contains("copies")) {
          r.copies = quantity(dps[k].at("copies"), file, dkey + ".copies");
        }
        r.when = conditions(dps[k], file, dkey);
        d.datapaths.push_back(r);
      }
    }
    if (c.contains("units")) {
      const json& us = c.at("units");
      if (!us.is_array()) throw TableError(file, key + ".units", "expected an array");
      for (std::size_t k = 0; k < us.size(); ++k) {
        const std::string ukey = key + ".units[" + std::to_string(k) + "]";
        UnitRef u;
        u.unit = text(us[k], "unit", file, ukey);
        u.count = quantity(member(us[k], "count", file, ukey), file, ukey + ".count");
        u.when = conditions(us[k], file, ukey);
        for (auto fmt : {gmmap::NumberFormat::kFloat32, gmmap::NumberFormat::kFloat19}) {
          if (!m.unit_um2_.count(genericToFormat(u.unit, fmt))) {
            throw TableError(file, ukey + ".unit", "no unit area for '" + u.unit + "'");
          }
        }
        d.units.push_back(u);
      }
    }
    if (d.logic_mm2 >= 0 && !d.datapaths.empty()) {
      throw TableError(file, key, "logic_mm2 and datapaths are exclusive");
    }
    if (c.contains("buffers")) {
      const json& bs = c.at("buffers");
      if (!bs.is_array()) throw TableError(file, key + ".buffers", "expected an array");
      for (const json& b : bs) {
        if (!b.is_string() || std::find(buffer_names.begin(), buffer_names.end(),
                                        b.get<std::string>()) == buffer_names.end()) {
          throw TableError(file, key + ".buffers", "unknown buffer " + b.dump());
        }
        d.buffers.push_back(b.get<std::string>());
      }
    }
    m.components_.push_back(std::move(d));
  }
  for (const std::string& a : m.accelerator_) {
    const bool known = std::any_of(m.components_.begin(), m.components_.end(),
                                   [&](const ComponentDef& d) { return d.name == a; });
    if (!known) throw TableError(file, "accelerator", "unknown component '" + a + "'");
  }
  // Every primitive a datapath can use (both formats) needs a unit area.
  for (const ComponentDef& d : m.components_) {
    for (const DatapathRef& r : d.datapaths) {
      const ActionRecipe* rec = m.library_.findAction(d.name, r.action);
      for (auto fmt : {gmmap::NumberFormat::kFloat32, gmmap::NumberFormat::kFloat19}) {
        for (const auto& [op, n] : m.library_.expand(rec->ops, fmt, "")) {
          if (!m.unit_um2_.count(op)) {
            throw TableError(file, "units_um2." + op,
                             "missing (used by " + d.name + "." + r.action + ")");
          }
        }
      }
    }
  }
  return m;
}

std::vector<std::string> AreaModel::components() const {
  std::vector<std::string> out;
  for (const ComponentDef& d : components_)
    out.push_back(d.name);
  return out;
}

double AreaModel::cellMm2(const std::string& unit) const {
  auto it = unit_um2_.find(unit);
  if (it == unit_um2_.end()) throw TableError(source_, "units_um2." + unit, "unknown unit");
  return it->second * 1e-6 * logic_factor_;
}

namespace {

// A copy count or unit count of the area table, for `arch`; an unknown structure key (an
// Architecture the platform did not fill) names the component.
double copiesOf(const Quantity& q, const Architecture& arch, const std::string& file,
                const std::string& component) {
  try {
    return q.resolve(arch);
  } catch (const std::out_of_range& e) {
    throw TableError(file, "components." + component, e.what());
  }
}

}  // namespace

AreaBreakdown AreaModel::evaluate(const Architecture& arch) const {
  AreaBreakdown out;
  const nlohmann::ordered_json knobs = arch.toJson();
  for (const ComponentDef& d : components_) {
    ComponentArea c;
    c.component = d.name;
    c.accelerator =
        std::find(accelerator_.begin(), accelerator_.end(), d.name) != accelerator_.end();
    if (d.logic_mm2 >= 0) {
      c.logic_mm2 = d.logic_mm2;
      c.parts.push_back({"logic", "literal", d.logic_mm2, 0});
    }
    const gmmap::NumberFormat fmt = arch.datapathFormat(d.name);
    auto holds = [&](const std::map<std::string, std::string>& when) {
      for (const auto& [k, v] : when) {
        if (!conditionHolds(k, v, knobs, arch, source_, d.name)) return false;
      }
      return true;
    };
    for (const DatapathRef& r : d.datapaths) {
      if (!holds(r.when)) continue;
      const ActionRecipe* rec = library_.findAction(d.name, r.action);
      double um2 = 0;
      for (const auto& [op, n] : library_.expand(rec->ops, fmt, ""))
        um2 += n * unit_um2_.at(op);
      const double mm2 =
          copiesOf(r.copies, arch, source_, d.name) * um2 * 1e-6 * logic_factor_ * (1 + logic_overhead_);
      c.logic_mm2 += mm2;
      c.parts.push_back({r.action, "datapath", mm2, 0});
    }
    for (const UnitRef& u : d.units) {
      if (!holds(u.when)) continue;
      const std::string op = genericToFormat(u.unit, fmt);
      const double mm2 = copiesOf(u.count, arch, source_, d.name) * unit_um2_.at(op) * 1e-6 *
                         logic_factor_ * (1 + logic_overhead_);
      c.logic_mm2 += mm2;
      c.parts.push_back({op + " units", "unit", mm2, 0});
    }
    for (const std::string& b : d.buffers) {
      const double kb = arch.bufferKb(b);
      const double mm2 = kb * sram_mm2_per_kb_;
      c.sram_kb += kb;
      c.sram_mm2 += mm2;
      c.parts.push_back({b, "buffer", mm2, kb});
    }
    out.total_mm2 += c.totalMm2();
    out.logic_mm2 += c.logic_mm2;
    out.sram_mm2 += c.sram_mm2;
    out.sram_kb += c.sram_kb;
    if (c.accelerator) out.accelerator_mm2 += c.totalMm2();
    out.components.push_back(std::move(c));
  }
  if (auto it = unit_um2_.find("nand2"); it != unit_um2_.end() && it->second > 0)
    out.gate_equivalents = out.logic_mm2 / cellMm2("nand2");
  return out;
}

std::vector<AreaStep> AreaModel::fig7cSteps(const Architecture& chip) const {
  std::vector<AreaStep> steps;
  // The baseline is the chip with the three approximations undone; every other knob and the
  // structural description stay the chip's.
  Architecture a = chip;
  a.fgbg_method = FgbgMethod::kSegments;
  a.ss_interleave_rows = 4;
  a.number_format = gmmap::NumberFormat::kFloat32;
  steps.push_back({"Baseline (free bases from segments, 4-row SS interleave, float32)", a, {}, 0});
  a.fgbg_method = FgbgMethod::kGaussians;
  steps.push_back({"+ FGBG from occupied Gaussians", a, {}, 0});
  a.ss_interleave_rows = 1;
  steps.push_back({"+ 1-cycle slope approximation (1 row buffered)", a, {}, 0});
  a.number_format = gmmap::NumberFormat::kFloat19;
  steps.push_back({"+ 19-bit Gaussians (covariance 32-bit)", a, {}, 0});
  for (AreaStep& s : steps)
    s.area = evaluate(s.arch);
  const double base = steps.front().area.accelerator_mm2;
  for (AreaStep& s : steps)
    s.reduction = base > 0 ? 1.0 - s.area.accelerator_mm2 / base : 0;
  return steps;
}

}  // namespace gleanmer::power
