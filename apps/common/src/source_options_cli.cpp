#include "gleanmer/apps/source_options_cli.h"

#include <CLI/CLI.hpp>

#include "gleanmer/scenarios/builtin_scenarios.h"

namespace gleanmer::apps {

using scenarios::builtinScenarioNames;

void addSourceOptions(CLI::App& app, scenarios::SourceOptions& opts) {
  std::string builtins;
  for (const auto& n : builtinScenarioNames())
    builtins += (builtins.empty() ? "" : "|") + n;
  auto* sc = app.add_option(
      "--scenario", opts.scenario,
      "Scenario: a built-in (" + builtins + ") or a scenario JSON file (default: room)");
  auto* tum = app.add_option("--tum", opts.tum_dir,
                             "TUM RGB-D sequence folder (depth.txt, depth/*.png, groundtruth.txt)");
  auto* ta = app.add_option("--tartanair", opts.tartanair_dir,
                            "TartanAir sequence folder (pose_left.txt, depth_left/*.npy)");
  sc->excludes(tum)->excludes(ta);
  tum->excludes(sc)->excludes(ta);
  ta->excludes(sc)->excludes(tum);
  app.add_option("--frames", opts.frames, "Use only the first N frames (default: all)")
      ->check(CLI::Range(1, 100000000));
  app.add_flag("--back-and-forth", opts.back_and_forth,
               "With --frames beyond the source's length: walk its frames back and forth "
               "(0..N-1, N-2..0, 1..) up to --frames (e.g. a long soak on a short trajectory)");
  app.add_option("--depth-scale", opts.depth_scale,
                 "TartanAir: 16-bit depth units per metre (default: the sequence's gleanmer.json, "
                 "else 1000)")
      ->check(CLI::Range(0.001f, 65535.0f));
  app.add_option("--dataset-preset", opts.dataset_preset,
                 "GMMap parameter preset for --tum/--tartanair: tum|room, soulcity|city, "
                 "gascola|forest (default: the sequence's gleanmer.json, else tum for --tum and "
                 "soulcity for --tartanair)");
  app.add_flag(
      "!--no-frame-cache", opts.frame_cache,
      "Render every frame of a scenario instead of reading it from, and storing it in, the frame "
      "cache ($GLEANMER_FRAME_CACHE, else $XDG_CACHE_HOME/gleanmer-vp/frames, else "
      "~/.cache/gleanmer-vp/frames; at most $GLEANMER_FRAME_CACHE_MAX_MB MiB, default 4096)");
}

}  // namespace gleanmer::apps
