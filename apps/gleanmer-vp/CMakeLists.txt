# gleanmer-vp: the VP's command line (run --elf / --scenario, sweep, compare, calibrate, validate,
# --print-config); gleanmer::platform's run() does the work.
gleanmer_app(gleanmer-vp SOURCES src/main.cpp src/calibration_commands.cpp
  LIBS gleanmer::platform gleanmer::apps_common gleanmer::calibration CLI11::CLI11 spdlog::spdlog)
# Sanitizer builds: the same runtime defaults as the test binaries (LeakSanitizer off). A run
# that ends on a fault leaves SystemC threads suspended mid-function, and the heap objects their
# coroutine stacks hold would be reported as leaks; ASan's other checks and UBSan stay on.
if(GLEANMER_SANITIZE)
  target_link_libraries(gleanmer-vp PRIVATE gleanmer_sanitizer_defaults)
endif()
