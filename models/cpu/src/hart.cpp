#include "gleanmer/cpu/hart.h"

#include <algorithm>
#include <bit>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <stdexcept>

namespace gleanmer::cpu {

static_assert(std::endian::native == std::endian::little,
              "the DMI fast path copies RISC-V little-endian data with memcpy");

namespace {

std::uint16_t saturate16(std::uint64_t v) {
  return static_cast<std::uint16_t>(v > 0xFFFFu ? 0xFFFFu : v);
}

std::string hex32(std::uint32_t v) {
  char buf[16];
  std::snprintf(buf, sizeof(buf), "0x%08x", v);
  return buf;
}

}  // namespace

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
  mepc_ = epc & ~1u;
  mcause_ = cause_value;
  mtval_ = tval;
  mstatus_ =
      (mstatus_ & mstatus::kMie) ? (mstatus_ | mstatus::kMpie) : (mstatus_ & ~mstatus::kMpie);
  mstatus_ &= ~mstatus::kMie;
  std::uint32_t target = mtvec_ & ~3u;
  if (is_irq && (mtvec_ & 1u)) target += 4u * (cause_value & ~cause::kInterrupt);
  cycle_ += timing_.trap_entry;
  pc_ = target;
  if (is_irq) {
    ++interrupts_;
    return;
  }
  ++traps_;
  if (target == mepc_) {
    // The handler's first instruction raised this exception: re-entering it would repeat the
    // same state forever (interrupts are now disabled), so report it instead of spinning.
    fatal_ = "trap loop: exception (mcause " + std::to_string(cause_value) + ", mtval " +
             hex32(tval) + ") at the trap vector " + hex32(target) +
             " itself; the handler cannot execute";
    exit_ = HartExit::kFatal;
    exit_pending_ = true;
    limit_ = 0;
  }
}

#define GLEANMER_SAVE() (pc_ = pc, cycle_ = cycles)
#define GLEANMER_LOAD() (pc = pc_, cycles = cycle_)
// Takes a synchronous exception for the instruction at pc and continues at the handler.
#define GLEANMER_RAISE(cause_code, tval) \
  {                                      \
    GLEANMER_SAVE();                     \
    enterTrap((cause_code), (tval), pc); \
    GLEANMER_LOAD();                     \
    continue;                            \
  }
#define GLEANMER_RETIRE(cls)                             \
  {                                                      \
    ++counts[static_cast<std::size_t>(InstrClass::cls)]; \
    pc += s->len;                                        \
    cycles += s->cost;                                   \
    continue;                                            \
  }
#define GLEANMER_ALU(expr) \
  {                        \
    x[s->rd] = (expr);     \
    GLEANMER_RETIRE(kAlu)  \
  }
#define GLEANMER_BRANCH(cond)                                          \
  {                                                                    \
    if (cond) {                                                        \
      ++counts[static_cast<std::size_t>(InstrClass::kBranchTaken)];    \
      pc += static_cast<std::uint32_t>(s->imm);                        \
      cycles += s->cost_taken;                                         \
    } else {                                                           \
      ++counts[static_cast<std::size_t>(InstrClass::kBranchNotTaken)]; \
      pc += s->len;                                                    \
      cycles += s->cost;                                               \
    }                                                                  \
    continue;                                                          \
  }
#define GLEANMER_LOAD_OP(kBytes, type)                                                             \
  {                                                                                                \
    const std::uint32_t addr = x[s->rs1] + static_cast<std::uint32_t>(s->imm);                     \
    const std::uint32_t off = addr - rd_.base;                                                     \
    std::uint32_t v;                                                                               \
    if (off < rd_.size && (addr & ((kBytes)-1u)) == 0) [[likely]] {                                \
      type t;                                                                                      \
      std::memcpy(&t, rd_.host + off, (kBytes));                                                   \
      v = static_cast<std::uint32_t>(t);                                                           \
      last_dmi_read_.note(cycles, addr);                                                           \
      cycles += rd_.stall;                                                                         \
      stall_cycles_ += rd_.stall;                                                                  \
    } else {                                                                                       \
      std::uint32_t stall = 0;                                                                     \
      GLEANMER_SAVE();                                                                             \
      const MemStatus st = loadSlow(addr, (kBytes), v, stall);                                     \
      cycles += stall;                                                                             \
      if (st != MemStatus::kOk)                                                                    \
        GLEANMER_RAISE(st == MemStatus::kMisaligned ? cause::kLoadMisaligned : cause::kLoadAccess, \
                       addr);                                                                      \
      v = static_cast<std::uint32_t>(static_cast<type>(v));                                        \
    }                                                                                              \
    x[s->rd] = v;                                                                                  \
    GLEANMER_RETIRE(kLoad)                                                                         \
  }
#define GLEANMER_STORE_OP(kBytes, type)                                                          \
  {                                                                                              \
    const std::uint32_t addr = x[s->rs1] + static_cast<std::uint32_t>(s->imm);                   \
    const std::uint32_t off = addr - wr_.base;                                                   \
    const std::uint32_t v = x[s->rs2];                                                           \
    if (off < wr_.size && (addr & ((kBytes)-1u)) == 0 && (addr & ~3u) != tohost_word_)           \
        [[likely]] {                                                                             \
      const type t = static_cast<type>(v);                                                       \
      std::memcpy(wr_.host + off, &t, (kBytes));                                                 \
      last_dmi_write_.note(cycles, addr);                                                        \
      cycles += wr_.stall;                                                                       \
      stall_cycles_ += wr_.stall;                                                                \
      if (page_table_[addr >> kPageShift] != nullptr) [[unlikely]]                               \
        invalidateSlots(addr, (kBytes));                                                         \
    } else {                                                                                     \
      std::uint32_t stall = 0;                                                                   \
      GLEANMER_SAVE();                                                                           \
      const MemStatus st = storeSlow(addr, (kBytes), v, stall);                                  \
      cycles += stall;                                                                           \
      if (st != MemStatus::kOk)                                                                  \
        GLEANMER_RAISE(                                                                          \
            st == MemStatus::kMisaligned ? cause::kStoreMisaligned : cause::kStoreAccess, addr); \
    }                                                                                            \
    GLEANMER_RETIRE(kStore)                                                                      \
  }

