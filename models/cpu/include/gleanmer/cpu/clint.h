#pragma once
// Clint: the core-local interruptor (SiFive layout) at GLEANMER_CLINT_BASE, one hart.
//   0x0000 msip        RW 32  bit 0 = machine software interrupt pending (MSIP)
//   0x4000 mtimecmp    RW 64  (lo 0x4000, hi 0x4004); reset value 2^64 - 1 (never)
//   0xBFF8 mtime       RW 64  (lo 0xBFF8, hi 0xBFFC)
// mtime is derived from simulated time through the `timebase` Clock (one tick per timebase
// cycle, plus the offset software wrote): mtime(t) = floor(t / timebase period) + offset.
// Accesses are 32-bit aligned words (64-bit accesses at mtimecmp/mtime are accepted too); any
// other width, byte enables or an offset without a register answer SLVERR. Every access adds
// `access_latency_cycles` of `bus_clock`. Register effects happen at sc_time_stamp() + the
// incoming delay (the CPU syncs before device accesses, so that is its local time).
//
// timer_irq = (mtime >= mtimecmp), software_irq = msip, updated at the exact crossing time by a
// timed method. The CPU also reads the same state directly (CpuCore::connectClint) so that it
// can stop its run-ahead at the next crossing: timer interrupts then do not depend on the
// quantum (docs/decisions/0026-quantum-invariant-interrupts.md).

#include <tlm_utils/simple_target_socket.h>

#include <cstdint>
#include <optional>
#include <systemc>
#include <tlm>

#include "gleanmer/clint_regs.h"
#include "gleanmer/core/clock.h"
#include "gleanmer/memory_map.h"

namespace gleanmer::cpu {

// The register map is sw-driver/include/gleanmer/clint_regs.h (shared with the firmware).
inline constexpr std::uint32_t kClintMsip = GLEANMER_CLINT_MSIP;
inline constexpr std::uint32_t kClintMtimecmp = GLEANMER_CLINT_MTIMECMP;
inline constexpr std::uint32_t kClintMtime = GLEANMER_CLINT_MTIME;
inline constexpr std::uint32_t kClintSize = GLEANMER_CLINT_SIZE;
static_assert(GLEANMER_CLINT_MTIMECMPH == GLEANMER_CLINT_MTIMECMP + 4 &&
              GLEANMER_CLINT_MTIMEH == GLEANMER_CLINT_MTIME + 4);

struct ClintConfig {
  std::uint32_t access_latency_cycles = 1;  // cycles of the bus clock per register access
};

class Clint : public sc_core::sc_module {
 public:
  tlm_utils::simple_target_socket<Clint> socket;
  sc_core::sc_out<bool> timer_irq;
  sc_core::sc_out<bool> software_irq;

  Clint(sc_core::sc_module_name name, const bus::Clock& timebase, const bus::Clock& bus_clock,
        const ClintConfig& config = {});

  // --- Direct, side-effect-free view (CpuCore, tests) ---
  std::uint64_t mtimeAt(const sc_core::sc_time& t) const;
  std::uint64_t mtimecmp() const { return mtimecmp_; }
  bool timerPendingAt(const sc_core::sc_time& t) const { return mtimeAt(t) >= mtimecmp_; }
  // Earliest time >= `from` at which mtime >= mtimecmp (`from` itself if already pending);
  // nullopt if that is beyond the representable simulated time.
  std::optional<sc_core::sc_time> timerCrossing(const sc_core::sc_time& from) const;
  bool softwarePending() const { return msip_; }
  // Incremented by every register write (observers cache what they derived from the state).
  std::uint64_t generation() const { return generation_; }
  const bus::Clock& timebase() const { return timebase_; }
  std::uint64_t accesses() const { return accesses_; }

 private:
  void b_transport(tlm::tlm_generic_payload& gp, sc_core::sc_time& delay);
  unsigned int transport_dbg(tlm::tlm_generic_payload& gp);
  bool readRegister(std::uint64_t offset, unsigned size, const sc_core::sc_time& at,
                    std::uint64_t& value) const;
  bool writeRegister(std::uint64_t offset, unsigned size, const sc_core::sc_time& at,
                     std::uint64_t value);
  void updateOutputs();

  const bus::Clock& timebase_;
  const bus::Clock& bus_clock_;
  ClintConfig config_;
  std::uint64_t mtime_offset_ = 0;
  std::uint64_t mtimecmp_ = ~std::uint64_t{0};
  bool msip_ = false;
  std::uint64_t accesses_ = 0;
  std::uint64_t generation_ = 0;
  sc_core::sc_event changed_;
};

}  // namespace gleanmer::cpu
