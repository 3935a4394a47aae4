cmake_minimum_required(VERSION 3.25)
project(gleanmer_vp VERSION 0.1.0 LANGUAGES C CXX)

# Gleanmer VP: a cycle-approximate SystemC/TLM-2.0 virtual prototype of the Gleanmer SoC.
# docs/architecture.md describes the layout and the dependency graph.

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# Executables (apps, tests) land in build/<preset>/bin.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(GleanmerOptions)
include(GleanmerDependencies)
include(GleanmerLibrary)
include(GleanmerTesting)

if(GLEANMER_FUZZ)
  # Every library is declared (the targets refer to one another) but built only when a fuzz
  # target links it.
  set(GLEANMER_LIBRARY_SCOPE EXCLUDE_FROM_ALL)
endif()
# Libraries, in dependency order (everything points toward models/gmmap).
add_subdirectory(models/output_file ${GLEANMER_LIBRARY_SCOPE})
add_subdirectory(models/config ${GLEANMER_LIBRARY_SCOPE})
add_subdirectory(models/gmmap ${GLEANMER_LIBRARY_SCOPE})
add_subdirectory(sw-driver ${GLEANMER_LIBRARY_SCOPE})
add_subdirectory(report ${GLEANMER_LIBRARY_SCOPE})
add_subdirectory(models/core ${GLEANMER_LIBRARY_SCOPE})
add_subdirectory(models/io ${GLEANMER_LIBRARY_SCOPE})
add_subdirectory(scenarios ${GLEANMER_LIBRARY_SCOPE})
add_subdirectory(baselines/octomap ${GLEANMER_LIBRARY_SCOPE})
add_subdirectory(models/cache ${GLEANMER_LIBRARY_SCOPE})
add_subdirectory(models/bus ${GLEANMER_LIBRARY_SCOPE})
add_subdirectory(models/cpu ${GLEANMER_LIBRARY_SCOPE})
add_subdirectory(models/accel ${GLEANMER_LIBRARY_SCOPE})
add_subdirectory(power ${GLEANMER_LIBRARY_SCOPE})
add_subdirectory(sweep ${GLEANMER_LIBRARY_SCOPE})
add_subdirectory(calibration ${GLEANMER_LIBRARY_SCOPE})
add_subdirectory(sensitivity ${GLEANMER_LIBRARY_SCOPE})
add_subdirectory(platform ${GLEANMER_LIBRARY_SCOPE})
if(GLEANMER_FUZZ)
  enable_testing()
  add_subdirectory(tests/fuzz)
  return()
endif()
# The host side of the firmware gets its own binary folder: build/<preset>/firmware is the
# cross-compiled project's own (its ELFs and its cmake_install.cmake), which would otherwise
# overwrite the host's install script for this folder.
add_subdirectory(firmware firmware-host)
# Executables.
add_subdirectory(apps)
# `cmake --install`: the GleanmerVP package (libraries, headers, apps, firmware).
include(GleanmerInstall)

if(GLEANMER_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

# The Python package gleanmer_vp (python/, docs/python.md): on by default when pybind11 and a
# Python 3 with numpy are found (GLEANMER_BUILD_PYTHON).
add_subdirectory(python)
