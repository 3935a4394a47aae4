#pragma once
// The frame-source options as the command-line tools parse them (apps::addSourceOptions), from
// a list of arguments: for the tests of the options and of the frame cache's flag.
#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "gleanmer/apps/source_options_cli.h"
#include "gleanmer/scenarios/source_options.h"

namespace gleanmer::testing {

inline scenarios::SourceOptions parseSourceOptions(std::vector<std::string> args) {
  CLI::App app{"test"};
  scenarios::SourceOptions opts;
  apps::addSourceOptions(app, opts);
  args.insert(args.begin(), "test");
  std::vector<const char*> argv;
  for (const auto& a : args)
    argv.push_back(a.c_str());
  app.parse(static_cast<int>(argv.size()), argv.data());
  return opts;
}

}  // namespace gleanmer::testing
