# gleanmer::sweep: configuration sweeps and their comparison (docs/sweeps.md): sweep files and
# plans, the local runner (parallel child processes) and the Slurm backend (sbatch job arrays),
# and comparisons of run reports (Markdown, JSON, SVG). Kernel-free; runs the VP as a program.
gleanmer_library(sweep
  SOURCES src/sweep.cpp src/sweep_slurm.cpp src/comparison.cpp
  PUBLIC nlohmann_json::nlohmann_json
  PRIVATE gleanmer::config gleanmer::output_file gleanmer::power gleanmer::report Threads::Threads)
