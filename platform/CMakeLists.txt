# gleanmer::platform: the SoC top, the parameter registry / JSON config, the run of an ELF or a
# frame source through the SoC (run() in src/run.cpp) and its summary and report. The command
# line is apps/gleanmer-vp.
gleanmer_library(platform
  SOURCES
    src/power_architecture.cpp
    src/parameters.cpp
    src/interrupt_controller.cpp
    src/soc.cpp
    src/cpu_phase_activity.cpp
    src/cpu_profile.cpp
    src/vcd.cpp
    src/run_summary.cpp
    src/config_block.cpp
    src/firmware_diagnosis.cpp
    src/run.cpp
    src/run_report.cpp
  PUBLIC gleanmer::config gleanmer::core gleanmer::bus gleanmer::io gleanmer::accel gleanmer::cpu
    gleanmer::memory_map gleanmer::scenarios gleanmer::power gleanmer::report gleanmer::output_file
    nlohmann_json::nlohmann_json
  PRIVATE spdlog::spdlog)
# The built-in frame-loop firmware is firmware/app/frame_loop.c, built by the firmware project
# into <build>/firmware/frame_loop.elf: its path is compiled in (run() also looks next to the
# executable and in ../firmware first, where the installed package puts it).
target_compile_definitions(gleanmer_platform PRIVATE
  GLEANMER_FRAME_LOOP_ELF="${CMAKE_BINARY_DIR}/firmware/frame_loop.elf")
