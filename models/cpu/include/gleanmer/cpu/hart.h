#pragma once
// Hart: the RV32IMC + Zicsr + Zifencei machine-mode instruction-set simulator core, without
// SystemC. It executes instructions against a MemoryInterface (plus optional DMI host windows),
// counts cycles with the CpuTiming table and stops when a cycle limit is reached, so the caller
// (CpuCore, or a kernel-free test) owns time, quantum and interrupt lines.
//
// Speed: instructions are decoded once into a per-address cache (4 KB pages of 16-byte slots, for
// addresses in memory regions) and interpreted by one switch; loads and stores to DMI windows
// are served inline. The cache entry of an address is invalidated by every store the hart makes
// to it (so self-modifying code works even without fence.i), by fence.i (whole cache) and by
// invalidateCode() (debugger and other masters). Traps, CSRs, devices and decoding are out of
// line. The member functions are defined by concern in models/cpu/src/hart*.cpp.
//
// Precise traps: an instruction that traps does not retire and changes no register or memory.

#include <array>
#include <cstdint>
#include <deque>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "gleanmer/cpu/cpu_config.h"
#include "gleanmer/cpu/decoder.h"
#include "gleanmer/cpu/memory_interface.h"

namespace gleanmer::cpu {

// Why Hart::run() returned.
enum class HartExit : std::uint8_t {
  kLimit,       // cycle() reached the limit given to run()
  kBreak,       // requestBreak() was called during run() (device access, stop request, ...)
  kWfi,         // retired a wfi with no enabled interrupt pending: sleep until wakeupPending()
  kTohost,      // a store wrote an odd value to the tohost word: see tohostValue()
  kBreakpoint,  // pc is at a debugger breakpoint; the instruction there has not executed
  kEbreak,      // pc is at an ebreak and ebreak-to-debugger is on; it has not executed
  kFatal,       // the hart cannot make progress: see fatalMessage()
  kWatchpoint,  // the instruction before pc accessed a watched range: see watchHit()
};

// What a debugger watchpoint stops on (gdb's Z2 write, Z3 read, Z4 access).
enum class WatchKind : std::uint8_t { kWrite, kRead, kAccess };
struct WatchHit {
  WatchKind kind = WatchKind::kWrite;  // the watchpoint's kind
  std::uint32_t address = 0;           // the first watched byte the access touched
};
const char* hartExitName(HartExit e);

namespace csr {
inline constexpr std::uint16_t kMstatus = 0x300, kMisa = 0x301, kMie = 0x304, kMtvec = 0x305,
                               kMstatush = 0x310, kMcountinhibit = 0x320, kMscratch = 0x340,
                               kMepc = 0x341, kMcause = 0x342, kMtval = 0x343, kMip = 0x344,
                               kMcycle = 0xB00, kMinstret = 0xB02, kMcycleh = 0xB80,
                               kMinstreth = 0xB82, kPmpcfg0 = 0x3A0, kPmpaddr0 = 0x3B0,
                               kCycle = 0xC00, kInstret = 0xC02, kCycleh = 0xC80, kInstreth = 0xC82,
                               kMvendorid = 0xF11, kMarchid = 0xF12, kMimpid = 0xF13,
                               kMhartid = 0xF14;
}  // namespace csr

namespace mstatus {
inline constexpr std::uint32_t kMie = 1u << 3, kMpie = 1u << 7, kMpp = 3u << 11;
}

// Interrupt bits of mip/mie (machine level).
namespace irq {
inline constexpr std::uint32_t kMsip = 1u << 3, kMtip = 1u << 7, kMeip = 1u << 11;
inline constexpr std::uint32_t kAll = kMsip | kMtip | kMeip;
}  // namespace irq

// mcause exception codes.
namespace cause {
inline constexpr std::uint32_t kFetchMisaligned = 0, kFetchAccess = 1, kIllegal = 2,
                               kBreakpoint = 3, kLoadMisaligned = 4, kLoadAccess = 5,
                               kStoreMisaligned = 6, kStoreAccess = 7, kEcallM = 11;
inline constexpr std::uint32_t kInterrupt = 0x80000000u;
inline constexpr std::uint32_t kSoftwareIrq = 3, kTimerIrq = 7, kExternalIrq = 11;
}  // namespace cause

// pmpcfg entry bits.
namespace pmp {
inline constexpr std::uint8_t kR = 1u << 0, kW = 1u << 1, kX = 1u << 2, kA = 3u << 3, kL = 1u << 7;
inline constexpr std::uint8_t kOff = 0u << 3, kTor = 1u << 3, kNa4 = 2u << 3, kNapot = 3u << 3;
inline constexpr unsigned kMaxEntries = 16;
}  // namespace pmp

inline constexpr std::uint32_t kMisaValue = 0x40001104u;  // RV32 (MXL=1), I, M, C

// The DMI accesses of one direction through the DMI window at `base`, by the length in bytes of
// the bus transaction each would have been (index 1..4: a fetch or aligned load/store is its
// size, a split piece that needs byte lanes is a 4-byte word with byte enables). The SystemC
// shell hands them to the bus, so that its statistics count what it would have carried.
struct DmiTraffic {
  std::uint32_t base = 0;
  bool write = false;
  std::array<std::uint64_t, 5> accesses{};
};

class Hart {
 public:
  Hart(const CpuTiming& timing, MemoryInterface& bus, std::uint32_t hart_id = 0,
       std::uint32_t reset_pc = 0);
  ~Hart();
  Hart(const Hart&) = delete;
  Hart& operator=(const Hart&) = delete;

