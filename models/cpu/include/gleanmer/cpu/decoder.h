#pragma once
// RV32IMC + Zicsr + Zifencei + machine-mode decoder (kernel-free). Compressed instructions are
// expanded to their base equivalent (same Op, len 2), so the interpreter has one case per
// operation. Reserved and unsupported encodings (F/D loads and stores, RV64-only forms, the
// reserved C encodings such as c.addi4spn with a zero immediate) decode to Op::kIllegal.

#include <cstdint>

#include "gleanmer/cpu/cpu_config.h"

namespace gleanmer::cpu {

enum class Op : std::uint8_t {
  kNotDecoded = 0,  // decode cache entry not filled yet (must stay 0)
  kIllegal,
  kLui,
  kAuipc,
  kJal,
  kJalr,
  kBeq,
  kBne,
  kBlt,
  kBge,
  kBltu,
  kBgeu,
  kLb,
  kLh,
  kLw,
  kLbu,
  kLhu,
  kSb,
  kSh,
  kSw,
  kAddi,
  kSlti,
  kSltiu,
  kXori,
  kOri,
  kAndi,
  kSlli,
  kSrli,
  kSrai,
  kAdd,
  kSub,
  kSll,
  kSlt,
  kSltu,
  kXor,
  kSrl,
  kSra,
  kOr,
  kAnd,
  kMul,
  kMulh,
  kMulhsu,
  kMulhu,
  kDiv,
  kDivu,
  kRem,
  kRemu,
  kFence,
  kFenceI,
  kEcall,
  kEbreak,
  kMret,
  kWfi,
  kCsrrw,
  kCsrrs,
  kCsrrc,
  kCsrrwi,
  kCsrrsi,
  kCsrrci,
  kDebugBreak,  // a debugger's software breakpoint (never produced by decode())
  kCount
};

InstrClass opClass(Op op);  // the class whose cost the op pays (branches: kBranchNotTaken)

struct DecodedInsn {
  Op op = Op::kIllegal;
  std::uint8_t rd = 0;   // architectural register numbers 0..31
  std::uint8_t rs1 = 0;  // for csrr*i: the 5-bit immediate
  std::uint8_t rs2 = 0;
  std::uint8_t len = 4;   // 2 for compressed encodings
  std::int32_t imm = 0;   // for csr ops: the CSR number
  std::uint32_t raw = 0;  // the instruction bits (16-bit encodings zero-extended)
};

// Length in bytes of the instruction whose low halfword is `low16`: 2 (compressed) or 4.
// Encodings of 48 bits and longer (bits [4:2] == 0b111 with [1:0] == 0b11) are illegal here and
// reported as length 4 by decode().
constexpr unsigned instructionLength(std::uint16_t low16) {
  return (low16 & 3u) == 3u ? 4u : 2u;
}

// Decodes one instruction. `bits` holds the 32-bit instruction, or a 16-bit compressed one in its
// low half (the upper half is ignored when the low two bits are not 0b11).
DecodedInsn decode(std::uint32_t bits);

}  // namespace gleanmer::cpu
