// Decoder tests: every compressed encoding expands to the same operation as its 32-bit
// equivalent (vectors assembled with GNU as from binutils-riscv64-unknown-elf), reserved
// encodings are illegal, and the 32-bit corner encodings decode as the ISA says.
#include "gleanmer/cpu/decoder.h"

#include <gtest/gtest.h>

#include <cstdint>

namespace gleanmer::cpu {
namespace {

struct Pair {
  std::uint16_t compressed;
  std::uint32_t expanded;
  const char* text;
};

// {compressed, 32-bit equivalent}: `as -march=rv32imc` output for the listed source lines.
constexpr Pair kPairs[] = {
    {0x0808, 0x01010513, "c.addi4spn a0, sp, 16"},
    {0x1fe4, 0x3fc10493, "c.addi4spn s1, sp, 1020"},
    {0x4150, 0x00452603, "c.lw a2, 4(a0)"},
    {0x5fe0, 0x07c7a403, "c.lw s0, 124(a5)"},
    {0xc0b4, 0x04d4a023, "c.sw a3, 64(s1)"},
    {0x0001, 0x00000013, "c.nop"},
    {0x1501, 0xfe050513, "c.addi a0, -32"},
    {0x02fd, 0x01f28293, "c.addi t0, 31"},
    {0x2ffd, 0x7fe000ef, "c.jal +2046"},
    {0x3001, 0x801ff0ef, "c.jal -2048"},
    {0x57fd, 0xfff00793, "c.li a5, -1"},
    {0x4fc5, 0x01100f93, "c.li t6, 17"},
    {0x7101, 0xe0010113, "c.addi16sp sp, -512"},
    {0x617d, 0x1f010113, "c.addi16sp sp, 496"},
    {0x6505, 0x00001537, "c.lui a0, 1"},
    {0x7301, 0xfffe0337, "c.lui t1, 0xfffe0"},
    {0x697d, 0x0001f937, "c.lui s2, 31"},
    {0x81fd, 0x01f5d593, "c.srli a1, 31"},
    {0x8405, 0x40145413, "c.srai s0, 1"},
    {0x9b01, 0xfe077713, "c.andi a4, -32"},
    {0x8d0d, 0x40b50533, "c.sub a0, a1"},
    {0x8cbd, 0x00f4c4b3, "c.xor s1, a5"},
    {0x8e55, 0x00d66633, "c.or a2, a3"},
    {0x8c65, 0x00947433, "c.and s0, s1"},
    {0xa101, 0x4000006f, "c.j +1024"},
    {0xbffd, 0xfffff06f, "c.j -2"},
    {0xb001, 0x801ff06f, "c.j -2048"},
    {0xcd7d, 0x0e050f63, "c.beqz a0, +254"},
    {0xf081, 0xf00490e3, "c.bnez s1, -256"},
    {0xdc7d, 0xfe040fe3, "c.beqz s0, -2"},
    {0x03fe, 0x01f39393, "c.slli t2, 31"},
    {0x50fe, 0x0fc12083, "c.lwsp ra, 252(sp)"},
    {0x4502, 0x00012503, "c.lwsp a0, 0(sp)"},
    {0x8082, 0x00008067, "c.jr ra"},
    {0x856e, 0x01b00533, "c.mv a0, s11"},
    {0x9002, 0x00100073, "c.ebreak"},
    {0x9282, 0x000280e7, "c.jalr t0"},
    {0x99c6, 0x011989b3, "c.add s3, a7"},
    {0xdff2, 0x0fc12e23, "c.swsp t3, 252(sp)"},
    {0xc02a, 0x00a12023, "c.swsp a0, 0(sp)"},
};

TEST(Decoder, CompressedExpandsToItsBaseEquivalent) {
  for (const Pair& p : kPairs) {
    SCOPED_TRACE(p.text);
    const DecodedInsn c = decode(p.compressed);
    const DecodedInsn e = decode(p.expanded);
    ASSERT_NE(e.op, Op::kIllegal);
    EXPECT_EQ(c.op, e.op) << static_cast<int>(c.op) << " vs " << static_cast<int>(e.op);
    EXPECT_EQ(c.rd, e.rd);
    EXPECT_EQ(c.rs1, e.rs1);
    if (c.op != Op::kAddi && c.op != Op::kLw && c.op != Op::kLui && c.op != Op::kJal &&
        c.op != Op::kJalr && c.op != Op::kSlli && c.op != Op::kSrli && c.op != Op::kSrai &&
        c.op != Op::kAndi && c.op != Op::kEbreak) {
      EXPECT_EQ(c.rs2, e.rs2);  // I-type words carry immediate bits in the rs2 field
    }
    EXPECT_EQ(c.imm, e.imm);
    EXPECT_EQ(c.len, 2);
    EXPECT_EQ(e.len, 4);
    EXPECT_EQ(c.raw, p.compressed);
  }
}

TEST(Decoder, ReservedCompressedEncodingsAreIllegal) {
  constexpr std::uint16_t kIllegal[] = {
      0x0000,  // all zeros (c.addi4spn with nzuimm = 0)
      0x0004,  // c.addi4spn a0', nzuimm = 0
      0x2000,  // c.fld (no D)
      0x6000,  // c.flw (no F)
      0x8000,  // reserved quadrant-0 opcode
      0xA000,  // c.fsd
      0xE000,  // c.fsw
      0x6101,  // c.addi16sp with nzimm = 0
      0x6081,  // c.lui ra, 0 (nzimm = 0)
      0x9001,  // c.srli with shamt[5] = 1 (RV32)
      0x9401,  // c.srai with shamt[5] = 1 (RV32)
      0x9C01,  // c.subw (RV64 only)
      0x9C21,  // c.addw (RV64 only)
      0x1082,  // c.slli ra, 32 (shamt[5] = 1, RV32)
      0x2082,  // c.fldsp
      0x6082,  // c.flwsp
      0xA002,  // c.fsdsp
      0xE002,  // c.fswsp
      0x4002,  // c.lwsp with rd = x0
      0x8002,  // c.jr with rs1 = x0
  };
  for (const std::uint16_t h : kIllegal) {
    const DecodedInsn d = decode(h);
    EXPECT_EQ(d.op, Op::kIllegal) << std::hex << h << " decoded as " << static_cast<int>(d.op);
    EXPECT_EQ(d.len, 2);
    EXPECT_EQ(d.raw, h);
  }
}

TEST(Decoder, CompressedHintsExecuteAsNoOps) {
  // c.addi x0, 1 / c.li x0, 1 / c.mv x0, a0 / c.add x0, a0 / c.slli x0, 1: rd = x0 hints.
  constexpr std::uint16_t kHints[] = {0x0005, 0x4005, 0x802A, 0x902A, 0x0006};
  for (const std::uint16_t h : kHints) {
    const DecodedInsn d = decode(h);
    EXPECT_NE(d.op, Op::kIllegal) << std::hex << h;
    EXPECT_EQ(d.rd, 0) << std::hex << h;
  }
}

TEST(Decoder, IllegalBaseEncodings) {
  constexpr std::uint32_t kIllegal[] = {
      0xFFFFFFFFu,  // all ones
      0x00004073u,  // SYSTEM funct3 = 4
      0x10200073u,  // sret (no S-mode)
      0x00200073u,  // uret
      0x12000073u,  // sfence.vma
      0x02001013u,  // slli with shamt[5] = 1 (RV32)
      0x02005013u,  // srli with shamt[5] = 1
      0x42005013u,  // srai with shamt[5] = 1
      0x04000033u,  // OP with funct7 = 2
      0x40001033u,  // sll with funct7 = 0x20
      0x00002063u,  // branch funct3 = 2
      0x00003003u,  // ld (RV64)
      0x00006003u,  // lwu (RV64)
      0x00003023u,  // sd (RV64)
      0x00002007u,  // flw (no F)
      0x0000202Fu,  // amoadd.w (no A)
      0x00001067u,  // jalr with funct3 = 1
      0x0000001Fu,  // 48-bit encoding space
      0x0000003Fu,  // 64-bit encoding space
      0x0000001Bu,  // OP-IMM-32 (RV64)
      0x00002013u | (0x1Fu << 2),
  };
  for (const std::uint32_t w : kIllegal) {
    const DecodedInsn d = decode(w);
    EXPECT_EQ(d.op, Op::kIllegal) << std::hex << w << " decoded as " << static_cast<int>(d.op);
    EXPECT_EQ(d.len, 4);
    EXPECT_EQ(d.raw, w);
  }
}

TEST(Decoder, BaseEncodingsAndImmediates) {
  // Values from `as -march=rv32im_zicsr_zifencei`.
  struct Case {
    std::uint32_t word;
    Op op;
    int rd, rs1, rs2;
    std::int32_t imm;
  };
  const Case cases[] = {
      {0x800000b7u, Op::kLui, 1, 0, 0, static_cast<std::int32_t>(0x80000000u)},  // lui ra,0x80000
      {0xfff00513u, Op::kAddi, 10, 0, 0, -1},                                    // li a0,-1
      {0x4015d593u, Op::kSrai, 11, 11, 0, 1},                                    // srai a1,a1,1
      {0x41f55513u, Op::kSrai, 10, 10, 0, 31},                                   // srai a0,a0,31
      {0x02b50533u, Op::kMul, 10, 10, 11, 0},                                    // mul a0,a0,a1
      {0x02b57533u, Op::kRemu, 10, 10, 11, 0},                                   // remu a0,a0,a1
      {0xfe0508e3u, Op::kBeq, 0, 10, 0, -16},                                    // beqz a0,.-16
      {0x8000006fu, Op::kJal, 0, 0, 0, -1048576},                                // j .-1MiB
      {0x34102573u, Op::kCsrrs, 10, 0, 0, 0x341},                                // csrr a0,mepc
      {0x30046073u, Op::kCsrrsi, 0, 8, 0, 0x300},                                // csrsi mstatus,8
      {0x0000100fu, Op::kFenceI, 0, 0, 0, 0},                                    // fence.i
      {0x0ff0000fu, Op::kFence, 0, 0, 0, 0},                                     // fence
      {0x8330000fu, Op::kFence, 0, 0, 0, 0},                                     // fence.tso
      {0x10500073u, Op::kWfi, 0, 0, 0, 0},
      {0x30200073u, Op::kMret, 0, 0, 0, 0},
  };
  for (const Case& c : cases) {
    const DecodedInsn d = decode(c.word);
    EXPECT_EQ(d.op, c.op) << std::hex << c.word << " -> " << static_cast<int>(d.op);
    EXPECT_EQ(d.rd, c.rd) << std::hex << c.word;
    EXPECT_EQ(d.rs1, c.rs1) << std::hex << c.word;
    if (c.op == Op::kMul || c.op == Op::kRemu) {
      EXPECT_EQ(d.rs2, c.rs2);
    }
    EXPECT_EQ(d.imm, c.imm) << std::hex << c.word;
  }
}

TEST(Decoder, InstructionLength) {
  EXPECT_EQ(instructionLength(0x0001), 2u);
  EXPECT_EQ(instructionLength(0x0002), 2u);
  EXPECT_EQ(instructionLength(0x0000), 2u);
  EXPECT_EQ(instructionLength(0x0013), 4u);
}

}  // namespace
}  // namespace gleanmer::cpu
