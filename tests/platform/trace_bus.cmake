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
foreach(re "cpu R 0x00000000 len=[24] bursts=1 beats=1 ready=0 grant=0 cost=5 TLM_OK_RESPONSE"
           "cpu R 0x40000000 len=4 bursts=0 beats=0 [^\n]* TLM_ADDRESS_ERROR_RESPONSE"
           "cpu W 0x20000000 len=4 [^\n]* TLM_GENERIC_ERROR_RESPONSE")
  if(NOT trace MATCHES "${re}")
    message(FATAL_ERROR "trace has no line matching '${re}'")
  endif()
endforeach()
