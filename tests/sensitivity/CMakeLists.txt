# Tests for the sensitivity command (docs/sensitivity.md): the library and the command against a
# fake runner (report figures an analytic function of its --set values), and gleanmer-vp's
# subcommand itself (bad input, one real run per point).
if(NOT TARGET gleanmer::sensitivity)
  return()
endif()
add_executable(sensitivity_fake_runner fake_runner.cpp)
target_link_libraries(sensitivity_fake_runner PRIVATE nlohmann_json::nlohmann_json
  gleanmer_warnings)
gleanmer_add_gtest(test_sensitivity SOURCES sensitivity_test.cpp
  LIBS gleanmer::sensitivity gleanmer::apps_common gleanmer::report TIMEOUT 60)
add_dependencies(test_sensitivity sensitivity_fake_runner)
target_compile_definitions(test_sensitivity PRIVATE
  GLEANMER_FAKE_RUNNER="$<TARGET_FILE:sensitivity_fake_runner>")

if(TARGET gleanmer-vp)
  set(expect ${PROJECT_SOURCE_DIR}/tests/platform/expect_exit.cmake)
  foreach(case "UnknownKey|nope|unknown key 'nope'" "BoolKey|cpu.dmi|'cpu.dmi' is a bool parameter")
    string(REPLACE "|" ";" case "${case}")
    list(GET case 0 name)
    list(GET case 1 key)
    list(GET case 2 message)
    add_test(NAME sensitivity.cli.BadInputExitCode.${name}
      COMMAND ${CMAKE_COMMAND}
              "-DCMD=$<TARGET_FILE:gleanmer-vp>;sensitivity;--out;${CMAKE_CURRENT_BINARY_DIR}/bad;--keys;${key}"
              -DEXPECT_CODE=120 "-DEXPECT_OUTPUT=^sensitivity: ${message}[^\n]*\n$" -P ${expect})
  endforeach()
  get_property(gleanmer_sens_fw_dir GLOBAL PROPERTY GLEANMER_FIRMWARE_DIR)
  if(gleanmer_sens_fw_dir AND TARGET gleanmer_firmware)
    add_test(NAME sensitivity.cli.RealRunsOfOneKey
      COMMAND ${CMAKE_COMMAND}
              "-DCMD=$<TARGET_FILE:gleanmer-vp>;sensitivity;--out;${CMAKE_CURRENT_BINARY_DIR}/real;--keys;accel.regression.evaluation_latency_cycles;--frames;2;-j;2"
              -DEXPECT_CODE=0 "-DEXPECT_OUTPUT=1 parameters, 3 points, 0 failed" -P ${expect})
    set_tests_properties(sensitivity.cli.RealRunsOfOneKey PROPERTIES TIMEOUT 120)
  endif()
endif()

gleanmer_isolate_frame_cache()
