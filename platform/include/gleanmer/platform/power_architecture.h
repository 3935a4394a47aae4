#pragma once
// The power and area model's view of a configuration: power::Architecture from the typed
// SocConfig (the power library reads no configuration itself).
#include <string>
#include <vector>

#include "gleanmer/platform/soc.h"
#include "gleanmer/power/architecture.h"

namespace gleanmer::platform {

// The chip's knobs from the accelerator, cache, memories and bus of `config`; the model's
// assumptions from power.arch.*. A fully associative cache has all its lines as ways.
power::Architecture architectureOf(const SocConfig& config);

// The architecture of a configuration loaded as gleanmer-vp loads it: `config_file` (a JSON
// config file, or a run's report.json whose "config" is the effective configuration; none if
// empty), then the `sets` (key=value). Throws ConfigError naming the key and its source.
power::Architecture architectureOfConfig(const std::string& config_file,
                                         const std::vector<std::string>& sets);

}  // namespace gleanmer::platform
