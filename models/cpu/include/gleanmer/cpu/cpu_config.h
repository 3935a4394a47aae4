#pragma once
// Configuration, statistics and stop reasons of the RV32IMC CPU. Plain C++ (no SystemC): the ISS
// core (Hart) and the SystemC shell (CpuCore) share these types.
//
// Timing model (docs/firmware.md, docs/decisions/0025-cpu-timing-model.md): every instruction
// costs the cycles of its class below, plus
//   - for loads and stores: the latency of the bus access (the delay b_transport adds, or the
//     tlm_dmi read/write latency on the DMI path), rounded up to whole CPU cycles;
//   - for every instruction: max(0, fetch latency - fetch_hidden_cycles), the part of the
//     instruction fetch latency the prefetch buffer does not hide;
//   - on a trap or interrupt entry: trap_entry.
// The defaults approximate a small two-stage in-order core (Ibex-like); they are assumptions,
// not measurements of the Gleanmer chip.

#include <array>
#include <cstdint>
#include <string>

#include "gleanmer/config/fields.h"

namespace gleanmer::cpu {

struct CpuTiming {
  std::uint32_t alu = 1;                  // integer register/immediate ops, lui, auipc
  std::uint32_t branch_taken = 3;         // conditional branch that is taken (pipeline refill)
  std::uint32_t branch_not_taken = 1;     // conditional branch that falls through
  std::uint32_t jump = 2;                 // jal, jalr
  std::uint32_t load = 1;                 // issue cycles of lb/lh/lw/lbu/lhu (+ bus latency)
  std::uint32_t store = 1;                // issue cycles of sb/sh/sw (+ bus latency)
  std::uint32_t mul = 3;                  // mul, mulh, mulhsu, mulhu
  std::uint32_t div = 34;                 // div, divu, rem, remu (iterative divider)
  std::uint32_t csr = 1;                  // csrrw/s/c(i)
  std::uint32_t system = 2;               // ecall, ebreak, mret, wfi, fence, fence.i
  std::uint32_t trap_entry = 3;           // extra cycles to enter a trap or interrupt handler
  std::uint32_t fetch_hidden_cycles = 2;  // fetch latency hidden by the prefetch buffer

  // Throws std::invalid_argument naming the field if a value is out of range (instruction
  // classes must cost 1..1000 cycles, so that every instruction advances time).
  void validate() const;

  static const config::Fields<CpuTiming>& fields();  // one key per member, in cycles
};

// What a load or store whose address is not a multiple of its size does
// (docs/decisions/0031-misaligned-split-option.md).
enum class MisalignedMode : std::uint8_t {
  kTrap,   // precise load/store address-misaligned exception (mcause 4/6, mtval = address)
  kSplit,  // done as word-aligned pieces, one bus access each (as Ibex does in hardware)
};
// Parses "trap" | "split"; throws std::invalid_argument naming `key` otherwise.
MisalignedMode parseMisalignedMode(const std::string& text,
                                   const std::string& key = "cpu.misaligned");

// Physical memory protection of the machine-mode-only hart (docs/decisions/0032-pmp.md).
// Entries 0..entries-1 exist (pmpcfg0..3, pmpaddr0..15); the others read as zero. An M-mode
// access is checked only against locked (L = 1) entries.
struct PmpConfig {
  std::uint32_t entries = 16;     // 0..16
  std::uint32_t granularity = 0;  // G: regions are multiples of 2^(G+2) bytes (0..29)

  static const config::Fields<PmpConfig>& fields();  // entries, granularity
};

struct CpuConfig {
  CpuTiming timing;
  MisalignedMode misaligned = MisalignedMode::kTrap;
  PmpConfig pmp;
  std::uint64_t quantum_cycles = 100000;  // temporal decoupling quantum, in CPU cycles (>= 1)
  bool dmi = true;                        // use DMI where targets grant it
  std::uint32_t reset_pc = 0;
  std::uint32_t hart_id = 0;
  std::uint64_t max_cycles = 0;  // 0 = unlimited; reaching it ends the run (kMaxCycles)
  // The platform's default cycle budget when max_cycles is 0 (0 = none): reaching it ends the run
  // like max_cycles (kMaxCycles, cycleBudgetReached()), but a sleeping CPU does not wait for it
  // (with nothing left to wake the CPU the simulation still ends at once, asleep).
  std::uint64_t cycle_budget = 0;
  double max_seconds = 0.0;  // host wall-clock limit, 0 = unlimited (kMaxSeconds)

  void validate() const;  // throws std::invalid_argument naming the field

  // quantum_cycles, dmi, reset_pc, hart_id, misaligned, pmp.*, timing.* (the run limits
  // max_cycles and max_seconds are the platform's sim.* keys).
  static const config::Fields<CpuConfig>& fields();
};

enum class StopReason {
  kNone,          // still running (or the simulation ended for another reason)
  kExitRegister,  // firmware wrote the sim-control exit register (requestStop)
  kTohost,        // firmware wrote (code << 1) | 1 to the tohost symbol
  kMaxCycles,     // CpuConfig::max_cycles reached
  kMaxSeconds,    // CpuConfig::max_seconds of host time elapsed
  kGdbDetach,     // the debugger killed the program or closed the connection
  kFatal,         // the CPU cannot continue (see CpuCore::fatalMessage())
  kRunaway,       // the firmware makes no progress: a trap loop or storm (Hart::runaway())
};
const char* stopReasonName(StopReason reason);

// Instruction classes, for the timing table and the per-class counts.
enum class InstrClass : std::uint8_t {
  kAlu,
  kBranchTaken,
  kBranchNotTaken,
  kJump,
  kLoad,
  kStore,
  kMul,
  kDiv,
  kCsr,
  kSystem,
  kCount
};
inline constexpr std::size_t kInstrClassCount = static_cast<std::size_t>(InstrClass::kCount);
const char* instrClassName(InstrClass c);

struct CpuStats {
  std::uint64_t instructions = 0;     // retired instructions
  std::uint64_t cycles = 0;           // CPU cycles since reset, including sleep
  std::uint64_t sleep_cycles = 0;     // cycles spent in WFI
  std::uint64_t stall_cycles = 0;     // bus latency cycles of loads and stores
  std::uint64_t traps = 0;            // synchronous exceptions taken
  std::uint64_t interrupts = 0;       // interrupts taken
  std::uint64_t device_accesses = 0;  // loads/stores to device (non-memory) regions
  std::uint64_t syncs = 0;            // quantum keeper synchronisations (SystemC shell)
  std::array<std::uint64_t, kInstrClassCount> per_class{};
};

}  // namespace gleanmer::cpu
