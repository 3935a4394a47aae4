# Fuzz targets, one per input kind (docs/fuzzing.md). Each is LLVMFuzzerTestOneInput in
# fuzz_<name>.cpp. With GLEANMER_FUZZ (preset fuzz, clang) it links libFuzzer and gets a smoke
# run over its corpus (test fuzz-smoke.<name>); in every other build it links replay_main.cpp,
# and test fuzz-replay.<name> runs it once on the committed corpus and regression inputs.
add_library(gleanmer_fuzz_support STATIC fuzz_support.cpp)
target_link_libraries(gleanmer_fuzz_support PRIVATE gleanmer_warnings)
if(NOT GLEANMER_FUZZ)
  add_library(gleanmer_fuzz_replay_main STATIC replay_main.cpp)
  target_link_libraries(gleanmer_fuzz_replay_main PRIVATE gleanmer_warnings)
endif()

set(GLEANMER_FUZZ_SMOKE_SECONDS 10 CACHE STRING "Wall-time bound of each fuzz smoke test")
set(GLEANMER_FUZZ_SMOKE_RUNS 20000 CACHE STRING "Executions bound of each fuzz smoke test")
# A fixed seed: the smoke test is a gate, so a checkout passes or fails the same way every time
# and a failure reruns as it failed. Finding new inputs is the long runs' job (docs/fuzzing.md).
set(GLEANMER_FUZZ_SMOKE_SEED 1 CACHE STRING "libFuzzer seed of each fuzz smoke test")

function(gleanmer_fuzz_target name)
  cmake_parse_arguments(F "" "" "LIBS" ${ARGN})
  set(t fuzz_${name})
  add_executable(${t} fuzz_${name}.cpp)
  target_link_libraries(${t} PRIVATE ${F_LIBS} gleanmer_fuzz_support gleanmer_warnings)
  target_include_directories(${t} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  set(inputs ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name})
    list(APPEND inputs ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name})
  endif()
  set(env "ASAN_OPTIONS=detect_leaks=1:abort_on_error=0;UBSAN_OPTIONS=print_stacktrace=1")
  if(GLEANMER_FUZZ)
    target_link_options(${t} PRIVATE -fsanitize=fuzzer)
    # libFuzzer runs every input of the corpus first; new inputs go to a scratch folder (the
    # first folder argument), never into the committed corpus.
    set(scratch ${CMAKE_CURRENT_BINARY_DIR}/smoke-corpus/${name})
    add_test(NAME fuzz-smoke.${name}
      COMMAND ${CMAKE_COMMAND} -DSCRATCH=${scratch} -P ${CMAKE_CURRENT_SOURCE_DIR}/run_fuzzer.cmake
        $<TARGET_FILE:${t}> -seed=${GLEANMER_FUZZ_SMOKE_SEED} -max_total_time=${GLEANMER_FUZZ_SMOKE_SECONDS}
        -runs=${GLEANMER_FUZZ_SMOKE_RUNS} -timeout=30 -rss_limit_mb=2048 -print_final_stats=1
        ${scratch} ${inputs})
    set_tests_properties(fuzz-smoke.${name} PROPERTIES LABELS fuzz-smoke TIMEOUT 300
      ENVIRONMENT "${env}")
    add_test(NAME fuzz-replay.${name} COMMAND ${t} -runs=0 ${inputs})
  else()
    target_link_libraries(${t} PRIVATE gleanmer_fuzz_replay_main)
    add_test(NAME fuzz-replay.${name} COMMAND ${t} ${inputs})
  endif()
  set_tests_properties(fuzz-replay.${name} PROPERTIES LABELS fuzz-replay TIMEOUT 300
    ENVIRONMENT "${env}")
endfunction()

gleanmer_fuzz_target(map_file LIBS gleanmer::gmmap)
gleanmer_fuzz_target(elf LIBS gleanmer::cpu_core)
gleanmer_fuzz_target(decoder LIBS gleanmer::cpu_core)
gleanmer_fuzz_target(scenario_json LIBS gleanmer::scenarios)
gleanmer_fuzz_target(config LIBS gleanmer::config gleanmer::cpu_core)
gleanmer_fuzz_target(tum LIBS gleanmer::scenarios)
gleanmer_fuzz_target(tartanair LIBS gleanmer::scenarios)
gleanmer_fuzz_target(png LIBS gleanmer::scenarios)
gleanmer_fuzz_target(npy LIBS gleanmer::scenarios)