HartExit Hart::runLoop() {
  std::uint32_t pc = pc_;
  std::uint64_t cycles = cycle_;
  std::uint32_t* const x = x_;
  std::uint64_t* const counts = counts_.data();
  // The code page of the last run (pages are never freed), so a short run does not start
  // with a lookup.
  CodePage* page = cur_page_;
  std::uint32_t page_base = page != nullptr ? cur_page_base_ : pc - kPageSize;

  while (cycles < limit_) {
    if (pc - page_base >= kPageSize) [[unlikely]] {
      // Addresses outside memory regions share the never-written uncached page, whose slots all
      // read kNotDecoded: they are decoded into scratch_ on every execution.
      page = codePageFor(pc);
      if (page == nullptr) page = uncached_page_.get();
      page_base = pc & ~(kPageSize - 1);
    }
    const Slot* s = &page->slots[(pc - page_base) >> 1];
  dispatch:
    switch (s->op) {
      case Op::kNotDecoded: {
        GLEANMER_SAVE();
        s = decodeAt(page == uncached_page_.get() ? &scratch_ : const_cast<Slot*>(s), pc, true);
        GLEANMER_LOAD();
        if (s == nullptr) continue;  // fetch fault: the trap was taken
        goto dispatch;
      }
      case Op::kIllegal:
        GLEANMER_RAISE(cause::kIllegal, static_cast<std::uint32_t>(s->imm));
      case Op::kLui:
        GLEANMER_ALU(static_cast<std::uint32_t>(s->imm));
      case Op::kAuipc:
        GLEANMER_ALU(pc + static_cast<std::uint32_t>(s->imm));
      case Op::kJal: {
        const std::uint32_t link = pc + s->len;
        pc += static_cast<std::uint32_t>(s->imm);
        x[s->rd] = link;
        ++counts[static_cast<std::size_t>(InstrClass::kJump)];
        cycles += s->cost;
        continue;
      }
      case Op::kJalr: {
        const std::uint32_t target = (x[s->rs1] + static_cast<std::uint32_t>(s->imm)) & ~1u;
        x[s->rd] = pc + s->len;
        pc = target;
        ++counts[static_cast<std::size_t>(InstrClass::kJump)];
        cycles += s->cost;
        continue;
      }
      case Op::kBeq:
        GLEANMER_BRANCH(x[s->rs1] == x[s->rs2]);
      case Op::kBne:
        GLEANMER_BRANCH(x[s->rs1] != x[s->rs2]);
      case Op::kBlt:
        GLEANMER_BRANCH(static_cast<std::int32_t>(x[s->rs1]) <
                        static_cast<std::int32_t>(x[s->rs2]));
      case Op::kBge:
        GLEANMER_BRANCH(static_cast<std::int32_t>(x[s->rs1]) >=
                        static_cast<std::int32_t>(x[s->rs2]));
      case Op::kBltu:
        GLEANMER_BRANCH(x[s->rs1] < x[s->rs2]);
      case Op::kBgeu:
        GLEANMER_BRANCH(x[s->rs1] >= x[s->rs2]);
      case Op::kLb:
        GLEANMER_LOAD_OP(1u, std::int8_t);
      case Op::kLh:
        GLEANMER_LOAD_OP(2u, std::int16_t);
      case Op::kLw:
        GLEANMER_LOAD_OP(4u, std::uint32_t);
      case Op::kLbu:
        GLEANMER_LOAD_OP(1u, std::uint8_t);
      case Op::kLhu:
        GLEANMER_LOAD_OP(2u, std::uint16_t);
      case Op::kSb:
        GLEANMER_STORE_OP(1u, std::uint8_t);
      case Op::kSh:
        GLEANMER_STORE_OP(2u, std::uint16_t);
      case Op::kSw:
        GLEANMER_STORE_OP(4u, std::uint32_t);
      case Op::kAddi:
        GLEANMER_ALU(x[s->rs1] + static_cast<std::uint32_t>(s->imm));
      case Op::kSlti:
        GLEANMER_ALU(static_cast<std::int32_t>(x[s->rs1]) < s->imm ? 1u : 0u);
      case Op::kSltiu:
        GLEANMER_ALU(x[s->rs1] < static_cast<std::uint32_t>(s->imm) ? 1u : 0u);
      case Op::kXori:
        GLEANMER_ALU(x[s->rs1] ^ static_cast<std::uint32_t>(s->imm));
      case Op::kOri:
        GLEANMER_ALU(x[s->rs1] | static_cast<std::uint32_t>(s->imm));
      case Op::kAndi:
        GLEANMER_ALU(x[s->rs1] & static_cast<std::uint32_t>(s->imm));
      case Op::kSlli:
        GLEANMER_ALU(x[s->rs1] << s->imm);
      case Op::kSrli:
        GLEANMER_ALU(x[s->rs1] >> s->imm);
      case Op::kSrai:
        GLEANMER_ALU(static_cast<std::uint32_t>(static_cast<std::int32_t>(x[s->rs1]) >> s->imm));
      case Op::kAdd:
        GLEANMER_ALU(x[s->rs1] + x[s->rs2]);
      case Op::kSub:
        GLEANMER_ALU(x[s->rs1] - x[s->rs2]);
      case Op::kSll:
        GLEANMER_ALU(x[s->rs1] << (x[s->rs2] & 31u));
      case Op::kSlt:
        GLEANMER_ALU(
            static_cast<std::int32_t>(x[s->rs1]) < static_cast<std::int32_t>(x[s->rs2]) ? 1u : 0u);
      case Op::kSltu:
        GLEANMER_ALU(x[s->rs1] < x[s->rs2] ? 1u : 0u);
      case Op::kXor:
        GLEANMER_ALU(x[s->rs1] ^ x[s->rs2]);
      case Op::kSrl:
        GLEANMER_ALU(x[s->rs1] >> (x[s->rs2] & 31u));
      case Op::kSra:
        GLEANMER_ALU(
            static_cast<std::uint32_t>(static_cast<std::int32_t>(x[s->rs1]) >> (x[s->rs2] & 31u)));
      case Op::kOr:
        GLEANMER_ALU(x[s->rs1] | x[s->rs2]);
      case Op::kAnd:
        GLEANMER_ALU(x[s->rs1] & x[s->rs2]);
      case Op::kMul:
        x[s->rd] = x[s->rs1] * x[s->rs2];
        GLEANMER_RETIRE(kMul);
      case Op::kMulh: {
        const std::int64_t p = static_cast<std::int64_t>(static_cast<std::int32_t>(x[s->rs1])) *
                               static_cast<std::int64_t>(static_cast<std::int32_t>(x[s->rs2]));
        x[s->rd] = static_cast<std::uint32_t>(static_cast<std::uint64_t>(p) >> 32);
        GLEANMER_RETIRE(kMul);
      }
      case Op::kMulhsu: {
        const std::int64_t p = static_cast<std::int64_t>(static_cast<std::int32_t>(x[s->rs1])) *
                               static_cast<std::int64_t>(x[s->rs2]);
        x[s->rd] = static_cast<std::uint32_t>(static_cast<std::uint64_t>(p) >> 32);
        GLEANMER_RETIRE(kMul);
      }
      case Op::kMulhu: {
        const std::uint64_t p = static_cast<std::uint64_t>(x[s->rs1]) * x[s->rs2];
        x[s->rd] = static_cast<std::uint32_t>(p >> 32);
        GLEANMER_RETIRE(kMul);
      }
      case Op::kDiv: {
        const auto a = static_cast<std::int32_t>(x[s->rs1]);
        const auto b = static_cast<std::int32_t>(x[s->rs2]);
        std::uint32_t q;
        if (b == 0) {
          q = 0xFFFFFFFFu;
        } else if (a == std::numeric_limits<std::int32_t>::min() && b == -1) {
          q = static_cast<std::uint32_t>(a);
        } else {
          q = static_cast<std::uint32_t>(a / b);
        }
        x[s->rd] = q;
        GLEANMER_RETIRE(kDiv);
      }
      case Op::kDivu: {
        const std::uint32_t b = x[s->rs2];
        x[s->rd] = b == 0 ? 0xFFFFFFFFu : x[s->rs1] / b;
        GLEANMER_RETIRE(kDiv);
      }
      case Op::kRem: {
        const auto a = static_cast<std::int32_t>(x[s->rs1]);
        const auto b = static_cast<std::int32_t>(x[s->rs2]);
        std::uint32_t r;
        if (b == 0) {
          r = static_cast<std::uint32_t>(a);
        } else if (a == std::numeric_limits<std::int32_t>::min() && b == -1) {
          r = 0;
        } else {
          r = static_cast<std::uint32_t>(a % b);
        }
        x[s->rd] = r;
        GLEANMER_RETIRE(kDiv);
      }
      case Op::kRemu: {
        const std::uint32_t b = x[s->rs2];
        x[s->rd] = b == 0 ? x[s->rs1] : x[s->rs1] % b;
        GLEANMER_RETIRE(kDiv);
      }
      case Op::kFence:
        GLEANMER_RETIRE(kSystem);
      case Op::kFenceI:
        GLEANMER_SAVE();
        flushCodeCache();
        GLEANMER_RETIRE(kSystem);
      case Op::kEcall:
        GLEANMER_RAISE(cause::kEcallM, 0);
      case Op::kEbreak:
        if (ebreak_to_debugger_) {
          exit_ = HartExit::kEbreak;
          exit_pending_ = true;
          goto out;
        }
        GLEANMER_RAISE(cause::kBreakpoint, pc);
      case Op::kMret: {
        pc = mepc_;
        mstatus_ =
            (mstatus_ & mstatus::kMpie) ? (mstatus_ | mstatus::kMie) : (mstatus_ & ~mstatus::kMie);
        mstatus_ |= mstatus::kMpie;
        ++counts[static_cast<std::size_t>(InstrClass::kSystem)];
        cycles += s->cost;
        requestInterruptCheck();
        continue;
      }
      case Op::kWfi:
        if ((mip_ & mie_) == 0) {
          exit_ = HartExit::kWfi;
          exit_pending_ = true;
          limit_ = 0;
        }
        GLEANMER_RETIRE(kSystem);
      case Op::kCsrrw:
      case Op::kCsrrs:
      case Op::kCsrrc:
      case Op::kCsrrwi:
      case Op::kCsrrsi:
      case Op::kCsrrci: {
        GLEANMER_SAVE();
        if (!execCsr(*s, cycles + s->cost)) {
          const std::uint32_t f3 =
              static_cast<std::uint32_t>(s->op) - static_cast<std::uint32_t>(Op::kCsrrw) + 1u;
          const std::uint32_t raw =
              (static_cast<std::uint32_t>(s->imm) << 20) |
              (static_cast<std::uint32_t>(s->rs1) << 15) | ((f3 < 4 ? f3 : f3 + 1) << 12) |
              (static_cast<std::uint32_t>(s->rd == kSink ? 0 : s->rd) << 7) | 0x73u;
          GLEANMER_RAISE(cause::kIllegal, raw);
        }
        GLEANMER_RETIRE(kCsr);
      }
      case Op::kDebugBreak:
        if (bp_skip_pc_ && *bp_skip_pc_ == pc) {
          bp_skip_pc_.reset();
          GLEANMER_SAVE();
          s = decodeAt(&scratch_, pc, false);
          GLEANMER_LOAD();
          if (s == nullptr) continue;
          goto dispatch;
        }
        exit_ = HartExit::kBreakpoint;
        exit_pending_ = true;
        goto out;
      case Op::kCount:
        break;
    }
    // Unreachable: every Op is handled above.
    std::abort();
  }
out:
  GLEANMER_SAVE();
  cur_page_ = page;
  cur_page_base_ = page_base;
  return exit_pending_ ? exit_ : HartExit::kLimit;
}

