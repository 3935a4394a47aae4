# gleanmer::power: activity vocabulary, Accelergy-style energy tables per corner, energy/area
# model, calibration and the run report (JSON, Markdown, SVG plots) (docs/power.md).
# Kernel-free C++: no SystemC. Tables live in power/tables, sweep files in power/sweeps.
gleanmer_library(power
  SOURCES
    src/activity.cpp
    src/architecture.cpp
    src/datapath.cpp
    src/area_model.cpp
    src/energy_table.cpp
    src/energy_model.cpp
    src/calibration.cpp
    src/run_report.cpp
    src/report_writer.cpp
    src/gmmap_activity.cpp
  PUBLIC gleanmer::gmmap nlohmann_json::nlohmann_json
  PRIVATE gleanmer::config gleanmer::output_file gleanmer::report)
# The default tables: GLEANMER_POWER_TABLES at run time, else the installed copy beside an
# installed tool (share/gleanmer-vp/power/tables, found from the executable's folder), else the
# source tree's.
file(RELATIVE_PATH _gleanmer_tables_from_bin "/prefix/${CMAKE_INSTALL_BINDIR}"
  "/prefix/${CMAKE_INSTALL_DATADIR}/gleanmer-vp/power/tables")
target_compile_definitions(gleanmer_power PRIVATE
  GLEANMER_POWER_TABLES_DIR="${CMAKE_CURRENT_SOURCE_DIR}/tables"
  GLEANMER_INSTALLED_TABLES_FROM_BIN="${_gleanmer_tables_from_bin}"
  GLEANMER_PROJECT_VERSION="${PROJECT_VERSION}")
install(DIRECTORY tables sweeps DESTINATION ${CMAKE_INSTALL_DATADIR}/gleanmer-vp/power)
