# Tests for platform (see cmake/GleanmerTesting.cmake: gleanmer_add_gtest).
set(GLEANMER_TRAFFIC_GENERATOR_DIR ${CMAKE_CURRENT_SOURCE_DIR}/../bus)
gleanmer_add_gtest(test_platform_config SYSTEMC SOURCES config_test.cpp LIBS gleanmer::platform)
target_compile_definitions(test_platform_config PRIVATE
  GLEANMER_CALIBRATION_DIR="${PROJECT_SOURCE_DIR}/calibration")
gleanmer_add_gtest(test_platform_intc SYSTEMC SOURCES interrupt_controller_test.cpp
  LIBS gleanmer::platform TIMEOUT 30)
target_include_directories(test_platform_intc PRIVATE ${GLEANMER_TRAFFIC_GENERATOR_DIR})
gleanmer_add_gtest(test_platform_soc SYSTEMC SOURCES soc_test.cpp LIBS gleanmer::platform TIMEOUT 30)
gleanmer_add_gtest(test_platform_power_architecture SYSTEMC SOURCES power_architecture_test.cpp
  LIBS gleanmer::platform TIMEOUT 30)
target_include_directories(test_platform_soc PRIVATE ${GLEANMER_TRAFFIC_GENERATOR_DIR})
gleanmer_add_gtest(test_platform_registers_doc SOURCES registers_doc_test.cpp)
target_compile_definitions(test_platform_registers_doc PRIVATE
  GLEANMER_DRIVER_INCLUDE="${PROJECT_SOURCE_DIR}/sw-driver/include"
  GLEANMER_REGISTERS_MD="${PROJECT_SOURCE_DIR}/docs/registers.md")

# gleanmer-vp command line: --print-config and configuration errors (exit codes in
# platform/include/gleanmer/platform/exit_codes.h).
function(gleanmer_cli_test name code regex)
  add_test(NAME platform.cli.${name}
    COMMAND ${CMAKE_COMMAND} "-DCMD=$<TARGET_FILE:gleanmer-vp>;${ARGN}" -DEXPECT_CODE=${code}
            "-DEXPECT_OUTPUT=${regex}" -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_exit.cmake)
  set_tests_properties(platform.cli.${name} PROPERTIES TIMEOUT 60)
endfunction()
gleanmer_cli_test(PrintConfig 0 "bus.width_bytes +\\= 8 +bytes" --print-config)
gleanmer_cli_test(PrintConfigWithSet 0 "cpu.quantum_cycles +\\= 1000 .*from --set"
  --set cpu.quantum_cycles=1000 --print-config)
gleanmer_cli_test(PrintConfigJson 0 "\"bus\": {.*\"width_bytes\": 16"
  --set bus.width_bytes=16 --print-config-json)
gleanmer_cli_test(UnknownKey 120 "unknown key 'cache.size_kb'" --set cache.size_kb=0 --print-config)
gleanmer_cli_test(OutOfRange 120 "key 'memories.sram.read_latency_cycles' = 5000: out of range"
  --set memories.sram.read_latency_cycles=5000 --print-config)
gleanmer_cli_test(QueryCoordinatesAboveTheLimitAreBadInput 120
  "key 'query.coordinates' = 1000000000: out of range \\[0, 10000000\\]"
  --set query.coordinates=1000000000 --print-config)
# One bad-input exit code (120) for every tool, CLI11 parse errors included.
foreach(tool_args IN ITEMS "gleanmer-vp|run;--no-such-option" "gleanmer-ref|--no-such-option"
                           "gleanmer-ref|--queries;4000000000"
                           "gleanmer-scene|info;--no-such-option"
                           "gleanmer-power-table|--no-such-option"
                           "gleanmer-power-estimate|--no-such-option"
                           "gleanmer-power-estimate|--queries;4000000000"
                           "gleanmer-cpu-tb|--no-such-option")
  string(REPLACE "|" ";" tool_args "${tool_args}")
  list(POP_FRONT tool_args tool)
  if(TARGET ${tool})
    string(REPLACE ";" "_" tag "${tool_args}")
    string(REGEX REPLACE "[^A-Za-z0-9_]" "" tag "${tag}")
    add_test(NAME platform.cli.BadInputExitCode.${tool}.${tag}
      COMMAND ${CMAKE_COMMAND} "-DCMD=$<TARGET_FILE:${tool}>;${tool_args}" -DEXPECT_CODE=120
              -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_exit.cmake)
    set_tests_properties(platform.cli.BadInputExitCode.${tool}.${tag} PROPERTIES TIMEOUT 60
      ENVIRONMENT "SC_COPYRIGHT_MESSAGE=DISABLE")
  endif()