#undef GLEANMER_SAVE
#undef GLEANMER_LOAD
#undef GLEANMER_RAISE
#undef GLEANMER_RETIRE
#undef GLEANMER_ALU
#undef GLEANMER_BRANCH
#undef GLEANMER_LOAD_OP
#undef GLEANMER_STORE_OP

// ---------------------------------------------------------------------------------------------
// Decoding and the decode cache
// ---------------------------------------------------------------------------------------------

bool Hart::inMemoryRegion(std::uint32_t addr) const {
  for (const auto& [base, size] : memory_regions_) {
    if (addr >= base && addr - base < size) return true;
  }
  return false;
}

Hart::CodePage* Hart::codePageFor(std::uint32_t pc) {
  const std::uint32_t index = pc >> kPageShift;
  if (CodePage* p = page_table_[index]) return p;
  if (!inMemoryRegion(pc)) return nullptr;
  pages_.push_back(std::make_unique<CodePage>());
  page_table_[index] = pages_.back().get();
  return page_table_[index];
}

bool Hart::fetchWord(std::uint32_t addr, std::uint64_t issue, std::uint32_t& word,
                     std::uint32_t& latency, std::uint32_t& wait) {
  bool ok = true;
  wait = 0;
  if (pmp_active_ && !pmpAllows(addr, 4, AccessType::kFetch)) {
    word = 0;
    latency = 0;
    return false;
  }
  if (const DmiRegion* r = findDmi(addr, 4, false)) {
    std::memcpy(&word, r->host + (addr - r->base), 4);
    latency = r->read_latency_cycles;
    last_dmi_read_.note(issue, addr);
  } else {
    word = 0;
    const BusResult b = bus_.read(addr, 4, word, AccessType::kFetch, issue);
    latency = b.latency_cycles;
    wait = std::min(b.wait_cycles, b.latency_cycles);
    ok = b.ok;
  }
  return ok;
}

