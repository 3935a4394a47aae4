#pragma once
// CpuCore: the SystemC/TLM-2.0 shell around the Hart (RV32IMC ISS).
//
// - One TLM-2.0 initiator socket for instruction fetches and data (to the AXI router).
// - Temporal decoupling with a tlm_quantumkeeper whose quantum is CpuConfig::quantum_cycles CPU
//   cycles (sync points at multiples of the quantum).
// - Memory regions (addMemoryRegion) are accessed without syncing, through DMI when the target
//   grants it (CpuConfig::dmi) and through b_transport with the local time offset otherwise.
//   Everything else is a device: the CPU syncs to its local time before the access (so the
//   device sees the exact time), passes a zero delay, waits one delta after it (so the device's
//   interrupt lines settle) and re-evaluates its interrupts.
// - Timing invariance: bus latency (b_transport's added delay or the tlm_dmi read/write latency,
//   which targets set to the same value) is rounded up to whole CPU cycles and charged to the
//   instruction; with a connected Clint the run-ahead stops at the next mtimecmp crossing, so
//   the cycle at which a timer interrupt is taken does not depend on the quantum or on DMI.
//   WFI sleeps on an event (interrupt lines, timer crossing, stop request): no spinning.
// - After a device access the CPU syncs at the end of the instruction, so that what the access
//   started (an engine's bus traffic) runs before the CPU books later bus slots: the host order
//   of bus requests is then the simulated order, whatever the quantum. The router revokes DMI
//   while another master shares a channel (the CPU then uses b_transport), so DMI on/off gives
//   the same cycles on the shared bus too; the CPU books its last DMI accesses on the router
//   before every wait, so other masters wait for them as for transactions (docs/dmi-booking.md).
// - Stopping: on a sim-control exit (requestStop), a tohost write, max_cycles or cycle_budget,
//   max_seconds, a fatal CPU state, the hart's runaway detector or a debugger kill, the CPU syncs
//   its local time and calls sc_stop(), so sc_time_stamp() is the exact simulated end time. If the
//   firmware sleeps in WFI with nothing left that could wake it, the kernel runs out of events:
//   sc_start() returns with stopReason() == kNone and asleep() == true.
// - GDB: enableGdb(port) makes the CPU wait for gdb before the first instruction (see
//   GdbServer for the protocol subset).
// - Options from CpuConfig: misaligned (trap | split: split pieces whose bytes are not a naturally
//   aligned access are word transactions with TLM byte enables) and pmp (entries, granularity).
// The platform must bind all three interrupt inputs (to constant-false signals if unused).

#include <tlm_utils/simple_initiator_socket.h>
#include <tlm_utils/tlm_quantumkeeper.h>

#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <systemc>
#include <tlm>
#include <utility>
#include <vector>

#include "gleanmer/bus/axi_extension.h"
#include "gleanmer/bus/dmi_booking.h"
#include "gleanmer/core/clock.h"
#include "gleanmer/cpu/cpu_config.h"
#include "gleanmer/cpu/elf_loader.h"
#include "gleanmer/cpu/gdb_server.h"
#include "gleanmer/cpu/hart.h"

namespace gleanmer::cpu {

// One of the CPU's bus accesses that was answered with an error (the access-fault trap follows):
// what the platform needs to explain it (CpuCore::setBusErrorObserver).
struct BusErrorEvent {
  std::uint32_t pc = 0;  // the instruction that made the access
  std::uint32_t address = 0;
  unsigned size = 0;   // bytes
  unsigned lanes = 0;  // byte enables of a split misaligned piece (0: none)
  AccessType type = AccessType::kLoad;
  std::uint32_t store_value = 0;  // the data of a store
  tlm::tlm_response_status response = tlm::TLM_GENERIC_ERROR_RESPONSE;
  std::uint64_t cycle = 0;  // the CPU cycle it was issued at
};

// One executed instruction of the instruction trace (CpuCore::setInstructionTrace).
struct TracedInstruction {
  std::uint64_t cycle = 0;  // the cycle it started at
  std::uint32_t pc = 0;
  std::uint32_t encoding = 0;  // 16 bits for a compressed instruction
  std::uint32_t next_pc = 0;   // the pc after it (a trap's vector if it trapped)
  bool retired = true;         // false: it trapped, or an interrupt was taken before it
  std::vector<std::pair<unsigned, std::uint32_t>> written;  // registers x1-x31 it changed
};

class Clint;

class CpuCore : public sc_core::sc_module, private MemoryInterface, private GdbTarget {
 public:
  tlm_utils::simple_initiator_socket<CpuCore> socket;  // instruction + data, to the AXI router
  sc_core::sc_in<bool> irq_external;                   // MEIP, from the interrupt controller
  sc_core::sc_in<bool> irq_timer;                      // MTIP, from the CLINT
  sc_core::sc_in<bool> irq_software;                   // MSIP, from the CLINT

