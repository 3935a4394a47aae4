# Simulation speed of the accelerator engines through the full VP: room 640x480 frames
# per host second vs the golden model's host time per frame in the same process, and query
# coordinates per host second. One SystemC run per process: the smoke test runs the small case.
if(TARGET gleanmer_firmware)
  gleanmer_add_benchmark(bench_accel SOURCES accel_bench.cpp
    LIBS gleanmer::platform gleanmer::scenarios gleanmer::gmmap
    SMOKE_ARGS --benchmark_filter=BM_RoomThroughVp/4/)
  # The frame-loop harness shared with bench_platform_frame (tests/bench/platform/vp_run_bench.h).
  if(TARGET bench_accel)
    target_include_directories(bench_accel PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../platform)
  endif()
endif()
