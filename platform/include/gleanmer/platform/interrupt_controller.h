#pragma once
// Interrupt controller at GLEANMER_INTC_BASE (docs/architecture.md "SoC platform";
// docs/registers.md): a small PLIC-like block. Sources latch *pending* on a rising edge of their
// line (or on raise()); firmware enables sources, claims the lowest-numbered pending+enabled source
// (which clears its pending bit and marks it in service) and completes it. `irq` (to
// CpuCore::irq_external, MEIP) is high while any source is pending, enabled and not in service.
//
// Registers (32-bit, offsets from GLEANMER_INTC_BASE):
//   0x00 PENDING   R   bit n = source n pending
//   0x04 ENABLE    RW  bit n = source n enabled (bit 0 is reserved and reads 0)
//   0x08 CLAIM     R   claim: id of the lowest pending+enabled source not in service, 0 = none
//                  W   complete: write a claimed id; an id not in service answers SLVERR
//   0x0C LEVEL     R   current level of the source lines
//   0x10 TRIGGER   W   set source n pending (software trigger, for tests and firmware)
#include <cstdint>
#include <systemc>

#include "gleanmer/core/register_device.h"
#include "gleanmer/intc_regs.h"

namespace gleanmer::platform {

// Source ids and register offsets: sw-driver/include/gleanmer/intc_regs.h is the single source
// of truth (firmware includes it too); these are the C++ names.
enum IntcSource : unsigned {
  kIntcAccelDone = GLEANMER_INTC_SRC_ACCEL_DONE,
  kIntcAccelError = GLEANMER_INTC_SRC_ACCEL_ERROR,
  kIntcFrameReady = GLEANMER_INTC_SRC_FRAME_READY,
  kIntcQueryReady = GLEANMER_INTC_SRC_QUERY_READY,
  kIntcTimer = GLEANMER_INTC_SRC_TIMER,
  kIntcIoError = GLEANMER_INTC_SRC_IO_ERROR,
};
inline constexpr unsigned kIntcMaxSources = GLEANMER_INTC_NUM_SOURCES;

inline constexpr std::uint32_t kIntcPending = GLEANMER_INTC_PENDING;
inline constexpr std::uint32_t kIntcEnable = GLEANMER_INTC_ENABLE;
inline constexpr std::uint32_t kIntcClaim = GLEANMER_INTC_CLAIM;
inline constexpr std::uint32_t kIntcLevel = GLEANMER_INTC_LEVEL;
inline constexpr std::uint32_t kIntcTrigger = GLEANMER_INTC_TRIGGER;

class InterruptController : public bus::RegisterDevice {
 public:
  sc_core::sc_out<bool> irq;

  SC_HAS_PROCESS(InterruptController);
  InterruptController(sc_core::sc_module_name name, const bus::Clock& clock,
                      std::uint32_t latency_cycles);

  // Drives source `source` from a signal: a rising edge latches pending. Call before sc_start.
  void connectSource(unsigned source, const sc_core::sc_signal_in_if<bool>& line);
  // Pulse: latches pending now (for models that signal by function call).
  void raise(unsigned source);
  // Level input from C++ (rising edge latches pending).
  void setLevel(unsigned source, bool level);

  std::uint32_t pending() const { return pending_; }
  std::uint32_t enabled() const { return enable_; }
  std::uint32_t inService() const { return in_service_; }
  std::uint32_t level() const { return level_; }
  std::uint64_t claims() const { return claims_; }

 private:
  std::uint32_t claim();
  bool complete(std::uint32_t id);
  void update();
  void drive();

  std::uint32_t pending_ = 0;
  std::uint32_t enable_ = 0;
  std::uint32_t in_service_ = 0;
  std::uint32_t level_ = 0;
  std::uint64_t claims_ = 0;
  sc_core::sc_event changed_;
};

}  // namespace gleanmer::platform
