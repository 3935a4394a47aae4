# gleanmer::output_file: files that are written whole or not at all (a temporary name in the
# target's folder, every write checked, renamed on success). Plain C++20, no dependencies: the
# lowest library, so that every writer (the golden model's map files included) can use it.
gleanmer_library(output_file
  SOURCES
    src/output_file.cpp)
