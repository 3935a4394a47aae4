# gleanmer::calibration: the paper's figures (paper_figures.json), the structural calibration
# (`gleanmer-vp calibrate`: a bounded derivative-free fit of at most six parameters inside their
# plausible ranges, on Room) and the validation table (`gleanmer-vp validate`), docs/calibration.md.
# Kernel-free; every model point is a run of the VP as a program through gleanmer::sweep.
gleanmer_library(calibration
  SOURCES src/paper_figures.cpp src/run_cache.cpp src/calibration.cpp src/validation.cpp
  PUBLIC gleanmer::sweep gleanmer::config nlohmann_json::nlohmann_json
  PRIVATE gleanmer::output_file)
# The figures file: the source tree's for a build-tree tool, the installed copy beside an
# installed one (share/gleanmer-vp/calibration, found from the executable's folder).
file(RELATIVE_PATH _gleanmer_figures_from_bin "/prefix/${CMAKE_INSTALL_BINDIR}"
  "/prefix/${CMAKE_INSTALL_DATADIR}/gleanmer-vp/calibration/paper_figures.json")
target_compile_definitions(gleanmer_calibration PRIVATE
  GLEANMER_PAPER_FIGURES_FILE="${CMAKE_CURRENT_SOURCE_DIR}/paper_figures.json"
  GLEANMER_INSTALLED_FIGURES_FROM_BIN="${_gleanmer_figures_from_bin}")
install(FILES paper_figures.json DESTINATION ${CMAKE_INSTALL_DATADIR}/gleanmer-vp/calibration)
