# Tests for models/bus. The router, memory and device suites use the table-driven traffic
# generator in traffic_generator.h (also used by tests/io and tests/platform).
gleanmer_add_gtest(test_bus_burst SOURCES burst_test.cpp LIBS gleanmer::bus_core)
gleanmer_add_gtest(test_bus_timing SOURCES bus_timing_test.cpp LIBS gleanmer::bus_core)
gleanmer_add_gtest(test_bus_dmi_booking_ledger SOURCES dmi_booking_ledger_test.cpp
  LIBS gleanmer::bus_core)
gleanmer_add_gtest(test_bus_router SYSTEMC SOURCES axi_router_test.cpp
  LIBS gleanmer::bus gleanmer::cache TIMEOUT 30)
gleanmer_add_gtest(test_bus_memory SYSTEMC SOURCES memory_test.cpp LIBS gleanmer::bus TIMEOUT 30)
gleanmer_add_gtest(test_bus_dmi_contention SYSTEMC SOURCES dmi_contention_test.cpp
  LIBS gleanmer::bus TIMEOUT 30)
