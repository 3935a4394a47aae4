# Gleanmer firmware (RISC-V RV32IMC, machine mode), built by the host build as an external
# project with firmware/toolchain-rv32.cmake. Every program is an ELF in this build folder.
cmake_minimum_required(VERSION 3.20)
project(gleanmer_firmware C ASM)

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
if(NOT GLEANMER_SW_DRIVER_INCLUDE)
  set(GLEANMER_SW_DRIVER_INCLUDE ${CMAKE_CURRENT_SOURCE_DIR}/../../sw-driver/include)
endif()
set(GLEANMER_FW_STACK_SIZE 4096 CACHE STRING "Stack bytes reserved at the top of the SRAM")

# The linker script is generated from the memory map header (the single source of truth).
set(memory_map ${GLEANMER_SW_DRIVER_INCLUDE}/gleanmer/memory_map.h)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${memory_map})
file(STRINGS ${memory_map} map_lines REGEX "^#define GLEANMER_[A-Z0-9_]+ +0x[0-9A-Fa-f]+u?")
foreach(line IN LISTS map_lines)
  string(REGEX MATCH "^#define (GLEANMER_[A-Z0-9_]+) +(0x[0-9A-Fa-f]+)" _ "${line}")
  set(${CMAKE_MATCH_1} ${CMAKE_MATCH_2})
endforeach()
foreach(required GLEANMER_SRAM_BASE GLEANMER_SRAM_SIZE GLEANMER_IO_BASE)
  if(NOT DEFINED ${required})
    message(FATAL_ERROR "firmware: ${required} not found in ${memory_map}")
  endif()
endforeach()
set(GLEANMER_LINKER_SCRIPT ${CMAKE_BINARY_DIR}/gleanmer.ld)
set(GLEANMER_LD_EXTRA_PHDRS "")
set(GLEANMER_LD_EXTRA_SECTIONS "")
configure_file(link/gleanmer.ld.in ${GLEANMER_LINKER_SCRIPT} @ONLY)
# A variant for the loader's bad-input test: a .mmio section in its own segment in the IO window.
set(GLEANMER_MMIO_LINKER_SCRIPT ${CMAKE_BINARY_DIR}/gleanmer_mmio_test.ld)
set(GLEANMER_LD_EXTRA_PHDRS "\n  mmio PT_LOAD FLAGS(6);")
set(GLEANMER_LD_EXTRA_SECTIONS "  .mmio ${GLEANMER_IO_BASE} : { KEEP(*(.mmio)) } :mmio\n")
configure_file(link/gleanmer.ld.in ${GLEANMER_MMIO_LINKER_SCRIPT} @ONLY)

set(common_flags -O2 -g -Wall -Wextra -Werror -fno-common)

# Runtime: start code, trap entry/dispatch, console stdout, exit through sim control.
add_library(gleanmer_fw_rt STATIC rt/start.S rt/trap_entry.S rt/runtime.c)
target_include_directories(gleanmer_fw_rt PUBLIC rt/include ${GLEANMER_SW_DRIVER_INCLUDE})
target_compile_options(gleanmer_fw_rt PRIVATE ${common_flags})
target_compile_definitions(gleanmer_fw_rt PUBLIC PICOLIBC_INTEGER_PRINTF_SCANF)
# The SDK's definition of the config block (in .data); the frame loop defines its own.
add_library(gleanmer_fw_config_block STATIC rt/config_block.c)
target_include_directories(gleanmer_fw_config_block PRIVATE rt/include ${GLEANMER_SW_DRIVER_INCLUDE})
target_compile_options(gleanmer_fw_config_block PRIVATE ${common_flags})

# gleanmer_c_program(<name> SOURCES <files> [OPT <flags>] [LINK <flags>] [SCRIPT <ld>]): a C
# program on the runtime with picolibc and the integer-only printf.
function(gleanmer_c_program name)
  cmake_parse_arguments(P "" "SCRIPT" "SOURCES;OPT;LINK" ${ARGN})
  add_executable(${name}.elf ${P_SOURCES})
  target_link_libraries(${name}.elf PRIVATE gleanmer_fw_rt)
  if(P_OPT)
    target_compile_options(${name}.elf PRIVATE -g -Wall -Wextra -Werror -fno-common ${P_OPT})
  else()
    target_compile_options(${name}.elf PRIVATE ${common_flags})
  endif()
  if(NOT P_SCRIPT)
    set(P_SCRIPT ${GLEANMER_LINKER_SCRIPT})
  endif()
  target_link_options(${name}.elf PRIVATE -nostartfiles -T${P_SCRIPT}
    -Wl,-Map=${CMAKE_BINARY_DIR}/${name}.map -DPICOLIBC_INTEGER_PRINTF_SCANF ${P_LINK})
  set_target_properties(${name}.elf PROPERTIES LINK_DEPENDS ${P_SCRIPT})
endfunction()

# isa_program(<name>): a self-checking instruction test (assembly, no libc, tohost).
function(isa_program name)
  add_executable(${name}.elf isa/${name}.S)
  target_include_directories(${name}.elf PRIVATE isa)
  target_link_options(${name}.elf PRIVATE -nostartfiles -nostdlib -Wl,--no-relax
    -T${GLEANMER_LINKER_SCRIPT} -Wl,-Map=${CMAKE_BINARY_DIR}/${name}.map)
  set_target_properties(${name}.elf PROPERTIES LINK_DEPENDS ${GLEANMER_LINKER_SCRIPT})