const Hart::Slot* Hart::decodeAt(Slot* slot, std::uint32_t pc, bool honour_breakpoints) {
  if (honour_breakpoints && breakpoints_.count(pc) != 0) {
    *slot = Slot{};
    slot->op = Op::kDebugBreak;
    slot->len = 2;
    return slot;
  }
  if (slot != &scratch_ && !inMemoryRegion(pc)) slot = &scratch_;
  std::uint32_t word = 0;
  std::uint32_t latency = 0;
  std::uint32_t wait = 0;  // of the latency, cycles waited for other masters (not steady state)
  // A decode miss fetches the instruction's aligned word(s), one access after the other, and
  // the instruction executes once they arrived: the miss costs the whole fetch latency, on top
  // of the steady-state fetch stall in the slot's cost. The CPU thus never overlaps its own bus
  // accesses, and DMI and b_transport see the same sequence of accesses at the same cycles.
  if (!fetchWord(pc & ~3u, cycle_, word, latency, wait)) {
    enterTrap(cause::kFetchAccess, pc, pc);
    return nullptr;
  }
  std::uint32_t raw = (pc & 2u) ? (word >> 16) : word;
  if (instructionLength(static_cast<std::uint16_t>(raw)) == 4 && (pc & 2u)) {
    // The instruction straddles two words: fetch the next one too.
    std::uint32_t next = 0;
    std::uint32_t latency_next = 0;
    std::uint32_t wait_next = 0;
    if (!fetchWord(pc + 2, cycle_ + latency, next, latency_next, wait_next)) {
      enterTrap(cause::kFetchAccess, pc + 2, pc);
      return nullptr;
    }
    raw = (raw & 0xFFFFu) | (next << 16);
    latency += latency_next;
    wait += wait_next;
    // A cached instruction crossing into the next page needs that page to exist, so that stores
    // there invalidate it (invalidateSlots looks at the page of the stored address).
    if (slot != &scratch_ && ((pc + 2) & (kPageSize - 1)) == 0 && codePageFor(pc + 2) == nullptr) {
      slot = &scratch_;
    }
  }
  // The steady-state fetch stall comes from the uncontended latency: a miss that waited for
  // another master pays the wait once (decision 0655), as with DMI, which never waits.
  fillSlot(*slot, decode(raw), latency - wait);
  cycle_ += latency;
  return slot;
}

void Hart::fillSlot(Slot& slot, const DecodedInsn& d, std::uint32_t fetch_latency) const {
  const std::uint32_t fetch_stall =
      fetch_latency > timing_.fetch_hidden_cycles ? fetch_latency - timing_.fetch_hidden_cycles : 0;
  std::uint32_t base = 0;
  switch (opClass(d.op)) {
    case InstrClass::kAlu:
      base = timing_.alu;
      break;
    case InstrClass::kBranchTaken:
    case InstrClass::kBranchNotTaken:
      base = timing_.branch_not_taken;
      break;
    case InstrClass::kJump:
      base = timing_.jump;
      break;
    case InstrClass::kLoad:
      base = timing_.load;
      break;
    case InstrClass::kStore:
      base = timing_.store;
      break;
    case InstrClass::kMul:
      base = timing_.mul;
      break;
    case InstrClass::kDiv:
      base = timing_.div;
      break;
    case InstrClass::kCsr:
      base = timing_.csr;
      break;
    case InstrClass::kSystem:
    case InstrClass::kCount:
      base = timing_.system;
      break;
  }
  slot.op = d.op;
  slot.rd = d.rd == 0 ? static_cast<std::uint8_t>(kSink) : d.rd;
  slot.rs1 = d.rs1;
  slot.rs2 = d.rs2;
  slot.imm = d.op == Op::kIllegal ? static_cast<std::int32_t>(d.raw) : d.imm;
  slot.len = d.len;
  slot.cost = saturate16(std::uint64_t{base} + fetch_stall);
  slot.cost_taken = saturate16(std::uint64_t{timing_.branch_taken} + fetch_stall);
}

void Hart::invalidateSlots(std::uint32_t addr, unsigned size) {
  // Halfwords from the one before addr (a 32-bit instruction starting there overlaps addr) up to
  // the last stored byte.
  const std::uint32_t start = (addr & ~1u) - 2u;
  const unsigned count = (size + (addr & 1u) + 1u) / 2u + 1u;
  for (unsigned i = 0; i < count; ++i) {
    const std::uint32_t a = start + 2u * i;
    if (CodePage* p = page_table_[a >> kPageShift]) {
      p->slots[(a & (kPageSize - 1)) >> 1].op = Op::kNotDecoded;
    }
  }
}

