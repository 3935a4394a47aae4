# A project outside the VP's tree that uses the installed GleanmerVP package.
cmake_minimum_required(VERSION 3.25)
project(gleanmer_consumer LANGUAGES C CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(GleanmerVP 0.1 REQUIRED)

# The golden model on a built-in scenario (gleanmer::gmmap, gleanmer::scenarios).
add_executable(golden_map golden_map.cpp)
target_link_libraries(golden_map PRIVATE gleanmer::gmmap gleanmer::scenarios)

# A SystemC piece of the platform: a clock domain and a stream FIFO between two threads.
add_executable(fifo_pipe fifo_pipe.cpp)
target_link_libraries(fifo_pipe PRIVATE gleanmer::core)

# The whole SoC (gleanmer::platform): one room frame on a firmware ELF given on the command line.
add_executable(soc_one_frame soc_one_frame.cpp)
target_link_libraries(soc_one_frame PRIVATE gleanmer::platform)