endforeach()
gleanmer_cli_test(BadConfigFile 120 "bad_config.json: unknown key 'bus.speed'"
  --config ${CMAKE_CURRENT_SOURCE_DIR}/data/bad_config.json --print-config)
# Bad JSON in a --config file: one line naming the file, the configuration error exit code (the
# 100000-level file used to overflow the stack while flattening).
set(bad_json_script ${PROJECT_SOURCE_DIR}/tests/config/bad_json_cli.cmake)
foreach(kind_regex IN ITEMS "deep|nested deeper than 64" "duplicate|duplicate key 'fx'"
                            "overflow|invalid JSON: byte [0-9]+: number overflow")
  string(REPLACE "|" ";" kind_regex "${kind_regex}")
  list(GET kind_regex 0 kind)
  list(GET kind_regex 1 regex)
  add_test(NAME platform.cli.BadJsonConfig_${kind}
    COMMAND ${CMAKE_COMMAND} -DKIND=${kind} -DFILE=${CMAKE_CURRENT_BINARY_DIR}/bad_${kind}.json
            "-DPREFIX={\"bus\": " "-DSUFFIX=}"
            "-DCMD=$<TARGET_FILE:gleanmer-vp>;--config;%JSON%;--print-config" -DEXPECT_CODE=120
            "-DEXPECT_OUTPUT=bad_${kind}.json: .*${regex}" -P ${bad_json_script})
  set_tests_properties(platform.cli.BadJsonConfig_${kind} PROPERTIES TIMEOUT 60)
endforeach()
gleanmer_cli_test(MissingElf 120 "File does not exist" run --elf /nonexistent.elf)
# --memory: one size limit shared with gleanmer-cpu-tb (cpu::kMaxExtraMemoryBytes), checked
# before anything is allocated.
gleanmer_cli_test(MemoryTooLarge 120 "0x80000000:0xffffffff: size must be between 1 byte and 1 GB"
  run --memory 0x80000000:0xffffffff --elf ${CMAKE_CURRENT_SOURCE_DIR}/CMakeLists.txt)
gleanmer_cli_test(MisalignedBadValue 120 "cpu.misaligned" --set cpu.misaligned=emulate --print-config)
gleanmer_cli_test(PmpEntriesOutOfRange 120 "cpu.pmp.entries" --set cpu.pmp.entries=17 --print-config)
# Cross-field checks run when the configuration is loaded, before anything is simulated.
gleanmer_cli_test(CacheGeometryRefusedUpFront 120
  "accel.cache.size_kb = 8 \\(from --set\\), accel.cache.line_bytes = 64 \\(default\\), accel.cache.ways = 11 \\(default\\): cache.capacity_bytes = 8192 is not a multiple"
  run --scenario room --frames 2 --set accel.cache.size_kb=8)
# The memory structure's widths: powers of two, a cache word no wider than its line.
gleanmer_cli_test(CacheWordWiderThanTheLineRefused 120
  "accel.cache.data_width_bytes = 8 \\(default\\).*cache.data_width_bytes = 8 is not a power of two of at most the 4-byte line"
  run --scenario room --frames 1 --set accel.cache.line_bytes=4)
gleanmer_cli_test(GlbWordNotAPowerOfTwoRefused 120
  "key 'memories.glb.word_bytes' = 6: expected a power of two"
  --set memories.glb.word_bytes=6 --print-config)
# Output files are whole or absent: a VCD or bus trace that cannot be written ends the run with
# 123 and the file named; bad output paths are refused (120) before anything is simulated.
# A 2-frame VCD fails only at its final flush, which throws after SystemC's coroutine switches:
# AddressSanitizer's stack bookkeeping cannot follow those and reports a false
# stack-buffer-overflow (decision 0063), so this case runs in the release suite only.
if(NOT GLEANMER_SANITIZE)
  gleanmer_cli_test(VcdToFullDevice 123 "gleanmer-vp: /dev/full: cannot write: No space left on device"
    run --scenario room --frames 2 --vcd /dev/full)
endif()
gleanmer_cli_test(BusTraceToFullDevice 123
  "gleanmer-vp: /dev/full: cannot write: No space left on device"
  run --scenario room --frames 2 --trace-bus /dev/full)
