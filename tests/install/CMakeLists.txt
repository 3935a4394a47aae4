# The installed package: `cmake --install` into a prefix inside this build folder, then an
# out-of-tree project (consumer/) finds it with find_package(GleanmerVP), builds three small
# programs (the golden model on the room; a clock domain and a StreamFifo under SystemC; the whole
# SoC running one room frame on the installed firmware) and runs them; the installed gleanmer-vp
# then runs one frame on the installed firmware too. Needs the whole
# build: the install copies every product target.
get_property(firmware_dir GLOBAL PROPERTY GLEANMER_FIRMWARE_DIR)
set(firmware OFF)
if(firmware_dir)
  set(firmware ON)
endif()
add_test(NAME install.ConsumerFindsPackageBuildsAndRuns
  COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${CMAKE_BINARY_DIR} -DPREFIX=${CMAKE_CURRENT_BINARY_DIR}/prefix
          -DSOURCE=${CMAKE_CURRENT_SOURCE_DIR}/consumer -DWORK=${CMAKE_CURRENT_BINARY_DIR}/consumer
          "-DGENERATOR=${CMAKE_GENERATOR}" -DLAUNCHER=${GLEANMER_CCACHE}
          -DCXX=${CMAKE_CXX_COMPILER} -DC=${CMAKE_C_COMPILER} -DFIRMWARE=${firmware}
          -DSANITIZE=${GLEANMER_SANITIZE}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/install_consumer.cmake)
set_tests_properties(install.ConsumerFindsPackageBuildsAndRuns PROPERTIES LABELS install
  TIMEOUT 600 ENVIRONMENT "SC_COPYRIGHT_MESSAGE=DISABLE;ASAN_OPTIONS=detect_leaks=0")

gleanmer_isolate_frame_cache()
