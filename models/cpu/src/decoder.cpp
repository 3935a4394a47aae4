#include "gleanmer/cpu/decoder.h"

namespace gleanmer::cpu {

namespace {

constexpr std::uint32_t bits(std::uint32_t v, unsigned hi, unsigned lo) {
  return (v >> lo) & ((1u << (hi - lo + 1)) - 1u);
}
constexpr std::uint32_t bit(std::uint32_t v, unsigned n) {
  return (v >> n) & 1u;
}
constexpr std::int32_t signExtend(std::uint32_t v, unsigned width) {
  const std::uint32_t m = 1u << (width - 1);
  return static_cast<std::int32_t>((v ^ m) - m);
}

DecodedInsn make(Op op, unsigned rd, unsigned rs1, unsigned rs2, std::int32_t imm,
                 std::uint32_t raw, unsigned len) {
  DecodedInsn d;
  d.op = op;
  d.rd = static_cast<std::uint8_t>(rd);
  d.rs1 = static_cast<std::uint8_t>(rs1);
  d.rs2 = static_cast<std::uint8_t>(rs2);
  d.imm = imm;
  d.raw = raw;
  d.len = static_cast<std::uint8_t>(len);
  return d;
}

DecodedInsn illegal(std::uint32_t raw, unsigned len) {
  return make(Op::kIllegal, 0, 0, 0, 0, raw, len);
}

DecodedInsn decode32(std::uint32_t w) {
  const unsigned opcode = bits(w, 6, 0);
  const unsigned rd = bits(w, 11, 7);
  const unsigned f3 = bits(w, 14, 12);
  const unsigned rs1 = bits(w, 19, 15);
  const unsigned rs2 = bits(w, 24, 20);
  const unsigned f7 = bits(w, 31, 25);
  const std::int32_t imm_i = static_cast<std::int32_t>(w) >> 20;
  const std::int32_t imm_s = signExtend((bits(w, 31, 25) << 5) | bits(w, 11, 7), 12);
  const std::int32_t imm_b = signExtend(
      (bit(w, 31) << 12) | (bit(w, 7) << 11) | (bits(w, 30, 25) << 5) | (bits(w, 11, 8) << 1), 13);
  const std::int32_t imm_u = static_cast<std::int32_t>(w & 0xFFFFF000u);
  const std::int32_t imm_j = signExtend(
      (bit(w, 31) << 20) | (bits(w, 19, 12) << 12) | (bit(w, 20) << 11) | (bits(w, 30, 21) << 1),
      21);
  switch (opcode) {
    case 0x37:
      return make(Op::kLui, rd, 0, 0, imm_u, w, 4);
    case 0x17:
      return make(Op::kAuipc, rd, 0, 0, imm_u, w, 4);
    case 0x6F:
      return make(Op::kJal, rd, 0, 0, imm_j, w, 4);
    case 0x67:
      if (f3 != 0) break;
      return make(Op::kJalr, rd, rs1, 0, imm_i, w, 4);
    case 0x63: {
      static constexpr Op kBranch[8] = {Op::kBeq, Op::kBne, Op::kIllegal, Op::kIllegal,
                                        Op::kBlt, Op::kBge, Op::kBltu,    Op::kBgeu};
      if (kBranch[f3] == Op::kIllegal) break;
      return make(kBranch[f3], 0, rs1, rs2, imm_b, w, 4);
    }
    case 0x03: {
      static constexpr Op kLoad[8] = {Op::kLb,  Op::kLh,  Op::kLw,      Op::kIllegal,
                                      Op::kLbu, Op::kLhu, Op::kIllegal, Op::kIllegal};
      if (kLoad[f3] == Op::kIllegal) break;
      return make(kLoad[f3], rd, rs1, 0, imm_i, w, 4);
    }
    case 0x23: {
      static constexpr Op kStore[8] = {Op::kSb,      Op::kSh,      Op::kSw,      Op::kIllegal,
                                       Op::kIllegal, Op::kIllegal, Op::kIllegal, Op::kIllegal};
      if (kStore[f3] == Op::kIllegal) break;
      return make(kStore[f3], 0, rs1, rs2, imm_s, w, 4);
    }
    case 0x13:
      switch (f3) {
        case 0:
          return make(Op::kAddi, rd, rs1, 0, imm_i, w, 4);
        case 2:
          return make(Op::kSlti, rd, rs1, 0, imm_i, w, 4);
        case 3:
          return make(Op::kSltiu, rd, rs1, 0, imm_i, w, 4);
        case 4:
          return make(Op::kXori, rd, rs1, 0, imm_i, w, 4);
        case 6:
          return make(Op::kOri, rd, rs1, 0, imm_i, w, 4);
        case 7:
          return make(Op::kAndi, rd, rs1, 0, imm_i, w, 4);
        case 1:  // RV32: shamt[5] (bit 25) must be zero
          if (f7 != 0) break;
          return make(Op::kSlli, rd, rs1, 0, static_cast<std::int32_t>(rs2), w, 4);
        case 5:
          if (f7 == 0) return make(Op::kSrli, rd, rs1, 0, static_cast<std::int32_t>(rs2), w, 4);
          if (f7 == 0x20) return make(Op::kSrai, rd, rs1, 0, static_cast<std::int32_t>(rs2), w, 4);
          break;
        default:
          break;
      }
      break;
    case 0x33: {
      if (f7 == 0) {
        static constexpr Op kOp[8] = {Op::kAdd, Op::kSll, Op::kSlt, Op::kSltu,
                                      Op::kXor, Op::kSrl, Op::kOr,  Op::kAnd};
        return make(kOp[f3], rd, rs1, rs2, 0, w, 4);
      }
      if (f7 == 1) {
        static constexpr Op kMulDiv[8] = {Op::kMul, Op::kMulh, Op::kMulhsu, Op::kMulhu,
                                          Op::kDiv, Op::kDivu, Op::kRem,    Op::kRemu};
        return make(kMulDiv[f3], rd, rs1, rs2, 0, w, 4);
      }
      if (f7 == 0x20) {
        if (f3 == 0) return make(Op::kSub, rd, rs1, rs2, 0, w, 4);
        if (f3 == 5) return make(Op::kSra, rd, rs1, rs2, 0, w, 4);
      }
      break;
    }
    case 0x0F:
      // FENCE (including FENCE.TSO and PAUSE, which are FENCE encodings): a no-op for a single
      // in-order hart. Reserved fields are ignored, as the spec asks of implementations.
      if (f3 == 0) return make(Op::kFence, 0, 0, 0, 0, w, 4);
      if (f3 == 1) return make(Op::kFenceI, 0, 0, 0, 0, w, 4);
      break;
    case 0x73:
      switch (f3) {
        case 0:
          if (w == 0x00000073u) return make(Op::kEcall, 0, 0, 0, 0, w, 4);
          if (w == 0x00100073u) return make(Op::kEbreak, 0, 0, 0, 0, w, 4);
          if (w == 0x30200073u) return make(Op::kMret, 0, 0, 0, 0, w, 4);
          if (w == 0x10500073u) return make(Op::kWfi, 0, 0, 0, 0, w, 4);
          break;
        case 1:
          return make(Op::kCsrrw, rd, rs1, 0, static_cast<std::int32_t>(bits(w, 31, 20)), w, 4);
        case 2:
          return make(Op::kCsrrs, rd, rs1, 0, static_cast<std::int32_t>(bits(w, 31, 20)), w, 4);
        case 3:
          return make(Op::kCsrrc, rd, rs1, 0, static_cast<std::int32_t>(bits(w, 31, 20)), w, 4);
        case 5:
          return make(Op::kCsrrwi, rd, rs1, 0, static_cast<std::int32_t>(bits(w, 31, 20)), w, 4);
        case 6:
          return make(Op::kCsrrsi, rd, rs1, 0, static_cast<std::int32_t>(bits(w, 31, 20)), w, 4);
        case 7:
          return make(Op::kCsrrci, rd, rs1, 0, static_cast<std::int32_t>(bits(w, 31, 20)), w, 4);
        default:
          break;
      }
      break;
    default:
      break;
  }
  return illegal(w, 4);
}

DecodedInsn decode16(std::uint32_t h) {
  const unsigned quadrant = h & 3u;
  const unsigned f3 = bits(h, 15, 13);
  const unsigned rdp = bits(h, 4, 2) + 8;   // rd' / rs2'
  const unsigned rs1p = bits(h, 9, 7) + 8;  // rs1' / rd'
  const unsigned rd = bits(h, 11, 7);
  const unsigned rs2 = bits(h, 6, 2);
  const std::int32_t imm6 = signExtend((bit(h, 12) << 5) | bits(h, 6, 2), 6);
  constexpr unsigned kSp = 2;
  constexpr unsigned kRa = 1;
  switch (quadrant) {
    case 0:
      switch (f3) {
        case 0: {  // c.addi4spn
          const std::uint32_t nzuimm =
              (bits(h, 12, 11) << 4) | (bits(h, 10, 7) << 6) | (bit(h, 6) << 2) | (bit(h, 5) << 3);
          if (nzuimm == 0) break;  // reserved (includes the all-zero halfword)
          return make(Op::kAddi, rdp, kSp, 0, static_cast<std::int32_t>(nzuimm), h, 2);
        }
        case 2: {  // c.lw
          const std::uint32_t uimm = (bits(h, 12, 10) << 3) | (bit(h, 6) << 2) | (bit(h, 5) << 6);
          return make(Op::kLw, rdp, rs1p, 0, static_cast<std::int32_t>(uimm), h, 2);
        }
        case 6: {  // c.sw
          const std::uint32_t uimm = (bits(h, 12, 10) << 3) | (bit(h, 6) << 2) | (bit(h, 5) << 6);
          return make(Op::kSw, 0, rs1p, rdp, static_cast<std::int32_t>(uimm), h, 2);
        }
        default:  // c.fld, c.flw, reserved, c.fsd, c.fsw: no F/D
          break;
      }
      break;
    case 1:
      switch (f3) {
        case 0:  // c.addi (rd = 0: c.nop or a hint; both execute as no-ops)
          return make(Op::kAddi, rd, rd, 0, imm6, h, 2);
        case 1:    // c.jal (RV32 only)
        case 5: {  // c.j
          const std::int32_t off = signExtend(
              (bit(h, 12) << 11) | (bit(h, 11) << 4) | (bits(h, 10, 9) << 8) | (bit(h, 8) << 10) |
                  (bit(h, 7) << 6) | (bit(h, 6) << 7) | (bits(h, 5, 3) << 1) | (bit(h, 2) << 5),
              12);
          return make(Op::kJal, f3 == 1 ? kRa : 0, 0, 0, off, h, 2);
        }
        case 2:  // c.li
          return make(Op::kAddi, rd, 0, 0, imm6, h, 2);
        case 3:
          if (rd == kSp) {  // c.addi16sp
            const std::int32_t nzimm =
                signExtend((bit(h, 12) << 9) | (bit(h, 6) << 4) | (bit(h, 5) << 6) |
                               (bits(h, 4, 3) << 7) | (bit(h, 2) << 5),
                           10);
            if (nzimm == 0) break;  // reserved
            return make(Op::kAddi, kSp, kSp, 0, nzimm, h, 2);
          } else {                 // c.lui
            if (imm6 == 0) break;  // reserved
            return make(Op::kLui, rd, 0, 0,
                        static_cast<std::int32_t>(static_cast<std::uint32_t>(imm6) << 12), h, 2);
          }
        case 4: {
          const unsigned f2 = bits(h, 11, 10);
          if (f2 == 0 || f2 == 1) {  // c.srli, c.srai; shamt[5] = 1 is reserved on RV32
            if (bit(h, 12)) break;
            return make(f2 == 0 ? Op::kSrli : Op::kSrai, rs1p, rs1p, 0,
                        static_cast<std::int32_t>(bits(h, 6, 2)), h, 2);
          }
          if (f2 == 2) return make(Op::kAndi, rs1p, rs1p, 0, imm6, h, 2);  // c.andi
          if (bit(h, 12)) break;  // c.subw / c.addw (RV64) and reserved
          static constexpr Op kArith[4] = {Op::kSub, Op::kXor, Op::kOr, Op::kAnd};
          return make(kArith[bits(h, 6, 5)], rs1p, rs1p, rdp, 0, h, 2);
        }
        case 6:    // c.beqz
        case 7: {  // c.bnez
          const std::int32_t off =
              signExtend((bit(h, 12) << 8) | (bits(h, 11, 10) << 3) | (bits(h, 6, 5) << 6) |
                             (bits(h, 4, 3) << 1) | (bit(h, 2) << 5),
                         9);
          return make(f3 == 6 ? Op::kBeq : Op::kBne, 0, rs1p, 0, off, h, 2);
        }
        default:
          break;
      }
      break;
    case 2:
      switch (f3) {
        case 0:  // c.slli (rd = 0 or shamt = 0: hints, executed as no-ops)
          if (bit(h, 12)) break;
          return make(Op::kSlli, rd, rd, 0, static_cast<std::int32_t>(rs2), h, 2);
        case 2: {              // c.lwsp
          if (rd == 0) break;  // reserved
          const std::uint32_t uimm =
              (bit(h, 12) << 5) | (bits(h, 6, 4) << 2) | (bits(h, 3, 2) << 6);
          return make(Op::kLw, rd, kSp, 0, static_cast<std::int32_t>(uimm), h, 2);
        }
        case 4:
          if (!bit(h, 12)) {
            if (rs2 == 0) {        // c.jr
              if (rd == 0) break;  // reserved
              return make(Op::kJalr, 0, rd, 0, 0, h, 2);
            }
            return make(Op::kAdd, rd, 0, rs2, 0, h, 2);  // c.mv
          }
          if (rs2 == 0) {
            if (rd == 0) return make(Op::kEbreak, 0, 0, 0, 0, h, 2);  // c.ebreak
            return make(Op::kJalr, kRa, rd, 0, 0, h, 2);              // c.jalr
          }
          return make(Op::kAdd, rd, rd, rs2, 0, h, 2);  // c.add
        case 6: {                                       // c.swsp
          const std::uint32_t uimm = (bits(h, 12, 9) << 2) | (bits(h, 8, 7) << 6);
          return make(Op::kSw, 0, kSp, rs2, static_cast<std::int32_t>(uimm), h, 2);
        }
        default:  // c.fldsp, c.flwsp, c.fsdsp, c.fswsp: no F/D
          break;
      }
      break;
    default:
      break;
  }
  return illegal(h, 2);
}

}  // namespace

DecodedInsn decode(std::uint32_t raw) {
  if ((raw & 3u) != 3u) return decode16(raw & 0xFFFFu);
  if ((raw & 0x1Cu) == 0x1Cu) return illegal(raw, 4);  // 48-bit and longer encodings
  return decode32(raw);
}

InstrClass opClass(Op op) {
  switch (op) {
    case Op::kJal:
    case Op::kJalr:
      return InstrClass::kJump;
    case Op::kBeq:
    case Op::kBne:
    case Op::kBlt:
    case Op::kBge:
    case Op::kBltu:
    case Op::kBgeu:
      return InstrClass::kBranchNotTaken;
    case Op::kLb:
    case Op::kLh:
    case Op::kLw:
    case Op::kLbu:
    case Op::kLhu:
      return InstrClass::kLoad;
    case Op::kSb:
    case Op::kSh:
    case Op::kSw:
      return InstrClass::kStore;
    case Op::kMul:
    case Op::kMulh:
    case Op::kMulhsu:
    case Op::kMulhu:
      return InstrClass::kMul;
    case Op::kDiv:
    case Op::kDivu:
    case Op::kRem:
    case Op::kRemu:
      return InstrClass::kDiv;
    case Op::kCsrrw:
    case Op::kCsrrs:
    case Op::kCsrrc:
    case Op::kCsrrwi:
    case Op::kCsrrsi:
    case Op::kCsrrci:
      return InstrClass::kCsr;
    case Op::kFence:
    case Op::kFenceI:
    case Op::kEcall:
    case Op::kEbreak:
    case Op::kMret:
    case Op::kWfi:
    case Op::kIllegal:
    case Op::kNotDecoded:
    case Op::kDebugBreak:
    case Op::kCount:
      return InstrClass::kSystem;
    default:
      return InstrClass::kAlu;
  }
}

}  // namespace gleanmer::cpu
