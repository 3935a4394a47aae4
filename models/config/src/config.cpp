#include "gleanmer/config/config.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <sstream>

#include "gleanmer/config/json_reader.h"

namespace gleanmer::config {

using nlohmann::json;

namespace {

const char* typeName(ParamType t) {
  switch (t) {
    case ParamType::kInt:
      return "integer";
    case ParamType::kFloat:
      return "number";
    case ParamType::kBool:
      return "boolean";
    case ParamType::kString:
      return "string";
  }
  return "?";
}

std::string formatNumber(double v) {
  std::ostringstream os;
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  os << std::setprecision(12) << v;
  return os.str();
}

std::string describe(const json& v) {
  return v.is_string() ? v.get<std::string>() : v.dump();
}

std::string valueText(const json& v) {
  return v.is_number_float() ? formatNumber(v.get<double>()) : describe(v);
}

// Empty if `v` (of the spec's JSON type) satisfies the spec, else why not.
std::string violation(const ParamSpec& spec, const json& v) {
  switch (spec.type) {
    case ParamType::kInt: {
      if (!v.is_number_integer()) return "expected an integer";
      const double d = v.get<double>();
      if (d < spec.min || d > spec.max) {
        return "out of range [" + formatNumber(spec.min) + ", " + formatNumber(spec.max) + "]";
      }
      if (spec.power_of_two) {
        const auto u = static_cast<std::uint64_t>(d);
        if (u == 0 || (u & (u - 1)) != 0) return "expected a power of two";
      }
      return "";
    }
    case ParamType::kFloat: {
      if (!v.is_number()) return "expected a number";
      const double d = v.get<double>();
      if (!std::isfinite(d) || d < spec.min || d > spec.max) {
        return "out of range [" + formatNumber(spec.min) + ", " + formatNumber(spec.max) + "]";
      }
      return "";
    }
    case ParamType::kBool:
      return v.is_boolean() ? "" : "expected true or false";
    case ParamType::kString: {
      if (!v.is_string()) return "expected a string";
      if (spec.choices.empty()) return "";
      std::string list;
      for (const std::string& c : spec.choices) {
        if (c == v.get<std::string>()) return "";
        list += (list.empty() ? "" : ", ") + c;
      }
      return "expected one of " + list;
    }
  }
  return "unknown type";
}

std::string rangeText(const ParamSpec& spec, const char* separator) {
  std::string range;
  if (spec.type == ParamType::kInt || spec.type == ParamType::kFloat) {
    range = "[" + formatNumber(spec.min) + ", " + formatNumber(spec.max) + "]";
  } else if (!spec.choices.empty()) {
    for (const std::string& c : spec.choices)
      range += (range.empty() ? "{" : separator) + c;
    range += "}";
  }
  return range;
}

}  // namespace

namespace {

ParamSpec numberParam(std::string key, ParamType type, nlohmann::json def, std::string unit,
                      double min, double max, std::string description) {
  ParamSpec s;
  s.key = std::move(key);
  s.type = type;
  s.default_value = std::move(def);
  s.unit = std::move(unit);
  s.min = min;
  s.max = max;
  s.description = std::move(description);
  return s;
}

}  // namespace

ParamSpec intParam(std::string key, std::int64_t def, std::string unit, double min, double max,
                   std::string description) {
  return numberParam(std::move(key), ParamType::kInt, def, std::move(unit), min, max,
                     std::move(description));
}

ParamSpec floatParam(std::string key, double def, std::string unit, double min, double max,
                     std::string description) {
  return numberParam(std::move(key), ParamType::kFloat, def, std::move(unit), min, max,
                     std::move(description));
}

ParamSpec pow2Param(std::string key, std::int64_t def, std::string unit, double min, double max,
                    std::string description) {
  ParamSpec s = intParam(std::move(key), def, std::move(unit), min, max, std::move(description));
  s.power_of_two = true;
  return s;
}

ParamSpec boolParam(std::string key, bool def, std::string description) {
  ParamSpec s;
  s.key = std::move(key);
  s.type = ParamType::kBool;
  s.default_value = def;
  s.description = std::move(description);
  return s;
}

ParamSpec choiceParam(std::string key, std::string def, std::vector<std::string> choices,
                      std::string description) {
  ParamSpec s;
  s.key = std::move(key);
  s.type = ParamType::kString;
  s.default_value = std::move(def);
  s.choices = std::move(choices);
  s.description = std::move(description);
  return s;
}

ParamRegistry::ParamRegistry(const std::vector<ParamSpec>& specs) {
  for (const ParamSpec& s : specs)
    add(s);
}

void ParamRegistry::add(ParamSpec spec) {
  if (specs_.count(spec.key) != 0) {
    throw std::logic_error("parameter '" + spec.key + "' declared twice");
  }
  for (const auto& [key, other] : specs_) {
    // "a.b" and "a.b.c" cannot both be parameters (a JSON value cannot be both).
    if (key.rfind(spec.key + ".", 0) == 0 || spec.key.rfind(key + ".", 0) == 0) {
      throw std::logic_error("parameter '" + spec.key + "' clashes with '" + key + "'");
    }
  }
  const std::string why = violation(spec, spec.default_value);
  if (!why.empty()) {
    throw std::logic_error("parameter '" + spec.key + "': default " + describe(spec.default_value) +
                           ": " + why);
  }
  if (spec.hasPlausibleRange()) {
    const double lo = spec.plausible_min;
    const double hi = spec.plausible_max;
    const bool numeric = spec.type == ParamType::kInt || spec.type == ParamType::kFloat;
    if (!numeric || !(lo <= hi) || lo < spec.min || hi > spec.max ||
        spec.plausible_reason.empty()) {
      throw std::logic_error("parameter '" + spec.key +
                             "': a plausible range must be numeric, ordered, inside the valid "
                             "range and give its reason");
    }
    const double d = spec.default_value.get<double>();
    if (d < lo || d > hi) {
      throw std::logic_error("parameter '" + spec.key + "': default " +
                             describe(spec.default_value) + " outside its plausible range");
    }
  }
  const std::string key = spec.key;
  specs_.emplace(key, std::move(spec));
}

void ParamRegistry::add(const std::vector<ParamSpec>& specs) {
  for (const ParamSpec& s : specs)
    add(s);
}

const ParamSpec* ParamRegistry::find(const std::string& key) const {
  auto it = specs_.find(key);
  return it == specs_.end() ? nullptr : &it->second;
}

namespace {

// Edit distance (insertions, deletions, substitutions), one row at a time.
std::size_t editDistance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = up;
    }
  }
  return row[b.size()];
}

