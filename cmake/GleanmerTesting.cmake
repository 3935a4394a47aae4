# Test helpers. Every GoogleTest binary is registered through gtest_discover_tests, so ctest runs
# one process per TEST (SystemC can elaborate only once per process). Binaries link one of two
# mains from tests/harness:
#   gleanmer_test_main     plain C++ suites
#   gleanmer_sc_test_main  SystemC suites: sc_main runs GoogleTest; any SystemC warning or error
#                          inside a test is a test failure.
# Both mains fail when no test was selected, so a suite that runs zero tests never passes.
include(GoogleTest)

# The frame cache the tests use (frame_cache.h): the test mains point GLEANMER_FRAME_CACHE here,
# and gleanmer_isolate_frame_cache gives every other test the same environment.
set(GLEANMER_TEST_FRAME_CACHE ${CMAKE_BINARY_DIR}/test-frame-cache)

# gleanmer_isolate_frame_cache(): every add_test test of the calling folder so far runs with
# GLEANMER_FRAME_CACHE=${GLEANMER_TEST_FRAME_CACHE}, so no test writes into the user's cache
# (gtest_discover_tests tests get it from their main). Call at the end of the folder.
function(gleanmer_isolate_frame_cache)
  get_property(tests DIRECTORY PROPERTY TESTS)
  if(tests)
    set_property(TEST ${tests} APPEND PROPERTY ENVIRONMENT
      "GLEANMER_FRAME_CACHE=${GLEANMER_TEST_FRAME_CACHE}")
  endif()
endfunction()

# gleanmer_add_gtest(<name> SOURCES ... [LIBS ...] [SYSTEMC] [TIMEOUT s] [LABELS ...])
function(gleanmer_add_gtest name)
  cmake_parse_arguments(T "SYSTEMC" "TIMEOUT" "SOURCES;LIBS;LABELS" ${ARGN})
  if(NOT T_SOURCES)
    message(FATAL_ERROR "gleanmer_add_gtest(${name}): no SOURCES")
  endif()
  if(NOT T_TIMEOUT)
    set(T_TIMEOUT 120)
  endif()
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} gleanmer_warnings GTest::gmock)
  if(T_SYSTEMC)
    target_link_libraries(${name} PRIVATE gleanmer_sc_test_main)
  else()
    target_link_libraries(${name} PRIVATE gleanmer_test_main)
  endif()
  # Only one variable: gtest_discover_tests flattens list-valued properties. Sanitizer options
  # are compiled into the test mains instead (apps/common/src/sanitizer_defaults.cpp).
  set(props TIMEOUT ${T_TIMEOUT} ENVIRONMENT "SC_COPYRIGHT_MESSAGE=DISABLE")
  if(T_LABELS)
    list(APPEND props LABELS "${T_LABELS}")
  endif()
  gtest_discover_tests(${name}
    TEST_PREFIX "${name}."
    DISCOVERY_TIMEOUT 60
    PROPERTIES ${props})
endfunction()

# gleanmer_add_benchmark(<name> SOURCES ... [LIBS ...] [SMOKE_ARGS ...])
# Builds a Google Benchmark binary. It is also registered as a ctest "smoke" test that runs each
# benchmark for a minimal time and only checks that it completes: benchmarks report speed, tests
# never assert wall time.
function(gleanmer_add_benchmark name)
  cmake_parse_arguments(B "" "" "SOURCES;LIBS;SMOKE_ARGS" ${ARGN})
  if(NOT TARGET benchmark::benchmark)
    message(STATUS "Google Benchmark not found: skipping ${name}")
    return()
  endif()
  add_executable(${name} ${B_SOURCES})
  target_link_libraries(${name} PRIVATE ${B_LIBS} gleanmer_warnings benchmark::benchmark
    benchmark::benchmark_main)
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)
  if(NOT B_SMOKE_ARGS)
    set(B_SMOKE_ARGS --benchmark_min_time=0.001)
  endif()
  add_test(NAME bench-smoke.${name} COMMAND ${name} ${B_SMOKE_ARGS})
  set_tests_properties(bench-smoke.${name} PROPERTIES LABELS "bench-smoke" TIMEOUT 300
    ENVIRONMENT
    "SC_COPYRIGHT_MESSAGE=DISABLE;ASAN_OPTIONS=detect_leaks=0;GLEANMER_FRAME_CACHE=${GLEANMER_TEST_FRAME_CACHE}")
endfunction()
