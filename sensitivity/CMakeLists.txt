# gleanmer::sensitivity: one-at-a-time sensitivity of the headline figures to the configuration
# (docs/sensitivity.md): every parameter moved to -50 % and +100 % of its default, each point a
# `gleanmer-vp run` through the sweep runner, the changes as a table, JSON and tornado charts.
# Kernel-free; runs the VP as a program.
gleanmer_library(sensitivity
  SOURCES src/sensitivity.cpp
  PUBLIC gleanmer::config gleanmer::sweep nlohmann_json::nlohmann_json
  PRIVATE gleanmer::report gleanmer::output_file gleanmer::power)