  // Architectural reset: x1..x31 = 0, pc = reset_pc, CSRs to reset values, decode cache flushed.
  // The cycle counter (time) keeps running.
  void reset(std::uint32_t reset_pc);

  // Executes until cycle() >= cycle_limit or another HartExit. Pending enabled interrupts are
  // taken at every instruction boundary (before the first instruction too).
  HartExit run(std::uint64_t cycle_limit);
  // Executes one instruction (or takes one pending interrupt).
  HartExit step() { return run(cycle_ + 1); }

  // --- Architectural state ---
  std::uint32_t pc() const { return pc_; }
  void setPc(std::uint32_t pc) { pc_ = pc & ~1u; }
  std::uint32_t reg(unsigned i) const { return i < 32 ? x_[i] : 0; }
  void setReg(unsigned i, std::uint32_t value) {
    if (i > 0 && i < 32) x_[i] = value;
  }
  // Debugger/test view of a CSR (no side effects); nullopt if it does not exist.
  std::optional<std::uint32_t> readCsr(std::uint16_t number) const;
  bool writeCsr(std::uint16_t number, std::uint32_t value);  // false if absent or read-only

  // --- Options ---
  // Misaligned loads/stores: precise trap (default) or split into word-aligned pieces, each a
  // bus access with its own latency (docs/decisions/0031-misaligned-split-option.md). A piece
  // that faults raises the access fault with mtval = the access's address; the other piece is
  // still performed (a store that faults half-way leaves the other piece's bytes written).
  void setMisalignedMode(MisalignedMode mode) { misaligned_ = mode; }
  // PMP: `entries` (0..16) implemented entries with granularity 2^(granularity+2) bytes; resets
  // all PMP registers to zero (docs/decisions/0032-pmp.md). Throws std::invalid_argument.
  void configurePmp(std::uint32_t entries, std::uint32_t granularity);
  // True if some locked entry is active: accesses are then checked (and the DMI fast path off).
  bool pmpEnforcing() const { return pmp_active_; }
  // Whether an M-mode access of [addr, addr+len) of `type` passes the PMP check.
  bool pmpAllows(std::uint32_t addr, unsigned len, AccessType type) const;

  // --- Time ---
  std::uint64_t cycle() const { return cycle_; }
  // Time passing outside run(): `cycles` of sleep in WFI (counted in mcycle and sleep_cycles).
  void addSleepCycles(std::uint64_t cycles);

  // --- Interrupt inputs (level-sensitive mip bits, any of irq::kAll) ---
  void setInterruptLines(std::uint32_t level_bits);
  // True if an interrupt is pending and enabled in mie (wakes wfi, whatever mstatus.MIE says).
  bool wakeupPending() const { return (mip_ & mie_) != 0; }

