# Test mains shared by all suites (see cmake/GleanmerTesting.cmake).
# OBJECT libraries: their objects are linked into every test, so sc_main (referenced only by
# libsystemc.so's main) is never dropped by the static-archive rule.
set(sanitizer_defaults ${PROJECT_SOURCE_DIR}/apps/common/src/sanitizer_defaults.cpp)
add_library(gleanmer_test_main OBJECT test_main.cpp run_all_tests.cpp ${sanitizer_defaults})
target_link_libraries(gleanmer_test_main PUBLIC GTest::gtest PRIVATE gleanmer_warnings)
target_include_directories(gleanmer_test_main PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_definitions(gleanmer_test_main PRIVATE
  GLEANMER_TEST_FRAME_CACHE="${GLEANMER_TEST_FRAME_CACHE}")

add_library(gleanmer_sc_test_main OBJECT sc_test_main.cpp run_all_tests.cpp ${sanitizer_defaults})
target_link_libraries(gleanmer_sc_test_main PUBLIC GTest::gtest gleanmer::systemc
  PRIVATE gleanmer_warnings)
target_include_directories(gleanmer_sc_test_main PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_definitions(gleanmer_sc_test_main PRIVATE
  GLEANMER_TEST_FRAME_CACHE="${GLEANMER_TEST_FRAME_CACHE}")

# Self-test of the harness: a binary with no TEST must exit non-zero.
add_executable(gleanmer_harness_empty_suite empty_suite.cpp)
target_link_libraries(gleanmer_harness_empty_suite PRIVATE gleanmer_test_main)
add_test(NAME harness.EmptySuiteFails COMMAND gleanmer_harness_empty_suite)
set_tests_properties(harness.EmptySuiteFails PROPERTIES WILL_FAIL TRUE)

# Self-test: a SystemC warning inside a test fails that test.
add_executable(gleanmer_harness_sc_warning sc_warning_suite.cpp)
target_link_libraries(gleanmer_harness_sc_warning PRIVATE gleanmer_sc_test_main)
add_test(NAME harness.ScWarningFailsTest COMMAND gleanmer_harness_sc_warning --gtest_filter=ScHarness.WarningFails)
set_tests_properties(harness.ScWarningFailsTest PROPERTIES WILL_FAIL TRUE ENVIRONMENT SC_COPYRIGHT_MESSAGE=DISABLE)
add_test(NAME harness.ScCleanTestPasses COMMAND gleanmer_harness_sc_warning --gtest_filter=ScHarness.CleanPasses)
set_tests_properties(harness.ScCleanTestPasses PROPERTIES ENVIRONMENT SC_COPYRIGHT_MESSAGE=DISABLE)
