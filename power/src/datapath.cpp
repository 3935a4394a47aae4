#include "gleanmer/power/datapath.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <set>
#include <sstream>

#include "gleanmer/config/json_reader.h"
#include "gleanmer/power/activity.h"
#include "gleanmer/power/table_error.h"

namespace gleanmer::power {

using json = nlohmann::json;

namespace table_json {

json parseFile(const std::filesystem::path& file) {
  try {
    return config::readJsonFile(file, "file");
  } catch (const config::JsonInputError& e) {
    // The reader's message starts with the file name; TableError adds it again.
    std::string what = e.what();
    const std::string prefix = file.string() + ": ";
    if (what.rfind(prefix, 0) == 0) what = what.substr(prefix.size());
    throw TableError(file.string(), "", what);
  }
}

const json& member(const json& obj, const std::string& name, const std::string& file,
                   const std::string& key) {
  if (!obj.is_object()) throw TableError(file, key, "expected an object");
  auto it = obj.find(name);
  if (it == obj.end()) {
    throw TableError(file, key.empty() ? name : key + "." + name, "missing");
  }
  return *it;
}

double number(const json& obj, const std::string& name, const std::string& file,
              const std::string& key) {
  const json& v = member(obj, name, file, key);
  const std::string k = key.empty() ? name : key + "." + name;
  if (!v.is_number()) throw TableError(file, k, "expected a number, got " + v.dump());
  const double d = v.get<double>();
  if (!std::isfinite(d)) throw TableError(file, k, "expected a finite number");
  return d;
}

std::string text(const json& obj, const std::string& name, const std::string& file,
                 const std::string& key) {
  const json& v = member(obj, name, file, key);
  if (!v.is_string()) {
    throw TableError(file, key.empty() ? name : key + "." + name,
                     "expected a string, got " + v.dump());
  }
  return v.get<std::string>();
}

std::string optionalText(const json& obj, const std::string& name, const std::string& file,
                         const std::string& key) {
  if (!obj.is_object() || !obj.contains(name)) return {};
  return text(obj, name, file, key);
}

Quantity quantity(const json& v, const std::string& file, const std::string& key) {
  Quantity q;
  if (v.is_number()) {
    q.value = v.get<double>();
    if (!std::isfinite(q.value) || q.value < 0) {
      throw TableError(file, key, "expected a non-negative number");
    }
    return q;
  }
  if (v.is_string()) {
    q.name = v.get<std::string>();
    const auto& names = Architecture::quantityNames();
    if (!Architecture::isStructureKey(q.name) &&
        std::find(names.begin(), names.end(), q.name) == names.end()) {
      throw TableError(file, key, "unknown architecture quantity '" + q.name + "'");
    }
    return q;
  }
  throw TableError(file, key, "expected a number or a quantity name, got " + v.dump());
}

std::string fnv1aHex(const std::string& bytes) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : bytes) {
    h ^= c;
    h *= 1099511628211ull;
  }
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

std::string fileHash(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return fnv1aHex(ss.str());
}

}  // namespace table_json

double Quantity::resolve(const Architecture& arch) const {
  return name.empty() ? value : arch.quantity(name);
}

std::string Quantity::text() const {
  if (!name.empty()) return name;
  std::ostringstream os;
  os << value;
  return os.str();
}

namespace {

using namespace table_json;

// Resolves "pj_of" chains with cycle detection.
double resolvePrimitive(const std::string& name, const json& defs, const std::string& file,
                        std::map<std::string, double>& done, std::set<std::string>& stack) {
  if (auto it = done.find(name); it != done.end()) return it->second;
  const std::string key = "primitives." + name;
  if (!defs.contains(name)) throw TableError(file, key, "unknown primitive");
  if (stack.count(name)) throw TableError(file, key, "pj_of cycle");
  stack.insert(name);
  const json& def = defs.at(name);
  if (!def.is_object()) throw TableError(file, key, "expected an object");
  double pj = 0;
  const bool has_pj = def.contains("pj");
  const bool has_of = def.contains("pj_of");
  if (has_pj == has_of) throw TableError(file, key, "needs exactly one of pj, pj_of");
  if (has_pj) {
    pj = number(def, "pj", file, key);
  } else {
    const json& of = def.at("pj_of");
    if (!of.is_object() || of.empty()) {
      throw TableError(file, key + ".pj_of", "expected an object {primitive: factor}");
    }
    for (const auto& [other, factor] : of.items()) {
      if (!factor.is_number()) {
        throw TableError(file, key + ".pj_of." + other, "expected a number");
      }
      pj += factor.get<double>() * resolvePrimitive(other, defs, file, done, stack);
    }
  }
  if (pj < 0) throw TableError(file, key, "negative energy");
  stack.erase(name);
  done[name] = pj;
  return pj;
}

}  // namespace

