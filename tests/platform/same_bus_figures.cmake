# cmake -DVP=gleanmer-vp -DOUT=dir "-DARGS=--scenario;room;--frames;3" -P same_bus_figures.cmake
# Runs the frame source with DMI on and off and fails unless summary.json, report.json and the
# activity files are identical apart from host timing and the cpu.dmi setting itself: every bus
# figure (transactions, busy cycles, utilisation, bursts) counts what the bus would have carried.
set(files summary.json report.json activity_construction.json activity_query.json)
foreach(mode dmi nodmi)
  set(opts "")
  if(mode STREQUAL "nodmi")
    set(opts --no-dmi)
  endif()
  file(REMOVE_RECURSE ${OUT}/${mode})
  execute_process(COMMAND ${VP} run ${opts} ${ARGS} --out ${OUT}/${mode} RESULT_VARIABLE code
    OUTPUT_VARIABLE out ERROR_VARIABLE err TIMEOUT 60)
  if(NOT code EQUAL 0)
    message(FATAL_ERROR "run ${opts}: exit ${code}\n${out}${err}")
  endif()
  foreach(f IN LISTS files)
    file(READ ${OUT}/${mode}/${f} json)
    # Host timing (and the DMI setting) are the only fields allowed to differ.
    if(f STREQUAL "summary.json")
      string(JSON json REMOVE "${json}" accelerator host)
      string(JSON json REMOVE "${json}" time host_s)
      string(JSON json REMOVE "${json}" time host_ms_per_frame)
      string(JSON transactions GET "${json}" bus transactions)
      message(STATUS "run ${opts}: ${transactions} bus transactions")
    elseif(f STREQUAL "report.json")
      string(JSON json REMOVE "${json}" host)
      string(JSON json REMOVE "${json}" config cpu dmi)
    endif()
    set(${mode}_${f} "${json}")
  endforeach()
endforeach()
foreach(f IN LISTS files)
  if(NOT dmi_${f} STREQUAL nodmi_${f})
    message(FATAL_ERROR "${f} differs with and without DMI (beyond host timing): compare "
                        "${OUT}/dmi/${f} and ${OUT}/nodmi/${f}")
  endif()
endforeach()
