# Tests for models/accel (see cmake/GleanmerTesting.cmake: gleanmer_add_gtest).
gleanmer_add_gtest(test_accel_residency SOURCES engine_residency_test.cpp LIBS gleanmer::accel_core)
gleanmer_add_gtest(test_accel_accelerator SYSTEMC SOURCES accelerator_test.cpp
  LIBS gleanmer::accel gleanmer::io gleanmer::scenarios TIMEOUT 60)
target_include_directories(test_accel_accelerator PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../io)
gleanmer_add_gtest(test_accel_cost_model SOURCES cost_model_test.cpp LIBS gleanmer::accel_core)
gleanmer_add_gtest(test_accel_construction_cost SOURCES construction_cost_test.cpp
  LIBS gleanmer::accel_core)
gleanmer_add_gtest(test_accel_query_cost_model SOURCES query_cost_model_test.cpp
  LIBS gleanmer::accel_core)
gleanmer_add_gtest(test_accel_epoch_kernel SYSTEMC SOURCES epoch_kernel_test.cpp
  LIBS gleanmer::accel)
