// Kernel-free tests of two Hart options: misaligned loads/stores split into aligned pieces
// (CpuConfig::misaligned = split, docs/decisions/0031-misaligned-split-option.md) and PMP for
// the machine-mode-only hart (docs/decisions/0032-pmp.md).
#include <gtest/gtest.h>

#include <cstring>
#include <memory>
#include <stdexcept>
#include <utility>
#include <vector>

#include "gleanmer/cpu/flat_memory.h"
#include "gleanmer/cpu/hart.h"
#include "rv_asm.h"

namespace gleanmer::cpu {
namespace {

using namespace gleanmer::cpu::test;  // NOLINT: the encoder's mnemonics read like assembly

constexpr std::uint32_t kRamSize = 0x8000;
constexpr std::uint32_t kHandler = 0x400;
constexpr std::uint32_t kData = 0x2000;
constexpr std::uint32_t kDevice = 0x40000000;

class HartOptionTest : public ::testing::Test {
 protected:
  void SetUp() override { resetMemory(0); }
  void resetMemory(std::uint32_t latency) {
    mem_ = FlatMemory();
    mem_.addRam("sram", 0, kRamSize, latency);
  }
  void load(const Program& p) { mem_.write(p.base(), p.bytes().data(), p.bytes().size()); }
  Hart& start(bool dmi, MisalignedMode mode = MisalignedMode::kSplit) {
    hart_ = std::make_unique<Hart>(timing_, mem_, 0, 0);
    hart_->setMisalignedMode(mode);
    mem_.connect(*hart_, dmi);
    hart_->setEbreakToDebugger(true);
    return *hart_;
  }
  HartExit runToEbreak(std::uint64_t limit = 1'000'000) {
    HartExit e;
    do {
      e = hart_->run(limit);
    } while (e == HartExit::kBreak);
    return e;
  }
  // Records mcause/mepc/mtval in s9/s10/s11, counts traps in s8 and resumes after the trapping
  // instruction (4 bytes), or at ra for an instruction fetch fault (a jalr into a region).
  void loadHandler() {
    Program h(kHandler);
    h << csrr(s9, csr::kMcause) << csrr(s10, csr::kMepc) << csrr(s11, csr::kMtval)
      << addi(s8, s8, 1) << addi(t6, zero, static_cast<std::int32_t>(cause::kFetchAccess))
      << bne(s9, t6, 12) << csrw(csr::kMepc, ra) << mret() << addi(t6, s10, 4)
      << csrw(csr::kMepc, t6) << mret();
    load(h);
  }
  void setVector(Program& p) {
    p.li(t0, kHandler);
    p << csrw(csr::kMtvec, t0);
  }

