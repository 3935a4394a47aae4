# models/bus (DESIGN.md section 3).
# gleanmer_bus_core (kernel-free, no SystemC): AXI burst arithmetic (beats, strobes, 4 KB and
#   256-beat splits) and the bus timing arithmetic (cost, arbitration, busy-until, outstanding,
#   address map), FIFO occupancy statistics. Tested without the SystemC kernel.
add_library(gleanmer_bus_core
  src/burst.cpp
  src/bus_timing.cpp
  src/fifo_occupancy.cpp
)
target_include_directories(gleanmer_bus_core PUBLIC include)
target_link_libraries(gleanmer_bus_core PRIVATE gleanmer_warnings)
add_library(gleanmer::bus_core ALIAS gleanmer_bus_core)

# gleanmer_bus: Clock, AxiRouter (LT AXI-4 interconnect), Sram, GlobalBuffer, RegisterDevice,
# StreamFifo (header-only template) and InterruptLine.
add_library(gleanmer_bus
  src/clock.cpp
  src/axi_router.cpp
  src/sram.cpp
  src/global_buffer.cpp
  src/register_device.cpp
)
target_include_directories(gleanmer_bus PUBLIC include)
target_link_libraries(gleanmer_bus PUBLIC gleanmer::systemc gleanmer_bus_core gleanmer::config PRIVATE gleanmer_warnings)
add_library(gleanmer::bus ALIAS gleanmer_bus)
