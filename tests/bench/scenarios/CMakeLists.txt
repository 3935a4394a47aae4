# Rendering speed of the built-in scenarios (ms per 640x480 frame, one thread and two).
gleanmer_add_benchmark(bench_scenarios_render SOURCES render_bench.cpp LIBS gleanmer::scenarios)
# The same packets cast through Intel Embree, for comparison (decision 0084), where Debian's
# libembree-dev is installed (scripts/setup installs it).
find_package(embree 3 QUIET)
if(TARGET bench_scenarios_render AND embree_FOUND)
  target_sources(bench_scenarios_render PRIVATE embree_ray_caster.cpp)
  target_link_libraries(bench_scenarios_render PRIVATE embree)
  target_compile_definitions(bench_scenarios_render PRIVATE GLEANMER_HAVE_EMBREE=1)
  target_include_directories(bench_scenarios_render PRIVATE ${PROJECT_SOURCE_DIR}/scenarios/src)
  target_compile_options(bench_scenarios_render PRIVATE -ffp-contract=off -fno-math-errno)
else()
  message(STATUS "Embree not found: bench_scenarios_render without the Embree comparison")
endif()
