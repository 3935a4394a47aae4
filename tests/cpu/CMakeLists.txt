# Tests for models/cpu.
#   gleanmer_cpu_core_test: kernel-free (Hart, decoder, ELF loader, FlatMemory).
gleanmer_add_gtest(gleanmer_cpu_core_test
  SOURCES decoder_test.cpp elf_loader_test.cpp hart_test.cpp hart_split_pmp_test.cpp
          hart_fetch_wait_test.cpp
  LIBS gleanmer::cpu_core
  LABELS cpu)

# The CPU test bench (SystemC): AxiRouter + Sram + SimControl + Console + Clint + CpuCore.
# Used by tests/cpu, tests/firmware and tests/bench/cpu.
add_library(gleanmer_cpu_testbench STATIC cpu_testbench.cpp)
target_include_directories(gleanmer_cpu_testbench PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(gleanmer_cpu_testbench
  PUBLIC gleanmer::cpu gleanmer::bus gleanmer::io gleanmer::memory_map
  PRIVATE gleanmer_warnings)

#   gleanmer_cpu_sc_test: CpuCore and Clint on the test bench.
gleanmer_add_gtest(gleanmer_cpu_sc_test SYSTEMC
  SOURCES cpu_core_test.cpp clint_test.cpp
  LIBS gleanmer_cpu_testbench
  TIMEOUT 60
  LABELS cpu)

# gleanmer-cpu-tb: runs an ELF on the test bench (script tests: invariance, GDB).
add_executable(gleanmer-cpu-tb testbench_main.cpp)
target_link_libraries(gleanmer-cpu-tb PRIVATE gleanmer_cpu_testbench CLI11::CLI11 gleanmer_warnings)
