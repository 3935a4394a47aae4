#pragma once
// The built-in scenarios (scenarios/data/*.json, embedded at build time) and opening a scenario
// by name or file.

#include <memory>
#include <string>
#include <vector>

#include "gleanmer/scenarios/frame_source.h"
#include "gleanmer/scenarios/scenario.h"

namespace gleanmer::scenarios {

std::vector<std::string> builtinScenarioNames();  // {"room", "city", "forest"}
// The JSON text of a built-in; InputError if there is no such built-in.
std::string builtinScenarioJson(const std::string& name);
// Its one-line "description" field.
std::string builtinScenarioDescription(const std::string& name);

// A built-in name, or the path of a scenario JSON file. InputError if it is neither (or the file
// is invalid).
std::unique_ptr<Scenario> loadScenario(const std::string& name_or_json_path);
std::unique_ptr<FrameSource> openScenario(const std::string& name_or_json_path);
// What loadScenario takes to load `sc` again: its built-in name, or the absolute path of its
// file; "" for a scenario built in code.
std::string scenarioLoadName(const Scenario& sc);

}  // namespace gleanmer::scenarios