  // --- Memory ---
  // Addresses in memory regions may be decode-cached; everything else (devices) is fetched on
  // every execution.
  void addMemoryRegion(std::uint32_t base, std::uint64_t size);
  void addDmiRegion(const DmiRegion& region);
  // Drops DMI windows overlapping [start, end] (inclusive, as in TLM invalidation).
  void invalidateDmi(std::uint64_t start, std::uint64_t end);
  void clearDmi();
  // The issue cycle and address of the last DMI read (write) since the previous call; false if
  // there was none. The SystemC shell books it on the bus before it yields (decision 0049).
  bool takeLastDmiAccess(bool write, std::uint64_t& cycle, std::uint32_t& addr);
  // Calls visit(const DmiTraffic&) for every window and direction with DMI accesses since the
  // previous call, then zeroes the counts.
  template <typename Visit>
  void takeDmiTraffic(Visit&& visit) {
    for (DmiTraffic& t : dmi_traffic_) {
      bool any = false;
      for (const std::uint64_t n : t.accesses)
        any = any || n != 0;
      if (!any) continue;
      visit(static_cast<const DmiTraffic&>(t));
      t.accesses = {};
    }
  }
  // Forgets decoded instructions overlapping [addr, addr + len) (external writes into code).
  void invalidateCode(std::uint32_t addr, std::uint64_t len);
  // Inline: the interpreter's fence.i calls it, and the interpreter's code layout (and speed)
  // depends on seeing its body.
  void flushCodeCache() {
    for (auto& p : pages_) {
      for (auto& slot : p->slots)
        slot.op = Op::kNotDecoded;
    }
  }

  // --- Run control and debug ---
  void requestBreak() {
    break_ = true;
    limit_ = 0;
  }
  void setTohostAddress(std::optional<std::uint32_t> addr);
  std::uint32_t tohostValue() const { return tohost_value_; }
  // Breakpoints do not change timing: the instruction's decoded slot is kept aside, not fetched
  // again (a debugger-inserted breakpoint costs no simulated cycle).
  void addBreakpoint(std::uint32_t addr);
  void removeBreakpoint(std::uint32_t addr);
  void clearBreakpoints();
  // Data watchpoints on [addr, addr + len): the instruction that accesses the range completes,
  // then run() returns kWatchpoint. No cost while none is set: with one set, loads and stores
  // take the slow path (as with PMP), which charges the same cycles as the inline DMI path.
  void addWatchpoint(std::uint32_t addr, std::uint32_t len, WatchKind kind);
  // False if there was no such watchpoint.
  bool removeWatchpoint(std::uint32_t addr, std::uint32_t len, WatchKind kind);
  void clearWatchpoints();
  const WatchHit& watchHit() const { return watch_hit_; }
  // Resume from a breakpoint or debugger ebreak: the instruction at pc() executes once.
  void resumeOverBreakpoint() { bp_skip_pc_ = pc_; }
  // ebreak stops the hart (HartExit::kEbreak) instead of trapping, as with dcsr.ebreakm = 1.
  void setEbreakToDebugger(bool on) { ebreak_to_debugger_ = on; }
  const std::string& fatalMessage() const { return fatal_; }
  // True if the last kFatal was the runaway detector (a trap loop or storm, below), not a
  // hardware impossibility; fatalMessage() says which rule fired.
  bool runaway() const { return runaway_; }

  // Runaway detector (docs/decisions/0064-runaway-firmware.md): the hart stops with kFatal and
  // runaway() when the firmware can no longer make progress through its trap handler:
  //   - an exception at the trap vector itself (mtvec points at nothing executable);
  //   - an exception with the same mcause and mepc as one still being handled (no mret since):
  //     the handler re-raises the trap it is handling (e.g. its stack pushes fault);
  //   - traps nested deeper than kMaxTrapNesting without an mret;
  //   - kTrapStormLimit traps in a row, each taken before the code the previous mret returned to
  //     retired one instruction (an interrupt that is never cleared, a fault that is never
  //     skipped). Polling loops and WFI retire instructions, so they are never stopped.
  static constexpr unsigned kMaxTrapNesting = 32;
  static constexpr std::uint32_t kTrapStormLimit = 10000;

  CpuStats stats() const;
  std::uint64_t instret() const;

 private:
  static constexpr unsigned kPageShift = 12;
  static constexpr std::uint32_t kPageSize = 1u << kPageShift;
  static constexpr unsigned kSink = 32;  // rd = x0 writes land here

