# cmake -DVP=gleanmer-vp -DDIR=scratch-folder -P output_paths.cmake
# Output paths are refused before anything is simulated: exit 120, one line naming the option
# and the path, no firmware output, no --out folder created.
file(REMOVE_RECURSE ${DIR})
file(MAKE_DIRECTORY ${DIR})
file(WRITE ${DIR}/plain "not a folder")

# ARGN drops empty arguments: EMPTY_AFTER names the option that gets an empty value ("").
function(expect_refused regex)
  if(DEFINED EMPTY_AFTER)
    execute_process(COMMAND ${VP} run --scenario room ${EMPTY_AFTER} "" --frames 2 ${ARGN}
      RESULT_VARIABLE code OUTPUT_VARIABLE out ERROR_VARIABLE err TIMEOUT 60)
  else()
    execute_process(COMMAND ${VP} run --scenario room --frames 2 ${ARGN}
      RESULT_VARIABLE code OUTPUT_VARIABLE out ERROR_VARIABLE err TIMEOUT 60)
  endif()
  set(all "${out}${err}")
  if(NOT code EQUAL 120)
    message(FATAL_ERROR "${ARGN}: exit ${code}, expected 120:\n${all}")
  endif()
  if(NOT all MATCHES "${regex}")
    message(FATAL_ERROR "${ARGN}: output does not match '${regex}':\n${all}")
  endif()
  if(all MATCHES "\\[fw\\]|firmware exit code")
    message(FATAL_ERROR "${ARGN}: the simulation ran before the refusal:\n${all}")
  endif()
  if(EXISTS ${DIR}/out)
    message(FATAL_ERROR "${ARGN}: the --out folder was created")
  endif()
endfunction()

expect_refused("--save-map ${DIR}/missing/m.map: the folder ${DIR}/missing does not exist"
  --out ${DIR}/out --save-map ${DIR}/missing/m.map)
expect_refused("--vcd ${DIR}/missing/w.vcd: the folder ${DIR}/missing does not exist"
  --out ${DIR}/out --vcd ${DIR}/missing/w.vcd)
expect_refused("--trace-bus ${DIR}: is a folder" --out ${DIR}/out --trace-bus ${DIR})
expect_refused("--out ${DIR}/plain/out: ${DIR}/plain is not a folder" --out ${DIR}/plain/out)
set(EMPTY_AFTER --out)
expect_refused("gleanmer-vp run: --out: the path is empty")
set(EMPTY_AFTER --save-map)
expect_refused("gleanmer-vp run: --save-map: the path is empty" --out ${DIR}/out)
unset(EMPTY_AFTER)

# Files directly in the --out folder are fine: it is created before the run.
execute_process(COMMAND ${VP} run --scenario room --frames 2 --out ${DIR}/new
                        --save-map ${DIR}/new/m.gmmap --vcd ${DIR}/new/w.vcd
                        --trace-bus ${DIR}/new/bus.txt
  RESULT_VARIABLE code OUTPUT_VARIABLE out ERROR_VARIABLE err TIMEOUT 60)
if(NOT code EQUAL 0)
  message(FATAL_ERROR "files in --out: exit ${code}:\n${out}${err}")
endif()
foreach(f summary.json report.json m.gmmap w.vcd bus.txt)
  if(NOT EXISTS ${DIR}/new/${f})
    message(FATAL_ERROR "files in --out: ${f} missing")
  endif()
endforeach()
file(GLOB temporaries ${DIR}/new/.*)
if(temporaries)
  message(FATAL_ERROR "temporaries left: ${temporaries}")
endif()
file(REMOVE_RECURSE ${DIR})