std::string genericToFormat(const std::string& op, gmmap::NumberFormat format) {
  if (op.rfind("fp_", 0) != 0) return op;
  return (format == gmmap::NumberFormat::kFloat19 ? "fp19_" : "fp32_") + op.substr(3);
}

DatapathLibrary DatapathLibrary::load(const std::filesystem::path& path) {
  const std::string file = path.string();
  const json j = parseFile(path);
  DatapathLibrary lib;
  lib.source_ = file;
  if (text(j, "format", file, "") != "gleanmer-power-actions/1") {
    throw TableError(file, "format", "expected \"gleanmer-power-actions/1\"");
  }
  const json& ref = member(j, "reference", file, "");
  lib.reference_node_nm_ = number(ref, "node_nm", file, "reference");
  lib.reference_vdd_ = number(ref, "vdd_v", file, "reference");

  const json& prims = member(j, "primitives", file, "");
  if (!prims.is_object()) throw TableError(file, "primitives", "expected an object");
  std::map<std::string, double> done;
  for (const auto& [name, def] : prims.items()) {
    if (!isValidName(name)) throw TableError(file, "primitives." + name, "malformed name");
    std::set<std::string> stack;
    Primitive p;
    p.name = name;
    p.pj = resolvePrimitive(name, prims, file, done, stack);
    p.provenance = text(def, "provenance", file, "primitives." + name);
    lib.primitives_[name] = p;
  }

  const json& sram = member(j, "sram", file, "");
  lib.sram_pj_64b_8kb_ = number(sram, "pj_64b_8kb", file, "sram");
  lib.sram_exponent_ = number(sram, "capacity_exponent", file, "sram");
  lib.sram_provenance_ = text(sram, "provenance", file, "sram");
  const json& wire = member(j, "wire", file, "");
  lib.wire_ff_per_um_ = number(wire, "ff_per_um", file, "wire");
  lib.wire_activity_ = number(wire, "activity", file, "wire");
  lib.wire_provenance_ = text(wire, "provenance", file, "wire");

  if (j.contains("macros")) {
    const json& macros = j.at("macros");
    if (!macros.is_object()) throw TableError(file, "macros", "expected an object");
    for (const auto& [name, def] : macros.items()) {
      const std::string key = "macros." + name;
      if (!isValidName(name)) throw TableError(file, key, "malformed name");
      if (lib.primitives_.count(name)) throw TableError(file, key, "shadows a primitive");
      lib.macros_[name] = member(def, "ops", file, key);
    }
  }

  const json& actions = member(j, "actions", file, "");
  if (!actions.is_array()) throw TableError(file, "actions", "expected an array");
  std::set<std::pair<std::string, std::string>> seen;
  for (std::size_t i = 0; i < actions.size(); ++i) {
    const json& a = actions[i];
    const std::string key = "actions[" + std::to_string(i) + "]";
    ActionRecipe r;
    r.component = text(a, "component", file, key);
    r.action = text(a, "action", file, key);
    const std::string rkey = "actions." + r.component + "." + r.action;
    if (!isValidName(r.component)) throw TableError(file, key + ".component", "malformed name");
    if (!isValidName(r.action)) throw TableError(file, key + ".action", "malformed name");
    if (!seen.insert({r.component, r.action}).second) throw TableError(file, rkey, "duplicate");
    r.per = text(a, "per", file, rkey);
    r.note = optionalText(a, "note", file, rkey);
    bool any = false;
    if (a.contains("ops")) {
      r.ops = a.at("ops");
      if (!r.ops.is_object()) throw TableError(file, rkey + ".ops", "expected an object");
      any = true;
    }
    if (a.contains("sram")) {
      const json& s = a.at("sram");
      if (!s.is_array()) throw TableError(file, rkey + ".sram", "expected an array");
      for (std::size_t k = 0; k < s.size(); ++k) {
        const std::string skey = rkey + ".sram[" + std::to_string(k) + "]";
        SramAccess acc;
        acc.buffer = text(s[k], "buffer", file, skey);
        const auto& names = Architecture::bufferNames();
        if (std::find(names.begin(), names.end(), acc.buffer) == names.end()) {
          throw TableError(file, skey + ".buffer", "unknown buffer '" + acc.buffer + "'");
        }
        acc.bits = quantity(member(s[k], "bits", file, skey), file, skey + ".bits");
        acc.count = quantity(member(s[k], "count", file, skey), file, skey + ".count");
        r.sram.push_back(acc);
      }
      any = true;
    }
    if (a.contains("wire")) {
      const json& w = a.at("wire");
      WireTransfer t;
      t.bits = quantity(member(w, "bits", file, rkey + ".wire"), file, rkey + ".wire.bits");
      t.mm = quantity(member(w, "mm", file, rkey + ".wire"), file, rkey + ".wire.mm");
      r.wire = t;
      any = true;
    }
    if (a.contains("pj")) {
      if (any) throw TableError(file, rkey + ".pj", "a literal pj excludes ops/sram/wire");
      r.pj = number(a, "pj", file, rkey);
      r.provenance = text(a, "provenance", file, rkey);
      any = true;
    }
    if (!any) throw TableError(file, rkey, "needs ops, sram, wire or pj");
    lib.actions_.push_back(std::move(r));
  }
  // Expand every recipe once in both formats so that unknown ops fail at load time.
  for (const ActionRecipe& r : lib.actions_) {
    for (auto fmt : {gmmap::NumberFormat::kFloat32, gmmap::NumberFormat::kFloat19}) {
      lib.expand(r.ops, fmt, "actions." + r.component + "." + r.action + ".ops");
    }
  }
  return lib;
}

