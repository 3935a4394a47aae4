# gleanmer_library(<name> [INTERFACE] [NO_INSTALL] [SOURCES ...] [PUBLIC ...] [PRIVATE ...])
# One library per folder: target gleanmer_<name>, alias gleanmer::<name> (the same name in the
# installed GleanmerVP package), public headers in the folder's include/, sources in src/, the
# project's warnings. Unless NO_INSTALL, the library and its include/ tree are installed and
# exported (cmake/GleanmerInstall.cmake writes the package).
include(GNUInstallDirs)
# The firmware goes to <prefix>/firmware: the installed gleanmer-vp finds its built-in frame loop
# at <bin>/../firmware/frame_loop.elf, as in the build tree.
set(GLEANMER_INSTALL_FIRMWAREDIR firmware CACHE STRING "Firmware folder under the install prefix")

function(gleanmer_library name)
  cmake_parse_arguments(L "INTERFACE;NO_INSTALL" "" "SOURCES;PUBLIC;PRIVATE" ${ARGN})
  set(t gleanmer_${name})
  set(include_dir ${CMAKE_CURRENT_SOURCE_DIR}/include)
  if(L_INTERFACE)
    add_library(${t} INTERFACE)
    target_include_directories(${t} INTERFACE
      $<BUILD_INTERFACE:${include_dir}> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
    target_link_libraries(${t} INTERFACE ${L_PUBLIC})
  else()
    add_library(${t} ${L_SOURCES})
    if(EXISTS ${include_dir})
      target_include_directories(${t} PUBLIC
        $<BUILD_INTERFACE:${include_dir}> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
    endif()
    # Warnings are a build-tree matter: consumers of the installed package do not get them.
    target_link_libraries(${t} PUBLIC ${L_PUBLIC}
      PRIVATE ${L_PRIVATE} $<BUILD_INTERFACE:gleanmer_warnings>)
  endif()
  set_target_properties(${t} PROPERTIES EXPORT_NAME ${name})
  add_library(gleanmer::${name} ALIAS ${t})
  if(L_NO_INSTALL)
    return()
  endif()
  install(TARGETS ${t} EXPORT GleanmerVPTargets
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
    LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
    INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  # Several libraries may share one folder's include/: install it once.
  get_property(done DIRECTORY PROPERTY GLEANMER_HEADERS_INSTALLED)
  if(EXISTS ${include_dir} AND NOT done)
    install(DIRECTORY ${include_dir}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
    set_property(DIRECTORY PROPERTY GLEANMER_HEADERS_INSTALLED TRUE)
  endif()
endfunction()

# gleanmer_app(<name> SOURCES ... [LIBS ...]): an executable in apps/<name>, installed to bin/
# (and, like every executable, built into build/<preset>/bin).
function(gleanmer_app name)
  cmake_parse_arguments(A "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${A_SOURCES})
  target_link_libraries(${name} PRIVATE ${A_LIBS} gleanmer_warnings)
  install(TARGETS ${name} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endfunction()