# Files written after the simulation fail the same way (and, under AddressSanitizer, the
# exception thrown after the kernel's coroutines ran is not taken for a stack overflow).
gleanmer_cli_test(ProfileToFullDevice 123
  "gleanmer-vp: /dev/full: cannot write: No space left on device"
  run --scenario room --frames 2 --profile /dev/full)
gleanmer_cli_test(SaveMapToFullDevice 123
  "/dev/full: cannot write: No space left on device"
  run --scenario room --frames 2 --save-map /dev/full)
add_test(NAME platform.cli.OutputPathsRefusedBeforeTheRun
  COMMAND ${CMAKE_COMMAND} -DVP=$<TARGET_FILE:gleanmer-vp>
          -DDIR=${CMAKE_CURRENT_BINARY_DIR}/output_paths -P ${CMAKE_CURRENT_SOURCE_DIR}/output_paths.cmake)
set_tests_properties(platform.cli.OutputPathsRefusedBeforeTheRun PROPERTIES TIMEOUT 120)
# docs/configuration.md is the output of --print-config-markdown (regenerate it with
# `gleanmer-vp --print-config-markdown > docs/configuration.md`).
add_test(NAME platform.cli.ConfigurationReferenceUpToDate
  COMMAND ${CMAKE_COMMAND} -DVP=$<TARGET_FILE:gleanmer-vp>
          -DPAGE=${PROJECT_SOURCE_DIR}/docs/configuration.md
          -DOUT=${CMAKE_CURRENT_BINARY_DIR}/configuration.md
          -P ${CMAKE_CURRENT_SOURCE_DIR}/configuration_page.cmake)
set_tests_properties(platform.cli.ConfigurationReferenceUpToDate PROPERTIES TIMEOUT 60)

