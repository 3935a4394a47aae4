// Hart: the interpreter. runLoop() executes decoded slots until the cycle limit or an exit; the
// common cases (ALU, branches, DMI loads and stores) stay in this function, everything else
// (traps, CSRs, decoding, bus accesses) is a call.
#include <cstdlib>
#include <cstring>
#include <limits>

#include "hart_private.h"

namespace gleanmer::cpu {

// The interpreter's state lives in locals (pc, cycles); these macros write it back before a call
// that may read or change it and reload it afterwards.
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
      ++rd_.accesses[(kBytes)];                                                                    \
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
      ++wr_.accesses[(kBytes)];                                                                  \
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
        noteTrapReturn();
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
          // The instruction's own slot: kept from the cache, else fetched now as its first
          // execution would be without the breakpoint (and kept for the next time).
          if (const auto it = bp_slots_.find(pc); it != bp_slots_.end()) {
            s = &it->second;
            goto dispatch;
          }
          GLEANMER_SAVE();
          Slot& kept = bp_slots_[pc];
          s = decodeAt(&kept, pc, false);
          GLEANMER_LOAD();
          if (s != &kept) bp_slots_.erase(pc);  // a fault or an uncacheable address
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

}  // namespace gleanmer::cpu
