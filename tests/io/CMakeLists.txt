# Tests for models/io (see cmake/GleanmerTesting.cmake: gleanmer_add_gtest).
gleanmer_add_gtest(test_io_devices SYSTEMC SOURCES io_devices_test.cpp
  LIBS gleanmer::io gleanmer::bus gleanmer::memory_map TIMEOUT 30)
target_include_directories(test_io_devices PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../bus)
gleanmer_add_gtest(test_io_link_timing SOURCES link_timing_test.cpp LIBS gleanmer::io_core)
gleanmer_add_gtest(test_io_streams SYSTEMC SOURCES streams_test.cpp LIBS gleanmer::io gleanmer::bus
  TIMEOUT 30)
