# platform: the SoC top, the parameter registry / JSON config, and the gleanmer-vp CLI
# (DESIGN.md sections 1, 3, 7).
add_library(gleanmer_platform
  src/parameters.cpp
  src/power_architecture.cpp
  src/interrupt_controller.cpp
  src/soc.cpp
  src/vcd.cpp
  src/run_summary.cpp
  src/config_block.cpp
  src/run.cpp
  src/run_report.cpp
)
target_include_directories(gleanmer_platform PUBLIC include)
target_link_libraries(gleanmer_platform
  PUBLIC gleanmer::config gleanmer::bus gleanmer::io gleanmer::accel gleanmer::cpu gleanmer::memory_map
    gleanmer::scenarios gleanmer::power nlohmann_json::nlohmann_json
  PRIVATE spdlog::spdlog gleanmer_warnings)
# The built-in frame-loop firmware is firmware/app/frame_loop.c, built by the firmware project
# into <build>/firmware/frame_loop.elf: its path is compiled in (run() also looks next to the
# executable first).
target_compile_definitions(gleanmer_platform PRIVATE
  GLEANMER_FRAME_LOOP_ELF="${CMAKE_BINARY_DIR}/firmware/frame_loop.elf")
add_library(gleanmer::platform ALIAS gleanmer_platform)

# gleanmer-vp (src/main.cpp: the command line; run() in src/run.cpp runs --elf / --scenario).
add_executable(gleanmer-vp src/main.cpp)
target_link_libraries(gleanmer-vp PRIVATE gleanmer_platform gleanmer::power CLI11::CLI11
  spdlog::spdlog gleanmer_warnings)
# Sanitizer builds: the same runtime defaults as the test binaries (LeakSanitizer off). A run
# that ends on a fault leaves SystemC threads suspended mid-function, and the heap objects their
# coroutine stacks hold would be reported as leaks; ASan's other checks and UBSan stay on.
if(GLEANMER_SANITIZE)
  target_sources(gleanmer-vp PRIVATE ${PROJECT_SOURCE_DIR}/tests/harness/sanitizer_defaults.cpp)
endif()
