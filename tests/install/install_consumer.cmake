# Installs the build into a scratch prefix, then configures, builds and runs the out-of-tree
# consumer (consumer/) against it. Arguments: -DBUILD_DIR -DPREFIX -DSOURCE -DWORK -DGENERATOR
# [-DLAUNCHER (compiler launcher, e.g. ccache)] [-DCXX -DC (compilers)] [-DFIRMWARE=ON (the build
# has the RISC-V firmware)] [-DSANITIZE=ON (build the consumer with ASan + UBSan as the package)].
foreach(v BUILD_DIR PREFIX SOURCE WORK GENERATOR)
  if(NOT ${v})
    message(FATAL_ERROR "install_consumer.cmake: -D${v} missing")
  endif()
endforeach()

function(run what)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE out)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${what} failed (${rc}):\n${out}")
  endif()
  set(run_output "${out}" PARENT_SCOPE)
endfunction()

file(REMOVE_RECURSE ${PREFIX} ${WORK})
run("cmake --install" ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${PREFIX})

# What the package promises besides the libraries.
foreach(f lib/cmake/GleanmerVP/GleanmerVPConfig.cmake lib/cmake/GleanmerVP/GleanmerVPConfigVersion.cmake
          lib/cmake/GleanmerVP/GleanmerVPTargets.cmake bin/gleanmer-vp bin/gleanmer-ref
          include/gleanmer/memory_map.h include/gleanmer/driver/gleanmer_driver.h
          include/gleanmer/core/clock.h include/gleanmer/platform/soc.h
          share/gleanmer-vp/power/tables share/gleanmer-vp/calibration/paper_figures.json)
  if(NOT EXISTS ${PREFIX}/${f})
    message(FATAL_ERROR "not installed: ${PREFIX}/${f}")
  endif()
endforeach()
if(FIRMWARE)
  foreach(f frame_loop.elf gleanmer.ld libgleanmer_fw_rt.a include/gleanmer_fw/runtime.h)
    if(NOT EXISTS ${PREFIX}/firmware/${f})
      message(FATAL_ERROR "not installed: ${PREFIX}/firmware/${f}")
    endif()
  endforeach()
endif()
# The app-side library and the test harness stay out of the package.
file(GLOB leaked ${PREFIX}/lib/libgleanmer_apps_common* ${PREFIX}/lib/*test* ${PREFIX}/include/gleanmer/apps)
if(leaked)
  message(FATAL_ERROR "installed but not part of the package: ${leaked}")
endif()

set(args -S ${SOURCE} -B ${WORK} -G ${GENERATOR} -DCMAKE_BUILD_TYPE=Release
    -DCMAKE_PREFIX_PATH=${PREFIX})
if(LAUNCHER)
  list(APPEND args -DCMAKE_CXX_COMPILER_LAUNCHER=${LAUNCHER} -DCMAKE_C_COMPILER_LAUNCHER=${LAUNCHER})
endif()
if(CXX)
  list(APPEND args -DCMAKE_CXX_COMPILER=${CXX} -DCMAKE_C_COMPILER=${C})
endif()
if(SANITIZE)
  list(APPEND args "-DCMAKE_CXX_FLAGS=-fsanitize=address,undefined -fno-omit-frame-pointer"
       "-DCMAKE_EXE_LINKER_FLAGS=-fsanitize=address,undefined")
endif()
run("consumer configure" ${CMAKE_COMMAND} ${args})
run("consumer build" ${CMAKE_COMMAND} --build ${WORK})

run("golden_map" ${WORK}/golden_map 3)
message(STATUS "${run_output}")
if(NOT run_output MATCHES "room 3 frames: 34 occupied, 12 free")
  message(FATAL_ERROR "golden_map: unexpected output: ${run_output}")
endif()
run("fifo_pipe" ${WORK}/fifo_pipe)
message(STATUS "${run_output}")
if(NOT run_output MATCHES "fifo pipe: sum 55, done at cycle 31")
  message(FATAL_ERROR "fifo_pipe: unexpected output: ${run_output}")
endif()

# Installed tools read the installed power tables, not the source tree's.
run("installed gleanmer-power-table --help" ${CMAKE_COMMAND} -E env --unset=GLEANMER_POWER_TABLES
    ${PREFIX}/bin/gleanmer-power-table --help)
if(NOT run_output MATCHES "default: ${PREFIX}/share/gleanmer-vp/power/tables\\)")
  message(FATAL_ERROR "installed gleanmer-power-table does not default to the installed tables:\n"
          "${run_output}")
endif()

run("installed gleanmer-vp validate --help" ${CMAKE_COMMAND} -E env --unset=GLEANMER_PAPER_FIGURES
    ${PREFIX}/bin/gleanmer-vp validate --help)
if(NOT run_output MATCHES "default: ${PREFIX}/share/gleanmer-vp/calibration/paper_figures.json\\)")
  message(FATAL_ERROR "installed gleanmer-vp validate does not default to the installed paper "
          "figures:\n${run_output}")
endif()

# The consumer's own SoC runs one frame of the room on the installed frame-loop firmware.
if(FIRMWARE)
  run("soc_one_frame" ${WORK}/soc_one_frame ${PREFIX}/firmware/frame_loop.elf)
  message(STATUS "${run_output}")
  if(NOT run_output MATCHES "soc one frame: exit 0, 1 frame\\(s\\) done, [1-9][0-9]* SoC cycles")
    message(FATAL_ERROR "soc_one_frame: unexpected output: ${run_output}")
  endif()
endif()

# The installed VP runs one frame of the room on its installed frame-loop firmware.
if(FIRMWARE)
  run("installed gleanmer-vp" ${PREFIX}/bin/gleanmer-vp run --scenario room --frames 1
      --out ${WORK}/vp_room1)
  file(READ ${WORK}/vp_room1/summary.json summary)
  string(JSON firmware GET "${summary}" firmware)
  if(NOT firmware STREQUAL "${PREFIX}/firmware/frame_loop.elf")
    message(FATAL_ERROR "installed gleanmer-vp ran ${firmware}, not the installed firmware")
  endif()
  if(NOT run_output MATCHES "frames done: 1")
    message(FATAL_ERROR "installed gleanmer-vp: unexpected output: ${run_output}")
  endif()
  message(STATUS "installed gleanmer-vp: one frame of the room on ${firmware}")
endif()
