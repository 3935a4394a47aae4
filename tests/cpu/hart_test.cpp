// Kernel-free tests of the ISS core (Hart + FlatMemory): instruction semantics and their corner
// cases, precise traps, interrupts and WFI, CSRs, timing, the decode cache, debug hooks.
#include "gleanmer/cpu/hart.h"

#include <gtest/gtest.h>

#include <memory>
#include <vector>

#include "gleanmer/cpu/flat_memory.h"
#include "rv_asm.h"

namespace gleanmer::cpu {
namespace {

using namespace gleanmer::cpu::test;  // NOLINT: the encoder's mnemonics read like assembly

constexpr std::uint32_t kRamSize = 0x8000;
constexpr std::uint32_t kHandler = 0x400;  // trap vector used by the tests
constexpr std::uint32_t kData = 0x2000;    // scratch data
constexpr std::uint32_t kUnmapped = 0x40000000;

class HartTest : public ::testing::Test {
 protected:
  void SetUp() override { mem_.addRam("sram", 0, kRamSize, ram_latency_); }

  void load(const Program& p) { mem_.write(p.base(), p.bytes().data(), p.bytes().size()); }

  Hart& start(bool dmi = true) {
    hart_ = std::make_unique<Hart>(timing_, mem_, 0, 0);
    mem_.connect(*hart_, dmi);
    hart_->setEbreakToDebugger(true);  // tests end programs with ebreak
    return *hart_;
  }

  // Runs until the program's final ebreak (or the limit); returns the exit.
  HartExit runToEbreak(std::uint64_t limit = 1'000'000) {
    HartExit e;
    do {
      e = hart_->run(limit);
    } while (e == HartExit::kBreak);
    return e;
  }

  // A handler at kHandler that skips the trapping instruction (mepc += 4) and returns,
  // recording mcause/mepc/mtval in s9/s10/s11 and counting traps in s8.
  void loadSkippingHandler(std::uint32_t skip = 4) {
    Program h(kHandler);
    h << csrr(s9, csr::kMcause) << csrr(s10, csr::kMepc) << csrr(s11, csr::kMtval)
      << addi(s8, s8, 1) << addi(t6, s10, static_cast<std::int32_t>(skip)) << csrw(csr::kMepc, t6)
      << mret();
    load(h);
  }
  void setVector(Program& p, std::uint32_t target = kHandler) {
    p.li(t0, target);
    p << csrw(csr::kMtvec, t0);
  }