void Hart::invalidateCode(std::uint32_t addr, std::uint64_t len) {
  if (len == 0) return;
  std::uint64_t done = 0;
  while (done < len) {
    const std::uint64_t chunk = len - done < 0x10000u ? len - done : 0x10000u;
    const auto a = static_cast<std::uint32_t>(addr + done);
    // Whole pages are cleared directly; partial ranges slot by slot.
    for (std::uint64_t off = 0; off < chunk; off += 2) {
      invalidateSlots(static_cast<std::uint32_t>(a + off), 2);
    }
    done += chunk;
  }
}

void Hart::flushCodeCache() {
  for (auto& p : pages_) {
    for (auto& slot : p->slots)
      slot.op = Op::kNotDecoded;
  }
}

void Hart::addMemoryRegion(std::uint32_t base, std::uint64_t size) {
  memory_regions_.emplace_back(base, size);
  cur_page_ = nullptr;  // the uncached page may now be cacheable
}

// ---------------------------------------------------------------------------------------------
// Memory slow paths and DMI
// ---------------------------------------------------------------------------------------------

const DmiRegion* Hart::findDmi(std::uint32_t addr, unsigned size, bool write) const {
  for (auto it = dmi_.rbegin(); it != dmi_.rend(); ++it) {
    const DmiRegion& r = *it;
    if (addr >= r.base && std::uint64_t{addr} + size <= std::uint64_t{r.base} + r.size &&
        (write ? r.writable : r.readable)) {
      return &r;
    }
  }
  return nullptr;
}

void Hart::refreshFastWindow(FastWindow& w, const DmiRegion& r, bool write) {
  const std::uint64_t base = (std::uint64_t{r.base} + 3u) & ~std::uint64_t{3};
  const std::uint64_t end = std::uint64_t{r.base} + r.size;
  if (end <= base + 4) {
    w = FastWindow{};
    return;
  }
  std::uint64_t size = (end - base) & ~std::uint64_t{3};
  if (size > 0xFFFFFFFCu) size = 0xFFFFFFFCu;
  w.base = static_cast<std::uint32_t>(base);
  w.size = static_cast<std::uint32_t>(size);
  w.host = r.host + (base - r.base);
  w.stall = write ? r.write_latency_cycles : r.read_latency_cycles;
}

Hart::MemStatus Hart::loadSlow(std::uint32_t addr, unsigned size, std::uint32_t& value,
                               std::uint32_t& stall) {
  if ((addr & (size - 1u)) != 0) {
    if (misaligned_ == MisalignedMode::kTrap) return MemStatus::kMisaligned;
    return loadSplit(addr, size, value, stall);
  }
  if (pmp_active_ && !pmpAllows(addr, size, AccessType::kLoad)) {
    value = 0;
    stall = 0;
    return MemStatus::kFault;
  }
  const std::uint64_t issue = cycle_;
  if (const DmiRegion* r = findDmi(addr, size, false)) {
    if (!pmp_active_) refreshFastWindow(rd_, *r, false);
    value = 0;
    std::memcpy(&value, r->host + (addr - r->base), size);
    stall = r->read_latency_cycles;
    last_dmi_read_.note(issue, addr);
  } else {
    value = 0;
    const BusResult b = bus_.read(addr, size, value, AccessType::kLoad, issue);
    stall = b.latency_cycles;
    if (!b.ok) {
      stall_cycles_ += stall;
      return MemStatus::kFault;
    }
  }
  stall_cycles_ += stall;
  return MemStatus::kOk;
}

Hart::MemStatus Hart::storeSlow(std::uint32_t addr, unsigned size, std::uint32_t value,
                                std::uint32_t& stall) {
  if ((addr & (size - 1u)) != 0) {
    if (misaligned_ == MisalignedMode::kTrap) return MemStatus::kMisaligned;
    return storeSplit(addr, size, value, stall);
  }
  if (pmp_active_ && !pmpAllows(addr, size, AccessType::kStore)) {
    stall = 0;
    return MemStatus::kFault;
  }
  const std::uint64_t issue = cycle_;
  if (const DmiRegion* r = findDmi(addr, size, true)) {
    if (!pmp_active_) refreshFastWindow(wr_, *r, true);
    std::memcpy(r->host + (addr - r->base), &value, size);
    stall = r->write_latency_cycles;
    last_dmi_write_.note(issue, addr);
  } else {
    const BusResult b = bus_.write(addr, size, value, issue);
    stall = b.latency_cycles;
    if (!b.ok) {
      stall_cycles_ += stall;
      return MemStatus::kFault;
    }
  }
  stall_cycles_ += stall;
  if (page_table_[addr >> kPageShift] != nullptr) invalidateSlots(addr, size);
  if ((addr & ~3u) == tohost_word_ && size == 4) {
    if (value & 1u) {
      tohost_value_ = value;
      exit_ = HartExit::kTohost;
      exit_pending_ = true;
      limit_ = 0;
    } else if (value != 0) {
      fatal_ = "tohost: write of " + hex32(value) +
               " (an HTIF system call) is not supported; only (code << 1) | 1 ends the run";
      exit_ = HartExit::kFatal;
      exit_pending_ = true;
      limit_ = 0;
    }
  }
  return MemStatus::kOk;
}

// Split misaligned accesses: one piece per aligned word the access touches, issued one after the
// other (the second when the first has completed plus the load/store issue cycles again). Both
// pieces are always performed, as Ibex does; a piece that faults makes the whole access fault.

Hart::MemStatus Hart::loadSplit(std::uint32_t addr, unsigned size, std::uint32_t& value,
                                std::uint32_t& stall) {
  value = 0;
  stall = 0;
  bool ok = true;
  std::uint32_t latency_sum = 0;
  for (unsigned done = 0; done < size;) {
    const std::uint32_t a = addr + done;
    const unsigned n = std::min(size - done, 4u - (a & 3u));
    if (done != 0) stall += timing_.load;
    std::uint32_t piece = 0;
    std::uint32_t latency = 0;
    if (!loadPiece(a, n, piece, cycle_ + stall, latency)) ok = false;
    stall += latency;
    latency_sum += latency;
    value |= piece << (8u * done);
    done += n;
  }
  stall_cycles_ += latency_sum;
  if (!ok) value = 0;
  return ok ? MemStatus::kOk : MemStatus::kFault;
}

