#pragma once
// AccelRegisterBlock: the accelerator's register window at GLEANMER_ACCEL_BASE (64 KB, one 4 KB
// page per engine and a top page; layout in sw-driver/include/gleanmer/accel_regs.h). One bus
// target; the top logic and every engine declare their registers in their own page. A page or
// offset without a register answers SLVERR (RegisterDevice rules).
#include <cstdint>
#include <functional>

#include "gleanmer/core/register_device.h"

namespace gleanmer::accel {

class AccelRegisterBlock : public bus::RegisterDevice {
 public:
  AccelRegisterBlock(sc_core::sc_module_name name, const bus::Clock& clock,
                     std::uint32_t latency_cycles)
      : RegisterDevice(name, clock, latency_cycles) {}

  // Throws std::invalid_argument for a page beyond the window or an offset beyond a page.
  void addPageRegister(unsigned page, std::uint32_t offset, Register reg);
  // A read-only register (32-bit accesses only) whose value is `read()`: IDs, status, levels,
  // configuration echoes.
  void addReadOnly(unsigned page, std::uint32_t offset, const char* name,
                   std::function<std::uint32_t()> read);
  // A read-only counter register: the low 32 bits of the 64-bit count `read()` (the model
  // counts in 64 bits; the register wraps).
  void addCounter(unsigned page, std::uint32_t offset, const char* name,
                  std::function<std::uint64_t()> read);
};

}  // namespace gleanmer::accel
