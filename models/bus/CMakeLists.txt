# models/bus: the AXI-4 interconnect and the memories.
#   gleanmer::bus_core (kernel-free, no SystemC): AXI burst arithmetic (beats, strobes, 4 KB and
#     256-beat splits) and the bus timing arithmetic (cost, arbitration, busy-until, outstanding,
#     address map), and the DMI booking ledger (grants, revocation, booking; docs/dmi-booking.md).
#     Tested without the SystemC kernel.
#   gleanmer::bus: AxiRouter (LT AXI-4 interconnect), Sram, GlobalBuffer.
gleanmer_library(bus_core SOURCES src/burst.cpp src/bus_timing.cpp src/dmi_booking_ledger.cpp)
gleanmer_library(bus SOURCES src/axi_router.cpp src/sram.cpp src/global_buffer.cpp
  PUBLIC gleanmer::systemc gleanmer::core gleanmer::bus_core gleanmer::config)
