# Firmware-on-VP tests (need the RISC-V firmware: firmware/CMakeLists.txt).
#   gleanmer_firmware_test      SystemC: programs on the CPU test bench vs host computations
#   gleanmer_firmware_isa_test  kernel-free: the per-instruction tests on the Hart
#   gleanmer_firmware_invariance_test: the same firmware under several quanta, DMI on and off,
#                               through gleanmer-cpu-tb: identical cycles and results
#   gleanmer_firmware_gdb_test  the GDB stub with a raw protocol client
#   firmware.gdb.*              gdb-multiarch in batch mode against gdb_target.elf
get_property(fw_dir GLOBAL PROPERTY GLEANMER_FIRMWARE_DIR)
if(NOT fw_dir)
  message(STATUS "tests/firmware: no firmware build: firmware-on-VP tests are not registered")
  return()
endif()

gleanmer_add_gtest(gleanmer_firmware_test SYSTEMC
  SOURCES firmware_test.cpp
  LIBS gleanmer_cpu_testbench
  TIMEOUT 120
  LABELS firmware cpu)
gleanmer_add_gtest(gleanmer_firmware_isa_test
  SOURCES isa_test.cpp
  LIBS gleanmer::cpu_core gleanmer::memory_map
  TIMEOUT 60
  LABELS firmware cpu)
gleanmer_add_gtest(gleanmer_firmware_invariance_test
  SOURCES invariance_test.cpp
  TIMEOUT 300
  LABELS firmware cpu)
#   gleanmer_firmware_gdb_test: the GDB stub at the protocol level (Ctrl-C, registers, memory,
#                               breakpoints, step, kill) with a raw RSP client
gleanmer_add_gtest(gleanmer_firmware_gdb_test
  SOURCES gdb_protocol_test.cpp
  LIBS gleanmer::cpu_core
  TIMEOUT 120
  LABELS firmware cpu)
foreach(t gleanmer_firmware_test gleanmer_firmware_isa_test gleanmer_firmware_invariance_test
          gleanmer_firmware_gdb_test)
  target_compile_definitions(${t} PRIVATE GLEANMER_FIRMWARE_DIR="${fw_dir}")
  add_dependencies(${t} gleanmer_firmware)
endforeach()
foreach(t gleanmer_firmware_invariance_test gleanmer_firmware_gdb_test)
  target_compile_definitions(${t} PRIVATE GLEANMER_CPU_TB="$<TARGET_FILE:gleanmer-cpu-tb>")
  add_dependencies(${t} gleanmer-cpu-tb)
endforeach()

