# power: activity vocabulary, Accelergy-style energy tables per corner, energy/area model,
# calibration, run reports (JSON, Markdown, SVG), sweeps and comparisons (docs/power.md).
# Kernel-free C++: no SystemC. Tables live in power/tables, sweep files in power/sweeps.
add_library(gleanmer_power
  src/activity.cpp
  src/architecture.cpp
  src/datapath.cpp
  src/area_model.cpp
  src/energy_table.cpp
  src/energy_model.cpp
  src/calibration.cpp
  src/run_report.cpp
  src/report_writer.cpp
  src/svg.cpp
  src/sweep.cpp
  src/sweep_slurm.cpp
  src/comparison.cpp
  src/cli.cpp
  src/gmmap_activity.cpp
  src/progress.cpp
)
target_include_directories(gleanmer_power PUBLIC include)
target_link_libraries(gleanmer_power
  PUBLIC gleanmer::gmmap nlohmann_json::nlohmann_json CLI11::CLI11
  PRIVATE gleanmer_warnings)
target_compile_definitions(gleanmer_power PRIVATE
  GLEANMER_POWER_TABLES_DIR="${CMAKE_CURRENT_SOURCE_DIR}/tables"
  GLEANMER_PROJECT_VERSION="${PROJECT_VERSION}")
add_library(gleanmer::power ALIAS gleanmer_power)

# gleanmer-power-table: inspect the resolved tables (tools/power_table.cpp).
add_executable(gleanmer-power-table tools/power_table.cpp)
# The tools read configurations as gleanmer-vp does (the platform's registry and derivation).
target_link_libraries(gleanmer-power-table PRIVATE gleanmer_power gleanmer::platform CLI11::CLI11
  gleanmer_warnings)

# gleanmer-power-estimate: energy of the golden model's work under the tables (tools/power_estimate.cpp).
add_executable(gleanmer-power-estimate tools/power_estimate.cpp)
target_link_libraries(gleanmer-power-estimate PRIVATE gleanmer_power gleanmer::platform
  gleanmer::scenarios
  CLI11::CLI11 gleanmer_warnings)
