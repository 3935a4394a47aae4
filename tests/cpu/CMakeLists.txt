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

# gleanmer-cpu-tb command line (expected exit code and output, as tests/platform's CLI tests).
function(gleanmer_cpu_tb_test name code regex)
  add_test(NAME cpu.tb.${name}
    COMMAND ${CMAKE_COMMAND} "-DCMD=$<TARGET_FILE:gleanmer-cpu-tb>;${ARGN}" -DEXPECT_CODE=${code}
            "-DEXPECT_OUTPUT=${regex}" -P ${PROJECT_SOURCE_DIR}/tests/platform/expect_exit.cmake)
  set_tests_properties(cpu.tb.${name} PROPERTIES TIMEOUT 60 LABELS cpu
    ENVIRONMENT "SC_COPYRIGHT_MESSAGE=DISABLE")
endfunction()
# --memory shares gleanmer-vp's parser and 1 GB limit: refused before anything is allocated.
gleanmer_cpu_tb_test(MemoryTooLarge 120 "0x80000000:0xffffffff: size must be between 1 byte and 1 GB"
  --elf ${CMAKE_CURRENT_SOURCE_DIR}/CMakeLists.txt --memory 0x80000000:0xffffffff)
# A program linked like riscv-test-env's p/link.ld (one PT_LOAD with PF_R only) loads with a
# warning and runs to its tohost pass.
find_program(GLEANMER_RV_GCC riscv64-unknown-elf-gcc)
if(GLEANMER_RV_GCC AND GLEANMER_BUILD_FIRMWARE)
  set(r_only_elf ${CMAKE_CURRENT_BINARY_DIR}/tohost_pass_r_only.elf)
  add_custom_command(OUTPUT ${r_only_elf}
    COMMAND ${GLEANMER_RV_GCC} -march=rv32imc -mabi=ilp32 -nostdlib -nostartfiles -static
            -Wl,--no-warn-rwx-segments -T ${CMAKE_CURRENT_SOURCE_DIR}/rv/p_link.ld
            ${CMAKE_CURRENT_SOURCE_DIR}/rv/tohost_pass.S -o ${r_only_elf}
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/rv/p_link.ld ${CMAKE_CURRENT_SOURCE_DIR}/rv/tohost_pass.S
    COMMENT "RISC-V program for the loader test: tohost_pass_r_only.elf")
  add_custom_target(cpu_test_programs ALL DEPENDS ${r_only_elf})
  gleanmer_cpu_tb_test(LoadsSegmentWithoutExecuteFlag 0
    "warn.*tohost_pass_r_only.elf: entry point 0x80000000 is in a segment without the execute flag.*result: stop=tohost exit=0"
    --elf ${r_only_elf} --memory 0x80000000:64K)
  # The same file on gleanmer-vp (the platform's loader path).
  add_test(NAME cpu.vp.LoadsSegmentWithoutExecuteFlag
    COMMAND ${CMAKE_COMMAND} "-DCMD=$<TARGET_FILE:gleanmer-vp>;run;--elf;${r_only_elf};--memory;0x80000000:64K;--max-cycles;100000"
            -DEXPECT_CODE=0 "-DEXPECT_OUTPUT=tohost_pass_r_only.elf: entry point 0x80000000 is in a segment without the execute flag"
            -P ${PROJECT_SOURCE_DIR}/tests/platform/expect_exit.cmake)
  set_tests_properties(cpu.vp.LoadsSegmentWithoutExecuteFlag PROPERTIES TIMEOUT 60 LABELS cpu
    ENVIRONMENT "SC_COPYRIGHT_MESSAGE=DISABLE")
endif()
add_subdirectory(differential)
