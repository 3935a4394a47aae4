# The installed GleanmerVP package: `cmake --install build/<preset> --prefix P` puts
#   P/lib/libgleanmer_*.a, P/include/gleanmer/...      the libraries and their public headers
#   P/bin/gleanmer-*                                    the apps
#   P/firmware/*.elf, gleanmer.ld, libgleanmer_fw_*.a, include/, cmake/   the firmware and its SDK
#                                                       (GleanmerFirmware package, see firmware/)
#   P/share/gleanmer-vp/power/{tables,sweeps}           the energy tables and sweep files
#   P/lib/cmake/GleanmerVP/                             the CMake package
# and a consumer writes find_package(GleanmerVP) and links gleanmer::gmmap, gleanmer::platform, ...
include(CMakePackageConfigHelpers)
set(GLEANMER_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/GleanmerVP)

install(TARGETS gleanmer_systemc EXPORT GleanmerVPTargets)
install(EXPORT GleanmerVPTargets NAMESPACE gleanmer:: DESTINATION ${GLEANMER_INSTALL_CMAKEDIR})
configure_package_config_file(${CMAKE_CURRENT_LIST_DIR}/GleanmerVPConfig.cmake.in
  ${CMAKE_BINARY_DIR}/GleanmerVPConfig.cmake INSTALL_DESTINATION ${GLEANMER_INSTALL_CMAKEDIR}
  PATH_VARS GLEANMER_INSTALL_FIRMWAREDIR)
write_basic_package_version_file(${CMAKE_BINARY_DIR}/GleanmerVPConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/GleanmerVPConfig.cmake
  ${CMAKE_BINARY_DIR}/GleanmerVPConfigVersion.cmake DESTINATION ${GLEANMER_INSTALL_CMAKEDIR})
