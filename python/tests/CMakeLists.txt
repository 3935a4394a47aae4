# The package's pytest suite against the build tree (PYTHONPATH=build/<preset>/python), and an
# install into a prefix inside this build folder imported from there.
add_test(NAME python.pytest
  COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}
  WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(python.pytest PROPERTIES LABELS python TIMEOUT 300 ENVIRONMENT
  "PYTHONPATH=${CMAKE_BINARY_DIR}/python;GLEANMER_VP_SOURCE_DIR=${PROJECT_SOURCE_DIR};PYTHONDONTWRITEBYTECODE=1;SC_COPYRIGHT_MESSAGE=DISABLE")
add_test(NAME python.install
  COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${CMAKE_BINARY_DIR} -DPREFIX=${CMAKE_CURRENT_BINARY_DIR}/prefix
          -DPYTHON=${Python3_EXECUTABLE} -DPACKAGE_DIR=${GLEANMER_PYTHON_INSTALL_DIR}
          -DCHECK=${CMAKE_CURRENT_SOURCE_DIR}/installed_package_check.py
          -P ${CMAKE_CURRENT_SOURCE_DIR}/install_and_import.cmake)
set_tests_properties(python.install PROPERTIES LABELS "python;install" TIMEOUT 300 ENVIRONMENT
  "PYTHONDONTWRITEBYTECODE=1;SC_COPYRIGHT_MESSAGE=DISABLE")
gleanmer_isolate_frame_cache()
