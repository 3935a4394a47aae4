// Fuzz target: configuration loading. The input is a JSON configuration file, then (after a "%%"
// line, fuzz_support.h) one `--set key=value` assignment per line, applied to a registry of the
// CPU's keys (cpu.*, every parameter kind but strings) and one key of each remaining kind. The
// effective configuration must load again from its own JSON dump with the same values.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <sstream>
#include <stdexcept>
#include <string>

#include "fuzz_support.h"
#include "gleanmer/config/config.h"
#include "gleanmer/config/fields.h"
#include "gleanmer/config/json_reader.h"
#include "gleanmer/cpu/cpu_config.h"

namespace {

using namespace gleanmer::config;

const ParamRegistry& registry() {
  static const ParamRegistry r = [] {
    ParamRegistry reg(specsOf(gleanmer::cpu::CpuConfig::fields(), {}, "cpu."));
    reg.add(floatParam("sim.seconds", 0.5, "s", 0.0, 1e6, "a float"));
    reg.add(pow2Param("bus.width_bytes", 8, "bytes", 1, 64, "a power of two"));
    reg.add(choiceParam("run.mode", "fast", {"fast", "slow"}, "a choice"));
    ParamSpec label;
    label.key = "run.label";
    label.type = ParamType::kString;
    label.default_value = "x";
    label.description = "any string";
    reg.add(label);
    return reg;
  }();
  return r;
}

std::string text(std::span<const std::uint8_t> part) {
  return {reinterpret_cast<const char*>(part.data()), part.size()};
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto parts = gleanmer::fuzz::splitParts(data, size, 2);
  Config config(registry());
  try {
    if (!parts[0].empty()) config.loadJson(parseJsonText(text(parts[0]), "fuzz.json"), "fuzz.json");
    if (parts.size() > 1) {
      std::istringstream lines(text(parts[1]));
      for (std::string line; std::getline(lines, line);)
        config.set(line);
    }
  } catch (const ConfigError&) {
    return 0;
  } catch (const JsonInputError&) {
    return 0;
  }
  std::ostringstream printed;
  config.print(printed);
  Config again(registry());
  again.loadJson(config.toJson(), "dump");
  for (const auto& [key, spec] : registry().all()) {
    if (again.valueOf(key) != config.valueOf(key)) std::abort();
  }
  gleanmer::cpu::CpuConfig cpu;
  readFields(config, gleanmer::cpu::CpuConfig::fields(), cpu, "cpu.");
  try {
    cpu.validate();
  } catch (const std::invalid_argument&) {
  }
  return 0;
}
