// Hart: construction and reset, the run loop around the interpreter, interrupts and trap entry,
// breakpoints and statistics. The other concerns have their own files: hart_execute.cpp (the
// interpreter), hart_decode_cache.cpp, hart_memory.cpp (loads, stores, DMI), hart_pmp.cpp and
// hart_csr.cpp.
#include <cstdlib>
#include <cstring>
#include <memory>
#include <new>
#include <string>

#include "hart_private.h"

namespace gleanmer::cpu {

const char* hartExitName(HartExit e) {
  switch (e) {
    case HartExit::kLimit:
      return "limit";
    case HartExit::kBreak:
      return "break";
    case HartExit::kWfi:
      return "wfi";
    case HartExit::kTohost:
      return "tohost";
    case HartExit::kBreakpoint:
      return "breakpoint";
    case HartExit::kEbreak:
      return "ebreak";
    case HartExit::kFatal:
      return "fatal";
    case HartExit::kWatchpoint:
      return "watchpoint";
  }
  return "?";
}

Hart::Hart(const CpuTiming& timing, MemoryInterface& bus, std::uint32_t hart_id,
           std::uint32_t reset_pc)
    : timing_(timing),
      bus_(bus),
      hart_id_(hart_id),
      page_table_(static_cast<CodePage**>(
                      std::calloc(std::size_t{1} << (32 - kPageShift), sizeof(CodePage*))),
                  [](CodePage** p) { std::free(p); }),
      uncached_page_(std::make_unique<CodePage>()) {
  timing_.validate();
  if (!page_table_) throw std::bad_alloc();
  reset(reset_pc);
}

Hart::~Hart() = default;

void Hart::reset(std::uint32_t reset_pc) {
  std::memset(x_, 0, sizeof(x_));
  pc_ = reset_pc & ~1u;
  mstatus_ = 0;
  mie_ = 0;
  mtvec_ = 0;
  mscratch_ = 0;
  mepc_ = 0;
  mcause_ = 0;
  mtval_ = 0;
  mcountinhibit_ = 0;
  mcycle_base_ = 0;
  mcycle_ref_ = cycle_;
  minstret_base_ = 0;
  minstret_ref_ = instret();
  exit_pending_ = false;
  break_ = false;
  bp_skip_pc_.reset();
  tohost_value_ = 0;
  fatal_.clear();
  trap_depth_ = 0;
  instret_after_mret_ = ~std::uint64_t{0};
  storm_traps_ = 0;
  runaway_ = false;
  pmpcfg_.fill(0);
  pmpaddr_.fill(0);
  pmpChanged();
  flushCodeCache();
  requestInterruptCheck();
}

// ---------------------------------------------------------------------------------------------
// Run loop
// ---------------------------------------------------------------------------------------------

HartExit Hart::run(std::uint64_t cycle_limit) {
  user_limit_ = cycle_limit;
  break_ = false;
  for (;;) {
    irq_check_ = false;
    limit_ = user_limit_;
    if ((mip_ & mie_) != 0 && (mstatus_ & mstatus::kMie) != 0) {
      takePendingInterrupt();
      bp_skip_pc_.reset();
    }
    if (cycle_ >= user_limit_) return HartExit::kLimit;
    runLoop();
    bp_skip_pc_.reset();
    if (exit_pending_) {
      exit_pending_ = false;
      return exit_;
    }
    if (break_) {
      break_ = false;
      return HartExit::kBreak;
    }
    if (!irq_check_) return HartExit::kLimit;
  }
}

bool Hart::takePendingInterrupt() {
  const std::uint32_t pending = mip_ & mie_;
  std::uint32_t code;
  if (pending & irq::kMeip) {
    code = cause::kExternalIrq;
  } else if (pending & irq::kMsip) {
    code = cause::kSoftwareIrq;
  } else if (pending & irq::kMtip) {
    code = cause::kTimerIrq;
  } else {
    return false;
  }
  enterTrap(cause::kInterrupt | code, 0, pc_);
  return true;
}

void Hart::enterTrap(std::uint32_t cause_value, std::uint32_t tval, std::uint32_t epc) {
  const bool is_irq = (cause_value & cause::kInterrupt) != 0;
  std::uint32_t target = mtvec_ & ~3u;
  if (is_irq && (mtvec_ & 1u)) target += 4u * (cause_value & ~cause::kInterrupt);
  checkRunaway(cause_value, tval, epc & ~1u, target);
  mepc_ = epc & ~1u;
  mcause_ = cause_value;
  mtval_ = tval;
  mstatus_ =
      (mstatus_ & mstatus::kMie) ? (mstatus_ | mstatus::kMpie) : (mstatus_ & ~mstatus::kMpie);
  mstatus_ &= ~mstatus::kMie;
  cycle_ += timing_.trap_entry;
  pc_ = target;
  if (is_irq) {
    ++interrupts_;
  } else {
    ++traps_;
  }
}

void Hart::checkRunaway(std::uint32_t cause_value, std::uint32_t tval, std::uint32_t epc,
                        std::uint32_t target) {
  const bool is_irq = (cause_value & cause::kInterrupt) != 0;
  const std::string what = std::string(is_irq ? "interrupt" : "exception") + " (mcause " +
                           hex32(cause_value) + ", mepc " + hex32(epc) + ", mtval " + hex32(tval) +
                           ")";
  if (!is_irq && target == epc) {
    // The handler's first instruction raised this exception: re-entering it would repeat the
    // same state forever (interrupts are now disabled).
    stopRunaway("trap loop: " + what + " at the trap vector " + hex32(target) +
                " itself; the handler cannot execute");
    return;
  }
  if (!is_irq) {
    for (unsigned i = 0; i < trap_depth_; ++i) {
      if (active_traps_[i].cause == cause_value && active_traps_[i].epc == epc) {
        stopRunaway("trap loop: " + what + " again while its handler runs (no mret since)");
        return;
      }
    }
  }
  if (trap_depth_ == kMaxTrapNesting) {
    stopRunaway("trap loop: " + what + " nested " + std::to_string(kMaxTrapNesting) +
                " traps deep without an mret");
    return;
  }
  if (trap_depth_ == 0) {
    storm_traps_ = instret() == instret_after_mret_ ? storm_traps_ + 1 : 0;
    if (storm_traps_ >= kTrapStormLimit) {
      stopRunaway("trap storm: " + std::to_string(kTrapStormLimit) +
                  " traps in a row without an instruction retired between them; last " + what);
      return;
    }
  }
  active_traps_[trap_depth_++] = ActiveTrap{cause_value, epc};
}

void Hart::noteTrapReturn() {
  if (trap_depth_ > 0) --trap_depth_;
  instret_after_mret_ = instret();
}

void Hart::stopRunaway(std::string message) {
  fatal_ = std::move(message);
  runaway_ = true;
  exit_ = HartExit::kFatal;
  exit_pending_ = true;
  limit_ = 0;
}

Hart::Slot* Hart::cachedSlot(std::uint32_t pc) {
  CodePage* p = page_table_[pc >> kPageShift];
  return p != nullptr ? &p->slots[(pc & (kPageSize - 1)) >> 1] : nullptr;
}

void Hart::addBreakpoint(std::uint32_t addr) {
  if (!breakpoints_.insert(addr).second) return;
  Slot* s = cachedSlot(addr);
  if (s == nullptr || s->op == Op::kNotDecoded) return;  // decodeAt makes the break slot
  bp_slots_[addr] = *s;
  *s = Slot{};
  s->op = Op::kDebugBreak;
  s->len = 2;
}

void Hart::removeBreakpoint(std::uint32_t addr) {
  if (breakpoints_.erase(addr) == 0) return;
  Slot* s = cachedSlot(addr);
  const auto saved = bp_slots_.find(addr);
  if (s != nullptr && s->op == Op::kDebugBreak) {
    // The instruction's own slot where the cache holds it; else not decoded, as it would be.
    if (saved != bp_slots_.end()) {
      *s = saved->second;
    } else {
      s->op = Op::kNotDecoded;
    }
  }
  if (saved != bp_slots_.end()) bp_slots_.erase(saved);
}

void Hart::clearBreakpoints() {
  while (!breakpoints_.empty())
    removeBreakpoint(*breakpoints_.begin());
}

// ---------------------------------------------------------------------------------------------
// Interrupt lines, time, statistics
// ---------------------------------------------------------------------------------------------

void Hart::setInterruptLines(std::uint32_t level_bits) {
  level_bits &= irq::kAll;
  if (level_bits != mip_) {
    mip_ = level_bits;
    requestInterruptCheck();
  }
}

void Hart::addSleepCycles(std::uint64_t cycles) {
  cycle_ += cycles;
  sleep_cycles_ += cycles;
}

std::uint64_t Hart::instret() const {
  std::uint64_t n = 0;
  for (const auto c : counts_)
    n += c;
  return n;
}

CpuStats Hart::stats() const {
  CpuStats s;
  s.instructions = instret();
  s.cycles = cycle_;
  s.sleep_cycles = sleep_cycles_;
  s.stall_cycles = stall_cycles_;
  s.traps = traps_;
  s.interrupts = interrupts_;
  s.per_class = counts_;
  return s;
}

}  // namespace gleanmer::cpu