  struct Slot {
    Op op;
    std::uint8_t rd;  // 32 (sink) when the instruction's rd is x0
    std::uint8_t rs1;
    std::uint8_t rs2;
    std::int32_t imm;          // kIllegal: the raw instruction bits (for mtval)
    std::uint16_t cost;        // class cost + fetch stall (branches: not taken)
    std::uint16_t cost_taken;  // branches: taken cost + fetch stall
    std::uint8_t len;
    std::uint8_t pad[3];
  };
  static_assert(sizeof(Slot) == 16);
  struct CodePage {
    std::array<Slot, kPageSize / 2> slots{};
  };
  // A DMI window cached for the inline fast path (size 0 = none).
  struct FastWindow {
    std::uint32_t base = 0;
    std::uint32_t size = 0;  // multiple of 4, base aligned to 4
    std::uint8_t* host = nullptr;
    std::uint32_t stall = 0;
    std::uint64_t* accesses = nullptr;  // DmiTraffic::accesses of the window's direction
  };
  enum class MemStatus : std::uint8_t { kOk, kMisaligned, kFault };

  HartExit runLoop();
  bool takePendingInterrupt();
  void enterTrap(std::uint32_t cause_value, std::uint32_t tval, std::uint32_t epc);
  // The runaway detector's view of trap entry (before the trap state is written) and of mret.
  void checkRunaway(std::uint32_t cause_value, std::uint32_t tval, std::uint32_t epc,
                    std::uint32_t target);
  void noteTrapReturn();
  void stopRunaway(std::string message);
  void requestInterruptCheck() {
    irq_check_ = true;
    limit_ = 0;
  }

  CodePage* codePageFor(std::uint32_t pc);
  bool inMemoryRegion(std::uint32_t addr) const;
  // Decodes the instruction at pc into `slot` (or into scratch_ if it may not be cached) and
  // returns the slot used; nullptr if the fetch faulted (the trap was taken).
  const Slot* decodeAt(Slot* slot, std::uint32_t pc, bool honour_breakpoints);
  bool fetchWord(std::uint32_t addr, std::uint64_t issue, std::uint32_t& word,
                 std::uint32_t& latency, std::uint32_t& wait);
  void fillSlot(Slot& slot, const DecodedInsn& d, std::uint32_t fetch_latency) const;
  void invalidateSlots(std::uint32_t addr, unsigned size);  // inline: src/hart_private.h
  Slot* cachedSlot(std::uint32_t pc);  // the decode-cache slot of pc, nullptr if uncached

  MemStatus loadSplit(std::uint32_t addr, unsigned size, std::uint32_t& value,
                      std::uint32_t& stall);
  MemStatus storeSplit(std::uint32_t addr, unsigned size, std::uint32_t value,
                       std::uint32_t& stall);
  // One piece of a split access: `n` bytes at `addr` inside one aligned word.
  bool loadPiece(std::uint32_t addr, unsigned n, std::uint32_t& value, std::uint64_t issue,
                 std::uint32_t& latency);
  bool storePiece(std::uint32_t addr, unsigned n, std::uint32_t value, std::uint64_t issue,
                  std::uint32_t& latency);
  std::uint32_t pmpaddrRead(unsigned i) const;
  void pmpcfgWrite(unsigned reg, std::uint32_t value);
  void pmpaddrWrite(unsigned i, std::uint32_t value);
  void pmpChanged();
  MemStatus loadSlow(std::uint32_t addr, unsigned size, std::uint32_t& value, std::uint32_t& stall);
  MemStatus storeSlow(std::uint32_t addr, unsigned size, std::uint32_t value, std::uint32_t& stall);
  const DmiRegion* findDmi(std::uint32_t addr, unsigned size, bool write) const;
  void refreshFastWindow(FastWindow& w, const DmiRegion& r, bool write);
  // The access counts of DMI window `r` in one direction (created on first use, never moved).
  std::uint64_t* dmiAccessCounts(const DmiRegion& r, bool write);

  // CSR instruction; false if illegal. `next_cycle` is the cycle the next instruction starts.
  bool execCsr(const Slot& s, std::uint64_t next_cycle);
  std::optional<std::uint32_t> csrValue(std::uint16_t number) const;
  void csrWrite(std::uint16_t number, std::uint32_t value, std::uint64_t next_cycle,
                std::uint64_t next_instret);
  static bool csrReadOnly(std::uint16_t number) { return (number >> 10) == 3; }
  std::uint64_t mcycleValue() const;
  std::uint64_t minstretValue() const;

  CpuTiming timing_;
  MemoryInterface& bus_;
  std::uint32_t hart_id_;