Hart::MemStatus Hart::storeSplit(std::uint32_t addr, unsigned size, std::uint32_t value,
                                 std::uint32_t& stall) {
  stall = 0;
  bool ok = true;
  std::uint32_t latency_sum = 0;
  for (unsigned done = 0; done < size;) {
    const std::uint32_t a = addr + done;
    const unsigned n = std::min(size - done, 4u - (a & 3u));
    if (done != 0) stall += timing_.store;
    std::uint32_t latency = 0;
    if (!storePiece(a, n, value >> (8u * done), cycle_ + stall, latency)) ok = false;
    stall += latency;
    latency_sum += latency;
    done += n;
  }
  stall_cycles_ += latency_sum;
  return ok ? MemStatus::kOk : MemStatus::kFault;
}

bool Hart::loadPiece(std::uint32_t addr, unsigned n, std::uint32_t& value, std::uint64_t issue,
                     std::uint32_t& latency) {
  value = 0;
  latency = 0;
  if (pmp_active_ && !pmpAllows(addr, n, AccessType::kLoad)) return false;
  if (const DmiRegion* r = findDmi(addr, n, false)) {
    std::memcpy(&value, r->host + (addr - r->base), n);
    latency = r->read_latency_cycles;
    last_dmi_read_.note(issue, addr);
    return true;
  }
  const unsigned lane = addr & 3u;
  BusResult b;
  if (n != 3 && (addr & (n - 1u)) == 0) {
    b = bus_.read(addr, n, value, AccessType::kLoad, issue);
  } else {
    std::uint32_t word = 0;
    b = bus_.readLanes(addr & ~3u, ((1u << n) - 1u) << lane, word, issue);
    value = (word >> (8u * lane)) & ((1u << (8u * n)) - 1u);
  }
  latency = b.latency_cycles;
  if (!b.ok) value = 0;
  return b.ok;
}

bool Hart::storePiece(std::uint32_t addr, unsigned n, std::uint32_t value, std::uint64_t issue,
                      std::uint32_t& latency) {
  latency = 0;
  if (pmp_active_ && !pmpAllows(addr, n, AccessType::kStore)) return false;
  if (const DmiRegion* r = findDmi(addr, n, true)) {
    std::memcpy(r->host + (addr - r->base), &value, n);
    latency = r->write_latency_cycles;
    last_dmi_write_.note(issue, addr);
  } else {
    const unsigned lane = addr & 3u;
    const std::uint32_t bytes = value & ((1u << (8u * n)) - 1u);
    const BusResult b =
        (n != 3 && (addr & (n - 1u)) == 0)
            ? bus_.write(addr, n, bytes, issue)
            : bus_.writeLanes(addr & ~3u, ((1u << n) - 1u) << lane, bytes << (8u * lane), issue);
    latency = b.latency_cycles;
    if (!b.ok) return false;
  }
  if (page_table_[addr >> kPageShift] != nullptr) invalidateSlots(addr, n);
  return true;
}

// ---------------------------------------------------------------------------------------------
// PMP (machine mode only: only locked entries restrict accesses)
// ---------------------------------------------------------------------------------------------

void Hart::configurePmp(std::uint32_t entries, std::uint32_t granularity) {
  if (entries > pmp::kMaxEntries || granularity > 29) {
    throw std::invalid_argument("PMP: " + std::to_string(entries) + " entries, granularity " +
                                std::to_string(granularity) +
                                ": must be 0..16 entries and G 0..29");
  }
  pmp_entries_ = entries;
  pmp_granularity_ = granularity;
  pmpcfg_.fill(0);
  pmpaddr_.fill(0);
  pmpChanged();
}

std::uint32_t Hart::pmpaddrRead(unsigned i) const {
  std::uint32_t v = pmpaddr_[i];
  const std::uint32_t g = pmp_granularity_;
  const std::uint8_t a = pmpcfg_[i] & pmp::kA;
  // Priv. spec 3.7.1.1: with G >= 2, NAPOT reads bits G-2..0 as ones; with G >= 1, OFF and TOR
  // read bits G-1..0 as zeros. The stored bits are kept either way.
  if (g >= 2 && a == pmp::kNapot) v |= (1u << (g - 1)) - 1u;
  if (g >= 1 && (a == pmp::kOff || a == pmp::kTor)) v &= ~((1u << g) - 1u);
  return v;
}

void Hart::pmpcfgWrite(unsigned reg, std::uint32_t value) {
  for (unsigned j = 0; j < 4; ++j) {
    const unsigned i = reg * 4 + j;
    if (i >= pmp_entries_ || (pmpcfg_[i] & pmp::kL) != 0) continue;  // locked: ignored
    auto b = static_cast<std::uint8_t>((value >> (8 * j)) &
                                       (pmp::kR | pmp::kW | pmp::kX | pmp::kA | pmp::kL));
    if ((b & pmp::kW) != 0 && (b & pmp::kR) == 0) b &= static_cast<std::uint8_t>(~pmp::kW);
    if (pmp_granularity_ >= 1 && (b & pmp::kA) == pmp::kNa4) b |= pmp::kNapot;
    pmpcfg_[i] = b;
  }
}

void Hart::pmpaddrWrite(unsigned i, std::uint32_t value) {
  if (i >= pmp_entries_ || (pmpcfg_[i] & pmp::kL) != 0) return;
  if (i + 1 < pmp_entries_ && (pmpcfg_[i + 1] & pmp::kL) != 0 &&
      (pmpcfg_[i + 1] & pmp::kA) == pmp::kTor) {
    return;  // the top of a locked TOR entry's range
  }
  pmpaddr_[i] = value;
}

