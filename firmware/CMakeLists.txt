# firmware: the RISC-V programs, built with the cross compiler as an external project
# (firmware/rv32, toolchain firmware/toolchain-rv32.cmake). The host build only drives it.
# Outputs: ${CMAKE_BINARY_DIR}/firmware/*.elf; the global property GLEANMER_FIRMWARE_DIR names
# that folder and the target gleanmer_firmware builds it (tests depend on it).
set_property(GLOBAL PROPERTY GLEANMER_FIRMWARE_DIR "")
if(NOT GLEANMER_BUILD_FIRMWARE)
  message(STATUS "firmware: GLEANMER_BUILD_FIRMWARE is OFF: not building the RISC-V firmware "
                 "(firmware-on-VP tests are skipped)")
  return()
endif()
find_program(GLEANMER_RV_GCC riscv64-unknown-elf-gcc)
if(NOT GLEANMER_RV_GCC)
  message(STATUS "firmware: riscv64-unknown-elf-gcc not found: not building the RISC-V firmware "
                 "(install gcc-riscv64-unknown-elf picolibc-riscv64-unknown-elf, see "
                 "scripts/setup); firmware-on-VP tests are skipped")
  return()
endif()
execute_process(COMMAND ${GLEANMER_RV_GCC} -print-file-name=picolibc.specs
                OUTPUT_VARIABLE _gleanmer_specs OUTPUT_STRIP_TRAILING_WHITESPACE
                RESULT_VARIABLE _gleanmer_rc ERROR_QUIET)
if(NOT _gleanmer_rc EQUAL 0 OR NOT IS_ABSOLUTE "${_gleanmer_specs}" OR
   NOT EXISTS "${_gleanmer_specs}")
  message(STATUS "firmware: picolibc.specs not found: not building the RISC-V firmware "
                 "(install picolibc-riscv64-unknown-elf); firmware-on-VP tests are skipped")
  return()
endif()

include(ExternalProject)
set(GLEANMER_FIRMWARE_DIR ${CMAKE_BINARY_DIR}/firmware)
# The programs the tests use (BUILD_BYPRODUCTS lets Ninja know who makes them).
set(GLEANMER_FIRMWARE_PROGRAMS
  hello crc32 qsort matmul traps timer irq_external bench gdb_target
  bad_unmapped bad_zeros bad_loop bad_sleep bad_mmio
  isa_alu isa_shift isa_branch isa_loadstore isa_muldiv isa_compressed isa_compressed_illegal
  isa_csr isa_traps isa_fence_i
  frame_loop frame_loop_bus_error
  buggy_irq_masked buggy_no_start buggy_no_ack buggy_readonly_store
  buggy_narrow_store buggy_writeonly_load buggy_bss_config)
set(_byproducts)
foreach(p IN LISTS GLEANMER_FIRMWARE_PROGRAMS)
  list(APPEND _byproducts ${GLEANMER_FIRMWARE_DIR}/${p}.elf)
endforeach()
set(_sdk_byproducts ${GLEANMER_FIRMWARE_DIR}/libgleanmer_fw_rt.a
  ${GLEANMER_FIRMWARE_DIR}/libgleanmer_fw_config_block.a
  ${GLEANMER_FIRMWARE_DIR}/app/libgleanmer_fw_driver.a)
ExternalProject_Add(gleanmer_firmware
  SOURCE_DIR ${CMAKE_CURRENT_SOURCE_DIR}/rv32
  BINARY_DIR ${GLEANMER_FIRMWARE_DIR}
  CMAKE_ARGS
    -DCMAKE_TOOLCHAIN_FILE=${CMAKE_CURRENT_SOURCE_DIR}/toolchain-rv32.cmake
    -DCMAKE_BUILD_TYPE=Release
    -DGLEANMER_SW_DRIVER_INCLUDE=${PROJECT_SOURCE_DIR}/sw-driver/include
  INSTALL_COMMAND ""
  BUILD_ALWAYS ON
  BUILD_BYPRODUCTS ${_byproducts} ${_sdk_byproducts}
  USES_TERMINAL_BUILD OFF)
set_property(GLOBAL PROPERTY GLEANMER_FIRMWARE_DIR ${GLEANMER_FIRMWARE_DIR})
set_property(GLOBAL PROPERTY GLEANMER_FIRMWARE_PROGRAMS "${GLEANMER_FIRMWARE_PROGRAMS}")

# The firmware SDK in the build tree: ${GLEANMER_FIRMWARE_DIR}/sdk (GleanmerFirmwareConfig.cmake
# and the toolchain file; docs/firmware.md "Your own firmware").
set_property(GLOBAL PROPERTY GLEANMER_FIRMWARE_SDK_DIR ${GLEANMER_FIRMWARE_DIR}/sdk)

# Installed: the ELFs and the SDK (linker script, runtime, driver and config-block libraries, their
# headers, the CMake package and toolchain file in firmware/cmake) to build more programs against
# the same memory map; the driver headers also install with gleanmer::memory_map.
install(FILES ${_byproducts} ${GLEANMER_FIRMWARE_DIR}/gleanmer.ld
  ${GLEANMER_FIRMWARE_DIR}/libgleanmer_fw_rt.a ${GLEANMER_FIRMWARE_DIR}/libgleanmer_fw_config_block.a
  ${GLEANMER_FIRMWARE_DIR}/app/libgleanmer_fw_driver.a
  DESTINATION ${GLEANMER_INSTALL_FIRMWAREDIR})
install(DIRECTORY rv32/rt/include/ ${PROJECT_SOURCE_DIR}/sw-driver/include/
  DESTINATION ${GLEANMER_INSTALL_FIRMWAREDIR}/include)
install(FILES ${GLEANMER_FIRMWARE_DIR}/sdk-install/GleanmerFirmwareConfig.cmake
  ${GLEANMER_FIRMWARE_DIR}/sdk-install/toolchain-rv32.cmake
  DESTINATION ${GLEANMER_INSTALL_FIRMWAREDIR}/cmake)