  // Hot state.
  std::uint32_t x_[33] = {};
  std::uint32_t pc_ = 0;
  std::uint64_t cycle_ = 0;
  std::uint64_t limit_ = 0;
  std::uint64_t user_limit_ = 0;
  std::array<std::uint64_t, kInstrClassCount> counts_{};
  FastWindow rd_;  // loads
  FastWindow wr_;  // stores
  // The issue cycle and address of the last DMI access of one direction (takeLastDmiAccess).
  struct LastDmiAccess {
    static constexpr std::uint64_t kNone = ~std::uint64_t{0};
    std::uint64_t cycle = kNone;
    std::uint32_t addr = 0;
    void note(std::uint64_t c, std::uint32_t a) {
      cycle = c;
      addr = a;
    }
  };
  LastDmiAccess last_dmi_read_;              // loads and fetches
  LastDmiAccess last_dmi_write_;             // stores
  std::uint32_t tohost_word_ = 0xFFFFFFFFu;  // never matches an aligned address when unset
  std::unique_ptr<CodePage*[], void (*)(CodePage**)> page_table_;
  std::unique_ptr<CodePage> uncached_page_;  // all kNotDecoded, never written
  CodePage* cur_page_ = nullptr;             // page of the last run (runLoop)
  std::uint32_t cur_page_base_ = 0;
  Slot scratch_{};  // uncached execution (device regions, debugger resume)

  HartExit exit_ = HartExit::kLimit;
  bool exit_pending_ = false;
  bool break_ = false;
  bool irq_check_ = false;

  // CSRs.
  std::uint32_t mstatus_ = mstatus::kMpp;
  std::uint32_t mie_ = 0;
  std::uint32_t mip_ = 0;
  std::uint32_t mtvec_ = 0;
  std::uint32_t mscratch_ = 0;
  std::uint32_t mepc_ = 0;
  std::uint32_t mcause_ = 0;
  std::uint32_t mtval_ = 0;
  std::uint32_t mcountinhibit_ = 0;
  std::uint64_t mcycle_base_ = 0, mcycle_ref_ = 0;
  std::uint64_t minstret_base_ = 0, minstret_ref_ = 0;

  // Cold state.
  MisalignedMode misaligned_ = MisalignedMode::kTrap;
  bool pmp_active_ = false;
  std::uint32_t pmp_entries_ = pmp::kMaxEntries;
  std::uint32_t pmp_granularity_ = 0;
  std::array<std::uint8_t, pmp::kMaxEntries> pmpcfg_{};
  std::array<std::uint32_t, pmp::kMaxEntries> pmpaddr_{};
  std::vector<std::pair<std::uint32_t, std::uint64_t>> memory_regions_;
  std::vector<DmiRegion> dmi_;
  std::deque<DmiTraffic> dmi_traffic_;  // a deque: the fast windows point into it
  std::vector<std::unique_ptr<CodePage>> pages_;
  std::set<std::uint32_t> breakpoints_;
  // The decode-cache slot of the instruction under a breakpoint, while the cache would hold it
  // without the debugger: resuming over the breakpoint executes it with its own cost and no new
  // fetch, so breakpoints leave the simulated cycles unchanged.
  std::map<std::uint32_t, Slot> bp_slots_;
  struct Watchpoint {
    std::uint32_t addr;
    std::uint32_t len;
    WatchKind kind;
  };
  std::vector<Watchpoint> watchpoints_;
  WatchHit watch_hit_;
  // Called after a successful load (write = false) or store: stops at the end of the instruction
  // if it touched a watched range.
  void checkWatchpoints(std::uint32_t addr, unsigned size, bool write);
  std::optional<std::uint32_t> bp_skip_pc_;
  bool ebreak_to_debugger_ = false;
  std::uint32_t tohost_value_ = 0;
  std::uint64_t sleep_cycles_ = 0;
  std::uint64_t stall_cycles_ = 0;
  std::uint64_t traps_ = 0;
  std::uint64_t interrupts_ = 0;
  std::string fatal_;
  // Runaway detector: the traps being handled (innermost last), the instret just after the last
  // mret and how many traps in a row came before the code returned to retired anything.
  struct ActiveTrap {
    std::uint32_t cause;
    std::uint32_t epc;
  };
  std::array<ActiveTrap, kMaxTrapNesting> active_traps_{};
  unsigned trap_depth_ = 0;
  std::uint64_t instret_after_mret_ = ~std::uint64_t{0};
  std::uint32_t storm_traps_ = 0;
  bool runaway_ = false;
};

}  // namespace gleanmer::cpu