const ActionRecipe* DatapathLibrary::findAction(const std::string& component,
                                                const std::string& action) const {
  for (const ActionRecipe& r : actions_)
    if (r.component == component && r.action == action) return &r;
  return nullptr;
}

double DatapathLibrary::sramPj(double kb, double bits) const {
  if (kb <= 0) return 0;
  return sram_pj_64b_8kb_ * (bits / 64.0) * std::pow(kb / 8.0, sram_exponent_);
}

double DatapathLibrary::wirePj(double bits, double mm) const {
  // fF/um * 1000 um/mm * mm = fF; * V^2 = fJ; /1000 = pJ.
  return bits * wire_activity_ * wire_ff_per_um_ * 1000.0 * mm * reference_vdd_ * reference_vdd_ /
         1000.0;
}

void DatapathLibrary::expandInto(const json& ops, gmmap::NumberFormat format, double scale,
                                 OpCounts& out, const std::string& where, int depth) const {
  if (depth > 16) throw TableError(source_, where, "macro nesting too deep (cycle?)");
  if (!ops.is_object()) throw TableError(source_, where, "expected an object");
  for (const auto& [raw, count] : ops.items()) {
    const std::string key = where + "." + raw;
    if (!count.is_number() || count.get<double>() < 0) {
      throw TableError(source_, key, "expected a non-negative count");
    }
    const double n = scale * count.get<double>();
    if (auto m = macros_.find(raw); m != macros_.end()) {
      expandInto(m->second, format, n, out, "macros." + raw + ".ops", depth + 1);
      continue;
    }
    const std::string op = genericToFormat(raw, format);
    if (!primitives_.count(op)) throw TableError(source_, key, "unknown primitive or macro");
    out[op] += n;
  }
}

OpCounts DatapathLibrary::expand(const json& ops, gmmap::NumberFormat format,
                                 const std::string& where) const {
  OpCounts out;
  expandInto(ops, format, 1.0, out, where, 0);
  return out;
}

OpCounts DatapathLibrary::expandAction(const ActionRecipe& r, const Architecture& arch) const {
  return expand(r.ops, arch.datapathFormat(r.component),
                "actions." + r.component + "." + r.action + ".ops");
}

}  // namespace gleanmer::power
