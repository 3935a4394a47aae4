# models/core: the building blocks every SystemC model shares (accelerator, IO, CPU, bus).
#   gleanmer::core_kernel_free: FifoOccupancy and InterruptLine, plain C++ (no SystemC), so that
#     their tests link without the kernel.
#   gleanmer::core: Clock (the only place where cycles become simulated time), RegisterDevice
#     (memory-mapped register pages) and StreamFifo (header-only template).
# The types keep the namespace gleanmer::bus they had before the split (docs/decisions).
gleanmer_library(core_kernel_free SOURCES src/fifo_occupancy.cpp)
gleanmer_library(core SOURCES src/clock.cpp src/register_device.cpp
  PUBLIC gleanmer::systemc gleanmer::core_kernel_free)
