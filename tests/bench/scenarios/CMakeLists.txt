# Rendering speed of the built-in scenarios (ms per 640x480 frame, one thread and two).
gleanmer_add_benchmark(bench_scenarios_render SOURCES render_bench.cpp LIBS gleanmer::scenarios)