void Hart::pmpChanged() {
  bool active = false;
  for (unsigned i = 0; i < pmp_entries_; ++i) {
    if ((pmpcfg_[i] & pmp::kL) != 0 && (pmpcfg_[i] & pmp::kA) != pmp::kOff) active = true;
  }
  if (active || pmp_active_) {
    // Cached decodes passed the fetch check of the old configuration; the DMI fast windows
    // skip the check altogether.
    flushCodeCache();
    rd_ = FastWindow{};
    wr_ = FastWindow{};
  }
  pmp_active_ = active;
}

bool Hart::pmpAllows(std::uint32_t addr, unsigned len, AccessType type) const {
  // Only locked entries can deny an M-mode access. (A partial match fails whatever the entry,
  // but the hart's accesses lie inside one aligned word and regions are multiples of 4 bytes.)
  if (!pmp_active_) return true;
  const std::uint64_t lo_a = addr;
  const std::uint64_t hi_a = lo_a + len;
  const std::uint64_t tor_mask = ~((std::uint64_t{1} << pmp_granularity_) - 1u);
  std::uint64_t prev_top = 0;
  for (unsigned i = 0; i < pmp_entries_; ++i) {
    const std::uint8_t cfg = pmpcfg_[i];
    const std::uint64_t raw = pmpaddr_[i];
    const std::uint64_t bottom = prev_top;
    prev_top = (raw & tor_mask) << 2;
    std::uint64_t lo = 0;
    std::uint64_t hi = 0;
    switch (cfg & pmp::kA) {
      case pmp::kOff:
        continue;
      case pmp::kTor:
        lo = bottom;
        hi = prev_top;
        break;
      case pmp::kNa4:
        lo = raw << 2;
        hi = lo + 4;
        break;
      default: {  // NAPOT: trailing ones give the size
        const std::uint64_t v = pmpaddrRead(i);
        const std::uint64_t ones = v ^ (v + 1);
        lo = (v & ~ones) << 2;
        hi = lo + ((ones + 1) << 2);
        break;
      }
    }
    if (hi_a <= lo || lo_a >= hi) continue;    // no byte matches (or an empty TOR range)
    if (lo_a < lo || hi_a > hi) return false;  // matches some bytes only
    if ((cfg & pmp::kL) == 0) return true;     // M-mode ignores unlocked entries
    const std::uint8_t need = type == AccessType::kFetch  ? pmp::kX
                              : type == AccessType::kLoad ? pmp::kR
                                                          : pmp::kW;
    return (cfg & need) != 0;
  }
  return true;
}

void Hart::addDmiRegion(const DmiRegion& region) {
  if (region.host == nullptr || region.size == 0) return;
  dmi_.push_back(region);  // searched newest first: a fresh grant shadows an older one
  rd_ = FastWindow{};
  wr_ = FastWindow{};
}

void Hart::invalidateDmi(std::uint64_t start, std::uint64_t end) {
  std::erase_if(dmi_, [&](const DmiRegion& r) {
    const std::uint64_t lo = r.base;
    const std::uint64_t hi = std::uint64_t{r.base} + r.size - 1;
    return lo <= end && start <= hi;
  });
  rd_ = FastWindow{};
  wr_ = FastWindow{};
}

bool Hart::takeLastDmiAccess(bool write, std::uint64_t& cycle, std::uint32_t& addr) {
  LastDmiAccess& last = write ? last_dmi_write_ : last_dmi_read_;
  if (last.cycle == LastDmiAccess::kNone) return false;
  cycle = last.cycle;
  addr = last.addr;
  last.cycle = LastDmiAccess::kNone;
  return true;
}

void Hart::clearDmi() {
  dmi_.clear();
  rd_ = FastWindow{};
  wr_ = FastWindow{};
}

void Hart::setTohostAddress(std::optional<std::uint32_t> addr) {
  tohost_word_ = addr ? (*addr & ~3u) : 0xFFFFFFFFu;
}

void Hart::addBreakpoint(std::uint32_t addr) {
  breakpoints_.insert(addr);
  invalidateCode(addr, 1);
}

void Hart::removeBreakpoint(std::uint32_t addr) {
  breakpoints_.erase(addr);
  invalidateCode(addr, 1);
}