std::string lastPart(const std::string& key) {
  const auto dot = key.rfind('.');
  return dot == std::string::npos ? key : key.substr(dot + 1);
}

}  // namespace

std::string ParamRegistry::suggestion(const std::string& key) const {
  // A typo: the closest key within a quarter of its length (at least 2 edits).
  std::string best;
  std::size_t best_d = std::max<std::size_t>(2, key.size() / 4) + 1;
  for (const auto& [k, spec] : specs_) {
    const std::size_t d = editDistance(key, k);
    if (d < best_d) {
      best_d = d;
      best = k;
    }
  }
  if (!best.empty()) return " (did you mean '" + best + "'?)";
  // A key without (or with the wrong) section: the only declared key with the same last part.
  const std::string tail = lastPart(key);
  std::string only;
  for (const auto& [k, spec] : specs_) {
    if (lastPart(k) != tail) continue;
    if (!only.empty()) return "";
    only = k;
  }
  return only.empty() ? "" : " (did you mean '" + only + "'?)";
}

Config::Config(const ParamRegistry& registry) : registry_(registry) {
  for (const auto& [key, spec] : registry_.all()) {
    values_[key] = spec.default_value;
    sources_[key] = "default";
  }
}

void Config::setValue(const std::string& key, const json& v, const std::string& source) {
  const ParamSpec* spec = registry_.find(key);
  if (spec == nullptr) {
    throw ConfigError(source + ": unknown key '" + key + "'" + registry_.suggestion(key));
  }
  auto bad = [&](const std::string& why) {
    return ConfigError(source + ": key '" + key + "' = " + describe(v) + ": " + why);
  };
  json stored;
  switch (spec->type) {
    case ParamType::kInt: {
      if (!v.is_number()) throw bad(std::string("expected ") + typeName(spec->type));
      const double d = v.get<double>();
      if (!v.is_number_integer() && std::floor(d) != d) throw bad("expected an integer");
      if (d < spec->min || d > spec->max) {
        throw bad("out of range [" + formatNumber(spec->min) + ", " + formatNumber(spec->max) +
                  "]");
      }
      stored = v.is_number_unsigned() ? json(v.get<std::uint64_t>())
                                      : json(static_cast<std::int64_t>(d));
      if (spec->power_of_two) {
        const auto u = static_cast<std::uint64_t>(d);
        if (u == 0 || (u & (u - 1)) != 0) throw bad("expected a power of two");
      }
      break;
    }
    case ParamType::kFloat: {
      if (!v.is_number()) throw bad(std::string("expected ") + typeName(spec->type));
      const double d = v.get<double>();
      if (!std::isfinite(d) || d < spec->min || d > spec->max) {
        throw bad("out of range [" + formatNumber(spec->min) + ", " + formatNumber(spec->max) +
                  "]");
      }
      stored = d;
      break;
    }
    case ParamType::kBool:
      if (!v.is_boolean()) throw bad("expected true or false");
      stored = v;
      break;
    case ParamType::kString: {
      if (!v.is_string()) throw bad("expected a string");
      const std::string s = v.get<std::string>();
      if (!spec->choices.empty()) {
        bool ok = false;
        std::string list;
        for (const std::string& c : spec->choices) {
          ok = ok || c == s;
          list += (list.empty() ? "" : ", ") + c;
        }
        if (!ok) throw bad("expected one of " + list);
      }
      stored = s;
      break;
    }
  }
  values_[key] = stored;
  sources_[key] = source;
}

