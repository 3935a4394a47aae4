#pragma once
// A configuration: every parameter is declared once in a ParamRegistry (key path, type, default,
// unit, allowed range or choices, description); a Config holds the effective values, loaded from
// defaults, then JSON files, then `--set key=value` overrides. Unknown keys, wrong types and
// out-of-range values are errors (ConfigError) whose message names the key and where the value
// came from (file path or "--set").
//
// The registry is normally not written by hand: typed config structs describe their fields
// (gleanmer/config/fields.h) and the registry is derived from those descriptions.
#include <cstdint>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <ostream>
#include <stdexcept>
#include <string>
#include <vector>

namespace gleanmer::config {

class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

enum class ParamType { kInt, kFloat, kBool, kString };

struct ParamSpec {
  std::string key;  // dotted path, e.g. "bus.width_bytes"
  ParamType type = ParamType::kInt;
  nlohmann::json default_value;
  std::string unit;  // "bytes", "cycles", "Hz", "V", "s", "" (dimensionless)
  double min = -std::numeric_limits<double>::infinity();  // numeric range, inclusive
  double max = std::numeric_limits<double>::infinity();
  std::vector<std::string> choices;  // allowed strings (kString), empty = any
  std::string description;
  bool power_of_two = false;  // kInt: the value must be a power of two
  // A structural parameter's plausible range (inside [min, max]) and the reason for it,
  // declared before any fit: calibration moves the parameter only inside this range, and a
  // fitted value at one of its ends is a model gap to report. NaN when not declared.
  double plausible_min = std::numeric_limits<double>::quiet_NaN();
  double plausible_max = std::numeric_limits<double>::quiet_NaN();
  std::string plausible_reason;
  bool hasPlausibleRange() const { return plausible_min == plausible_min; }
};

// One-line declarations.
ParamSpec intParam(std::string key, std::int64_t def, std::string unit, double min, double max,
                   std::string description);
ParamSpec floatParam(std::string key, double def, std::string unit, double min, double max,
                     std::string description);
ParamSpec pow2Param(std::string key, std::int64_t def, std::string unit, double min, double max,
                    std::string description);  // an intParam that must be a power of two
ParamSpec boolParam(std::string key, bool def, std::string description);
ParamSpec choiceParam(std::string key, std::string def, std::vector<std::string> choices,
                      std::string description);

class ParamRegistry {
 public:
  ParamRegistry() = default;
  explicit ParamRegistry(const std::vector<ParamSpec>& specs);
  // Throws std::logic_error on a duplicate key or a default that violates its own range.
  void add(ParamSpec spec);
  void add(const std::vector<ParamSpec>& specs);
  const ParamSpec* find(const std::string& key) const;
  // " (did you mean 'K'?)" for the declared key closest to an unknown `key` (a few edits away,
  // or the only key ending in its last part), else "".
  std::string suggestion(const std::string& key) const;
  const std::map<std::string, ParamSpec>& all() const { return specs_; }

 private:
  std::map<std::string, ParamSpec> specs_;  // ordered by key: deterministic printing
};

class Config {
 public:
  explicit Config(const ParamRegistry& registry);

  // A JSON object, nested ({"bus": {"width_bytes": 8}}) or with dotted keys
  // ({"bus.width_bytes": 8}); `source` names it in errors.
  void loadJson(const nlohmann::json& json, const std::string& source);
  void loadFile(const std::string& path);
  // "key=value"; the value is parsed according to the parameter's type.
  void set(const std::string& assignment, const std::string& source = "--set");
  void setValue(const std::string& key, const nlohmann::json& value, const std::string& source);

  std::int64_t getInt(const std::string& key) const;
  std::uint64_t getUint(const std::string& key) const;
  double getDouble(const std::string& key) const;
  bool getBool(const std::string& key) const;
  std::string getString(const std::string& key) const;
  // The stored value of a registered key (already checked against its spec).
  const nlohmann::json& valueOf(const std::string& key) const;
  const std::string& sourceOf(const std::string& key) const;

  // Effective configuration, one parameter per line: key = value unit  [range] (source).
  void print(std::ostream& os) const;
  // Nested JSON of the effective values (loadable again by loadJson).
  nlohmann::json toJson() const;
  // The configuration reference: one Markdown table row per parameter (key, type, default,
  // unit, range or choices, description), of the registry's defaults.
  void printMarkdown(std::ostream& os) const;
  const ParamRegistry& registry() const { return registry_; }

 private:
  const nlohmann::json& value(const std::string& key, ParamType expected) const;
  void flatten(const nlohmann::json& json, const std::string& prefix, const std::string& source);

  const ParamRegistry& registry_;
  std::map<std::string, nlohmann::json> values_;
  std::map<std::string, std::string> sources_;
};

}  // namespace gleanmer::config