void Hart::clearBreakpoints() {
  for (const std::uint32_t a : breakpoints_)
    invalidateCode(a, 1);
  breakpoints_.clear();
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

// ---------------------------------------------------------------------------------------------
// CSRs
// ---------------------------------------------------------------------------------------------

std::uint64_t Hart::mcycleValue() const {
  return (mcountinhibit_ & 1u) ? mcycle_base_ : mcycle_base_ + (cycle_ - mcycle_ref_);
}

std::uint64_t Hart::minstretValue() const {
  return (mcountinhibit_ & 4u) ? minstret_base_ : minstret_base_ + (instret() - minstret_ref_);
}

std::optional<std::uint32_t> Hart::csrValue(std::uint16_t n) const {
  switch (n) {
    case csr::kMstatus:
      return mstatus_ | mstatus::kMpp;
    case csr::kMisa:
      return kMisaValue;
    case csr::kMie:
      return mie_;
    case csr::kMtvec:
      return mtvec_;
    case csr::kMstatush:
      return 0u;
    case csr::kMcountinhibit:
      return mcountinhibit_;
    case csr::kMscratch:
      return mscratch_;
    case csr::kMepc:
      return mepc_;
    case csr::kMcause:
      return mcause_;
    case csr::kMtval:
      return mtval_;
    case csr::kMip:
      return mip_;
    case csr::kMcycle:
    case csr::kCycle:
      return static_cast<std::uint32_t>(mcycleValue());
    case csr::kMcycleh:
    case csr::kCycleh:
      return static_cast<std::uint32_t>(mcycleValue() >> 32);
    case csr::kMinstret:
    case csr::kInstret:
      return static_cast<std::uint32_t>(minstretValue());
    case csr::kMinstreth:
    case csr::kInstreth:
      return static_cast<std::uint32_t>(minstretValue() >> 32);
    case csr::kMvendorid:
    case csr::kMarchid:
    case csr::kMimpid:
    case 0xF15:  // mconfigptr
      return 0u;
    case csr::kMhartid:
      return hart_id_;
    case 0x7A0:  // tselect: no triggers (reads 0, tdata1 type 0)
    case 0x7A1:
    case 0x7A2:
    case 0x7A3:
      return 0u;
    default:
      break;
  }
  if (n >= csr::kPmpcfg0 && n < csr::kPmpcfg0 + 4) {
    const unsigned base = (n - csr::kPmpcfg0) * 4u;
    return static_cast<std::uint32_t>(pmpcfg_[base]) |
           (static_cast<std::uint32_t>(pmpcfg_[base + 1]) << 8) |
           (static_cast<std::uint32_t>(pmpcfg_[base + 2]) << 16) |
           (static_cast<std::uint32_t>(pmpcfg_[base + 3]) << 24);
  }
  if (n >= csr::kPmpaddr0 && n < csr::kPmpaddr0 + pmp::kMaxEntries) {
    const unsigned i = n - csr::kPmpaddr0;
    return i < pmp_entries_ ? pmpaddrRead(i) : 0u;
  }
  if ((n >= 0x323 && n <= 0x33F) ||                                // mhpmevent3..31
      (n >= 0xB03 && n <= 0xB1F) || (n >= 0xB83 && n <= 0xB9F) ||  // mhpmcounter3..31(h)
      (n >= 0xC03 && n <= 0xC1F) || (n >= 0xC83 && n <= 0xC9F) ||  // hpmcounter3..31(h)
      (n >= 0x3A0 && n <= 0x3AF) || (n >= 0x3B0 && n <= 0x3EF)) {  // pmpcfg4..15, pmpaddr16..63
    return 0u;
  }
  return std::nullopt;
}

void Hart::csrWrite(std::uint16_t n, std::uint32_t v, std::uint64_t next_cycle,
                    std::uint64_t next_instret) {
  switch (n) {
    case csr::kMstatus:
      mstatus_ = v & (mstatus::kMie | mstatus::kMpie);
      requestInterruptCheck();
      break;
    case csr::kMie:
      mie_ = v & irq::kAll;
      requestInterruptCheck();
      break;
    case csr::kMtvec:
      mtvec_ = (v & ~3u) | ((v & 3u) == 1u ? 1u : 0u);
      break;
    case csr::kMcountinhibit: {
      const std::uint32_t nv = v & 5u;
      if ((nv ^ mcountinhibit_) & 1u) {
        const std::uint64_t cur =
            (mcountinhibit_ & 1u) ? mcycle_base_ : mcycle_base_ + (next_cycle - mcycle_ref_);
        mcycle_base_ = cur;
        mcycle_ref_ = next_cycle;
      }
      if ((nv ^ mcountinhibit_) & 4u) {
        const std::uint64_t cur = (mcountinhibit_ & 4u)
                                      ? minstret_base_
                                      : minstret_base_ + (next_instret - minstret_ref_);
        minstret_base_ = cur;
        minstret_ref_ = next_instret;
      }
      mcountinhibit_ = nv;
      break;
    }
    case csr::kMscratch:
      mscratch_ = v;
      break;
    case csr::kMepc:
      mepc_ = v & ~1u;
      break;
    case csr::kMcause:
      mcause_ = v;
      break;
    case csr::kMtval:
      mtval_ = v;
      break;
    case csr::kMcycle:
    case csr::kMcycleh: {
      // The written value is what the next instruction reads (priv. spec: the write replaces the
      // increment).
      const std::uint64_t cur = mcycleValue();
      mcycle_base_ = n == csr::kMcycle ? ((cur & 0xFFFFFFFF00000000ull) | v)
                                       : ((std::uint64_t{v} << 32) | (cur & 0xFFFFFFFFu));
      mcycle_ref_ = next_cycle;
      break;
    }
    case csr::kMinstret:
    case csr::kMinstreth: {
      const std::uint64_t cur = minstretValue();
      minstret_base_ = n == csr::kMinstret ? ((cur & 0xFFFFFFFF00000000ull) | v)
                                           : ((std::uint64_t{v} << 32) | (cur & 0xFFFFFFFFu));
      minstret_ref_ = next_instret;
      break;
    }
    default:  // misa, mip, mstatush, counters without hardware, triggers: WARL, read-only
      if (n >= csr::kPmpcfg0 && n < csr::kPmpcfg0 + 4) {
        pmpcfgWrite(n - csr::kPmpcfg0, v);
        pmpChanged();
      } else if (n >= csr::kPmpaddr0 && n < csr::kPmpaddr0 + pmp::kMaxEntries) {
        pmpaddrWrite(n - csr::kPmpaddr0, v);
        pmpChanged();
      }
      break;
  }
}

bool Hart::execCsr(const Slot& s, std::uint64_t next_cycle) {
  const auto number = static_cast<std::uint16_t>(s.imm);
  const bool immediate = s.op == Op::kCsrrwi || s.op == Op::kCsrrsi || s.op == Op::kCsrrci;
  const bool is_write_op = s.op == Op::kCsrrw || s.op == Op::kCsrrwi;
  const bool writes = is_write_op || s.rs1 != 0;
  const std::optional<std::uint32_t> old = csrValue(number);
  if (!old) return false;
  if (writes && csrReadOnly(number)) return false;
  const std::uint32_t operand = immediate ? s.rs1 : x_[s.rs1];
  if (writes) {
    std::uint32_t nv;
    switch (s.op) {
      case Op::kCsrrw:
      case Op::kCsrrwi:
        nv = operand;
        break;
      case Op::kCsrrs:
      case Op::kCsrrsi:
        nv = *old | operand;
        break;
      default:
        nv = *old & ~operand;
        break;
    }
    csrWrite(number, nv, next_cycle, instret() + 1);
  }
  x_[s.rd] = *old;
  return true;
}

std::optional<std::uint32_t> Hart::readCsr(std::uint16_t number) const {
  return csrValue(number);
}

bool Hart::writeCsr(std::uint16_t number, std::uint32_t value) {
  if (!csrValue(number) || csrReadOnly(number)) return false;
  csrWrite(number, value, cycle_, instret());
  return true;
}

}  // namespace gleanmer::cpu