endfunction()

gleanmer_c_program(hello SOURCES programs/hello.c)
gleanmer_c_program(crc32 SOURCES programs/crc32.c)
gleanmer_c_program(qsort SOURCES programs/qsort.c)
gleanmer_c_program(matmul SOURCES programs/matmul.c)
gleanmer_c_program(traps SOURCES programs/traps.c)
gleanmer_c_program(timer SOURCES programs/timer.c)
gleanmer_c_program(irq_external SOURCES programs/irq_external.c)
gleanmer_c_program(bench SOURCES programs/bench.c)
gleanmer_c_program(gdb_target SOURCES programs/gdb_target.c OPT -Og)
gleanmer_c_program(bad_unmapped SOURCES programs/bad_unmapped.c)
gleanmer_c_program(bad_zeros SOURCES programs/bad_zeros.c)
gleanmer_c_program(bad_loop SOURCES programs/bad_loop.c)
gleanmer_c_program(bad_sleep SOURCES programs/bad_sleep.c)
gleanmer_c_program(bad_mmio SOURCES programs/bad_mmio.c SCRIPT ${GLEANMER_MMIO_LINKER_SCRIPT})

# Frame loops with one bug each (programs/buggy_frames.c), for the VP's fault and hang diagnosis.
foreach(bug irq_masked no_start no_ack readonly_store narrow_store writeonly_load bss_config)
  string(TOUPPER ${bug} _define)
  gleanmer_c_program(buggy_${bug} SOURCES programs/buggy_frames.c)
  target_link_libraries(buggy_${bug}.elf PRIVATE gleanmer_fw_driver)
  if(NOT bug STREQUAL "bss_config")
    target_link_libraries(buggy_${bug}.elf PRIVATE gleanmer_fw_config_block)
  endif()
  target_include_directories(buggy_${bug}.elf PRIVATE rt/include)
  target_compile_definitions(buggy_${bug}.elf PRIVATE BUG_${_define})
endforeach()

foreach(t isa_alu isa_shift isa_branch isa_loadstore isa_muldiv isa_compressed
          isa_compressed_illegal isa_csr isa_traps isa_fence_i)
  isa_program(${t})
endforeach()

# Application firmware on the driver API (firmware/app: the frame loop of gleanmer-vp --scenario).
add_subdirectory(${CMAKE_CURRENT_SOURCE_DIR}/../app ${CMAKE_BINARY_DIR}/app)

# The firmware SDK (cmake/GleanmerFirmwareConfig.cmake.in, docs/firmware.md "Your own firmware"):
# sdk/ for this build tree (absolute paths into it and the sources), sdk-install/ for the install
# tree (firmware/cmake under the prefix, paths relative to the package file), each with the
# toolchain file next to the package file.
if(NOT GLEANMER_SDK_TEMPLATE)
  set(GLEANMER_SDK_TEMPLATE ${CMAKE_CURRENT_SOURCE_DIR}/../../cmake/GleanmerFirmwareConfig.cmake.in)
endif()
set(_toolchain ${CMAKE_CURRENT_SOURCE_DIR}/../toolchain-rv32.cmake)
set(SDK_LINKER_SCRIPT ${GLEANMER_LINKER_SCRIPT})
set(SDK_INCLUDE_DIRS "\"${CMAKE_CURRENT_SOURCE_DIR}/rt/include\" \"${GLEANMER_SW_DRIVER_INCLUDE}\"")
set(SDK_RUNTIME_LIB ${CMAKE_BINARY_DIR}/libgleanmer_fw_rt.a)
set(SDK_DRIVER_LIB ${CMAKE_BINARY_DIR}/app/libgleanmer_fw_driver.a)
set(SDK_CONFIG_BLOCK_LIB ${CMAKE_BINARY_DIR}/libgleanmer_fw_config_block.a)
configure_file(${GLEANMER_SDK_TEMPLATE} ${CMAKE_BINARY_DIR}/sdk/GleanmerFirmwareConfig.cmake @ONLY)
configure_file(${_toolchain} ${CMAKE_BINARY_DIR}/sdk/toolchain-rv32.cmake COPYONLY)
set(_root "\${_gleanmer_fw_here}/..")
set(SDK_LINKER_SCRIPT "${_root}/gleanmer.ld")
set(SDK_INCLUDE_DIRS "\"${_root}/include\"")
set(SDK_RUNTIME_LIB "${_root}/libgleanmer_fw_rt.a")
set(SDK_DRIVER_LIB "${_root}/libgleanmer_fw_driver.a")
set(SDK_CONFIG_BLOCK_LIB "${_root}/libgleanmer_fw_config_block.a")
configure_file(${GLEANMER_SDK_TEMPLATE} ${CMAKE_BINARY_DIR}/sdk-install/GleanmerFirmwareConfig.cmake
  @ONLY)
configure_file(${_toolchain} ${CMAKE_BINARY_DIR}/sdk-install/toolchain-rv32.cmake COPYONLY)
