# Build options shared by every target. Warnings are always on; -Werror is switched on by the
# test command (scripts/test) and in CI, so a warning never lands.
option(GLEANMER_WERROR "Treat compiler warnings as errors" OFF)
option(GLEANMER_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(GLEANMER_BUILD_TESTS "Build the GoogleTest suites and benchmarks" ON)
option(GLEANMER_BUILD_FIRMWARE "Build the RISC-V firmware with the cross compiler" ON)
# The libFuzzer build (preset fuzz, clang only): the fuzz targets of tests/fuzz and the libraries
# they link, with ASan + UBSan; no apps, firmware or GoogleTest suites (docs/fuzzing.md).
option(GLEANMER_FUZZ "Build only the libFuzzer targets (clang) with ASan + UBSan" OFF)

# Every target gets its warnings through this interface library, so third-party code
# (included as -isystem by its imported targets) stays out of them.
add_library(gleanmer_warnings INTERFACE)
target_compile_options(gleanmer_warnings INTERFACE
  $<$<COMPILE_LANGUAGE:CXX,C>:-Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor -Wcast-align
    -Wunused -Woverloaded-virtual -Wnull-dereference -Wdouble-promotion -Wformat=2
    -Wimplicit-fallthrough>)
if(GLEANMER_WERROR)
  target_compile_options(gleanmer_warnings INTERFACE -Werror)
endif()

if(GLEANMER_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

if(GLEANMER_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "GLEANMER_FUZZ needs clang (libFuzzer): configure with the fuzz preset")
  endif()
  # fuzzer-no-link: coverage instrumentation everywhere; only the fuzz targets link libFuzzer.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
    -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_program(GLEANMER_CCACHE ccache)
if(GLEANMER_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(CMAKE_C_COMPILER_LAUNCHER ${GLEANMER_CCACHE})
  set(CMAKE_CXX_COMPILER_LAUNCHER ${GLEANMER_CCACHE})
endif()
