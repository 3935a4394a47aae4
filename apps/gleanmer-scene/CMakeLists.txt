# gleanmer-scene: list, inspect, render and export scenarios (docs/scenarios.md).
gleanmer_app(gleanmer-scene SOURCES src/main.cpp
  LIBS gleanmer::scenarios gleanmer::apps_common gleanmer::output_file spdlog::spdlog fmt::fmt
    CLI11::CLI11 nlohmann_json::nlohmann_json)
