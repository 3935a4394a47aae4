# Tests for power (see cmake/GleanmerTesting.cmake: gleanmer_add_gtest). All kernel-free; those
# that evaluate the real tables link the platform for the chip's structural description
# (chip_architecture.h).
if(NOT TARGET gleanmer::power)
  return()
endif()
gleanmer_add_gtest(test_power_energy SYSTEMC SOURCES energy_model_test.cpp LIBS gleanmer::power gleanmer::platform TIMEOUT 30)
gleanmer_add_gtest(test_power_tables SYSTEMC SOURCES tables_test.cpp LIBS gleanmer::power gleanmer::platform TIMEOUT 30)
gleanmer_add_gtest(test_power_area SYSTEMC SOURCES area_test.cpp LIBS gleanmer::power gleanmer::platform TIMEOUT 30)
gleanmer_add_gtest(test_power_construction_structure SYSTEMC SOURCES construction_structure_test.cpp
  LIBS gleanmer::power gleanmer::platform TIMEOUT 30)
gleanmer_add_gtest(test_power_report SYSTEMC SOURCES report_test.cpp
  LIBS gleanmer::power gleanmer::report gleanmer::platform TIMEOUT 30)
target_compile_definitions(test_power_report PRIVATE
  GLEANMER_POWER_GOLDEN_DIR="${CMAKE_CURRENT_SOURCE_DIR}/golden")
target_include_directories(test_power_report PRIVATE ${PROJECT_SOURCE_DIR}/tests/report)

# The fake runner stands in for `gleanmer-vp run` in the sweep tests.
add_executable(power_fake_runner fake_runner.cpp)
target_link_libraries(power_fake_runner PRIVATE gleanmer::power gleanmer_warnings)
gleanmer_add_gtest(test_power_sweep SOURCES sweep_test.cpp
  LIBS gleanmer::power gleanmer::sweep gleanmer::report gleanmer::apps_common CLI11::CLI11 TIMEOUT 60)
add_dependencies(test_power_sweep power_fake_runner)
target_include_directories(test_power_sweep PRIVATE ${PROJECT_SOURCE_DIR}/tests/report)
target_compile_definitions(test_power_sweep PRIVATE
  GLEANMER_FAKE_RUNNER="$<TARGET_FILE:power_fake_runner>"
  GLEANMER_POWER_SWEEPS_DIR="${PROJECT_SOURCE_DIR}/power/sweeps")
gleanmer_add_gtest(test_power_gmmap_activity SYSTEMC SOURCES gmmap_activity_test.cpp
  LIBS gleanmer::power gleanmer::scenarios gleanmer::platform TIMEOUT 60)

# The Slurm backend against fake sbatch/squeue/scancel (fake_slurm/); the test on a real one-node
# cluster is tests/slurm/sweep_slurm_test.sh (docs/sweeps.md).
gleanmer_add_gtest(test_power_sweep_slurm SOURCES sweep_slurm_test.cpp
  LIBS gleanmer::power gleanmer::sweep gleanmer::apps_common TIMEOUT 60)
add_dependencies(test_power_sweep_slurm power_fake_runner)
target_compile_definitions(test_power_sweep_slurm PRIVATE
  GLEANMER_FAKE_RUNNER="$<TARGET_FILE:power_fake_runner>"
  GLEANMER_FAKE_SLURM_DIR="${CMAKE_CURRENT_SOURCE_DIR}/fake_slurm")

# The run report of `gleanmer-vp run --out` (platform::writeRunReport): runs the room through the
# VP in process (SystemC) and as two gleanmer-vp processes (identical bytes).
get_property(gleanmer_power_fw_dir GLOBAL PROPERTY GLEANMER_FIRMWARE_DIR)
if(TARGET gleanmer::platform AND TARGET gleanmer-vp AND gleanmer_power_fw_dir
   AND TARGET gleanmer_firmware)
  gleanmer_add_gtest(test_power_run_report SYSTEMC SOURCES run_report_test.cpp
    LIBS gleanmer::platform gleanmer::power TIMEOUT 120)
  add_dependencies(test_power_run_report gleanmer_firmware gleanmer-vp)
  target_compile_definitions(test_power_run_report PRIVATE
    GLEANMER_VP="$<TARGET_FILE:gleanmer-vp>")
endif()
