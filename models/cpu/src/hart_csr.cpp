// Hart: the machine-mode CSRs (trap setup and handling, counters, PMP registers) and the CSR
// instructions.
#include "hart_private.h"

namespace gleanmer::cpu {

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
