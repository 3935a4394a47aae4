#include "gleanmer/scenarios/builtin_scenarios.h"

#include <filesystem>
#include <string_view>
#include <utility>

#include "gleanmer/scenarios/input_error.h"
#include "json_reader.h"

namespace gleanmer::scenarios {
namespace detail {
// Generated from scenarios/data/*.json (scenarios/cmake/EmbedScenarios.cmake).
const std::vector<std::pair<std::string_view, std::string_view>>& embeddedScenarios();
}  // namespace detail

namespace {

std::string knownList() {
  std::string s;
  for (const auto& n : builtinScenarioNames())
    s += (s.empty() ? "" : ", ") + n;
  return s;
}

// How loadScenario names the file of a built-in (Scenario::source()).
constexpr std::string_view kBuiltinSuffix = ".json (built-in)";

const std::string_view* findBuiltin(const std::string& name) {
  for (const auto& [n, text] : detail::embeddedScenarios()) {
    if (n == name) return &text;
  }
  return nullptr;
}

}  // namespace

std::vector<std::string> builtinScenarioNames() {
  std::vector<std::string> names;
  for (const auto& [n, text] : detail::embeddedScenarios())
    names.emplace_back(n);
  return names;
}

std::string builtinScenarioJson(const std::string& name) {
  const auto* text = findBuiltin(name);
  if (!text)
    throw InputError("unknown built-in scenario '" + name + "' (built-ins: " + knownList() + ")");
  return std::string(*text);
}

std::string builtinScenarioDescription(const std::string& name) {
  const std::string file = name + ".json (built-in)";
  const auto j = detail::parseJsonText(builtinScenarioJson(name), file);
  return j.value("description", std::string());
}

std::unique_ptr<Scenario> loadScenario(const std::string& name_or_json_path) {
  if (const auto* text = findBuiltin(name_or_json_path)) {
    return Scenario::fromJson(std::string(*text), name_or_json_path + std::string(kBuiltinSuffix));
  }
  std::error_code ec;
  if (std::filesystem::exists(name_or_json_path, ec)) return Scenario::fromFile(name_or_json_path);
  throw InputError("scenario '" + name_or_json_path + "': neither a built-in (" + knownList() +
                   ") nor an existing JSON file");
}

std::unique_ptr<FrameSource> openScenario(const std::string& name_or_json_path) {
  return loadScenario(name_or_json_path);
}

std::string scenarioLoadName(const Scenario& sc) {
  const std::string& file = sc.source();
  if (file.empty()) return "";
  if (file.size() > kBuiltinSuffix.size() && file.ends_with(kBuiltinSuffix)) {
    const std::string name = file.substr(0, file.size() - kBuiltinSuffix.size());
    if (findBuiltin(name)) return name;
  }
  std::error_code ec;
  const std::filesystem::path abs = std::filesystem::absolute(file, ec);
  return ec ? file : abs.lexically_normal().string();
}

}  // namespace gleanmer::scenarios
