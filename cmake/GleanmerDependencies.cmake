# Third-party dependencies, all from Debian packages (installed by scripts/setup).
# cmake/GleanmerVPConfig.cmake.in finds the same ones for users of the installed package.

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(spdlog REQUIRED)
find_package(fmt REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(PNG REQUIRED)
find_package(ZLIB REQUIRED)  # the frame cache (libpng needs it too)
find_package(Threads REQUIRED)

# SystemC 2.3.4 + TLM 2.0: Debian ships pkg-config files only. The library was built as C++17,
# so every translation unit that includes SystemC must define SC_CPLUSPLUS=201703L (else the
# sc_api_version_..._cxx202002L symbol is undefined at link time).
set(GLEANMER_SYSTEMC_CPLUSPLUS 201703L CACHE STRING "C++ standard libsystemc was built with")
find_package(PkgConfig REQUIRED)
pkg_check_modules(SystemC REQUIRED IMPORTED_TARGET systemc>=2.3.4)
add_library(gleanmer_systemc INTERFACE)
set_target_properties(gleanmer_systemc PROPERTIES EXPORT_NAME systemc)
target_link_libraries(gleanmer_systemc INTERFACE PkgConfig::SystemC)
target_compile_definitions(gleanmer_systemc INTERFACE SC_CPLUSPLUS=${GLEANMER_SYSTEMC_CPLUSPLUS}
  SC_INCLUDE_DYNAMIC_PROCESSES)
add_library(gleanmer::systemc ALIAS gleanmer_systemc)

# elfutils' libdw: the DWARF line tables that name the source line of a firmware fault or hang.
pkg_check_modules(libdw REQUIRED IMPORTED_TARGET libdw)

if(GLEANMER_BUILD_TESTS)
  find_package(GTest REQUIRED)
  find_package(benchmark QUIET)
endif()
