# cmake -DKIND=deep|duplicate|overflow -DFILE=path [-DPREFIX=text -DSUFFIX=text]
#       "-DCMD=prog;arg;%JSON%;..." -DEXPECT_CODE=N -DEXPECT_OUTPUT=regex -P bad_json_cli.cmake
# Writes a bad JSON file (PREFIX + the bad value + SUFFIX), runs CMD with %JSON% replaced by its
# path, and fails unless the exit code is EXPECT_CODE and stderr is ONE line matching
# EXPECT_OUTPUT. The deep file (100000 levels, 600 KB) is generated here, not kept in the tree.
cmake_minimum_required(VERSION 3.20)
if(KIND STREQUAL "deep")
  string(REPEAT "{\"a\":" 100000 open)
  string(REPEAT "}" 100000 close)
  set(value "${open}1${close}")
elseif(KIND STREQUAL "duplicate")
  set(value "{\"fx\": 50, \"fx\": 500}")
elseif(KIND STREQUAL "overflow")
  set(value "1e400")
else()
  message(FATAL_ERROR "unknown KIND '${KIND}'")
endif()
file(WRITE "${FILE}" "${PREFIX}${value}${SUFFIX}")
list(TRANSFORM CMD REPLACE "%JSON%" "${FILE}")
execute_process(COMMAND ${CMD} RESULT_VARIABLE code OUTPUT_VARIABLE out ERROR_VARIABLE err
  TIMEOUT 60)
if(NOT "${code}" STREQUAL "${EXPECT_CODE}")
  message(FATAL_ERROR "exit code ${code}, expected ${EXPECT_CODE}; output:\n${out}${err}")
endif()
string(STRIP "${err}" stripped)
string(FIND "${stripped}" "\n" newline)
if(NOT newline EQUAL -1)
  message(FATAL_ERROR "expected a one-line error, got:\n${err}")
endif()
if(NOT stripped MATCHES "${EXPECT_OUTPUT}")
  message(FATAL_ERROR "error '${stripped}' does not match '${EXPECT_OUTPUT}'")
endif()
