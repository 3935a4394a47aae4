# cmake -DVP=gleanmer-vp (-DELF=prog.elf | "-DARGS=--scenario;room;--frames;2") [-DQUANTA_ONLY=ON]
#       -P same_cycles.cmake
# Runs the program (or the frame source with the frame-loop firmware) with DMI on/off and quanta
# of 1, 1000 and 100000 cycles; fails unless every run exits 0 and reports the same cycle count
# (and, with a frame source, the same per-frame summary line).
if(NOT DEFINED ARGS)
  set(ARGS --elf ${ELF})
endif()
set(first "")
set(first_frames "")
# QUANTA_ONLY: only the quantum varies (DMI on). A bus master that runs while the CPU executes
# (the Gaussian management engine's AXI bursts during a cache flush) contends with the CPU's SRAM
# traffic on the shared bus; the router revokes the CPU's DMI meanwhile and the CPU syncs after
# device accesses, so every variant gives the same cycles (decision 0049).
# (Variants: options separated by commas, "-" for none.)
set(variants "-" "--no-dmi" "--quantum-cycles,1" "--no-dmi,--quantum-cycles,1" "--quantum-cycles,1000")
if(QUANTA_ONLY)
  set(variants "-" "--quantum-cycles,1" "--quantum-cycles,1000" "--quantum-cycles,100000")
endif()
foreach(variant IN LISTS variants)
  set(opts "")
  if(NOT variant STREQUAL "-")
    string(REPLACE "," ";" opts "${variant}")
  endif()
  execute_process(COMMAND ${VP} run ${opts} ${ARGS} RESULT_VARIABLE code
    OUTPUT_VARIABLE out ERROR_VARIABLE err TIMEOUT 60)
  if(NOT code EQUAL 0)
    message(FATAL_ERROR "run ${opts}: exit ${code}\n${out}${err}")
  endif()
  if(NOT err MATCHES "cycles ([0-9]+)")
    message(FATAL_ERROR "run ${opts}: no cycle count in\n${err}")
  endif()
  set(cycles ${CMAKE_MATCH_1})
  set(frames "")
  if(err MATCHES "per frame [^\n]*")
    set(frames "${CMAKE_MATCH_0}")
  endif()
  message(STATUS "run ${opts}: ${cycles} cycles")
  if(first STREQUAL "")
    set(first ${cycles})
    set(first_frames "${frames}")
  elseif(NOT cycles EQUAL first OR NOT frames STREQUAL first_frames)
    message(FATAL_ERROR "run ${opts}: ${cycles} cycles (${frames}), first run ${first} "
                        "(${first_frames})")
  endif()
endforeach()
