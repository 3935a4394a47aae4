# gleanmer_io: external IO (DESIGN.md section 3): the console and sim-control pages, the stream
# pages (depth input, pose mailbox, query input/output) with their FIFOs, and the host side
# testbench HostLink that streams a scenarios::FrameSource into the SoC at the link bandwidth.
# LinkTiming is kernel-free: its own library (gleanmer::io_core), so that its tests link without
# SystemC (a SystemC library in a test without sc_main fails to link in sanitizer builds).
add_library(gleanmer_io_core src/link_timing.cpp)
target_include_directories(gleanmer_io_core PUBLIC include)
target_link_libraries(gleanmer_io_core PRIVATE gleanmer_warnings)
add_library(gleanmer::io_core ALIAS gleanmer_io_core)

add_library(gleanmer_io
  src/console.cpp
  src/sim_control.cpp
  src/depth_input.cpp
  src/pose_mailbox.cpp
  src/query_streams.cpp
  src/host_link.cpp
)
target_include_directories(gleanmer_io PUBLIC include)
target_link_libraries(gleanmer_io PUBLIC gleanmer::io_core gleanmer::bus gleanmer::config gleanmer::memory_map
  gleanmer::scenarios PRIVATE gleanmer_warnings)
add_library(gleanmer::io ALIAS gleanmer_io)
