# The Hart against QEMU: random sandboxed RV32IMC + Zicsr programs run on both, their dumped
# state compared (gleanmer-isa-diff). The generator and runners are test code, not product.
add_executable(gleanmer-isa-diff
  random_program.cpp elf_writer.cpp hart_run.cpp qemu_run.cpp differential.cpp isa_diff_main.cpp)
target_include_directories(gleanmer-isa-diff PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(gleanmer-isa-diff PRIVATE gleanmer::cpu_core CLI11::CLI11 gleanmer_warnings)

find_program(GLEANMER_QEMU_RV32 qemu-system-riscv32)
if(GLEANMER_QEMU_RV32)
  # The suite's short run: 500 programs, 0 mismatches.
  add_test(NAME cpu.isa_diff.Short500
    COMMAND gleanmer-isa-diff --seed 1 --programs 500 --qemu ${GLEANMER_QEMU_RV32})
  set_tests_properties(cpu.isa_diff.Short500 PROPERTIES TIMEOUT 120 LABELS cpu)
  # The differential catches a broken instruction: with mulh computing mulhsu it must report a
  # mismatch and trace it to a mulh.
  add_test(NAME cpu.isa_diff.CatchesBrokenMulh
    COMMAND ${CMAKE_COMMAND}
            "-DCMD=$<TARGET_FILE:gleanmer-isa-diff>;--seed;1;--programs;500;--traces;1;--inject-fault;mulh-sign;--qemu;${GLEANMER_QEMU_RV32}"
            -DEXPECT_CODE=1 "-DEXPECT_OUTPUT=mismatch: seed 1 program.*first divergence: instruction [0-9]+ at pc [0-9a-f]+: [0-9a-f]+ mulh "
            -P ${PROJECT_SOURCE_DIR}/tests/platform/expect_exit.cmake)
  set_tests_properties(cpu.isa_diff.CatchesBrokenMulh PROPERTIES TIMEOUT 120 LABELS cpu)
else()
  message(STATUS "qemu-system-riscv32 not found: the ISS differential tests are not registered")
endif()
