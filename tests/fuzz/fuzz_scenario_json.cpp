// Fuzz target: scenario files (parseScenarioDefinition: the strict JSON reader, every key's
// checks, presets and overrides). A definition that parses and has at most 16 frames is also built
// into a Scenario (the camera-inside-an-obstacle check walks every frame).
#include <cstddef>
#include <cstdint>
#include <string>

#include "gleanmer/gmmap/errors.h"
#include "gleanmer/scenarios/input_error.h"
#include "gleanmer/scenarios/scenario.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace gleanmer::scenarios;
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    ScenarioDefinition def = parseScenarioDefinition(text, "fuzz.json");
    if (def.trajectory.frameCount() <= 16) {
      const Scenario s(std::move(def));
      (void)s.frameCount();
    }
  } catch (const InputError&) {
  } catch (const gleanmer::gmmap::InputError&) {
  }
  return 0;
}