void Config::flatten(const json& j, const std::string& prefix, const std::string& source) {
  for (auto it = j.begin(); it != j.end(); ++it) {
    // A top-level "$..." member is a note about the file (e.g. "$provenance" of a fitted
    // layer), not a parameter.
    if (prefix.empty() && !it.key().empty() && it.key()[0] == '$') continue;
    const std::string key = prefix.empty() ? it.key() : prefix + "." + it.key();
    if (it->is_object()) {
      flatten(*it, key, source);
    } else {
      setValue(key, *it, source);
    }
  }
}

void Config::loadJson(const json& j, const std::string& source) {
  if (!j.is_object()) throw ConfigError(source + ": the configuration must be a JSON object");
  flatten(j, "", source);
}

void Config::loadFile(const std::string& path) {
  json j;
  try {
    j = readJsonFile(path, "configuration file");
  } catch (const JsonInputError& e) {
    throw ConfigError(e.what());
  }
  loadJson(j, path);
}

void Config::set(const std::string& assignment, const std::string& source) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0) {
    throw ConfigError(source + ": expected key=value, got '" + assignment + "'");
  }
  const std::string key = assignment.substr(0, eq);
  const std::string text = assignment.substr(eq + 1);
  const ParamSpec* spec = registry_.find(key);
  if (spec == nullptr) {
    throw ConfigError(source + ": unknown key '" + key + "'" + registry_.suggestion(key));
  }
  json v;
  switch (spec->type) {
    case ParamType::kInt:
    case ParamType::kFloat: {
      // Integers may be written in hex (0x...) or with an exponent (125e6).
      const bool hex = spec->type == ParamType::kInt && text.rfind("0x", 0) == 0;
      const std::string digits = hex ? text.substr(2) : text;
      std::size_t used = 0;
      try {
        if (hex) {
          v = std::stoull(digits, &used, 16);
        } else {
          const double d = std::stod(digits, &used);
          v = d;
          if (spec->type == ParamType::kInt && std::floor(d) == d && std::fabs(d) < 9e15) {
            v = static_cast<std::int64_t>(d);
          }
        }
      } catch (const std::exception&) {
        used = 0;
      }
      if (digits.empty() || used != digits.size()) {
        throw ConfigError(source + ": key '" + key + "' = " + text + ": expected " +
                          typeName(spec->type));
      }
      break;
    }
    case ParamType::kBool:
      if (text == "true" || text == "1") {
        v = true;
      } else if (text == "false" || text == "0") {
        v = false;
      } else {
        throw ConfigError(source + ": key '" + key + "' = " + text + ": expected true or false");
      }
      break;
    case ParamType::kString:
      v = text;
      break;
  }
  setValue(key, v, source);
}