  // Throws std::invalid_argument for an invalid config (CpuConfig::validate).
  CpuCore(sc_core::sc_module_name name, const bus::Clock& clock, const CpuConfig& config);
  ~CpuCore() override;

  // --- Set-up (before sc_start) ---
  // Whether [base, base+size) is memory (DMI-able, decode-cacheable, no sync) or a device.
  void addMemoryRegion(std::uint64_t base, std::uint64_t size);
  // Exact timer/software interrupts from this CLINT (run-ahead stops at mtimecmp crossings).
  void connectClint(const Clint& clint);
  void setTohostAddress(std::uint32_t addr);  // optional tohost watch (riscv-tests convention)
  void setResetPc(std::uint32_t pc);          // e.g. the ELF entry point
  // Listens on 127.0.0.1:tcp_port (0 = a free port, see gdbPort()) and waits for gdb before
  // running. Throws std::runtime_error if the port cannot be opened.
  void enableGdb(int tcp_port);
  int gdbPort() const;
  // Load targets writing through the socket's transport_dbg, one per memory region (for
  // loadElf/placeElf).
  std::vector<LoadTarget> debugLoadTargets();

  // --- Run control ---
  // Ends the run (e.g. from the sim-control device's b_transport): the CPU finishes the current
  // instruction, syncs and calls sc_stop(). The first request wins.
  void requestStop(StopReason why, int exit_code);
  StopReason stopReason() const { return stop_reason_; }
  int exitCode() const { return exit_code_; }
  const std::string& fatalMessage() const { return fatal_; }
  bool asleep() const { return asleep_; }
  // The run was stopped (limit, host fault, sim control) while the CPU slept in WFI.
  bool stoppedInWfi() const { return stopped_in_wfi_; }
  // kMaxCycles came from CpuConfig::cycle_budget (the platform's default), not max_cycles.
  bool cycleBudgetReached() const { return budget_reached_; }

  // --- Observation ---
  // Called for every bus access answered with an error (DECERR, SLVERR), before the trap; it
  // must not add simulated time (the platform only formats a line).
  void setBusErrorObserver(std::function<void(const BusErrorEvent&)> observer) {
    bus_error_observer_ = std::move(observer);
  }
  // Instruction trace: every instruction that starts at a cycle in [start, end) is reported to
  // `sink` after it executed. The CPU then runs one instruction at a time, which changes host
  // speed only: the simulated cycles are those of the run without trace.
  void setInstructionTrace(std::function<void(const TracedInstruction&)> sink, std::uint64_t start,
                           std::uint64_t end) {
    trace_sink_ = std::move(sink);
    trace_start_ = start;
    trace_end_ = end;
  }
  // Extra `monitor` commands for gdb (the platform's devices): handler(command line) returns the
  // text to print, or std::nullopt if the command is not its own. Runs while the simulation is
  // frozen; it must not add simulated time.
  void setMonitorHandler(std::function<std::optional<std::string>(const std::string&)> handler,
                         std::string help) {
    monitor_handler_ = std::move(handler);
    monitor_help_ = std::move(help);
  }
  const CpuStats& stats() const;  // retired instructions, cycles, per-class counts, sleep, ...
  const CpuConfig& config() const { return config_; }
  const bus::Clock& clock() const { return clock_; }
  Hart& hart() { return *hart_; }
  const Hart& hart() const { return *hart_; }

 private:
  class QuantumKeeper : public tlm_utils::tlm_quantumkeeper {
   public:
    void setQuantum(const sc_core::sc_time& q) { quantum_ = q; }
    sc_core::sc_time nextSyncPoint() const { return m_next_sync_point; }

   protected:
    sc_core::sc_time compute_local_quantum() override;

   private:
    sc_core::sc_time quantum_ = sc_core::SC_ZERO_TIME;
    std::uint64_t next_boundary_ = 0;  // ps
  };
  static constexpr std::uint64_t kNever = ~std::uint64_t{0};

  void run();
  void irqMethod();

  // Time mapping: CPU cycle c happens at base_ps_ + (c - base_cycle_) * period_ps_ (in units
  // of the SystemC time resolution, sc_time::value()).
  std::uint64_t psOf(std::uint64_t cycle) const {
    return base_ps_ + (cycle - base_cycle_) * period_ps_;
  }
  sc_core::sc_time timeOf(std::uint64_t cycle) const;
  std::uint64_t cycleAtOrAfterPs(std::uint64_t ps) const;
  std::uint64_t cycleAtOrAfter(const sc_core::sc_time& t) const;
  void refreshTimer();
  void refreshSyncPoint();
  void syncTo(std::uint64_t cycle);
  void bookDmiAccesses();
  void rebase();
  std::uint64_t limitCycle();
  void updateInterruptLines();
  void sleep();
  void stop(StopReason why, int code);
  bool checkWallClock();
  bool cyclesExhausted(std::uint64_t cycle);  // max_cycles or cycle_budget reached: stops
  std::uint32_t latencyCycles(const sc_core::sc_time& latency) const;
  bool isMemory(std::uint32_t addr, unsigned size) const;
  void requestDmi(std::uint32_t addr, bool write);

