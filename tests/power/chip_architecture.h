#pragma once
// The chip's Architecture as the platform derives it from the default configuration, with the
// structural description (Architecture::structure) filled in: the area and energy tables name
// its configuration keys, so tests evaluate the real tables with this, not with a
// default-constructed Architecture.
#include "gleanmer/platform/config.h"
#include "gleanmer/platform/power_architecture.h"
#include "gleanmer/power/architecture.h"

namespace gleanmer::power {

inline Architecture chipArchitecture() {
  static const Architecture a =
      platform::architectureOf(platform::SocConfig::fromConfig(platform::Config()));
  return a;
}

// The paper's Fig. 7c baseline: the chip with its three approximations undone.
inline Architecture baselineArchitecture() {
  Architecture a = chipArchitecture();
  const Architecture b = Architecture::baseline();
  a.fgbg_method = b.fgbg_method;
  a.ss_interleave_rows = b.ss_interleave_rows;
  a.number_format = b.number_format;
  return a;
}

}  // namespace gleanmer::power
