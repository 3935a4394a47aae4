# gleanmer-ref: the golden GMMap model's CLI (docs/gmmap.md).
gleanmer_app(gleanmer-ref SOURCES src/main.cpp src/accuracy.cpp src/cross_section.cpp
  LIBS gleanmer::gmmap gleanmer::octomap_baseline gleanmer::scenarios gleanmer::apps_common gleanmer::output_file CLI11::CLI11
    nlohmann_json::nlohmann_json spdlog::spdlog fmt::fmt)