  // Debugger.
  // Reports the stop to gdb (unless !report) and serves it until it resumes the program.
  void debuggerStop(int signal, bool breakpoint, bool report = true);
  bool pollDebugger();

  // MemoryInterface (the Hart's bus).
  BusResult read(std::uint32_t addr, unsigned size, std::uint32_t& value, AccessType type,
                 std::uint64_t cycle) override;
  BusResult write(std::uint32_t addr, unsigned size, std::uint32_t value,
                  std::uint64_t cycle) override;
  BusResult readLanes(std::uint32_t word_addr, unsigned lanes, std::uint32_t& value,
                      std::uint64_t cycle) override;
  BusResult writeLanes(std::uint32_t word_addr, unsigned lanes, std::uint32_t value,
                       std::uint64_t cycle) override;
  // lanes != 0: a word access (size 4) with these byte enables.
  BusResult transport(tlm::tlm_command cmd, std::uint32_t addr, unsigned size, std::uint32_t& value,
                      std::uint64_t cycle, unsigned lanes = 0, AccessType type = AccessType::kLoad);
  std::size_t debugRead(std::uint32_t addr, std::uint8_t* data, std::size_t len) override;
  std::size_t debugWrite(std::uint32_t addr, const std::uint8_t* data, std::size_t len) override;

  // GdbTarget.
  bool readRegister(unsigned regno, std::uint32_t& value) override;
  bool writeRegister(unsigned regno, std::uint32_t value) override;
  std::size_t readMemory(std::uint32_t addr, std::uint8_t* data, std::size_t len) override;
  std::size_t writeMemory(std::uint32_t addr, const std::uint8_t* data, std::size_t len) override;
  void setBreakpoint(std::uint32_t addr, bool insert) override;
  bool setWatchpoint(WatchKind kind, std::uint32_t addr, std::uint32_t len, bool insert) override;
  std::string monitor(const std::string& command) override;

  void invalidate_direct_mem_ptr(sc_dt::uint64 start, sc_dt::uint64 end);

  const bus::Clock& clock_;
  CpuConfig config_;
  std::unique_ptr<Hart> hart_;
  QuantumKeeper qk_;
  const Clint* clint_ = nullptr;
  std::vector<std::pair<std::uint64_t, std::uint64_t>> memory_regions_;
  std::vector<std::pair<std::uint64_t, std::uint64_t>> dmi_refused_;  // ranges that said no
  std::optional<std::uint32_t> tohost_;

  std::uint64_t base_ps_ = 0;
  std::uint64_t base_cycle_ = 0;
  std::uint64_t period_ps_ = 1;
  std::uint64_t next_sync_cycle_ = 0;   // first cycle at or after the quantum keeper's sync point
  std::uint64_t next_sync_ps_ = 0;      // that sync point
  std::uint64_t timer_cycle_ = kNever;  // first cycle at which the CLINT's MTIP is pending
  std::uint64_t clint_generation_ = kNever;
  sc_core::sc_event wake_event_;
  bool asleep_ = false;
  bool stopped_in_wfi_ = false;
  bool sync_after_device_ = false;  // a device access: sync at the end of the instruction

  StopReason stop_reason_ = StopReason::kNone;
  int exit_code_ = 0;
  std::string fatal_;
  bool stopped_ = false;
  bool budget_reached_ = false;

  std::function<void(const BusErrorEvent&)> bus_error_observer_;
  std::function<std::optional<std::string>(const std::string&)> monitor_handler_;
  std::string monitor_help_;
  std::function<void(const TracedInstruction&)> trace_sink_;
  std::uint64_t trace_start_ = 0;
  std::uint64_t trace_end_ = 0;
  HartExit tracedStep();  // one instruction, reported to trace_sink_

  std::unique_ptr<GdbServer> gdb_;
  std::chrono::steady_clock::time_point wall_start_;
  std::chrono::steady_clock::time_point last_poll_;
  std::uint32_t ebreak_resume_pc_ = 0;
  bool ebreak_stop_ = false;
  bool watch_stop_ = false;  // the hart stopped on a watchpoint: debuggerStop reports it

  tlm::tlm_generic_payload gp_;
  bus::BusWaitExtension bus_wait_;          // attached to gp_: the router's wait for other masters
  bus::DmiBooking* dmi_booking_ = nullptr;  // where DMI accesses are booked (from the grant)
  std::uint32_t dmi_master_ = 0;
  std::uint64_t device_accesses_ = 0;
  std::uint64_t syncs_ = 0;
  mutable CpuStats stats_;
};

}  // namespace gleanmer::cpu
