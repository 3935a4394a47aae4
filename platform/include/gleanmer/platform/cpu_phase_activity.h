#pragma once
// The CPU's work in each accelerator phase, for the energy model: retired instructions per class,
// cycles awake and asleep (WFI), and its data accesses per target (SRAM words, global-buffer and
// interconnect beats). The SoC closes an interval whenever the accelerator changes phase (always
// at a CPU store to its CONTROL register, so the CPU's counters are exact there); the interval
// still open counts for the current phase. docs/power.md ("CPU and SRAM") says how the counts are
// charged.
#include <array>
#include <cstdint>
#include <vector>

#include "gleanmer/accel/accelerator.h"
#include "gleanmer/bus/axi_router.h"
#include "gleanmer/cpu/cpu_core.h"
#include "gleanmer/power/activity.h"

namespace gleanmer::platform {

class CpuPhaseActivity {
 public:
  CpuPhaseActivity(const cpu::CpuCore& cpu, const bus::AxiRouter& router,
                   std::uint32_t cpu_master, const accel::Accelerator& accel);

  // Books what the CPU did since the last call to `ending` (the accelerator's phase observer).
  void close(accel::AccelPhase ending);

  // What the CPU did in `phase`, so far.
  struct Totals {
    std::array<std::uint64_t, cpu::kInstrClassCount> per_class{};
    std::uint64_t cycles = 0;        // CPU clock cycles, awake and asleep
    std::uint64_t sleep_cycles = 0;  // in WFI
    std::vector<bus::PathStats> paths;  // the CPU's accesses, per router target
  };
  Totals totals(accel::AccelPhase phase) const;

  // Adds `phase`'s counts to `a` (power vocabulary: cpu.instr_*, sram words, glb and interconnect
  // beats and bursts) and the CPU's residency, its cycles converted from the CPU clock
  // (`cpu_hz`) to `a`'s domain (`phase_hz`), awake = active and asleep = idle.
  void addTo(power::Activity& a, accel::AccelPhase phase, double cpu_hz, double phase_hz) const;

 private:
  Totals snapshot() const;

  const cpu::CpuCore& cpu_;
  const bus::AxiRouter& router_;
  std::uint32_t cpu_master_;
  const accel::Accelerator& accel_;
  Totals last_;  // counters at the last close
  std::array<Totals, accel::kAccelPhases> phases_;
};

}  // namespace gleanmer::platform