# Firmware-on-VP tests of the platform (need the RISC-V cross compiler and the CPU model).
# fw/bus_faults.c: DECERR / SLVERR reach the CPU as access-fault traps and the firmware reports
# them on the console.
find_program(GLEANMER_RV_GCC riscv64-unknown-elf-gcc)
if(GLEANMER_RV_GCC AND GLEANMER_BUILD_FIRMWARE)
  set(fw_dir ${CMAKE_CURRENT_SOURCE_DIR}/fw)
  set(fw_elfs)
  # <name>[=<source>:<-D option>]: fw/<name>.c, or fw/<source>.c built with the option.
  foreach(prog bus_faults intc_irq spin compute sleep_forever glb_stream misaligned
          illegal_no_handler glb_overflow stack_overflow timer_storm timer_polling
          exit_code_119=exit_code:-DCODE=119 exit_code_256=exit_code:-DCODE=256
          exit_code_139=exit_code:-DCODE=139 exit_code_minus1=exit_code:-DCODE=-1)
    set(src ${prog})
    set(def)
    if(prog MATCHES "^([a-z0-9_]+)=([a-z0-9_]+):(.*)$")
      set(prog ${CMAKE_MATCH_1})
      set(src ${CMAKE_MATCH_2})
      set(def ${CMAKE_MATCH_3})
    endif()
    set(elf ${CMAKE_CURRENT_BINARY_DIR}/${prog}.elf)
    add_custom_command(OUTPUT ${elf}
      COMMAND ${GLEANMER_RV_GCC} -march=rv32im -misa-spec=2.2 -mabi=ilp32 -Os -ffreestanding
              -nostdlib -Wl,--no-warn-rwx-segments -I${PROJECT_SOURCE_DIR}/sw-driver/include
              ${def} -T ${fw_dir}/link.ld ${fw_dir}/start.S ${fw_dir}/${src}.c -lgcc -o ${elf}
      DEPENDS ${fw_dir}/link.ld ${fw_dir}/start.S ${fw_dir}/${src}.c
              ${PROJECT_SOURCE_DIR}/sw-driver/include/gleanmer/memory_map.h
      COMMENT "RISC-V firmware for the platform tests: ${prog}.elf")
    list(APPEND fw_elfs ${elf})
  endforeach()
  add_custom_target(platform_test_firmware ALL DEPENDS ${fw_elfs})
  set(bus_faults ${CMAKE_CURRENT_BINARY_DIR}/bus_faults.elf)
  set(intc_irq ${CMAKE_CURRENT_BINARY_DIR}/intc_irq.elf)
  if(TARGET gleanmer_cpu)
    gleanmer_cli_test(BusFaultsReachFirmware 0
      "\\[fw\\] DECERR load: mcause=0x00000005 mtval=0x40000000 ok.*\\[fw\\] SLVERR store accel: mcause=0x00000007 mtval=0x20000000 ok.*all bus errors reported"
      run --elf ${bus_faults})
    gleanmer_cli_test(BusFaultsNoDmi 0 "all bus errors reported" run --no-dmi --elf ${bus_faults})
    gleanmer_cli_test(InterruptControllerDrivesMeip 0
      "\\[fw\\] irq ACCEL_DONE.*\\[fw\\] irq TIMER.*interrupt controller ok" run --elf ${intc_irq})
    gleanmer_cli_test(MaxCyclesExitCode 121 "max-cycles" run --max-cycles 200 --elf ${intc_irq})
    set(spin ${CMAKE_CURRENT_BINARY_DIR}/spin.elf)
    gleanmer_cli_test(HungFirmwareStopsAtMaxCycles 121 "max-cycles"
      run --max-cycles 1000000 --elf ${spin})
    gleanmer_cli_test(HungFirmwareStopsAtMaxSeconds 122 "max-seconds"
      run --max-seconds 0.2 --set sim.budget_cycles_per_frame=0 --elf ${spin})
    gleanmer_add_gtest(test_platform_contention SYSTEMC SOURCES soc_contention_test.cpp
      LIBS gleanmer::platform TIMEOUT 60)
    target_include_directories(test_platform_contention PRIVATE ${GLEANMER_TRAFFIC_GENERATOR_DIR})
    target_compile_definitions(test_platform_contention PRIVATE
      GLEANMER_VP="$<TARGET_FILE:gleanmer-vp>"
      GLEANMER_GLB_STREAM_ELF="${CMAKE_CURRENT_BINARY_DIR}/glb_stream.elf")
    add_dependencies(test_platform_contention gleanmer-vp platform_test_firmware)
    # cpu.misaligned (decision 0031): split completes misaligned accesses, trap (default) traps.
    set(misaligned ${CMAKE_CURRENT_BINARY_DIR}/misaligned.elf)
    gleanmer_cli_test(MisalignedSplitCompletes 0 "firmware exit code 0"
      run --set cpu.misaligned=split --elf ${misaligned})
    gleanmer_cli_test(MisalignedSplitNoDmi 0 "firmware exit code 0"
      run --no-dmi --set cpu.misaligned=split --elf ${misaligned})
    gleanmer_cli_test(MisalignedTrapsByDefault 14 "firmware exit code 14" run --elf ${misaligned})
    gleanmer_cli_test(SleepingForeverIsFatal 123 "nothing can wake it"
      run --elf ${CMAKE_CURRENT_BINARY_DIR}/sleep_forever.elf)
    # Runaway firmware stops by default (docs/decisions/0064-runaway-firmware.md): the
    # detector's one stop line names the rule, the PC and its function, mcause and mtval.
    set(b ${CMAKE_CURRENT_BINARY_DIR})
    gleanmer_cli_test(RunawayIllegalInstructionWithoutHandler 126
      "runaway, the firmware did not exit \\(process exit 126\\).*runaway: trap loop: exception \\(mcause 0x00000002, mepc 0x[0-9a-f]+, mtval 0xffffffff\\) again while its handler runs.*mepc 0x[0-9a-f]+ in main"
      run --elf ${b}/illegal_no_handler.elf)
    gleanmer_cli_test(RunawayGlobalBufferOverflowWithoutHandler 126
      "runaway: trap loop: exception \\(mcause 0x00000007, mepc 0x[0-9a-f]+, mtval 0x10080000\\).*in main"
      run --elf ${b}/glb_overflow.elf)
    gleanmer_cli_test(RunawayStackOverflow 126
      "runaway: trap loop: exception \\(mcause 0x00000007.*again while its handler runs.*mepc 0x[0-9a-f]+ in trap_handler"
      run --elf ${b}/stack_overflow.elf)
    gleanmer_cli_test(RunawayTimerInterruptStorm 126
      "runaway: trap storm: 10000 traps in a row.*mcause 0x80000007"
      run --elf ${b}/timer_storm.elf)
    gleanmer_cli_test(PollingAndWfiTimerFirmwareIsNotStopped 0 "firmware exit code 0 \\(process exit 0\\)"
      run --elf ${b}/timer_polling.elf)
    gleanmer_cli_test(HungFirmwareStopsAtTheDefaultBudget 121
      "max-cycles: the default cycle budget of 100000000 cycles.*pc 0x[0-9a-f]+ in main"
      run --elf ${b}/spin.elf)
    gleanmer_cli_test(MaxCyclesNamesTheFinalPc 121 "max-cycles: 1000 cycles; pc 0x[0-9a-f]+ in main"
      run --max-cycles 1000 --elf ${b}/spin.elf)
    # Firmware exit codes: 0..119 pass through; others are 127 (never 0, never 128 and above).
    gleanmer_cli_test(FirmwareExitCode119PassesThrough 119 "firmware exit code 119 \\(process exit 119\\)"
      run --elf ${b}/exit_code_119.elf)
    gleanmer_cli_test(FirmwareExitCode256IsNotSuccess 127
      "firmware exit code 256 \\(outside 0..119\\) \\(process exit 127\\)" run --elf ${b}/exit_code_256.elf)
    gleanmer_cli_test(FirmwareExitCode139IsNotASignal 127 "firmware exit code 139"
      run --elf ${b}/exit_code_139.elf)
    gleanmer_cli_test(FirmwareExitCodeNegative 127 "firmware exit code -1"
      run --elf ${b}/exit_code_minus1.elf)
    # run --scenario with the built-in frame-loop firmware (firmware/app/frame_loop.c).
    get_property(gleanmer_fw_dir GLOBAL PROPERTY GLEANMER_FIRMWARE_DIR)
    if(gleanmer_fw_dir AND TARGET gleanmer_firmware)
      gleanmer_add_gtest(test_platform_scenario SYSTEMC SOURCES scenario_test.cpp
        LIBS gleanmer::platform TIMEOUT 120)
      add_dependencies(test_platform_scenario gleanmer_firmware)
      # Kernel-free, but the platform library links SystemC: the SystemC test main.
      gleanmer_add_gtest(test_platform_cpu_profile SYSTEMC SOURCES cpu_profile_test.cpp
        LIBS gleanmer::platform)
      gleanmer_add_gtest(test_platform_cpu_energy SYSTEMC SOURCES cpu_energy_test.cpp
        LIBS gleanmer::platform TIMEOUT 120)
      add_dependencies(test_platform_cpu_energy gleanmer_firmware)
      add_test(NAME platform.cli.PollingCostsTheCpuEnergyItsInstructionsDo
        COMMAND ${CMAKE_COMMAND} -DVP=$<TARGET_FILE:gleanmer-vp>
                -DOUT=${CMAKE_CURRENT_BINARY_DIR}/wait_mode_energy
                -P ${CMAKE_CURRENT_SOURCE_DIR}/wait_mode_energy.cmake)
      set_tests_properties(platform.cli.PollingCostsTheCpuEnergyItsInstructionsDo
                           PROPERTIES TIMEOUT 120)
      add_test(NAME platform.cli.ProfileCyclesAddUpToTheRuns
        COMMAND ${CMAKE_COMMAND} -DVP=$<TARGET_FILE:gleanmer-vp>
                -DOUT=${CMAKE_CURRENT_BINARY_DIR}/profile_check
                -P ${CMAKE_CURRENT_SOURCE_DIR}/profile_check.cmake)
      set_tests_properties(platform.cli.ProfileCyclesAddUpToTheRuns PROPERTIES TIMEOUT 120)
      gleanmer_add_gtest(test_platform_engines SYSTEMC SOURCES engines_bitexact_test.cpp
        LIBS gleanmer::platform TIMEOUT 240)
      add_dependencies(test_platform_engines gleanmer_firmware)
      # A fully associative (ways = 0) and an 88-way cache run end to end with the report (the
      # power and area model take the resolved geometry).
      gleanmer_cli_test(FullyAssociativeCacheRunWithReport 0 "queries done: 64 coordinates.*firmware exit code 0"
        run --scenario room --frames 1 --set accel.cache.ways=0 --set query.coordinates=64
        --out ${CMAKE_CURRENT_BINARY_DIR}/room1_fully_associative)
      gleanmer_cli_test(EightyEightWayCacheRunWithReport 0 "queries done: 64 coordinates.*firmware exit code 0"
        run --scenario room --frames 1 --set accel.cache.ways=88 --set query.coordinates=64
        --out ${CMAKE_CURRENT_BINARY_DIR}/room1_88_ways)
      add_test(NAME platform.cli.ScenarioRoomTwentyFramesAllReported
        COMMAND ${CMAKE_COMMAND} -DVP=$<TARGET_FILE:gleanmer-vp> -DFRAMES=20
                -DOUT=${CMAKE_CURRENT_BINARY_DIR}/room20 -P ${CMAKE_CURRENT_SOURCE_DIR}/scenario_frames.cmake)
      set_tests_properties(platform.cli.ScenarioRoomTwentyFramesAllReported PROPERTIES TIMEOUT 120)
      find_program(GLEANMER_VCD2FST vcd2fst)  # GTKWave's converter, optional
      set(vcd2fst_arg)
      if(GLEANMER_VCD2FST)
        set(vcd2fst_arg -DVCD2FST=${GLEANMER_VCD2FST})
      endif()
      add_test(NAME platform.cli.ScenarioVcd
        COMMAND ${CMAKE_COMMAND} -DVP=$<TARGET_FILE:gleanmer-vp> ${vcd2fst_arg}
                -DVCD=${CMAKE_CURRENT_BINARY_DIR}/room2.vcd -P ${CMAKE_CURRENT_SOURCE_DIR}/vcd_check.cmake)
      set_tests_properties(platform.cli.ScenarioVcd PROPERTIES TIMEOUT 120)
      # Faults end with a clear message and an exit code; nothing hangs.
      gleanmer_cli_test(FaultShortPayload 2
        "\\[fw\\] frame 1: depth input error 2 \\(short payload\\), 307200 bytes \\(header says 614400\\)"
        run --scenario room --frames 3 --fault short-payload@1)
      gleanmer_cli_test(FaultOversizePayload 2
        "\\[fw\\] frame 1: depth input error 3 \\(oversize payload\\), 615680 bytes"
        run --scenario room --frames 3 --fault oversize-payload@1)
      gleanmer_cli_test(FaultPoseWrittenTwice 2
        "\\[fw\\] frame 1: pose mailbox error 4 \\(pose written twice without a frame\\)"
        run --scenario room --frames 3 --fault double-pose@1)
      gleanmer_cli_test(FaultStreamStopsMidFrame 3
        "\\[fw\\] frame 1: accelerator error 2 \\(input timeout\\) in engine page 1, info 240"
        run --scenario room --frames 3 --fault stop-mid-frame@1)
      gleanmer_cli_test(FaultFirmwareNeverAnswersWatchdog 125
        "host link: frame 0 row 4: the depth FIFO stayed full for 10000000 cycles"
        run --scenario room --frames 2 --elf ${CMAKE_CURRENT_BINARY_DIR}/spin.elf)
      # The host's query workload generation honours --max-seconds (10 million coordinates
      # take far longer than the limit to generate; the timeout catches a run that ignores it).
      gleanmer_cli_test(QueryWorkloadHonoursMaxSeconds 122 "max-seconds: 1 s of host time"
        run --scenario room --frames 2 --set query.coordinates=10000000 --max-seconds 1)
      set_tests_properties(platform.cli.QueryWorkloadHonoursMaxSeconds PROPERTIES TIMEOUT 20)
      gleanmer_cli_test(FaultFirmwareNeverAnswersMaxCycles 121 "max-cycles"
        run --scenario room --frames 2 --max-cycles 2000000 --elf ${CMAKE_CURRENT_BINARY_DIR}/spin.elf)
      gleanmer_cli_test(FaultBusErrorTrapReported 4
        "\\[fw\\] bus error: store access fault at address 0x2000000c"
        run --scenario room --frames 3 --elf ${gleanmer_fw_dir}/frame_loop_bus_error.elf)
      if(TARGET gleanmer-scene)
        add_test(NAME platform.cli.RecordedSequencesTumAndTartanAir
          COMMAND ${CMAKE_COMMAND} -DVP=$<TARGET_FILE:gleanmer-vp>
                  -DSCENE=$<TARGET_FILE:gleanmer-scene> -DDIR=${CMAKE_CURRENT_BINARY_DIR}/datasets
                  -P ${CMAKE_CURRENT_SOURCE_DIR}/dataset_run.cmake)
        set_tests_properties(platform.cli.RecordedSequencesTumAndTartanAir PROPERTIES TIMEOUT 120)
      endif()
      # --stats-every: one line per block of frames (wall and CPU time per frame, memory).
      gleanmer_cli_test(StatsEveryPrintsTimeAndMemory 0
        "stats: 4 frames, [0-9.]+ host ms/frame \\([0-9.]+ CPU ms/frame\\) over the last 2, RSS [0-9.]+ MB"
        run --scenario room --frames 4 --stats-every 2)
      if(TARGET gleanmer-ref)
        add_test(NAME platform.cli.EmptyDepthFramesAddNothingInBothModels
          COMMAND ${CMAKE_COMMAND} -DVP=$<TARGET_FILE:gleanmer-vp> -DREF=$<TARGET_FILE:gleanmer-ref>
                  -DSCENARIO=${CMAKE_CURRENT_SOURCE_DIR}/data/empty_view.json
                  -DDIR=${CMAKE_CURRENT_BINARY_DIR}/empty_depth_frames
                  -P ${CMAKE_CURRENT_SOURCE_DIR}/empty_depth_frames.cmake)
        set_tests_properties(platform.cli.EmptyDepthFramesAddNothingInBothModels
                             PROPERTIES TIMEOUT 120)
      endif()
      # The bus figures (and everything else simulated in the reports) with DMI on and off.
      foreach(topology shared crossbar)
        add_test(NAME platform.cli.SameBusFiguresWithAndWithoutDmi.${topology}
          COMMAND ${CMAKE_COMMAND} -DVP=$<TARGET_FILE:gleanmer-vp>
                  -DOUT=${CMAKE_CURRENT_BINARY_DIR}/same_bus_figures_${topology}
                  "-DARGS=--scenario;room;--frames;3;--set;bus.topology=${topology}"
                  -P ${CMAKE_CURRENT_SOURCE_DIR}/same_bus_figures.cmake)
        set_tests_properties(platform.cli.SameBusFiguresWithAndWithoutDmi.${topology}
                             PROPERTIES TIMEOUT 120)
      endforeach()
      # DMI on/off and the quantum on the default shared bus, where the CPU's SRAM traffic and
      # the Gaussian management engine's write-back bursts share the channels (the router
      # revokes DMI while the engine uses them, decision 0049); and with one channel pair per
      # target. SameCyclesAcrossQuanta adds a quantum of 100000 cycles (DMI on).
      add_test(NAME platform.cli.SameCyclesWithAndWithoutDmi.scenario
        COMMAND ${CMAKE_COMMAND} -DVP=$<TARGET_FILE:gleanmer-vp> "-DARGS=--scenario;room;--frames;2"
                -P ${CMAKE_CURRENT_SOURCE_DIR}/same_cycles.cmake)
      set_tests_properties(platform.cli.SameCyclesWithAndWithoutDmi.scenario PROPERTIES TIMEOUT 120)
      add_test(NAME platform.cli.SameCyclesWithAndWithoutDmi.scenario_crossbar
        COMMAND ${CMAKE_COMMAND} -DVP=$<TARGET_FILE:gleanmer-vp>
                "-DARGS=--scenario;room;--frames;2;--set;bus.topology=crossbar"
                -P ${CMAKE_CURRENT_SOURCE_DIR}/same_cycles.cmake)
      set_tests_properties(platform.cli.SameCyclesWithAndWithoutDmi.scenario_crossbar
                           PROPERTIES TIMEOUT 120)
      add_test(NAME platform.cli.SameCyclesAcrossQuanta.scenario
        COMMAND ${CMAKE_COMMAND} -DVP=$<TARGET_FILE:gleanmer-vp> "-DARGS=--scenario;room;--frames;2"
                -DQUANTA_ONLY=ON -P ${CMAKE_CURRENT_SOURCE_DIR}/same_cycles.cmake)
      set_tests_properties(platform.cli.SameCyclesAcrossQuanta.scenario PROPERTIES TIMEOUT 120)
      gleanmer_cli_test(ScenarioUnknown 120 "scenario 'nosuch': neither a built-in"
        run --scenario nosuch)
      gleanmer_cli_test(FaultUnknown 120 "--fault bogus: unknown fault"
        run --scenario room --frames 1 --fault bogus)
      gleanmer_cli_test(FaultNeedsASource 120 "--fault needs a frame source"
        run --elf ${bus_faults} --fault short-payload)
    endif()
    add_test(NAME platform.cli.TraceBusWritesTransactions
      COMMAND ${CMAKE_COMMAND} -DVP=$<TARGET_FILE:gleanmer-vp> -DELF=${bus_faults}
              -DTRACE=${CMAKE_CURRENT_BINARY_DIR}/bus_faults.trace
              -P ${CMAKE_CURRENT_SOURCE_DIR}/trace_bus.cmake)
    # DMI and the quantum never change simulated time (the summary's cycle count).
    foreach(prog bus_faults intc_irq)
      add_test(NAME platform.cli.SameCyclesWithAndWithoutDmi.${prog}
        COMMAND ${CMAKE_COMMAND} -DVP=$<TARGET_FILE:gleanmer-vp> -DELF=${CMAKE_CURRENT_BINARY_DIR}/${prog}.elf
                -P ${CMAKE_CURRENT_SOURCE_DIR}/same_cycles.cmake)
      set_tests_properties(platform.cli.SameCyclesWithAndWithoutDmi.${prog} PROPERTIES TIMEOUT 60)
    endforeach()
  endif()
