#pragma once
// The platform's configuration: a gleanmer::config::Config over the platform's registry (every
// key of SocConfig and WorkloadConfig, derived from their field descriptions in
// src/parameters.cpp). The configuration types are gleanmer::config's; the names below keep the
// platform's call sites short.
#include <ostream>

#include "gleanmer/config/config.h"

namespace gleanmer::platform {

using config::boolParam;
using config::choiceParam;
using config::ConfigError;
using config::floatParam;
using config::intParam;
using config::ParamRegistry;
using config::ParamSpec;
using config::ParamType;
using config::pow2Param;

// The registry of every platform parameter.
const ParamRegistry& platformRegistry();

// The configuration reference page (docs/configuration.md): every key with its type, default,
// unit, range and description, generated from the field descriptions.
void writeConfigurationReference(std::ostream& os);

// A Config over platformRegistry() unless another registry is given.
class Config : public config::Config {
 public:
  explicit Config(const ParamRegistry& registry = platformRegistry()) : config::Config(registry) {}
};

}  // namespace gleanmer::platform