find_program(GLEANMER_GDB_MULTIARCH gdb-multiarch)
if(GLEANMER_GDB_MULTIARCH)
  add_test(NAME firmware.gdb.BreakContinueReadStepFinish
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/gdb_session_test.sh $<TARGET_FILE:gleanmer-cpu-tb>
            ${fw_dir}/gdb_target.elf ${GLEANMER_GDB_MULTIARCH})
  set_tests_properties(firmware.gdb.BreakContinueReadStepFinish PROPERTIES TIMEOUT 120
    LABELS "firmware;cpu" ENVIRONMENT "SC_COPYRIGHT_MESSAGE=DISABLE")
  # gleanmer-vp --gdb 0: breakpoint, stepi, a software watchpoint, continue; the same cycles as without gdb.
  add_test(NAME firmware.gdb.VpCyclesUnchangedUnderGdb
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/gdb_vp_cycles_test.sh $<TARGET_FILE:gleanmer-vp>
            ${fw_dir}/gdb_target.elf ${GLEANMER_GDB_MULTIARCH})
  set_tests_properties(firmware.gdb.VpCyclesUnchangedUnderGdb PROPERTIES TIMEOUT 120
    LABELS "firmware;cpu" ENVIRONMENT "SC_COPYRIGHT_MESSAGE=DISABLE")
  # The frame loop on two room frames under gdb (breakpoint, steps, next, a hardware watchpoint):
  # the same instructions, cycles and console output as without gdb.
  add_test(NAME firmware.gdb.FrameLoopCyclesUnchangedUnderGdb
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/gdb_frame_loop_test.sh $<TARGET_FILE:gleanmer-vp>
            ${fw_dir}/frame_loop.elf ${GLEANMER_GDB_MULTIARCH})
  set_tests_properties(firmware.gdb.FrameLoopCyclesUnchangedUnderGdb PROPERTIES TIMEOUT 180
    LABELS "firmware;cpu" ENVIRONMENT "SC_COPYRIGHT_MESSAGE=DISABLE")
  # Hardware watch/rwatch/awatch (Z2-Z4) and monitor cycles; the same cycles as without gdb.
  add_test(NAME firmware.gdb.HardwareWatchpointsKeepCycles
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/gdb_hw_watch_test.sh $<TARGET_FILE:gleanmer-vp>
            ${fw_dir}/gdb_target.elf ${GLEANMER_GDB_MULTIARCH})
  set_tests_properties(firmware.gdb.HardwareWatchpointsKeepCycles PROPERTIES TIMEOUT 120
    LABELS "firmware;cpu" ENVIRONMENT "SC_COPYRIGHT_MESSAGE=DISABLE")
  # Device registers written and read from gdb (console, CLINT), monitor regs/diagnose/cycles.
  add_test(NAME firmware.gdb.DeviceRegistersAndMonitor
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/gdb_device_test.sh $<TARGET_FILE:gleanmer-vp>
            ${fw_dir}/gdb_target.elf ${GLEANMER_GDB_MULTIARCH})
  set_tests_properties(firmware.gdb.DeviceRegistersAndMonitor PROPERTIES TIMEOUT 120
    LABELS "firmware;cpu" ENVIRONMENT "SC_COPYRIGHT_MESSAGE=DISABLE")
else()
  message(STATUS "tests/firmware: gdb-multiarch not found: the GDB session test is not registered")
endif()

# gleanmer-vp --trace-insn (whole run and a window): the lines, and the cycles of the run without.
add_test(NAME firmware.trace.InstructionTraceKeepsCycles
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/trace_insn_test.sh $<TARGET_FILE:gleanmer-vp>
          ${fw_dir}/gdb_target.elf)
set_tests_properties(firmware.trace.InstructionTraceKeepsCycles PROPERTIES TIMEOUT 120
  LABELS "firmware;cpu" ENVIRONMENT "SC_COPYRIGHT_MESSAGE=DISABLE")

# firmware.sdk.TemplateBuildsAndRuns: the firmware/examples/template project configured and built
# out of tree with only the SDK (build/<preset>/firmware/sdk), then run on gleanmer-vp.
get_property(fw_sdk GLOBAL PROPERTY GLEANMER_FIRMWARE_SDK_DIR)
add_test(NAME firmware.sdk.TemplateBuildsAndRuns
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/sdk_template_test.sh
          ${PROJECT_SOURCE_DIR}/firmware/examples/template ${fw_sdk} $<TARGET_FILE:gleanmer-vp>)
set_tests_properties(firmware.sdk.TemplateBuildsAndRuns PROPERTIES TIMEOUT 300
  LABELS "firmware" ENVIRONMENT "SC_COPYRIGHT_MESSAGE=DISABLE")

# firmware.diagnosis.*: the VP's own one-line diagnosis of a firmware bug (a masked accelerator
# interrupt, START_FRAME never written, DONE never acknowledged, a store to a read-only register,
# a narrow store to a word register, a load of a write-only one, a jump into unmapped memory, a config block in .bss, a WFI deadlock under --max-cycles).
foreach(c irq_masked no_start no_ack readonly_store narrow_store writeonly_load unmapped_fetch
          bss_config max_cycles_wfi)
  add_test(NAME firmware.diagnosis.${c}
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/diagnosis_test.sh $<TARGET_FILE:gleanmer-vp>
            ${fw_dir} ${c})
  set_tests_properties(firmware.diagnosis.${c} PROPERTIES TIMEOUT 120 LABELS "firmware"
    ENVIRONMENT "SC_COPYRIGHT_MESSAGE=DISABLE")
endforeach()
