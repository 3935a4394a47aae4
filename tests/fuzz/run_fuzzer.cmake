# cmake -DSCRATCH=DIR -P run_fuzzer.cmake FUZZER ARGS...: empties SCRATCH (the folder libFuzzer
# writes new inputs to), runs FUZZER ARGS and fails if it fails.
set(cmd)
math(EXPR last "${CMAKE_ARGC} - 1")
foreach(i RANGE 4 ${last})
  list(APPEND cmd "${CMAKE_ARGV${i}}")
endforeach()
file(REMOVE_RECURSE "${SCRATCH}")
file(MAKE_DIRECTORY "${SCRATCH}")
execute_process(COMMAND ${cmd} RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "fuzzer exited with ${rc}")
endif()