  CpuTiming timing_;
  FlatMemory mem_;
  std::unique_ptr<Hart> hart_;
};

// ---------------------------------------------------------------------------------------------
// Misaligned split
// ---------------------------------------------------------------------------------------------

TEST_F(HartOptionTest, SplitLoadsReturnTheBytesAtEveryOffset) {
  // Bytes kData + i = 0x80 + i (the high bit set: sign extension shows).
  std::vector<std::uint8_t> bytes(16);
  for (unsigned i = 0; i < bytes.size(); ++i)
    bytes[i] = static_cast<std::uint8_t>(0x80 + i);
  mem_.write(kData, bytes.data(), bytes.size());
  auto le = [&](unsigned off, unsigned n) {
    std::uint32_t v = 0;
    for (unsigned k = 0; k < n; ++k)
      v |= std::uint32_t{bytes[off + k]} << (8 * k);
    return v;
  };
  auto sext16 = [](std::uint32_t v) {
    return static_cast<std::uint32_t>(static_cast<std::int32_t>(static_cast<std::int16_t>(v)));
  };
  Program p;
  p.li(s0, kData);
  p << lw(a0, 1, s0) << lw(a1, 2, s0) << lw(a2, 3, s0)  // cross the word at kData + 4
    << lh(a3, 1, s0)                                    // inside a word (lanes 1..2)
    << lh(a4, 3, s0) << lhu(a5, 3, s0)                  // cross the word
    << lhu(a6, 5, s0) << lw(a7, 7, s0) << ebreak();
  load(p);
  for (const bool dmi : {true, false}) {
    SCOPED_TRACE(dmi ? "dmi" : "interface");
    start(dmi);
    ASSERT_EQ(runToEbreak(), HartExit::kEbreak);
    EXPECT_EQ(hart_->reg(a0), le(1, 4));
    EXPECT_EQ(hart_->reg(a1), le(2, 4));
    EXPECT_EQ(hart_->reg(a2), le(3, 4));
    EXPECT_EQ(hart_->reg(a3), sext16(le(1, 2)));
    EXPECT_EQ(hart_->reg(a4), sext16(le(3, 2)));
    EXPECT_EQ(hart_->reg(a5), le(3, 2));
    EXPECT_EQ(hart_->reg(a6), le(5, 2));
    EXPECT_EQ(hart_->reg(a7), le(7, 4));
    EXPECT_EQ(hart_->stats().traps, 0u);
  }
}

TEST_F(HartOptionTest, SplitStoresWriteExactlyTheirBytes) {
  Program p;
  p.li(s0, kData);
  p.li(a0, 0x11223344);
  p.li(a1, 0xAABBCCDD);
  p << sw(a0, 1, s0)   // kData+1..4 (bytes 1..3 of one word, byte 0 of the next)
    << sh(a1, 11, s0)  // kData+11..12 (crosses)
    << sh(a1, 17, s0)  // kData+17..18 (lanes 1..2 of one word)
    << sw(a1, 22, s0)  // kData+22..25 (two halfwords)
    << sw(a0, 27, s0)  // kData+27..30 (byte 3, then bytes 0..2)
    << ebreak();
  load(p);
  for (const bool dmi : {true, false}) {
    SCOPED_TRACE(dmi ? "dmi" : "interface");
    std::vector<std::uint8_t> fill(32, 0xEE);
    mem_.write(kData, fill.data(), fill.size());
    start(dmi);
    ASSERT_EQ(runToEbreak(), HartExit::kEbreak);
    std::vector<std::uint8_t> expected(32, 0xEE);
    auto put = [&](unsigned off, std::uint32_t v, unsigned n) {
      for (unsigned k = 0; k < n; ++k)
        expected[off + k] = static_cast<std::uint8_t>(v >> (8 * k));
    };
    put(1, 0x11223344, 4);
    put(11, 0xCCDD, 2);
    put(17, 0xCCDD, 2);
    put(22, 0xAABBCCDD, 4);
    put(27, 0x11223344, 4);
    std::vector<std::uint8_t> got(32);
    mem_.read(kData, got.data(), got.size());
    EXPECT_EQ(got, expected);
  }
}

TEST_F(HartOptionTest, EachSplitPieceCostsItsOwnBusLatency) {
  // RAM latency 3: a misaligned access that crosses a word costs one more load/store issue and
  // one more latency than the aligned one; one that stays inside a word costs the same.
  resetMemory(3);
  auto cyclesFor = [&](std::uint32_t base, bool dmi) {
    Program p;
    p.li(s0, base);
    p << lw(a0, 1, s0)  // crosses when base is aligned
      << lh(a1, 1, s0)  // inside a word
      << sw(a0, 6, s0)  // crosses (kData + 6..9)
      << sh(a1, 9, s0)  // inside a word
      << ebreak();
    load(p);
    start(dmi);
    EXPECT_EQ(runToEbreak(), HartExit::kEbreak);
    return std::make_pair(hart_->cycle(), hart_->stats().stall_cycles);
  };
  for (const bool dmi : {true, false}) {
    SCOPED_TRACE(dmi ? "dmi" : "interface");
    const auto split = cyclesFor(kData, dmi);
    Program q;
    q.li(s0, kData);
    q << lw(a0, 0, s0) << lh(a1, 2, s0) << sw(a0, 8, s0) << sh(a1, 10, s0) << ebreak();
    load(q);
    start(dmi);
    ASSERT_EQ(runToEbreak(), HartExit::kEbreak);
    const std::uint64_t aligned = hart_->cycle();
    EXPECT_EQ(split.first, aligned + (timing_.load + 3) + (timing_.store + 3));
    EXPECT_EQ(split.second, hart_->stats().stall_cycles + 6u);
  }
}

TEST_F(HartOptionTest, TrapModeStillRaisesTheMisalignedException) {
  Program p;
  setVector(p);
  p.li(s0, kData + 1);
  p << lw(a0, 0, s0) << ebreak();
  load(p);
  loadHandler();
  start(true, MisalignedMode::kTrap);
  ASSERT_EQ(runToEbreak(), HartExit::kEbreak);
  EXPECT_EQ(hart_->reg(s9), cause::kLoadMisaligned);
  EXPECT_EQ(hart_->reg(s11), kData + 1);
}

TEST_F(HartOptionTest, SplitPieceFaultRaisesAccessFaultWithTheOriginalAddress) {
  // The RAM ends at 0x8000: the second piece of each access is a bus error.
  Program p;
  setVector(p);
  p.li(s0, kRamSize - 2);
  p.li(a0, 0x55);
  p.li(a1, 0x11223344);
  p << lw(a0, -1, s0)  // 0x7FFD..0x8000: load fault, a0 keeps 0x55
    << addi(s2, s9, 0) << addi(s3, s11, 0)
    << sw(a1, 0, s0)  // 0x7FFE..0x8001: the first piece is written, the second faults
    << addi(s4, s9, 0) << addi(s5, s11, 0) << ebreak();
  load(p);
  loadHandler();
  for (const bool dmi : {true, false}) {
    SCOPED_TRACE(dmi ? "dmi" : "interface");
    mem_.writeWord(kRamSize - 4, 0);
    start(dmi);
    ASSERT_EQ(runToEbreak(), HartExit::kEbreak);
    EXPECT_EQ(hart_->reg(a0), 0x55u);
    EXPECT_EQ(hart_->reg(s2), cause::kLoadAccess);
    EXPECT_EQ(hart_->reg(s3), kRamSize - 3);
    EXPECT_EQ(hart_->reg(s4), cause::kStoreAccess);
    EXPECT_EQ(hart_->reg(s5), kRamSize - 2);
    EXPECT_EQ(mem_.readWord(kRamSize - 4), 0x33440000u);  // bytes 0x7FFE..0x7FFF
    EXPECT_EQ(hart_->reg(s8), 2u);
  }
}

TEST_F(HartOptionTest, SplitAccessToADeviceUsesNaturallyAlignedPieces) {
  std::vector<std::pair<std::uint32_t, unsigned>> reads;
  mem_.addDevice(
      "dev", kDevice, 0x100,
      [&](std::uint32_t off, unsigned size, std::uint32_t& v) {
        reads.emplace_back(off, size);
        v = 0x0101u * (off + 1);
        return true;
      },
      nullptr);
  Program p;
  setVector(p);
  p.li(s0, kDevice);
  p << lw(a0, 2, s0)  // halfwords at 2 and 4
    << lh(a1, 1, s0)  // lanes 1..2 of one word: the device has no byte enables -> access fault
    << ebreak();
  load(p);
  loadHandler();
  start(true);
  ASSERT_EQ(runToEbreak(), HartExit::kEbreak);
  EXPECT_EQ(reads, (std::vector<std::pair<std::uint32_t, unsigned>>{{2, 2}, {4, 2}}));
  EXPECT_EQ(hart_->reg(a0), (0x0505u << 16) | 0x0303u);
  EXPECT_EQ(hart_->reg(s9), cause::kLoadAccess);
  EXPECT_EQ(hart_->reg(s11), kDevice + 1);
}

TEST_F(HartOptionTest, SplitStoreIntoCodeInvalidatesTheDecodedInstruction) {
  // Code at 0x1000: addi a0, a0, 1; jalr zero, ra. Called once (decoded and cached), patched by
  // one misaligned word store at 0x1001 (bytes 1..3 of the addi, whose imm is in bits 31:20, and
  // byte 0 of the jalr, unchanged), called again: the new instruction must run.
  const std::uint32_t new_insn = addi(a0, a0, 16);
  const std::uint32_t ret = jalr(zero, ra, 0);
  Program code(0x1000);
  code << addi(a0, a0, 1) << ret;
  Program m;
  m.li(t1, 0x1000);
  m.li(s0, 0x1001);
  m.li(a1, (new_insn >> 8) | ((ret & 0xFFu) << 24));
  m << jalr(ra, t1, 0) << sw(a1, 0, s0) << jalr(ra, t1, 0) << ebreak();
  load(m);
  for (const bool dmi : {true, false}) {
    SCOPED_TRACE(dmi ? "dmi" : "interface");
    load(code);
    start(dmi);
    ASSERT_EQ(runToEbreak(), HartExit::kEbreak);
    EXPECT_EQ(mem_.readWord(0x1000), new_insn);
    EXPECT_EQ(hart_->reg(a0), 1u + 16u);
  }
}

// ---------------------------------------------------------------------------------------------
// PMP
// ---------------------------------------------------------------------------------------------

TEST_F(HartOptionTest, PmpAddrGranularityIsDetectableAsInThePrivilegedSpec) {
  // Write 0 to pmpcfg0, all ones to pmpaddr0, read back: the lowest set bit is G.
  for (const std::uint32_t g : {0u, 1u, 2u, 5u}) {
    SCOPED_TRACE(g);
    Program p;
    p.li(t0, 0xFFFFFFFF);
    p << csrw(csr::kPmpcfg0, zero) << csrw(csr::kPmpaddr0, t0) << csrr(a0, csr::kPmpaddr0);
    // NAPOT: bits G-2..0 read as ones; OFF again: bits G-1..0 read as zero, the stored bits stay.
    p.li(t1, pmp::kNapot);
    p << csrrs(zero, csr::kPmpcfg0, t1) << csrr(a1, csr::kPmpaddr0)
      << csrrc(zero, csr::kPmpcfg0, t1) << csrr(a2, csr::kPmpaddr0) << ebreak();
    load(p);
    start(true);
    hart_->configurePmp(16, g);
    ASSERT_EQ(runToEbreak(), HartExit::kEbreak);
    const std::uint32_t low = g == 0 ? 0u : (1u << g) - 1u;
    EXPECT_EQ(hart_->reg(a0), 0xFFFFFFFFu & ~low);
    EXPECT_EQ(hart_->reg(a1), 0xFFFFFFFFu);
    EXPECT_EQ(hart_->reg(a2), 0xFFFFFFFFu & ~low);
  }
}

TEST_F(HartOptionTest, PmpCfgFieldsAreWarl) {
  Program p;
  // Entry 0: R=0 W=1 (reserved: W dropped), bits 5..6 (reserved: dropped); entry 1: NA4 with
  // G = 2 (not selectable: NAPOT); entry 2: RWX TOR.
  p.li(t0, (0x0Fu << 16) | (pmp::kNa4 << 8) | (0x60u | pmp::kW | pmp::kX));
  p << csrw(csr::kPmpcfg0, t0) << csrr(a0, csr::kPmpcfg0);
  // Only 6 entries: pmpaddr6.. and pmpcfg1's upper half read as zero. (pmpaddr5 is written
  // before pmpcfg1 locks entries 4 and 5.)
  p.li(t0, 0xFFFFFFFF);
  p << csrw(csr::kPmpaddr0 + 6, t0) << csrr(a2, csr::kPmpaddr0 + 6) << csrw(csr::kPmpaddr0 + 5, t0)
    << csrw(csr::kPmpcfg0 + 1, t0) << csrr(a1, csr::kPmpcfg0 + 1) << csrr(a3, csr::kPmpaddr0 + 5)
    << csrr(a4, csr::kPmpcfg0 + 2) << csrr(a5, 0x3C0) << ebreak();
  load(p);
  start(true);
  hart_->configurePmp(6, 2);
  ASSERT_EQ(runToEbreak(), HartExit::kEbreak);
  EXPECT_EQ(hart_->reg(a0), (0x0Fu << 16) | (std::uint32_t{pmp::kNapot} << 8) | pmp::kX);
  // Entries 4 and 5 exist (pmpcfg1 bytes 0..1): L|A|X|W|R = 0x9F each; NA4 -> NAPOT is already
  // the value written (A = 3).
  EXPECT_EQ(hart_->reg(a1), 0x9F9Fu);
  EXPECT_EQ(hart_->reg(a2), 0u);
  EXPECT_EQ(hart_->reg(a3), 0xFFFFFFFFu);  // entry 5 is NAPOT: low bit reads as one anyway
  EXPECT_EQ(hart_->reg(a4), 0u);
  EXPECT_EQ(hart_->reg(a5), 0u);
}

TEST_F(HartOptionTest, LockedEntriesCannotBeRewritten) {
  Program p;
  p.li(t0, 0x1000 >> 2);
  p << csrw(csr::kPmpaddr0, t0);
  p.li(t0, 0x2000 >> 2);
  p << csrw(csr::kPmpaddr0 + 1, t0);
  // Entry 1: locked TOR [0x1000, 0x2000) RWX: pmpcfg1 and pmpaddr1 are locked, and so is pmpaddr0
  // (the bottom of a locked TOR range).
  p.li(t0, std::uint32_t{pmp::kL | pmp::kTor | pmp::kR | pmp::kW | pmp::kX} << 8);
  p << csrw(csr::kPmpcfg0, t0);
  p.li(t1, 0x7777);
  p << csrw(csr::kPmpaddr0, t1) << csrw(csr::kPmpaddr0 + 1, t1) << csrw(csr::kPmpcfg0, zero)
    << csrr(a0, csr::kPmpaddr0) << csrr(a1, csr::kPmpaddr0 + 1) << csrr(a2, csr::kPmpcfg0)
    << csrw(csr::kPmpaddr0 + 2, t1) << csrr(a3, csr::kPmpaddr0 + 2) << ebreak();
  load(p);
  start(true);
  ASSERT_EQ(runToEbreak(), HartExit::kEbreak);
  EXPECT_EQ(hart_->reg(a0), 0x1000u >> 2);
  EXPECT_EQ(hart_->reg(a1), 0x2000u >> 2);
  EXPECT_EQ(hart_->reg(a2), std::uint32_t{pmp::kL | pmp::kTor | 7u} << 8);
  EXPECT_EQ(hart_->reg(a3), 0x7777u);
  EXPECT_TRUE(hart_->pmpEnforcing());
  // A reset unlocks (priv. spec: A and L reset to 0).
  hart_->reset(0);
  EXPECT_FALSE(hart_->pmpEnforcing());
  EXPECT_EQ(hart_->readCsr(csr::kPmpcfg0), 0u);
}

// Regions (G = 0):
//   entry 0: NAPOT [kData, kData + 0x100), locked, R only
//   entry 1: NA4 at kData + 0x200, locked, no permission
//   entry 2: OFF, pmpaddr = 0x3000 >> 2 (bottom of entry 3)
//   entry 3: TOR [0x3000, 0x3100), locked, R W (no X)
//   entry 4: NAPOT everything, not locked, no permission (M-mode ignores it)
Program pmpSetup() {
  Program p;
  p.li(t0, (kData >> 2) | ((0x100 >> 3) - 1));
  p << csrw(csr::kPmpaddr0, t0);
  p.li(t0, (kData + 0x200) >> 2);
  p << csrw(csr::kPmpaddr0 + 1, t0);
  p.li(t0, 0x3000 >> 2);
  p << csrw(csr::kPmpaddr0 + 2, t0);
  p.li(t0, 0x3100 >> 2);
  p << csrw(csr::kPmpaddr0 + 3, t0);
  p.li(t0, 0xFFFFFFFF);
  p << csrw(csr::kPmpaddr0 + 4, t0);
  p.li(t0, pmp::kNapot);
  p << csrw(csr::kPmpcfg0 + 1, t0);
  p.li(t0, (std::uint32_t{pmp::kL | pmp::kTor | pmp::kR | pmp::kW} << 24) |
               (std::uint32_t{pmp::kL | pmp::kNa4} << 8) | (pmp::kL | pmp::kNapot | pmp::kR));
  p << csrw(csr::kPmpcfg0, t0);
  return p;
}

TEST_F(HartOptionTest, LockedEntriesDenyMachineModeAccessesPrecisely) {
  Program code(0x3000);
  code << addi(a7, a7, 1) << jalr(zero, ra, 0);
  load(code);
  Program p;
  setVector(p);
  p.li(s0, kData);
  p.li(s1, 0x3000);
  p.li(a0, 0x5A5A);
  // Before PMP: the store fills the DMI fast window, the call decodes and caches 0x3000.
  p << sw(a0, 0, s0) << jalr(ra, s1, 0);
  Program setup = pmpSetup();
  for (std::size_t i = 0; i < setup.bytes().size(); i += 4) {
    std::uint32_t w;
    std::memcpy(&w, &setup.bytes()[i], 4);
    p << w;
  }
  p.li(a1, 0x1111);
  p << sw(a1, 4, s0)                                         // entry 0 is read-only: store fault
    << addi(s2, s9, 0) << addi(s3, s11, 0) << lw(a2, 0, s0)  // read allowed: 0x5A5A
    << lw(a3, 0x200, s0)                                     // entry 1: no R: load fault
    << addi(s4, s9, 0) << addi(s5, s11, 0) << lw(a4, 0x204, s0)  // outside entry 1: fine
    << jalr(ra, s1, 0)  // entry 3: no X: fetch fault at 0x3000
    << addi(s6, s9, 0) << addi(s7, s11, 0) << sw(a1, 0x10, s1)
    << lw(a5, 0x10, s1)  // entry 3: R W allowed
    << ebreak();
  load(p);
  loadHandler();
  for (const bool dmi : {true, false}) {
    SCOPED_TRACE(dmi ? "dmi" : "interface");
    mem_.writeWord(kData + 4, 0);
    start(dmi);
    ASSERT_EQ(runToEbreak(), HartExit::kEbreak);
    EXPECT_TRUE(hart_->pmpEnforcing());
    EXPECT_EQ(hart_->reg(a7), 1u);  // the call before PMP only
    EXPECT_EQ(hart_->reg(s2), cause::kStoreAccess);
    EXPECT_EQ(hart_->reg(s3), kData + 4);
    EXPECT_EQ(mem_.readWord(kData + 4), 0u);
    EXPECT_EQ(hart_->reg(a2), 0x5A5Au);
    EXPECT_EQ(hart_->reg(s4), cause::kLoadAccess);
    EXPECT_EQ(hart_->reg(s5), kData + 0x200);
    EXPECT_EQ(hart_->reg(a3), 0u);
    EXPECT_EQ(hart_->reg(s6), cause::kFetchAccess);
    EXPECT_EQ(hart_->reg(s7), 0x3000u);
    EXPECT_EQ(hart_->reg(a5), 0x1111u);
    EXPECT_EQ(hart_->reg(s8), 3u);
    EXPECT_FALSE(hart_->pmpAllows(kData, 4, AccessType::kStore));
    EXPECT_TRUE(hart_->pmpAllows(kData + 0xFC, 4, AccessType::kLoad));
    EXPECT_TRUE(hart_->pmpAllows(kData + 0x100, 4, AccessType::kStore));  // entry 4: unlocked
    EXPECT_FALSE(hart_->pmpAllows(0x30FC, 4, AccessType::kFetch));
    EXPECT_TRUE(hart_->pmpAllows(0x3100, 4, AccessType::kFetch));
    EXPECT_TRUE(hart_->pmpAllows(0x2FFC, 4, AccessType::kFetch));
  }
}

TEST_F(HartOptionTest, SplitPiecesAreCheckedSeparately) {
  // Entry 0: locked NA4 at kData + 4 without permissions; a misaligned word load at kData + 2
  // touches it with its second piece: load access fault, mtval = the access's address.
  Program p;
  setVector(p);
  p.li(t0, (kData + 4) >> 2);
  p << csrw(csr::kPmpaddr0, t0);
  p.li(t0, pmp::kL | pmp::kNa4);
  p << csrw(csr::kPmpcfg0, t0);
  p.li(s0, kData);
  p << lw(a0, 2, s0) << lh(a1, 1, s0) << ebreak();
  load(p);
  loadHandler();
  mem_.writeWord(kData, 0x44332211);
  start(true);
  ASSERT_EQ(runToEbreak(), HartExit::kEbreak);
  EXPECT_EQ(hart_->reg(s9), cause::kLoadAccess);
  EXPECT_EQ(hart_->reg(s11), kData + 2);
  EXPECT_EQ(hart_->reg(a0), 0u);
  EXPECT_EQ(hart_->reg(a1), 0x3322u);  // inside the first word: allowed
  EXPECT_EQ(hart_->reg(s8), 1u);
}

TEST_F(HartOptionTest, NoPmpEntriesReadAsZero) {
  Program p;
  p.li(t0, 0xFFFFFFFF);
  p << csrw(csr::kPmpaddr0, t0) << csrr(a0, csr::kPmpaddr0) << csrw(csr::kPmpcfg0, t0)
    << csrr(a1, csr::kPmpcfg0) << ebreak();
  load(p);
  start(true);
  hart_->configurePmp(0, 0);
  ASSERT_EQ(runToEbreak(), HartExit::kEbreak);
  EXPECT_EQ(hart_->reg(a0), 0u);
  EXPECT_EQ(hart_->reg(a1), 0u);
  EXPECT_FALSE(hart_->pmpEnforcing());
}

TEST(PmpConfig, ValidateRejectsOutOfRange) {
  CpuConfig c;
  c.pmp.entries = 17;
  EXPECT_THROW(c.validate(), std::invalid_argument);
  c.pmp.entries = 16;
  c.pmp.granularity = 30;
  EXPECT_THROW(c.validate(), std::invalid_argument);
  EXPECT_EQ(parseMisalignedMode("split"), MisalignedMode::kSplit);
  EXPECT_EQ(parseMisalignedMode("trap"), MisalignedMode::kTrap);
  EXPECT_THROW(parseMisalignedMode("emulate"), std::invalid_argument);
}

}  // namespace
}  // namespace gleanmer::cpu
