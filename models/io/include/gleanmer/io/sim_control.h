#pragma once
// Sim control at GLEANMER_SIMCTRL_BASE: firmware ends the run with an exit code.
//   0x00 EXIT  W  (4 bytes) end the simulation with this exit code (GLEANMER_SIMCTRL_EXIT)
// The write calls the stop handler given at construction; the SoC passes one that calls
// CpuCore::requestStop(StopReason::kExitRegister, code), which syncs the CPU's local time and
// calls sc_stop(). Without a handler the device calls sc_stop() itself.
#include <cstdint>
#include <functional>
#include <optional>

#include "gleanmer/core/register_device.h"

namespace gleanmer::io {

inline constexpr std::uint32_t kSimCtrlExit = 0x00;

class SimControl : public bus::RegisterDevice {
 public:
  using StopHandler = std::function<void(int exit_code)>;

  SimControl(sc_core::sc_module_name name, const bus::Clock& clock, std::uint32_t latency_cycles,
             StopHandler on_exit = nullptr);

  void setStopHandler(StopHandler on_exit) { on_exit_ = std::move(on_exit); }
  // The code written to EXIT, if the firmware wrote one.
  std::optional<int> exitCode() const { return exit_code_; }

 private:
  StopHandler on_exit_;
  std::optional<int> exit_code_;
};

}  // namespace gleanmer::io
