#include "random_program.h"

#include <algorithm>
#include <cstring>
#include <functional>
#include <sstream>
#include <stdexcept>

#include "rv_asm.h"

namespace gleanmer::cpu::differential {

namespace {

using namespace gleanmer::cpu::test;  // NOLINT: the encoder's mnemonics read as assembly

// sp-relative slots below the scratch region (never touched by a body) and the dump area above.
constexpr int kSaveX5 = -4, kSaveX6 = -8, kSaveX7 = -12, kTrapCount = -16, kTrapHash = -20,
              kNext = -24;
constexpr int kSig = 256;
constexpr std::uint16_t kCsrMscratch = 0x340, kCsrMepc = 0x341, kCsrMcause = 0x342,
                        kCsrMtval = 0x343, kCsrMstatus = 0x300, kCsrMtvec = 0x305,
                        kCsrMvendorid = 0xF11, kCsrCustomRw = 0x7C0;

// splitmix64: small, fast and the same on every platform (std distributions are not).
class Rng {
 public:
  explicit Rng(std::uint64_t seed) : s_(seed) {}
  std::uint64_t next() {
    std::uint64_t z = (s_ += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  std::uint32_t below(std::uint32_t n) { return static_cast<std::uint32_t>(next() % n); }
  bool chance(unsigned percent) { return below(100) < percent; }

 private:
  std::uint64_t s_;
};

Reg reg(std::uint32_t i) {
  return static_cast<Reg>(i);
}

// --- Compressed encodings (RV32C) ---
std::uint32_t bit(std::uint32_t v, unsigned b) {
  return (v >> b) & 1u;
}
std::uint32_t bits(std::uint32_t v, unsigned hi, unsigned lo) {
  return (v >> lo) & ((1u << (hi - lo + 1)) - 1);
}
std::uint16_t cCi(std::uint32_t f3, std::int32_t imm, std::uint32_t rd, std::uint32_t op) {
  const auto u = static_cast<std::uint32_t>(imm);
  return static_cast<std::uint16_t>((f3 << 13) | (bit(u, 5) << 12) | (rd << 7) |
                                    (bits(u, 4, 0) << 2) | op);
}
std::uint16_t cLwsp(std::uint32_t rd, std::uint32_t off) {
  return static_cast<std::uint16_t>((2u << 13) | (bit(off, 5) << 12) | (rd << 7) |
                                    (bits(off, 4, 2) << 4) | (bits(off, 7, 6) << 2) | 2u);
}
std::uint16_t cSwsp(std::uint32_t rs2, std::uint32_t off) {
  return static_cast<std::uint16_t>((6u << 13) | (bits(off, 5, 2) << 9) | (bits(off, 7, 6) << 7) |
                                    (rs2 << 2) | 2u);
}
std::uint16_t cAddi4spn(std::uint32_t rdp, std::uint32_t u) {
  return static_cast<std::uint16_t>((bits(u, 5, 4) << 11) | (bits(u, 9, 6) << 7) |
                                    (bit(u, 2) << 6) | (bit(u, 3) << 5) | (rdp << 2));
}
std::uint16_t cLwSw(std::uint32_t f3, std::uint32_t rp, std::uint32_t rs1p, std::uint32_t off) {
  return static_cast<std::uint16_t>((f3 << 13) | (bits(off, 5, 3) << 10) | (rs1p << 7) |
                                    (bit(off, 2) << 6) | (bit(off, 6) << 5) | (rp << 2));
}
std::uint16_t cAlu(std::uint32_t f2, std::uint32_t rdp, std::uint32_t rs2p) {
  return static_cast<std::uint16_t>((0x23u << 10) | (rdp << 7) | (f2 << 5) | (rs2p << 2) | 1u);
}
std::uint16_t cShiftAndi(std::uint32_t kind, std::uint32_t rdp, std::int32_t imm) {
  const auto u = static_cast<std::uint32_t>(imm);
  return static_cast<std::uint16_t>((4u << 13) | (bit(u, 5) << 12) | (kind << 10) | (rdp << 7) |
                                    (bits(u, 4, 0) << 2) | 1u);
}
std::uint16_t cBranch(std::uint32_t f3, std::uint32_t rs1p, std::int32_t off) {
  const auto o = static_cast<std::uint32_t>(off);
  return static_cast<std::uint16_t>((f3 << 13) | (bit(o, 8) << 12) | (bits(o, 4, 3) << 10) |
                                    (rs1p << 7) | (bits(o, 7, 6) << 5) | (bits(o, 2, 1) << 3) |
                                    (bit(o, 5) << 2) | 1u);
}
std::uint16_t cJump(std::uint32_t f3, std::int32_t off) {
  const auto o = static_cast<std::uint32_t>(off);
  return static_cast<std::uint16_t>((f3 << 13) | (bit(o, 11) << 12) | (bit(o, 4) << 11) |
                                    (bits(o, 9, 8) << 9) | (bit(o, 10) << 8) | (bit(o, 6) << 7) |
                                    (bit(o, 7) << 6) | (bits(o, 3, 1) << 3) | (bit(o, 5) << 2) |
                                    1u);
}
std::uint16_t cCr(std::uint32_t f4, std::uint32_t rd, std::uint32_t rs2) {
  return static_cast<std::uint16_t>((f4 << 12) | (rd << 7) | (rs2 << 2) | 2u);
}

std::uint32_t csrOp(std::uint32_t f3, std::uint32_t rd, std::uint32_t csr, std::uint32_t src) {
  return (csr << 20) | (src << 15) | (f3 << 12) | (rd << 7) | 0x73u;
}

// One instruction of a body. Branches and jumps know their target item and re-encode
// themselves once the layout is known.
struct Item {
  std::uint32_t bits = 0;
  std::uint8_t len = 4;
  bool target_ok = true;  // false inside a sequence (a jump there would skip its set-up)
  int target = -1;        // item index jumped to (-1: none)
  int anchor = -1;        // offset relative to this item's address (auipc); -1: to itself
  std::function<std::uint32_t(std::int32_t)> encode;
};

class BodyBuilder {
 public:
  explicit BodyBuilder(Rng& rng) : rng_(rng) {}

  std::vector<Item> build() {
    const unsigned steps = 4 + rng_.below(40);
    for (unsigned i = 0; i < steps; ++i)
      step();
    return std::move(items_);
  }

 private:
  Reg anyRd() {
    std::uint32_t r = 1 + rng_.below(30);  // 1..30, then skip sp
    if (r >= 2) ++r;
    return reg(r);
  }
  Reg anyRs() { return reg(rng_.below(32)); }
  std::uint32_t primeReg() { return 8 + rng_.below(8); }  // x8..x15 (never sp)
  std::int32_t imm12() {
    switch (rng_.below(4)) {
      case 0:
        return static_cast<std::int32_t>(rng_.below(33)) - 16;
      case 1:
        return rng_.chance(50) ? 2047 : -2048;
      default:
        return static_cast<std::int32_t>(rng_.below(4096)) - 2048;
    }
  }
  std::int32_t imm6() { return static_cast<std::int32_t>(rng_.below(64)) - 32; }

  int add32(std::uint32_t bits, bool target_ok = true) {
    items_.push_back(Item{bits, 4, target_ok, -1, -1, nullptr});
    return static_cast<int>(items_.size()) - 1;
  }
  int add16(std::uint16_t bits, bool target_ok = true) {
    items_.push_back(Item{bits, 2, target_ok, -1, -1, nullptr});
    return static_cast<int>(items_.size()) - 1;
  }
  // A forward target: 1..8 items past the item `from` (the end of the body if beyond).
  int forwardFrom(int from) { return from + 1 + static_cast<int>(rng_.below(8)); }
  void jumpItem(int index, int target, std::function<std::uint32_t(std::int32_t)> encode,
                int anchor = -1) {
    items_[index].target = target;
    items_[index].anchor = anchor;
    items_[index].encode = std::move(encode);
    items_[index].bits = items_[index].encode(0);
  }

  // A scratch offset for an access of `size` bytes, naturally aligned.
  std::int32_t scratchOffset(unsigned size) {
    return static_cast<std::int32_t>(rng_.below(kScratchBytes / size) * size);
  }

  void step() {
    const unsigned pick = rng_.below(100);
    if (pick < 12) return aluReg();
    if (pick < 24) return aluImm();
    if (pick < 34) return mulDiv();
    if (pick < 37) return upper();
    if (pick < 45) return load();
    if (pick < 53) return store();
    if (pick < 60) return branch();
    if (pick < 64) return jump();
    if (pick < 70) return csr();
    if (pick < 73) return trap();
    if (pick < 86) return compressedAlu();
    if (pick < 92) return compressedMemory();
    if (pick < 99) return compressedControl();
    return fences();
  }

  void aluReg() {
    static constexpr std::uint32_t kF3F7[][2] = {{0, 0}, {0, 0x20}, {1, 0},    {2, 0}, {3, 0},
                                                 {4, 0}, {5, 0},    {5, 0x20}, {6, 0}, {7, 0}};
    const auto& op = kF3F7[rng_.below(10)];
    add32(enc::r(op[1], anyRs(), anyRs(), op[0], anyRd(), 0x33));
  }
  void aluImm() {
    const Reg rd = anyRd(), rs = anyRs();
    switch (rng_.below(9)) {
      case 0:
        add32(addi(rd, rs, imm12()));
        break;
      case 1:
        add32(slti(rd, rs, imm12()));
        break;
      case 2:
        add32(sltiu(rd, rs, imm12()));
        break;
      case 3:
        add32(xori(rd, rs, imm12()));
        break;
      case 4:
        add32(ori(rd, rs, imm12()));
        break;
      case 5:
        add32(andi(rd, rs, imm12()));
        break;
      case 6:
        add32(slli(rd, rs, rng_.below(32)));
        break;
      case 7:
        add32(srli(rd, rs, rng_.below(32)));
        break;
      default:
        add32(srai(rd, rs, rng_.below(32)));
        break;
    }
  }
  void mulDiv() { add32(enc::r(1, anyRs(), anyRs(), rng_.below(8), anyRd(), 0x33)); }
  void upper() {
    const std::uint32_t imm20 = rng_.chance(50) ? rng_.below(1u << 20) : rng_.below(4) << 18;
    add32(rng_.chance(60) ? lui(anyRd(), imm20) : auipc(anyRd(), imm20));
  }

  // The address of a load or store: sp + offset, or a register holding scratch + masked data.
  void memoryAccess(unsigned size, const std::function<std::uint32_t(Reg base, int off)>& insn) {
    if (rng_.chance(50)) {
      add32(insn(sp, scratchOffset(size)));
      return;
    }
    const Reg rb = anyRd(), rs = anyRs();
    const auto mask = static_cast<std::int32_t>((kScratchBytes - 1) & ~(size - 1));
    const std::int32_t bias = static_cast<std::int32_t>(rng_.below(5) * 4) - 8;
    add32(andi(rb, rs, mask));
    add32(add(rb, rb, sp), false);
    if (bias != 0) add32(addi(rb, rb, bias), false);  // the access adds -bias back
    add32(insn(rb, -bias), false);
  }
  void load() {
    static constexpr std::uint32_t kF3[] = {0, 1, 2, 4, 5};  // lb lh lw lbu lhu
    const std::uint32_t f3 = kF3[rng_.below(5)];
    const unsigned size = 1u << (f3 & 3);
    const Reg rd = anyRd();
    memoryAccess(size, [&](Reg base, int off) { return enc::i(off, base, f3, rd, 0x03); });
  }
  void store() {
    const std::uint32_t f3 = rng_.below(3);  // sb sh sw
    const Reg rs = anyRs();
    memoryAccess(1u << f3, [&](Reg base, int off) { return enc::s(off, rs, base, f3, 0x23); });
  }
  void branch() {
    static constexpr std::uint32_t kF3[] = {0, 1, 4, 5, 6, 7};
    const std::uint32_t f3 = kF3[rng_.below(6)];
    const Reg a = anyRs(), b = anyRs();
    const int i = add32(0);
    jumpItem(i, forwardFrom(i), [=](std::int32_t off) { return enc::b(off, b, a, f3); });
  }
  void jump() {
    const Reg rd = rng_.chance(30) ? zero : anyRd();
    if (rng_.chance(50)) {
      const int i = add32(0);
      jumpItem(i, forwardFrom(i), [=](std::int32_t off) { return jal(rd, off); });
      return;
    }
    const Reg rt = anyRd();
    const int a = add32(auipc(rt, 0));
    const int j = add32(0, false);
    jumpItem(
        j, forwardFrom(j), [=](std::int32_t off) { return jalr(rd, rt, off); }, a);
  }
  void csr() {
    static constexpr std::uint16_t kCsrs[] = {kCsrMscratch, kCsrMepc, kCsrMcause, kCsrMtval};
    const std::uint32_t rd = rng_.chance(20) ? 0u : static_cast<std::uint32_t>(anyRd());
    const unsigned pick = rng_.below(10);
    if (pick < 7) {
      const std::uint32_t f3 = 1 + rng_.below(3) + (rng_.chance(30) ? 4 : 0);
      const std::uint16_t number = kCsrs[rng_.below(4)];
      std::uint32_t src = f3 >= 4 ? rng_.below(32) : static_cast<std::uint32_t>(anyRs());
      bool in_sequence = false;
      if (number == kCsrMepc) {
        // Only even values reach mepc: its bit 0 is always zero, but QEMU 7.2 keeps a written
        // one (csrrc cannot set it).
        if (f3 >= 4) {
          src &= ~1u;
        } else if (f3 != 3) {
          const Reg rt = anyRd();
          add32(andi(rt, reg(src), -2));
          src = rt;
          in_sequence = true;
        }
      }
      add32(csrOp(f3, rd, number, src), !in_sequence);
    } else {
      // mstatus: read, set or clear MIE; only MIE and MPIE of the old value are kept (the other
      // fields are implementation-defined: QEMU 7.2 reads MPP = 0 without U-mode).
      const std::uint32_t f3 = pick == 7 ? 2 : (pick == 8 ? 6 : 7);
      add32(csrOp(f3, rd, kCsrMstatus, f3 == 2 ? 0 : (rng_.chance(70) ? 8 : 0)));
      if (rd != 0) add32(andi(reg(rd), reg(rd), 0x88), false);
    }
  }
  void trap() {
    switch (rng_.below(7)) {
      case 0:
        add32(ecall());
        break;
      case 1:
        add32(ebreak());
        break;
      case 2:
        add16(0x9002);
        break;  // c.ebreak
      case 3:
        add16(0x0000);
        break;  // the defined illegal instruction
      case 4:
        add32(csrOp(1, 0, kCsrMvendorid, anyRs()));
        break;  // write to a read-only CSR
      case 5:
        add32(csrOp(2, anyRd(), kCsrCustomRw, 0));
        break;  // a CSR that does not exist
      default:
        add32(0x0000000Bu | (anyRd() << 7) | (anyRs() << 15));
        break;  // custom-0
    }
  }
  void compressedAlu() {
    const std::uint32_t rdp = primeReg() - 8, rs2p = primeReg() - 8;
    const Reg rd = anyRd();
    switch (rng_.below(12)) {
      case 0: {
        std::int32_t imm = imm6();
        if (imm == 0) imm = 1;
        add16(cCi(0, imm, rd, 1));  // c.addi
        break;
      }
      case 1:
        add16(cCi(2, imm6(), rd, 1));
        break;  // c.li
      case 2: {
        std::int32_t imm = imm6();
        if (imm == 0) imm = -1;
        add16(cCi(3, imm, rd, 1));  // c.lui (rd is neither x0 nor sp)
        break;
      }
      case 3:
        add16(cCi(0, 1 + static_cast<std::int32_t>(rng_.below(31)), rd, 2));
        break;  // c.slli
      case 4:
        add16(cShiftAndi(0, rdp, 1 + static_cast<std::int32_t>(rng_.below(31))));
        break;
      case 5:
        add16(cShiftAndi(1, rdp, 1 + static_cast<std::int32_t>(rng_.below(31))));
        break;
      case 6:
        add16(cShiftAndi(2, rdp, imm6()));
        break;  // c.andi
      case 7:
        add16(cAlu(rng_.below(4), rdp, rs2p));
        break;  // c.sub c.xor c.or c.and
      case 8:
        add16(cCr(8, rd, anyRd()));
        break;  // c.mv
      case 9:
        add16(cCr(9, rd, anyRd()));
        break;  // c.add
      case 10:
        add16(cAddi4spn(rdp, 4 * (1 + rng_.below(255))));
        break;
      default:
        add16(0x0001);
        break;  // c.nop
    }
  }
  void compressedMemory() {
    const std::uint32_t rp = primeReg();
    const std::uint32_t off = 4 * rng_.below(kScratchWords);
    switch (rng_.below(4)) {
      case 0:
        add16(cLwsp(anyRd(), off));
        break;
      case 1:
        add16(cSwsp(anyRs(), off));
        break;
      default: {
        // c.lw / c.sw through a prime register set to sp + part of the offset.
        const std::uint32_t split = 4 * rng_.below(off / 4 + 1);
        const std::uint32_t rbp = primeReg();
        add32(addi(reg(rbp), sp, static_cast<std::int32_t>(off - split)));
        add16(cLwSw(rng_.chance(50) ? 2 : 6, rp - 8, rbp - 8, split), false);
        break;
      }
    }
  }
  void compressedControl() {
    const unsigned pick = rng_.below(4);
    if (pick == 0) {
      const std::uint32_t rsp = primeReg() - 8, f3 = rng_.chance(50) ? 6 : 7;
      const int i = add16(0);
      jumpItem(i, forwardFrom(i), [=](std::int32_t off) { return cBranch(f3, rsp, off); });
    } else if (pick == 1) {
      const std::uint32_t f3 = rng_.chance(50) ? 5 : 1;  // c.j, c.jal (writes ra)
      const int i = add16(0);
      jumpItem(i, forwardFrom(i), [=](std::int32_t off) { return cJump(f3, off); });
    } else {
      // c.jr / c.jalr to auipc + addi.
      const Reg rt = anyRd();
      const int a = add32(auipc(rt, 0));
      const int s = add32(0, false);
      const int j = add16(cCr(pick == 2 ? 8 : 9, rt, 0), false);
      jumpItem(
          s, forwardFrom(j), [=](std::int32_t off) { return addi(rt, rt, off); }, a);
    }
  }
  void fences() { add32(rng_.chance(50) ? fence() : fence_i()); }

  Rng& rng_;
  std::vector<Item> items_;
};

std::uint32_t interestingValue(Rng& rng) {
  switch (rng.below(10)) {
    case 0:
      return 0;
    case 1:
      return 1;
    case 2:
      return 0xFFFFFFFFu;
    case 3:
      return 0x80000000u;
    case 4:
      return 0x7FFFFFFFu;
    case 5:
      return static_cast<std::uint32_t>(static_cast<std::int32_t>(rng.below(33)) - 16);
    case 6:
      return kScratchBase + rng.below(kScratchBytes);
    case 7:
      return static_cast<std::uint32_t>(static_cast<std::int16_t>(rng.next()));
    default:
      return static_cast<std::uint32_t>(rng.next());
  }
}

void patchLi(Program& p, std::uint32_t addr, Reg rd, std::uint32_t value) {
  Program tmp(addr);
  tmp.li(rd, value);
  std::uint32_t w[2];
  std::memcpy(w, tmp.bytes().data(), 8);
  p.patch32(addr, w[0]);
  p.patch32(addr + 4, w[1]);
}

void emitHandler(Program& p) {
  p << sw(t0, kSaveX5, sp) << sw(t1, kSaveX6, sp) << sw(t2, kSaveX7, sp);
  p << lw(t0, kTrapCount, sp) << addi(t0, t0, 1) << sw(t0, kTrapCount, sp);
  // mtval of an illegal instruction (0 or its bits) and of a breakpoint (0 or its address) is
  // implementation-defined: it is set to 0 before it reaches the compared state. Other traps
  // (ecall) must leave 0 in it.
  p << csrr(t0, kCsrMcause) << addi(t0, t0, -2) << sltiu(t0, t0, 2) << beq(t0, zero, 8)
    << csrw(kCsrMtval, zero);
  // hash = rotl(hash, 5) ^ mcause ^ mtval ^ mepc
  p << lw(t0, kTrapHash, sp) << slli(t1, t0, 5) << srli(t0, t0, 27) << or_(t0, t0, t1);
  p << csrr(t1, kCsrMcause) << xor_(t0, t0, t1) << csrr(t1, kCsrMtval) << xor_(t0, t0, t1);
  p << csrr(t1, kCsrMepc) << xor_(t0, t0, t1);
  p << sw(t0, kTrapHash, sp);
  // Return past the instruction: 2 or 4 bytes, from its low two bits.
  p << csrr(t0, kCsrMepc) << lhu(t1, 0, t0) << andi(t1, t1, 3) << addi(t2, zero, 3)
    << addi(t0, t0, 2) << bne(t1, t2, 8) << addi(t0, t0, 2) << csrw(kCsrMepc, t0);
  p << lw(t0, kSaveX5, sp) << lw(t1, kSaveX6, sp) << lw(t2, kSaveX7, sp) << mret();
}

// print(a0 = words, a1 = count): 8 lower-case hex digits per word on the UART. Uses t0-t6.
void emitPrint(Program& p) {
  p.li(t6, kUartBase);
  const std::uint32_t word = p.here();
  p << lw(t0, 0, a0) << addi(t1, zero, 28);
  const std::uint32_t nibble = p.here();
  p << srl(t2, t0, t1) << andi(t2, t2, 15) << slti(t3, t2, 10) << addi(t2, t2, '0')
    << bne(t3, zero, 8) << addi(t2, t2, 'a' - '0' - 10) << sb(t2, 0, t6) << addi(t1, t1, -4);
  p << bge(t1, zero, p.to(nibble));
  p << addi(a0, a0, 4) << addi(a1, a1, -1);
  p << bne(a1, zero, p.to(word));
  p << jalr(zero, ra, 0);
}

void emitDump(Program& p, std::uint32_t print) {
  for (unsigned r = 1; r < 32; ++r)
    p << sw(reg(r), kSig + 4 * static_cast<int>(r - 1), sp);
  int slot = kSig + 4 * static_cast<int>(kRegWords);
  for (std::uint16_t c : {kCsrMscratch, kCsrMepc, kCsrMcause, kCsrMtval}) {
    p << csrr(ra, c) << sw(ra, slot, sp);
    slot += 4;
  }
  p.li(gp, kMstatusMask);
  p << csrr(ra, kCsrMstatus) << and_(ra, ra, gp) << sw(ra, slot, sp);
  p << lw(ra, kTrapCount, sp) << sw(ra, slot + 4, sp);
  p << lw(ra, kTrapHash, sp) << sw(ra, slot + 8, sp);
  p << addi(a0, sp, kSig) << addi(a1, zero, kRegWords + kCsrWords + kTrapWords);
  p << jal(ra, p.to(print));
  p << addi(a0, sp, 0) << addi(a1, zero, kScratchWords);
  p << jal(ra, p.to(print));
  p.li(t6, kUartBase);
  p << addi(t0, zero, '\n') << sb(t0, 0, t6);
  p << lw(ra, kNext, sp) << jalr(zero, ra, 0);
}

// One program; returns the address of its `next` li (patched by the caller).
std::uint32_t emitProgram(Program& p, std::uint64_t seed, std::uint64_t index, std::uint32_t dump,
                          ProgramSpan& span) {
  Rng rng(seed * 0x9E3779B97F4A7C15ull + index * 0xD1B54A32D192ED03ull + 1);
  span.index = index;
  span.start = p.here();
  const std::uint32_t next_li = p.here();
  p.li(ra, 0);
  p << sw(ra, kNext, sp);
  for (unsigned w = 0; w < kScratchWords; ++w) {
    p.li(ra, interestingValue(rng));
    p << sw(ra, static_cast<std::int32_t>(4 * w), sp);
  }
  p << sw(zero, kTrapCount, sp) << sw(zero, kTrapHash, sp);
  for (std::uint16_t c : {kCsrMscratch, kCsrMepc, kCsrMcause, kCsrMtval}) {
    p.li(ra, interestingValue(rng) & (c == kCsrMepc ? ~1u : ~0u));
    p << csrw(c, ra);
  }
  p.li(ra, 0x1800u | (rng.chance(50) ? 0x80u : 0u) | (rng.chance(50) ? 0x8u : 0u));
  p << csrw(kCsrMstatus, ra);
  for (unsigned r = 1; r < 32; ++r) {
    if (r != sp) p.li(reg(r), interestingValue(rng));
  }

  span.body = p.here();
  BodyBuilder builder(rng);
  std::vector<Item> items = builder.build();
  items.push_back(Item{0, 4, true, -1, -1, nullptr});  // the jump to the dump routine
  const int n = static_cast<int>(items.size()) - 1;
  std::vector<std::uint32_t> addr(items.size());
  std::uint32_t a = span.body;
  for (std::size_t i = 0; i < items.size(); ++i) {
    addr[i] = a;
    a += items[i].len;
  }
  for (std::size_t i = 0; i < items.size(); ++i) {
    Item& it = items[i];
    if (it.encode) {
      int t = std::min(it.target, n);
      while (t < n && !items[t].target_ok)
        ++t;
      const std::uint32_t from = addr[it.anchor >= 0 ? it.anchor : static_cast<int>(i)];
      it.bits = it.encode(static_cast<std::int32_t>(addr[t] - from));
    }
    if (it.len == 2) {
      p.emit16(static_cast<std::uint16_t>(it.bits));
    } else if (static_cast<int>(i) == n) {
      span.end = p.here();
      const std::int32_t off = p.to(dump);
      if (off < -(1 << 20)) throw std::length_error("random program image too large for jal");
      p << jal(zero, off);
    } else {
      p.emit32(it.bits);
    }
  }
  return next_li;
}

}  // namespace

std::string lineWordName(unsigned i) {
  static const char* const kCsrNames[] = {"mscratch", "mepc", "mcause", "mtval", "mstatus"};
  std::ostringstream os;  // (not "x" + std::to_string: GCC 12 warns -Wrestrict on it)
  if (i < kRegWords) {
    os << 'x' << i + 1;
  } else if (i < kRegWords + kCsrWords) {
    os << kCsrNames[i - kRegWords];
  } else if (i < kRegWords + kCsrWords + kTrapWords) {
    os << (i == kRegWords + kCsrWords ? "trap count" : "trap hash");
  } else {
    os << "scratch[" << i - kRegWords - kCsrWords - kTrapWords << ']';
  }
  return os.str();
}

TestImage generateImage(std::uint64_t seed, std::uint64_t first, std::uint64_t count) {
  if (count == 0) throw std::invalid_argument("generateImage: no programs");
  Program p(kImageBase);
  // Start-up: sp = scratch, mtvec = handler, jump to the first program (patched below).
  p.li(sp, kScratchBase);
  const std::uint32_t li_handler = p.here();
  p.li(ra, 0);
  p << csrw(kCsrMtvec, ra);
  const std::uint32_t li_first = p.here();
  p.li(ra, 0);
  p << jalr(zero, ra, 0);
  const std::uint32_t handler = p.here();  // 4-aligned: only 32-bit instructions so far
  emitHandler(p);
  patchLi(p, li_handler, ra, handler);
  const std::uint32_t print = p.here();
  emitPrint(p);
  const std::uint32_t dump = p.here();
  emitDump(p, print);
  const std::uint32_t finish = p.here();
  p.li(ra, kFinisherBase);
  p.li(gp, kFinisherPass);
  p << sw(gp, 0, ra) << jal(zero, 0);

  TestImage image;
  image.dump = dump;
  std::uint32_t pending_next = li_first;
  for (std::uint64_t k = 0; k < count; ++k) {
    ProgramSpan span;
    const std::uint32_t start = p.here();
    const std::uint32_t next_li = emitProgram(p, seed, first + k, dump, span);
    patchLi(p, pending_next, ra, start);
    pending_next = next_li;
    image.programs.push_back(span);
  }
  patchLi(p, pending_next, ra, finish);
  if (p.here() >= kScratchBase - 64)
    throw std::length_error("random program image reaches the scratch region");
  image.bytes = p.bytes();
  return image;
}

}  // namespace gleanmer::cpu::differential
