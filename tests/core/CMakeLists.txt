# Tests for models/core.
gleanmer_add_gtest(test_core_clock SYSTEMC SOURCES clock_test.cpp LIBS gleanmer::core)
gleanmer_add_gtest(test_core_fifo_occupancy SOURCES fifo_occupancy_test.cpp
  LIBS gleanmer::core_kernel_free)
gleanmer_add_gtest(test_core_stream_fifo SYSTEMC SOURCES stream_fifo_test.cpp LIBS gleanmer::core
  TIMEOUT 30)