const json& Config::value(const std::string& key, ParamType expected) const {
  const ParamSpec* spec = registry_.find(key);
  if (spec == nullptr) throw std::logic_error("no parameter '" + key + "' in the registry");
  if (spec->type != expected) {
    throw std::logic_error("parameter '" + key + "' is a " + typeName(spec->type) + ", read as " +
                           typeName(expected));
  }
  return values_.at(key);
}

std::int64_t Config::getInt(const std::string& key) const {
  return value(key, ParamType::kInt).get<std::int64_t>();
}
std::uint64_t Config::getUint(const std::string& key) const {
  const json& v = value(key, ParamType::kInt);
  if (v.is_number_unsigned()) return v.get<std::uint64_t>();
  const std::int64_t i = v.get<std::int64_t>();
  if (i < 0) throw std::logic_error("parameter '" + key + "' is negative");
  return static_cast<std::uint64_t>(i);
}
double Config::getDouble(const std::string& key) const {
  return value(key, ParamType::kFloat).get<double>();
}
bool Config::getBool(const std::string& key) const {
  return value(key, ParamType::kBool).get<bool>();
}
std::string Config::getString(const std::string& key) const {
  return value(key, ParamType::kString).get<std::string>();
}
const json& Config::valueOf(const std::string& key) const {
  if (registry_.find(key) == nullptr) {
    throw std::logic_error("no parameter '" + key + "' in the registry");
  }
  return values_.at(key);
}
const std::string& Config::sourceOf(const std::string& key) const {
  return sources_.at(key);
}

namespace {

std::string plausibleText(const ParamSpec& spec) {
  std::ostringstream os;
  os << spec.plausible_min << ".." << spec.plausible_max;
  return os.str();
}

}  // namespace

void Config::print(std::ostream& os) const {
  std::size_t width = 0;
  for (const auto& [key, spec] : registry_.all())
    width = std::max(width, key.size());
  for (const auto& [key, spec] : registry_.all()) {
    const std::string value_text = valueText(values_.at(key));
    const std::string range = rangeText(spec, "|");
    os << std::left << std::setw(static_cast<int>(width)) << key << " = " << std::setw(14)
       << value_text << ' ' << std::setw(12) << spec.unit << ' ' << std::setw(20) << range << ' '
       << spec.description;
    if (spec.hasPlausibleRange()) os << " {plausible " << plausibleText(spec) << "}";
    if (sources_.at(key) != "default") os << " (from " << sources_.at(key) << ")";
    os << '\n';
  }
}

void Config::printMarkdown(std::ostream& os) const {
  auto cell = [](std::string text) {
    std::string out;
    for (const char ch : text)
      out += ch == '|' ? std::string("\\|") : std::string(1, ch);
    return out;
  };
  os << "| key | type | default | unit | range | plausible range | description |\n"
     << "|---|---|---|---|---|---|---|\n";
  for (const auto& [key, spec] : registry_.all()) {
    std::string type = typeName(spec.type);
    if (spec.power_of_two) type += ", power of two";
    os << "| `" << key << "` | " << type << " | `" << cell(valueText(spec.default_value)) << "` | "
       << cell(spec.unit) << " | " << cell(rangeText(spec, ", ")) << " | "
       << cell(spec.hasPlausibleRange() ? plausibleText(spec) + ": " + spec.plausible_reason : "")
       << " | " << cell(spec.description) << " |\n";
  }
}

json Config::toJson() const {
  json out = json::object();
  for (const auto& [key, v] : values_) {
    json* node = &out;
    std::size_t start = 0;
    for (std::size_t dot = key.find('.'); dot != std::string::npos; dot = key.find('.', start)) {
      node = &(*node)[key.substr(start, dot - start)];
      start = dot + 1;
    }
    (*node)[key.substr(start)] = v;
  }
  return out;
}

}  // namespace gleanmer::config
