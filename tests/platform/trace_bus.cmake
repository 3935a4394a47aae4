# cmake -DVP=gleanmer-vp -DELF=prog.elf -DTRACE=file -P trace_bus.cmake
# --trace-bus writes one line per bus transaction, including the error responses. A one-beat
# SRAM fetch costs arbitration 1 + address phase 1 + beat 1 + response 1 + SRAM latency 1.
file(REMOVE ${TRACE})
execute_process(COMMAND ${VP} run --no-dmi --trace-bus ${TRACE} --elf ${ELF} RESULT_VARIABLE code
  OUTPUT_QUIET ERROR_QUIET TIMEOUT 60)
if(NOT code EQUAL 0)
  message(FATAL_ERROR "run: exit ${code}")
endif()
file(READ ${TRACE} trace)
# Columns: issue grant done master target cmd address bytes bursts beats wait busy response.
foreach(re "# issue grant done master target cmd address bytes bursts beats wait busy response"
           "\n0 0 5 cpu sram R 0x00000000 [24] 1 1 0 5 OKAY\n"
           "\n[0-9]+ [0-9]+ [0-9]+ cpu - R 0x40000000 4 0 0 0 1 DECERR\n"
           "\n[0-9]+ [0-9]+ [0-9]+ cpu accel W 0x20000000 4 1 1 0 [0-9]+ SLVERR\n")
  if(NOT trace MATCHES "${re}")
    message(FATAL_ERROR "trace has no line matching '${re}'")
  endif()
endforeach()