endif()

# The standard RISC-V ISA tests (riscv-software-src/riscv-tests, "p" environment), run with
# `gleanmer-vp run --memory 0x80000000:64K --elf` (decision 0036). They are not in the
# repository: configure with -DGLEANMER_RISCV_TESTS_DIR=<checkout with env/ populated> to build
# rv32ui, rv32um (-march=rv32im), rv32uc (rv32imc) and rv32mi and register one ctest each
# (label riscv-tests; the test's exit code is its failing TESTNUM, 0 = pass).
set(GLEANMER_RISCV_TESTS_DIR "" CACHE PATH "riscv-tests checkout for the ISA compliance ctests")
if(GLEANMER_RISCV_TESTS_DIR AND GLEANMER_RV_GCC AND TARGET gleanmer_cpu)
  set(rvt ${GLEANMER_RISCV_TESTS_DIR})
  if(NOT EXISTS ${rvt}/env/p/riscv_test.h OR NOT EXISTS ${rvt}/isa/macros/scalar/test_macros.h)
    message(FATAL_ERROR "GLEANMER_RISCV_TESTS_DIR=${rvt}: env/p/riscv_test.h or "
                        "isa/macros/scalar/test_macros.h missing (is the env submodule there?)")
  endif()
  set(rvt_elfs)
  foreach(suite rv32ui rv32um rv32uc rv32mi)
    set(march rv32im)
    if(suite STREQUAL "rv32uc")
      set(march rv32imc)
    endif()
    file(GLOB sources ${rvt}/isa/${suite}/*.S)
    foreach(src IN LISTS sources)
      get_filename_component(name ${src} NAME_WE)
      set(elf ${CMAKE_CURRENT_BINARY_DIR}/riscv-tests/${suite}-p-${name})
      add_custom_command(OUTPUT ${elf}
        COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_CURRENT_BINARY_DIR}/riscv-tests
        COMMAND ${GLEANMER_RV_GCC} -march=${march} -misa-spec=2.2 -mabi=ilp32 -static
                -mcmodel=medany -fvisibility=hidden -nostdlib -nostartfiles
                -Wl,--no-warn-rwx-segments -I${rvt}/env/p -I${rvt}/isa/macros/scalar
                -T ${rvt}/env/p/link.ld ${src} -o ${elf}
        DEPENDS ${src} COMMENT "riscv-tests: ${suite}-p-${name}")
      list(APPEND rvt_elfs ${elf})
      # ma_data expects misaligned accesses to complete (cpu.misaligned=split, decision 0031);
      # ma_addr expects them to trap (the default).
      set(extra)
      if(name STREQUAL "ma_data")
        set(extra --set cpu.misaligned=split)
      endif()
      add_test(NAME riscv-tests.${suite}-p-${name}
        COMMAND gleanmer-vp run --memory 0x80000000:64K --max-cycles 10000000 ${extra}
                --elf ${elf})
      set_tests_properties(riscv-tests.${suite}-p-${name} PROPERTIES LABELS riscv-tests
        TIMEOUT 30 ENVIRONMENT SC_COPYRIGHT_MESSAGE=DISABLE)
    endforeach()
  endforeach()
  add_custom_target(riscv_tests ALL DEPENDS ${rvt_elfs})
endif()

# Waveforms (VcdWriter, VcdTracer) and the config block.
gleanmer_add_gtest(test_platform_vcd SYSTEMC SOURCES vcd_test.cpp LIBS gleanmer::platform
  TIMEOUT 30)
target_include_directories(test_platform_vcd PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../io)

gleanmer_isolate_frame_cache()