  CpuTiming timing_;
  std::uint32_t ram_latency_ = 0;
  FlatMemory mem_;
  std::unique_ptr<Hart> hart_;
};

TEST_F(HartTest, IntegerArithmetic) {
  Program p;
  p.li(a0, 0x7FFFFFFF);
  p.li(a1, 1);
  p << add(a2, a0, a1)      // overflow wraps to 0x80000000
    << sub(a3, zero, a1)    // -1
    << slt(a4, a2, a0)      // signed: 0x80000000 < 0x7FFFFFFF
    << sltu(a5, a2, a0)     // unsigned: no
    << sltiu(a6, zero, -1)  // 0 < 0xFFFFFFFF unsigned
    << slti(a7, a3, 0)      // -1 < 0
    << xori(s2, a3, 0x555) << ori(s3, zero, -2048) << andi(s4, a3, 0x7FF)
    << auipc(s5, 1)  // pc of this instruction + 0x1000
    << ebreak();
  load(p);
  start();
  ASSERT_EQ(runToEbreak(), HartExit::kEbreak);
  EXPECT_EQ(hart_->reg(a2), 0x80000000u);
  EXPECT_EQ(hart_->reg(a3), 0xFFFFFFFFu);
  EXPECT_EQ(hart_->reg(a4), 1u);
  EXPECT_EQ(hart_->reg(a5), 0u);
  EXPECT_EQ(hart_->reg(a6), 1u);
  EXPECT_EQ(hart_->reg(a7), 1u);
  EXPECT_EQ(hart_->reg(s2), 0xFFFFFAAAu);
  EXPECT_EQ(hart_->reg(s3), 0xFFFFF800u);
  EXPECT_EQ(hart_->reg(s4), 0x7FFu);
  EXPECT_EQ(hart_->reg(s5), 0x1000u + 16u + 4u * 9u);
}

TEST_F(HartTest, DivisionByZeroAndOverflow) {
  Program p;
  p.li(a0, 0x80000000);  // INT_MIN
  p.li(a1, 0xFFFFFFFF);  // -1
  p.li(a2, 7);
  p << div(s2, a0, a1)     // overflow: INT_MIN
    << rem(s3, a0, a1)     // overflow: 0
    << div(s4, a2, zero)   // /0: -1
    << divu(s5, a2, zero)  // /0: 2^32-1
    << rem(s6, a2, zero)   // %0: dividend
    << remu(s7, a0, zero)  // %0: dividend
    << divu(t3, a0, a2)    // 0x80000000 / 7
    << rem(t4, a1, a2)     // -1 % 7 = -1 (sign of dividend)
    << div(t5, a1, a2)     // -1 / 7 = 0 (rounds toward zero)
    << ebreak();
  load(p);
  start();
  ASSERT_EQ(runToEbreak(), HartExit::kEbreak);
  EXPECT_EQ(hart_->reg(s2), 0x80000000u);
  EXPECT_EQ(hart_->reg(s3), 0u);
  EXPECT_EQ(hart_->reg(s4), 0xFFFFFFFFu);
  EXPECT_EQ(hart_->reg(s5), 0xFFFFFFFFu);
  EXPECT_EQ(hart_->reg(s6), 7u);
  EXPECT_EQ(hart_->reg(s7), 0x80000000u);
  EXPECT_EQ(hart_->reg(t3), 0x80000000u / 7u);
  EXPECT_EQ(hart_->reg(t4), 0xFFFFFFFFu);
  EXPECT_EQ(hart_->reg(t5), 0u);
}

TEST_F(HartTest, MultiplyHighVariants) {
  Program p;
  p.li(a0, 0x80000000);    // INT_MIN
  p.li(a1, 0xFFFFFFFF);    // -1 / 2^32-1
  p << mul(s2, a0, a1)     // low: 0x80000000
    << mulh(s3, a0, a1)    // INT_MIN * -1 = 2^31: high 0
    << mulhu(s4, a0, a1)   // 2^31 * (2^32-1): high 0x7FFFFFFF
    << mulhsu(s5, a0, a1)  // -2^31 * (2^32-1): high 0x80000000
    << mulhsu(s6, a1, a1)  // -1 * (2^32-1): high 0xFFFFFFFF
    << mulh(s7, a1, a1)    // 1: high 0
    << ebreak();
  load(p);
  start();
  ASSERT_EQ(runToEbreak(), HartExit::kEbreak);
  EXPECT_EQ(hart_->reg(s2), 0x80000000u);
  EXPECT_EQ(hart_->reg(s3), 0u);
  EXPECT_EQ(hart_->reg(s4), 0x7FFFFFFFu);
  EXPECT_EQ(hart_->reg(s5), 0x80000000u);
  EXPECT_EQ(hart_->reg(s6), 0xFFFFFFFFu);
  EXPECT_EQ(hart_->reg(s7), 0u);
}

TEST_F(HartTest, ShiftsUseTheLowFiveBits) {
  Program p;
  p.li(a0, 0x80000001);
  p.li(a1, 33);          // shifts by 33 shift by 1
  p.li(a2, 0xFFFFFFE0);  // shift amount 0 (low five bits)
  p << sll(s2, a0, a1) << srl(s3, a0, a1) << sra(s4, a0, a1) << sll(s5, a0, a2) << srai(s6, a0, 31)
    << srli(s7, a0, 31) << slli(t3, a0, 31) << ebreak();
  load(p);
  start();
  ASSERT_EQ(runToEbreak(), HartExit::kEbreak);
  EXPECT_EQ(hart_->reg(s2), 0x00000002u);
  EXPECT_EQ(hart_->reg(s3), 0x40000000u);
  EXPECT_EQ(hart_->reg(s4), 0xC0000000u);
  EXPECT_EQ(hart_->reg(s5), 0x80000001u);
  EXPECT_EQ(hart_->reg(s6), 0xFFFFFFFFu);
  EXPECT_EQ(hart_->reg(s7), 1u);
  EXPECT_EQ(hart_->reg(t3), 0x80000000u);
}

TEST_F(HartTest, LoadsSignAndZeroExtendAndStoresWriteTheirLanes) {
  Program p;
  p.li(s0, kData);
  p.li(a0, 0x8081F0F1);
  p << sw(a0, 0, s0) << lb(s2, 0, s0) << lbu(s3, 0, s0) << lh(s4, 2, s0) << lhu(s5, 2, s0)
    << lw(s6, 0, s0);
  p.li(a1, 0x11223344);
  p << sw(a1, 4, s0) << sb(a0, 5, s0) << sh(a0, 6, s0) << lw(s7, 4, s0) << ebreak();
  load(p);
  start();
  ASSERT_EQ(runToEbreak(), HartExit::kEbreak);
  EXPECT_EQ(hart_->reg(s2), 0xFFFFFFF1u);
  EXPECT_EQ(hart_->reg(s3), 0xF1u);
  EXPECT_EQ(hart_->reg(s4), 0xFFFF8081u);
  EXPECT_EQ(hart_->reg(s5), 0x8081u);
  EXPECT_EQ(hart_->reg(s6), 0x8081F0F1u);
  EXPECT_EQ(hart_->reg(s7), 0xF0F1F144u);
}

TEST_F(HartTest, RegisterZeroIsHardwired) {
  Program p;
  p.li(s0, kData);
  p.li(a0, 1234);
  p << sw(a0, 0, s0) << addi(zero, zero, 5) << lw(zero, 0, s0) << jal(zero, 4)
    << add(a1, zero, zero) << csrr(zero, csr::kMisa) << ebreak();
  load(p);
  start();
  ASSERT_EQ(runToEbreak(), HartExit::kEbreak);
  EXPECT_EQ(hart_->reg(zero), 0u);
  EXPECT_EQ(hart_->reg(a1), 0u);
}

TEST_F(HartTest, JumpsLinkAndClearBitZero) {
  Program p;
  p.li(ra, 0x41);  // jalr target 0x41 + 0 -> 0x40 (bit 0 cleared); rd == rs1 uses the old value
  p << jalr(ra, ra, 0);
  while (p.here() < 0x40)
    p << nop();
  p << jal(s2, 8) << ebreak() << ebreak();
  load(p);
  start();
  ASSERT_EQ(runToEbreak(), HartExit::kEbreak);
  EXPECT_EQ(hart_->pc(), 0x48u);
  EXPECT_EQ(hart_->reg(ra), 12u);
  EXPECT_EQ(hart_->reg(s2), 0x44u);
}

TEST_F(HartTest, CompressedProgram) {
  Program p;
  p.emit16(0x4fc5);  // c.li t6, 17
  p.emit16(0x1501);  // c.addi a0, -32
  p.emit16(0x856e);  // c.mv a0, s11 (s11 = 0)
  p.emit16(0x0505);  // c.addi a0, 1
  p.emit16(0x9546);  // c.add a0, a7 (a7 = 0)
  p << lui(t0, 0);
  p << addi(t0, t0, 0x20);  // t0 = 0x20
  p.emit16(0x9282);         // 0x12: c.jalr t0 -> 0x20, ra = 0x14
  p.emit16(0x9002);         // 0x14: c.ebreak (not reached)
  while (p.here() < 0x20)
    p.emit16(0x0001);
  p.emit16(0x9002);  // 0x20: c.ebreak
  load(p);
  start();
  ASSERT_EQ(runToEbreak(), HartExit::kEbreak);
  EXPECT_EQ(hart_->pc(), 0x20u);
  EXPECT_EQ(hart_->reg(t6), 17u);
  EXPECT_EQ(hart_->reg(a0), 1u);
  EXPECT_EQ(hart_->reg(ra), 0x14u);
}

TEST_F(HartTest, IllegalInstructionTrapIsPrecise) {
  Program p;
  setVector(p);
  p.li(a0, 5);
  const std::uint32_t bad = p.here();
  p << 0xFFFFFFFFu << addi(a1, a0, 1) << ebreak();
  load(p);
  loadSkippingHandler();
  start();
  ASSERT_EQ(runToEbreak(), HartExit::kEbreak);
  EXPECT_EQ(hart_->reg(s8), 1u);
  EXPECT_EQ(hart_->reg(s9), cause::kIllegal);
  EXPECT_EQ(hart_->reg(s10), bad);
  EXPECT_EQ(hart_->reg(s11), 0xFFFFFFFFu);
  EXPECT_EQ(hart_->reg(a1), 6u);
}

TEST_F(HartTest, IllegalCompressedTrapReportsTheHalfword) {
  Program p;
  setVector(p);
  const std::uint32_t bad = p.here();
  p.emit16(0x4002);  // c.lwsp x0: reserved
  p.emit16(0x0001);
  p << ebreak();
  load(p);
  loadSkippingHandler(2);
  start();
  ASSERT_EQ(runToEbreak(), HartExit::kEbreak);
  EXPECT_EQ(hart_->reg(s9), cause::kIllegal);
  EXPECT_EQ(hart_->reg(s10), bad);
  EXPECT_EQ(hart_->reg(s11), 0x4002u);
}

TEST_F(HartTest, MisalignedAccessesTrapWithoutSideEffects) {
  Program p;
  setVector(p);
  p.li(s0, kData + 1);
  p.li(a0, 77);
  p << lw(a0, 0, s0);  // misaligned load: a0 keeps 77
  p << csrr(s2, csr::kMcause) << csrr(s3, csr::kMtval);
  p.li(a1, 0x12345678);
  p << sw(a1, 1, s0);  // kData + 2: misaligned word store
  p << csrr(s4, csr::kMcause) << csrr(s5, csr::kMtval) << lh(s6, -1, s0)  // kData: aligned, ok
    << sh(a1, 0, s0)  // kData + 1: misaligned half store
    << csrr(s7, csr::kMcause) << ebreak();
  load(p);
  loadSkippingHandler();
  start();
  ASSERT_EQ(runToEbreak(), HartExit::kEbreak);
  EXPECT_EQ(hart_->reg(a0), 77u);
  EXPECT_EQ(hart_->reg(s2), cause::kLoadMisaligned);
  EXPECT_EQ(hart_->reg(s3), kData + 1);
  EXPECT_EQ(hart_->reg(s4), cause::kStoreMisaligned);
  EXPECT_EQ(hart_->reg(s5), kData + 2);
  EXPECT_EQ(hart_->reg(s6), 0u);  // nothing was stored
  EXPECT_EQ(hart_->reg(s7), cause::kStoreMisaligned);
  EXPECT_EQ(mem_.readWord(kData), 0u);
  EXPECT_EQ(mem_.readWord(kData + 4), 0u);
  EXPECT_EQ(hart_->reg(s8), 3u);
}

TEST_F(HartTest, BusErrorsBecomeAccessFaults) {
  Program p;
  setVector(p);
  p.li(s0, kUnmapped);
  p.li(a0, 9);
  p << lw(a0, 8, s0) << csrr(s2, csr::kMcause) << csrr(s3, csr::kMtval) << sb(a0, 3, s0)
    << csrr(s4, csr::kMcause) << csrr(s5, csr::kMtval) << ebreak();
  load(p);
  loadSkippingHandler();
  start();
  ASSERT_EQ(runToEbreak(), HartExit::kEbreak);
  EXPECT_EQ(hart_->reg(a0), 9u);
  EXPECT_EQ(hart_->reg(s2), cause::kLoadAccess);
  EXPECT_EQ(hart_->reg(s3), kUnmapped + 8);
  EXPECT_EQ(hart_->reg(s4), cause::kStoreAccess);
  EXPECT_EQ(hart_->reg(s5), kUnmapped + 3);
}

TEST_F(HartTest, JumpIntoUnmappedMemoryIsAFetchAccessFault) {
  Program p;
  setVector(p);
  p.li(s0, kUnmapped + 0x10);
  const std::uint32_t jump = p.here();
  p << jalr(ra, s0, 0);
  load(p);
  Program h(kHandler);
  h << csrr(s9, csr::kMcause) << csrr(s10, csr::kMepc) << csrr(s11, csr::kMtval) << ebreak();
  load(h);
  start();
  ASSERT_EQ(runToEbreak(), HartExit::kEbreak);
  EXPECT_EQ(hart_->reg(s9), cause::kFetchAccess);
  EXPECT_EQ(hart_->reg(s10), kUnmapped + 0x10);  // mepc: the target that could not be fetched
  EXPECT_EQ(hart_->reg(s11), kUnmapped + 0x10);
  EXPECT_EQ(hart_->reg(ra), jump + 4);
}

TEST_F(HartTest, ExecutingZerosIsAnIllegalInstruction) {
  Program p;
  setVector(p);
  p.li(s0, 0x3000);  // zero-filled RAM
  p << jalr(zero, s0, 0);
  load(p);
  Program h(kHandler);
  h << csrr(s9, csr::kMcause) << csrr(s10, csr::kMepc) << csrr(s11, csr::kMtval) << ebreak();
  load(h);
  start();
  ASSERT_EQ(runToEbreak(), HartExit::kEbreak);
  EXPECT_EQ(hart_->reg(s9), cause::kIllegal);
  EXPECT_EQ(hart_->reg(s10), 0x3000u);
  EXPECT_EQ(hart_->reg(s11), 0u);
}

TEST_F(HartTest, TrapLoopAtAnUnexecutableVectorIsFatalNotAHang) {
  Program p;
  setVector(p, kUnmapped);
  p << 0xFFFFFFFFu;
  load(p);
  start();
  EXPECT_EQ(hart_->run(100'000'000), HartExit::kFatal);
  EXPECT_LT(hart_->cycle(), 100u);
  EXPECT_NE(hart_->fatalMessage().find("trap vector"), std::string::npos) << hart_->fatalMessage();
}

// The runaway detector (Hart::runaway()): a handler that re-raises the trap it handles.
TEST_F(HartTest, TrapRaisedAgainInsideItsHandlerIsRunaway) {
  Program p;
  setVector(p);
  p << 0xFFFFFFFFu;
  load(p);
  Program h(kHandler);  // a "handler" that jumps back to the illegal instruction, without mret
  h << csrr(t6, csr::kMepc) << jalr(zero, t6, 0);
  load(h);
  start();
  EXPECT_EQ(hart_->run(100'000'000), HartExit::kFatal);
  EXPECT_TRUE(hart_->runaway());
  EXPECT_LT(hart_->cycle(), 100u);
  EXPECT_NE(hart_->fatalMessage().find("again while its handler runs"), std::string::npos)
      << hart_->fatalMessage();
}

TEST_F(HartTest, TrapsNestedWithoutMretBeyondTheLimitAreRunaway) {
  Program p;
  setVector(p);
  p << ecall();
  load(p);
  // Every nested trap comes from a different pc: the handler jumps to the next ecall of a table.
  constexpr std::uint32_t kTable = kHandler + 0x100;
  Program h(kHandler);
  h << addi(t5, t5, 1) << slli(t6, t5, 2) << addi(t6, t6, static_cast<std::int32_t>(kTable))
    << jalr(zero, t6, 0);
  load(h);
  Program table(kTable);
  for (unsigned i = 0; i < Hart::kMaxTrapNesting + 4; ++i)
    table << ecall();
  load(table);
  start();
  EXPECT_EQ(hart_->run(100'000'000), HartExit::kFatal);
  EXPECT_TRUE(hart_->runaway());
  EXPECT_NE(hart_->fatalMessage().find("nested 32 traps deep"), std::string::npos)
      << hart_->fatalMessage();
  EXPECT_EQ(hart_->stats().traps, Hart::kMaxTrapNesting + 1);  // the last one is taken
}

TEST_F(HartTest, FaultNeverSkippedIsATrapStorm) {
  Program p;
  setVector(p);
  p << 0xFFFFFFFFu;
  load(p);
  loadSkippingHandler(0);  // returns to the illegal instruction: it never retires
  start();
  EXPECT_EQ(hart_->run(100'000'000), HartExit::kFatal);
  EXPECT_TRUE(hart_->runaway());
  EXPECT_NE(hart_->fatalMessage().find("trap storm"), std::string::npos) << hart_->fatalMessage();
  EXPECT_EQ(hart_->stats().traps, Hart::kTrapStormLimit + 1);  // the first is not a repeat
}

TEST_F(HartTest, HandledTrapsInALoopAreProgressNotAStorm) {
  Program p;
  setVector(p);
  p.li(a0, 3 * Hart::kTrapStormLimit);
  const std::uint32_t loop = p.here();
  p << 0xFFFFFFFFu << addi(a0, a0, -1);
  p << bne(a0, zero, static_cast<std::int32_t>(loop - p.here())) << ebreak();
  load(p);
  loadSkippingHandler();
  start();
  EXPECT_EQ(runToEbreak(100'000'000), HartExit::kEbreak);
  EXPECT_FALSE(hart_->runaway());
  EXPECT_EQ(hart_->reg(s8), 3 * Hart::kTrapStormLimit);
}

TEST_F(HartTest, EcallAndEbreakTrap) {
  Program p;
  setVector(p);
  const std::uint32_t ec = p.here();
  p << ecall() << csrr(s2, csr::kMcause) << csrr(s3, csr::kMepc);
  const std::uint32_t eb = p.here();
  p << ebreak() << csrr(s4, csr::kMcause) << csrr(s5, csr::kMtval) << jal(zero, 0);
  load(p);
  loadSkippingHandler();
  start();
  hart_->setEbreakToDebugger(false);
  EXPECT_EQ(hart_->run(10'000), HartExit::kLimit);  // ends in `j .`: bounded by the limit
  EXPECT_EQ(hart_->reg(s2), cause::kEcallM);
  EXPECT_EQ(hart_->reg(s3), ec + 4);  // the handler advanced mepc past the ecall
  EXPECT_EQ(hart_->reg(s4), cause::kBreakpoint);
  EXPECT_EQ(hart_->reg(s5), eb);
}

TEST_F(HartTest, NestedTrapsSaveAndRestoreState) {
  // main: enable MIE, execute an illegal instruction. The handler saves mepc/mcause, raises an
  // ecall inside itself (nested), whose handler path returns past the ecall; the outer handler
  // restores mepc and returns past the illegal instruction. mstatus.MIE must be 1 again.
  Program p;
  setVector(p);
  p << csrrsi(zero, csr::kMstatus, 8);
  p << 0xFFFFFFFFu << csrr(s2, csr::kMstatus) << ebreak();
  load(p);
  Program h(kHandler);
  const std::uint32_t nested = kHandler + 0x80;
  h << csrr(t0, csr::kMcause);
  h.li(t1, cause::kEcallM);
  h << beq(t0, t1, static_cast<std::int32_t>(nested - (kHandler + 12)));
  h << csrr(s3, csr::kMepc) << csrr(s4, csr::kMcause) << csrr(s5, csr::kMstatus) << ecall()
    << csrr(s6, csr::kMcause)  // after the nested trap returned
    << addi(s3, s3, 4) << csrw(csr::kMepc, s3) << mret();
  while (h.here() < nested)
    h << nop();
  h << addi(s7, s7, 1) << csrr(t2, csr::kMepc) << addi(t2, t2, 4) << csrw(csr::kMepc, t2) << mret();
  load(h);
  start();
  ASSERT_EQ(runToEbreak(), HartExit::kEbreak);
  EXPECT_EQ(hart_->reg(s4), cause::kIllegal);
  EXPECT_EQ(hart_->reg(s5) & (mstatus::kMie | mstatus::kMpie), mstatus::kMpie);
  EXPECT_EQ(hart_->reg(s6), cause::kEcallM);
  EXPECT_EQ(hart_->reg(s7), 1u);
  // The nested trap set MPIE = 0 (MIE was 0 in the handler), but its mret set MPIE = 1 again,
  // so the outer mret re-enables interrupts, as the ISA specifies.
  EXPECT_EQ(hart_->reg(s2) & mstatus::kMie, mstatus::kMie);
  EXPECT_EQ(hart_->reg(s2) & mstatus::kMpp, mstatus::kMpp);
}

// A device that acknowledges interrupts: writing a cause code drops that line.
class InterruptTest : public HartTest {
 protected:
  static constexpr std::uint32_t kAck = 0x20000000;
  void SetUp() override {
    HartTest::SetUp();
    mem_.addDevice("ack", kAck, 4, nullptr, [this](std::uint32_t, unsigned, std::uint32_t v) {
      order_.push_back(v);
      lines_ &= ~(1u << (v & 31u));
      hart_->setInterruptLines(lines_);
      return true;
    });
  }
  // Handler: ack the cause code and return.
  void loadAckHandler() {
    Program h(kHandler);
    h << csrr(t0, csr::kMcause) << slli(t0, t0, 1) << srli(t0, t0, 1);
    h.li(t1, kAck);
    h << sw(t0, 0, t1) << addi(s8, s8, 1) << mret();
    load(h);
  }
  std::uint32_t lines_ = 0;
  std::vector<std::uint32_t> order_;
};

TEST_F(InterruptTest, PriorityIsExternalThenSoftwareThenTimer) {
  Program p;
  setVector(p);
  p.li(t0, irq::kAll);
  p << csrw(csr::kMie, t0) << csrrsi(zero, csr::kMstatus, 8) << nop() << ebreak();
  load(p);
  loadAckHandler();
  start();
  lines_ = irq::kAll;
  hart_->setInterruptLines(lines_);
  ASSERT_EQ(runToEbreak(), HartExit::kEbreak);
  EXPECT_EQ(order_, (std::vector<std::uint32_t>{cause::kExternalIrq, cause::kSoftwareIrq,
                                                cause::kTimerIrq}));
  EXPECT_EQ(hart_->stats().interrupts, 3u);
}

TEST_F(InterruptTest, MaskedInterruptIsNotTakenAndWfiFallsThrough) {
  Program p;
  setVector(p);
  p.li(t0, irq::kMtip);
  p << csrw(csr::kMie, t0) << wfi() << csrr(s2, csr::kMip) << ebreak();
  load(p);
  loadAckHandler();
  start();
  lines_ = irq::kMtip;
  hart_->setInterruptLines(lines_);
  ASSERT_EQ(runToEbreak(), HartExit::kEbreak);  // no kWfi: an enabled interrupt is pending
  EXPECT_EQ(hart_->reg(s2), irq::kMtip);
  EXPECT_EQ(hart_->reg(s8), 0u);  // mstatus.MIE = 0: never taken
}

TEST_F(InterruptTest, WfiSleepsUntilAnInterruptAndReturnsAfterIt) {
  Program p;
  setVector(p);
  p.li(t0, irq::kMsip);
  p << csrw(csr::kMie, t0) << csrrsi(zero, csr::kMstatus, 8);
  const std::uint32_t after_wfi = p.here() + 4;
  p << wfi() << csrr(s2, csr::kMepc) << ebreak();
  load(p);
  Program h(kHandler);
  h << csrr(s3, csr::kMepc) << csrr(s4, csr::kMcause);
  h.li(t1, kAck);
  h.li(t2, cause::kSoftwareIrq);
  h << sw(t2, 0, t1) << mret();
  load(h);
  start();
  ASSERT_EQ(hart_->run(1'000'000), HartExit::kWfi);
  EXPECT_EQ(hart_->pc(), after_wfi);
  const std::uint64_t before = hart_->cycle();
  hart_->addSleepCycles(500);
  lines_ = irq::kMsip;
  hart_->setInterruptLines(lines_);
  ASSERT_EQ(runToEbreak(), HartExit::kEbreak);
  EXPECT_EQ(hart_->reg(s3), after_wfi);
  EXPECT_EQ(hart_->reg(s4), cause::kInterrupt | cause::kSoftwareIrq);
  EXPECT_GE(hart_->cycle(), before + 500);
  EXPECT_EQ(hart_->stats().sleep_cycles, 500u);
}

TEST_F(InterruptTest, VectoredModeJumpsToBasePlusFourTimesCause) {
  Program p;
  p.li(t0, kHandler | 1u);
  p << csrw(csr::kMtvec, t0);
  p.li(t0, irq::kMtip);
  p << csrw(csr::kMie, t0) << csrrsi(zero, csr::kMstatus, 8) << nop() << ebreak();
  load(p);
  Program h(kHandler);
  for (int i = 0; i < 16; ++i)
    h << addi(s5, zero, i) << nop();  // not reached
  load(h);
  Program v(kHandler + 4 * cause::kTimerIrq);
  v.li(t1, kAck);
  v.li(t2, cause::kTimerIrq);
  v << sw(t2, 0, t1) << addi(s6, zero, 77) << mret();
  load(v);
  start();
  lines_ = irq::kMtip;
  hart_->setInterruptLines(lines_);
  ASSERT_EQ(runToEbreak(), HartExit::kEbreak);
  EXPECT_EQ(hart_->reg(s6), 77u);
  EXPECT_EQ(hart_->reg(s5), 0u);
}

TEST_F(InterruptTest, MretRestoresMieFromMpie) {
  Program p;
  setVector(p);
  p << csrrsi(zero, csr::kMstatus, 8);
  p << ecall() << csrr(s2, csr::kMstatus) << ebreak();
  load(p);
  Program h(kHandler);
  h << csrr(s3, csr::kMstatus) << csrr(t0, csr::kMepc) << addi(t0, t0, 4) << csrw(csr::kMepc, t0)
    << mret();
  load(h);
  start();
  ASSERT_EQ(runToEbreak(), HartExit::kEbreak);
  EXPECT_EQ(hart_->reg(s3) & (mstatus::kMie | mstatus::kMpie), mstatus::kMpie);
  EXPECT_EQ(hart_->reg(s2) & (mstatus::kMie | mstatus::kMpie), mstatus::kMie | mstatus::kMpie);
}

TEST_F(HartTest, CsrRules) {
  Program p;
  setVector(p);
  p << csrr(s2, csr::kMisa) << csrw(csr::kMisa, zero) << csrr(s3, csr::kMisa)  // WARL: ignored
    << csrr(s4, csr::kMhartid) << csrw(csr::kMvendorid, zero)  // read-only: illegal (s8 = 1)
    << csrr(s5, csr::kMvendorid)                               // read with x0 source: fine
    << csrr(s6, 0x7C0)                                         // absent CSR: illegal (s8 = 2)
    << csrr(s6, 0xC01);                                        // time: absent (s8 = 3)
  p.li(a0, 0x1235);
  p << csrw(csr::kMepc, a0) << csrr(s7, csr::kMepc)  // bit 0 cleared
    << csrrw(t3, csr::kMscratch, a0) << csrrw(t4, csr::kMscratch, zero);
  p.li(a1, 0xFFFFFFFF);
  p << csrw(csr::kMstatus, a1) << csrr(t5, csr::kMstatus) << csrw(csr::kMstatus, zero) << ebreak();
  load(p);
  loadSkippingHandler();
  start();
  ASSERT_EQ(runToEbreak(), HartExit::kEbreak);
  EXPECT_EQ(hart_->reg(s2), kMisaValue);
  EXPECT_EQ(hart_->reg(s3), kMisaValue);
  EXPECT_EQ(hart_->reg(s4), 0u);
  EXPECT_EQ(hart_->reg(s5), 0u);
  EXPECT_EQ(hart_->reg(s8), 3u);
  EXPECT_EQ(hart_->reg(s7), 0x1234u);
  EXPECT_EQ(hart_->reg(t3), 0u);
  EXPECT_EQ(hart_->reg(t4), 0x1235u);
  EXPECT_EQ(hart_->reg(t5), mstatus::kMie | mstatus::kMpie | mstatus::kMpp);
}

TEST_F(HartTest, CountersCountExactly) {
  // minstret: csrr minstret twice with 3 instructions in between -> difference 4.
  // mcycle: the same window costs 3 alu + 1 csr cycles with the default timing.
  Program p;
  p << csrr(s2, csr::kMinstret) << csrr(s4, csr::kMcycle) << nop() << nop() << nop()
    << csrr(s3, csr::kMinstret) << csrr(s5, csr::kMcycle);
  p.li(a0, 100);
  p << csrw(csr::kMinstret, a0) << csrr(s6, csr::kMinstret)  // the write replaces the increment
    << csrrsi(zero, csr::kMcountinhibit, 5) << csrr(s7, csr::kMcycle) << nop() << nop()
    << csrr(t3, csr::kMcycle) << csrr(t4, csr::kMinstret) << csrr(t5, csr::kMinstreth) << ebreak();
  load(p);
  start();
  ASSERT_EQ(runToEbreak(), HartExit::kEbreak);
  EXPECT_EQ(hart_->reg(s3) - hart_->reg(s2), 5u);
  EXPECT_EQ(hart_->reg(s5) - hart_->reg(s4), 3u * timing_.alu + 2u * timing_.csr);
  EXPECT_EQ(hart_->reg(s6), 100u);
  EXPECT_EQ(hart_->reg(s7), hart_->reg(t3));  // inhibited: frozen
  EXPECT_EQ(hart_->reg(t4), 102u);  // frozen after the inhibit write (which itself retired)
  EXPECT_EQ(hart_->reg(t5), 0u);
}

TEST_F(HartTest, CycleCountFollowsTheTimingTableAndMemoryLatency) {
  ram_latency_ = 3;
  timing_.fetch_hidden_cycles = 1;  // fetch stall = 3 - 1 = 2 per instruction
  mem_ = FlatMemory();
  mem_.addRam("sram", 0, kRamSize, ram_latency_);
  Program p;
  p.li(s0, kData);                  // 2 alu
  p << lw(a0, 0, s0)                // load + 3
    << sw(a0, 4, s0)                // store + 3
    << mul(a1, a0, a0)              // mul
    << div(a2, a1, s0)              // div
    << beq(zero, zero, 8)           // taken
    << nop() << bne(zero, zero, 8)  // not taken
    << jal(zero, 4) << ebreak();
  load(p);
  for (const bool dmi : {true, false}) {
    SCOPED_TRACE(dmi ? "dmi" : "interface");
    start(dmi);
    ASSERT_EQ(runToEbreak(), HartExit::kEbreak);
    const std::uint64_t fetch = 2;
    const std::uint64_t miss = 10 * 3;  // a decode miss for each instruction and the ebreak
    const std::uint64_t expected = miss + 2 * (timing_.alu + fetch) + (timing_.load + fetch + 3) +
                                   (timing_.store + fetch + 3) + (timing_.mul + fetch) +
                                   (timing_.div + fetch) + (timing_.branch_taken + fetch) +
                                   (timing_.branch_not_taken + fetch) + (timing_.jump + fetch);
    EXPECT_EQ(hart_->cycle(), expected);
    const CpuStats st = hart_->stats();
    EXPECT_EQ(st.instructions, 9u);
    EXPECT_EQ(st.stall_cycles, 6u);
    EXPECT_EQ(st.per_class[static_cast<std::size_t>(InstrClass::kBranchTaken)], 1u);
    EXPECT_EQ(st.per_class[static_cast<std::size_t>(InstrClass::kBranchNotTaken)], 1u);
    if (!dmi) {
      EXPECT_GT(mem_.interfaceAccesses(), 0u);
    }
  }
}

TEST_F(HartTest, StoresIntoCodeAreSeenWithoutFenceI) {
  // A loop body instruction is rewritten by the program itself: the next pass executes the new
  // instruction (the store invalidates the decoded entry).
  Program p;
  p.li(s2, 0);
  const std::uint32_t target = p.here();
  p << addi(s2, s2, 1);  // rewritten to addi s2, s2, 100 after the first pass
  p << addi(s3, s3, 1);
  p.li(t0, 2);
  p << beq(s3, t0, 28);  // second pass done -> exit
  p.li(t1, addi(s2, s2, 100));
  p.li(t2, target);
  p << sw(t1, 0, t2) << jal(zero, static_cast<std::int32_t>(target - (p.here())));
  p << ebreak();
  load(p);
  start();
  ASSERT_EQ(runToEbreak(), HartExit::kEbreak);
  EXPECT_EQ(hart_->reg(s2), 101u);
}

TEST_F(HartTest, FenceIPicksUpExternalCodeWrites) {
  Program p;
  const std::uint32_t target = 0x100;
  p << jal(ra, static_cast<std::int32_t>(target)) << fence_i()
    << jal(ra, static_cast<std::int32_t>(target - 8)) << ebreak();
  load(p);
  Program f(target);
  f << addi(s2, s2, 1) << jalr(zero, ra, 0);
  load(f);
  start();
  // First call executes and caches addi s2,1; then the test (another master) rewrites it before
  // the fence.i.
  ASSERT_EQ(hart_->step(), HartExit::kLimit);  // jal
  ASSERT_EQ(hart_->step(), HartExit::kLimit);  // addi (decoded + cached)
  mem_.writeWord(target, addi(s2, s2, 10));
  ASSERT_EQ(runToEbreak(), HartExit::kEbreak);
  EXPECT_EQ(hart_->reg(s2), 11u);
}

TEST_F(HartTest, TohostEndsTheRun) {
  Program p;
  p.li(s0, 0x1000);
  p.li(a0, (5u << 1) | 1u);
  p << sw(zero, 0, s0) << sw(a0, 0, s0) << addi(s2, zero, 1) << ebreak();
  load(p);
  start();
  hart_->setTohostAddress(0x1000);
  ASSERT_EQ(hart_->run(1000), HartExit::kTohost);
  EXPECT_EQ(hart_->tohostValue() >> 1, 5u);
  EXPECT_EQ(hart_->reg(s2), 0u);  // stopped right after the store
}

TEST_F(HartTest, InfiniteLoopIsBoundedByTheCycleLimit) {
  Program p;
  p << jal(zero, 0);
  load(p);
  start();
  EXPECT_EQ(hart_->run(10'000), HartExit::kLimit);
  EXPECT_GE(hart_->cycle(), 10'000u);
  EXPECT_LT(hart_->cycle(), 10'000u + timing_.jump);
}

TEST_F(HartTest, BreakpointsStopBeforeTheInstructionAndResumeOverIt) {
  Program p;
  p << addi(a0, zero, 1) << addi(a0, a0, 1) << addi(a0, a0, 1) << ebreak();
  load(p);
  start();
  hart_->addBreakpoint(4);
  ASSERT_EQ(hart_->run(1000), HartExit::kBreakpoint);
  EXPECT_EQ(hart_->pc(), 4u);
  EXPECT_EQ(hart_->reg(a0), 1u);
  ASSERT_EQ(hart_->run(1000), HartExit::kBreakpoint);  // still there without resume
  hart_->resumeOverBreakpoint();
  ASSERT_EQ(hart_->step(), HartExit::kLimit);
  EXPECT_EQ(hart_->pc(), 8u);
  EXPECT_EQ(hart_->reg(a0), 2u);
  hart_->removeBreakpoint(4);
  hart_->setPc(0);
  ASSERT_EQ(runToEbreak(), HartExit::kEbreak);
  EXPECT_EQ(hart_->reg(a0), 3u);
}

// Watchpoints stop after the access (the load's register is written, the store is in memory),
// report the kind and the first watched byte touched, and leave the cycle count of the run
// unchanged, with DMI (the fast path is left while one is set) and without.
TEST_F(HartTest, WatchpointsStopAfterTheAccessWithoutChangingCycles) {
  Program p;
  p.li(s0, kData);
  p.li(a0, 0x11223344);
  p << sw(a0, 4, s0)   // 1: write of kData+4
    << lw(a1, 8, s0)   // 2: read of kData+8
    << sb(a0, 5, s0)   // 3: byte write inside kData+4..7
    << lw(a2, 4, s0)   // 4: read of kData+4
    << addi(a3, zero, 7) << ebreak();
  load(p);
  for (const bool dmi : {true, false}) {
    SCOPED_TRACE(dmi ? "dmi" : "no dmi");
    start(dmi);
    ASSERT_EQ(runToEbreak(), HartExit::kEbreak);
    const std::uint64_t plain_cycles = hart_->cycle();
    const std::uint64_t plain_instret = hart_->instret();

    start(dmi);
    hart_->addWatchpoint(kData + 4, 4, WatchKind::kWrite);
    hart_->addWatchpoint(kData + 8, 4, WatchKind::kRead);
    std::vector<std::pair<WatchKind, std::uint32_t>> hits;
    std::vector<std::uint32_t> pcs;
    HartExit e;
    while ((e = runToEbreak()) == HartExit::kWatchpoint) {
      hits.emplace_back(hart_->watchHit().kind, hart_->watchHit().address);
      pcs.push_back(hart_->pc());
      if (hits.size() == 1) {
        std::uint32_t stored = 0;
        mem_.read(kData + 4, &stored, 4);
        EXPECT_EQ(stored, 0x11223344u);  // the store completed before the stop
      }
      if (hits.size() == 2) {
        hart_->removeWatchpoint(kData + 8, 4, WatchKind::kRead);
        hart_->addWatchpoint(kData + 6, 1, WatchKind::kAccess);
      }
    }
    ASSERT_EQ(e, HartExit::kEbreak);
    ASSERT_EQ(hits.size(), 4u);
    EXPECT_EQ(hits[0], std::make_pair(WatchKind::kWrite, kData + 4));
    EXPECT_EQ(hits[1], std::make_pair(WatchKind::kRead, kData + 8));
    EXPECT_EQ(hits[2], std::make_pair(WatchKind::kWrite, kData + 5));  // the sb, not kData+6
    EXPECT_EQ(hits[3], std::make_pair(WatchKind::kAccess, kData + 6));  // the lw of kData+4..7
    EXPECT_EQ(pcs[1], pcs[0] + 4);  // each stop is right after its instruction
    EXPECT_EQ(hart_->reg(a2), 0x11224444u);
    EXPECT_EQ(hart_->reg(a3), 7u);
    EXPECT_EQ(hart_->cycle(), plain_cycles);
    EXPECT_EQ(hart_->instret(), plain_instret);
    EXPECT_FALSE(hart_->removeWatchpoint(kData + 8, 4, WatchKind::kRead));
  }
}

TEST_F(HartTest, BreakRequestFromADeviceStopsAfterTheInstruction) {
  mem_.addDevice("dev", 0x20000000, 4, nullptr, [this](std::uint32_t, unsigned, std::uint32_t) {
    hart_->requestBreak();
    return true;
  });
  Program p;
  p.li(s0, 0x20000000);
  p << sw(zero, 0, s0) << addi(a0, zero, 1) << ebreak();
  load(p);
  start();
  ASSERT_EQ(hart_->run(1000), HartExit::kBreak);
  EXPECT_EQ(hart_->pc(), 12u);
  EXPECT_EQ(hart_->reg(a0), 0u);
  ASSERT_EQ(hart_->run(1000), HartExit::kEbreak);
  EXPECT_EQ(hart_->reg(a0), 1u);
}

TEST_F(HartTest, ExecutionFromADeviceRegionIsNotCached) {
  // Code fetched from a device region is fetched again on every execution.
  std::uint32_t word = addi(a0, a0, 1);
  int fetches = 0;
  mem_.addDevice(
      "rom", 0x20000000, 8,
      [&](std::uint32_t off, unsigned size, std::uint32_t& v) {
        ++fetches;
        const std::uint32_t w = off < 4 ? word : jalr(zero, ra, 0);
        EXPECT_EQ(size, 4u);
        v = w;
        return true;
      },
      nullptr);
  Program p;
  p.li(s0, 0x20000000);
  p << jalr(ra, s0, 0) << jalr(ra, s0, 0) << ebreak();
  load(p);
  start();
  ASSERT_EQ(runToEbreak(), HartExit::kEbreak);
  EXPECT_EQ(hart_->reg(a0), 2u);
  EXPECT_EQ(fetches, 4);  // 2 calls x 2 instructions (aligned word fetches)
}

TEST(CpuTiming, ValidateRejectsZeroCost) {
  CpuTiming t;
  t.div = 0;
  EXPECT_THROW(t.validate(), std::invalid_argument);
  CpuConfig c;
  c.quantum_cycles = 0;
  EXPECT_THROW(c.validate(), std::invalid_argument);
}

}  // namespace
}  // namespace gleanmer::cpu
