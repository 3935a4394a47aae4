# models/io: external IO.
#   gleanmer::io_core (kernel-free): the FrameSource interface and its Frame (what the host link
#     streams; the scenarios library implements it) and LinkTiming, so that scenarios and the
#     timing tests link without SystemC.
#   gleanmer::io: the console and sim-control pages, the stream pages (depth input, pose mailbox,
#     query input/output) with their FIFOs, and the testbench HostLink that streams a FrameSource
#     into the SoC at the link bandwidth.
gleanmer_library(io_core SOURCES src/link_timing.cpp PUBLIC gleanmer::gmmap)
gleanmer_library(io
  SOURCES
    src/console.cpp
    src/sim_control.cpp
    src/depth_input.cpp
    src/pose_mailbox.cpp
    src/query_streams.cpp
    src/host_link.cpp
  PUBLIC gleanmer::io_core gleanmer::core gleanmer::config gleanmer::memory_map)
