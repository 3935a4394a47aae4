# cmake -DBUILD_DIR= -DPREFIX= -DPYTHON= -DPACKAGE_DIR= -DCHECK= -P install_and_import.cmake
# Installs the build into PREFIX, then runs CHECK with the installed package on PYTHONPATH (and
# without GLEANMER_VP, so the package must find the installed gleanmer-vp itself).
file(REMOVE_RECURSE ${PREFIX})
execute_process(COMMAND ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${PREFIX}
                RESULT_VARIABLE rc OUTPUT_QUIET)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "cmake --install failed: ${rc}")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} -E env --unset=GLEANMER_VP
                        PYTHONPATH=${PREFIX}/${PACKAGE_DIR} ${PYTHON} ${CHECK} ${PREFIX}
                RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "the installed package failed its check: ${rc}")
endif()
