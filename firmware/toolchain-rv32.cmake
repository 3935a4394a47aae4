# CMake toolchain for Gleanmer firmware: bare-metal RV32IMC (machine mode), Debian's
# riscv64-unknown-elf-gcc 12 + picolibc (docs/firmware.md "Toolchain and build").
#
#   cmake -S firmware/rv32 -B build-fw -G Ninja \
#         -DCMAKE_TOOLCHAIN_FILE=firmware/toolchain-rv32.cmake
#
# Pitfalls handled here:
# - There is no rv32imc multilib: -march=rv32imc links the rv32im picolibc (no A instructions).
# - A _zicsr/_zifencei suffix in -march breaks multilib selection (an rv64 crt gets picked), so
#   the ISA spec 2.2 is used instead: Zicsr and Zifencei are part of I there, for the compiler,
#   the assembler and the multilib choice alike.
# - --specs=picolibc.specs goes in the C flags only (CMake also passes them when linking; a
#   second --specs on the link line is a fatal "attempt to rename spec" error).
# - Debian ships no libstdc++ for this target: C++ firmware is linked with the C driver.
set(CMAKE_SYSTEM_NAME Generic)
set(CMAKE_SYSTEM_PROCESSOR riscv32)

set(GLEANMER_RV_PREFIX riscv64-unknown-elf- CACHE STRING "Cross tool prefix")
set(CMAKE_C_COMPILER ${GLEANMER_RV_PREFIX}gcc)
set(CMAKE_CXX_COMPILER ${GLEANMER_RV_PREFIX}g++)
set(CMAKE_ASM_COMPILER ${GLEANMER_RV_PREFIX}gcc)
set(CMAKE_OBJCOPY ${GLEANMER_RV_PREFIX}objcopy CACHE FILEPATH "objcopy for the firmware")
set(CMAKE_OBJDUMP ${GLEANMER_RV_PREFIX}objdump CACHE FILEPATH "objdump for the firmware")
set(CMAKE_SIZE ${GLEANMER_RV_PREFIX}size CACHE FILEPATH "size for the firmware")
set(CMAKE_TRY_COMPILE_TARGET_TYPE STATIC_LIBRARY)  # no crt0/linker script during checks

set(GLEANMER_RV_ARCH "rv32imc" CACHE STRING "-march (a plain multilib name, no _z suffixes)")
set(GLEANMER_RV_ABI "ilp32" CACHE STRING "-mabi")
set(_gleanmer_rv "-march=${GLEANMER_RV_ARCH} -misa-spec=2.2 -mabi=${GLEANMER_RV_ABI}")
set(CMAKE_C_FLAGS_INIT "${_gleanmer_rv} --specs=picolibc.specs -ffunction-sections -fdata-sections")
set(CMAKE_CXX_FLAGS_INIT "${_gleanmer_rv} --specs=picolibc.specs -ffunction-sections -fdata-sections -fno-exceptions -fno-rtti -fno-threadsafe-statics")
set(CMAKE_ASM_FLAGS_INIT "${_gleanmer_rv}")
set(CMAKE_EXE_LINKER_FLAGS_INIT "-Wl,--gc-sections")
set(CMAKE_CXX_LINK_EXECUTABLE
    "<CMAKE_C_COMPILER> <FLAGS> <CMAKE_CXX_LINK_FLAGS> <LINK_FLAGS> <OBJECTS> -o <TARGET> <LINK_LIBRARIES>")

set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)

# The firmware SDK installs (and the build tree generates) this file next to
# GleanmerFirmwareConfig.cmake: find_package(GleanmerFirmware) then needs no other flag.
if(EXISTS "${CMAKE_CURRENT_LIST_DIR}/GleanmerFirmwareConfig.cmake" AND NOT GleanmerFirmware_DIR)
  set(GleanmerFirmware_DIR "${CMAKE_CURRENT_LIST_DIR}" CACHE PATH "The Gleanmer firmware SDK")
endif()
