#pragma once
// The one bad-input exit code of every Gleanmer tool (gleanmer-vp, gleanmer-ref, gleanmer-scene,
// gleanmer-power-table, gleanmer-power-estimate, gleanmer-cpu-tb): a command-line error (CLI11's
// parse errors included), a bad option value, configuration or input file. It is gleanmer-vp's
// kExitBadInput (platform/include/gleanmer/platform/exit_codes.h), outside the range of codes a
// firmware passes through and below the 128 + signal codes of a shell.
#include <CLI/CLI.hpp>

namespace gleanmer::apps {

inline constexpr int kExitBadInput = 120;

// CLI11 prints its message (or the help); --help and --version stay 0, every parse error is bad
// input.
inline int exitForParseError(const CLI::App& app, const CLI::ParseError& e) {
  return app.exit(e) == 0 ? 0 : kExitBadInput;
}

}  // namespace gleanmer::apps
