// SystemC tests of CpuCore on the CPU test bench (AxiRouter + Sram + devices + Clint). Each TEST
// elaborates its own bench (ctest runs one process per TEST).
#include "gleanmer/cpu/cpu_core.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <memory>
#include <sstream>
#include <string>
#include <systemc>

#include "cpu_testbench.h"
#include "gleanmer/cpu/flat_memory.h"
#include "gleanmer/memory_map.h"
#include "rv_asm.h"

namespace gleanmer::cpu {
namespace {

using namespace gleanmer::cpu::test;  // NOLINT: assembler mnemonics
using testbench::Testbench;
using testbench::TestbenchConfig;

constexpr std::uint32_t kHandler = 0x400;

void loadProgram(Testbench& tb, const Program& p) {
  tb.write(p.base(), p.bytes().data(), p.bytes().size());
}

void exitWith(Program& p, Reg value) {
  p.li(t6, GLEANMER_SIMCTRL_BASE + GLEANMER_SIMCTRL_EXIT);
  p << sw(value, 0, t6) << jal(zero, 0);
}

TEST(CpuCore, ExitRegisterStopsAtTheExactSimulatedTime) {
  TestbenchConfig cfg;
  Testbench tb("tb", cfg);
  Program p;
  p.li(a0, 42);
  exitWith(p, a0);
  loadProgram(tb, p);
  sc_core::sc_start();
  EXPECT_EQ(tb.cpu().stopReason(), StopReason::kExitRegister);
  EXPECT_EQ(tb.cpu().exitCode(), 42);
  const CpuStats& s = tb.cpu().stats();
  EXPECT_EQ(s.instructions, 5u);
  EXPECT_EQ(sc_core::sc_time_stamp(), tb.clock().cycles(s.cycles));
  EXPECT_EQ(s.device_accesses, 1u);
}

TEST(CpuCore, ConsolePrintsLines) {
  TestbenchConfig cfg;
  Testbench tb("tb", cfg);
  Program p;
  p.li(s0, GLEANMER_CONSOLE_BASE + GLEANMER_CONSOLE_TX);
  for (const char c : std::string("hi\nok\n")) {
    p << addi(a0, zero, c) << sw(a0, 0, s0);
  }
  exitWith(p, zero);
  loadProgram(tb, p);
  sc_core::sc_start();
  EXPECT_EQ(tb.consoleLines(), (std::vector<std::string>{"hi", "ok"}));
}

// The same program on the kernel-free Hart with a FlatMemory whose latencies equal the bus's
// (router single beat 2 + target 1 = 3 cycles): the SystemC CPU must count exactly the same
// cycles, with DMI on or off and for any quantum.
Program invarianceProgram() {
  Program p;
  p.li(s0, 0x2000);
  p.li(s1, GLEANMER_GLB_BASE);
  p.li(t0, 150);
  const std::uint32_t loop = p.here();
  p << lw(a0, 0, s0) << addi(a0, a0, 3) << sw(a0, 0, s0) << lw(a1, 0, s1) << add(a1, a1, a0)
    << sw(a1, 4, s1) << lw(a1, 4, s1) << sw(a1, 0, s1) << mul(a2, a1, a0) << divu(a3, a2, t0)
    << andi(a4, a3, 1);
  p << beq(a4, zero, 8) << addi(s2, s2, 1);
  p << addi(t0, t0, -1);
  p << bne(t0, zero, p.to(loop));
  p << andi(a5, s2, 0x3f);
  exitWith(p, a5);
  return p;
}

struct Reference {
  std::uint64_t cycles;
  std::uint64_t instructions;
  std::uint32_t code;
};

// One access through the default router and a 1-cycle memory: arbitration 1 + address phase 1
// + beat 1 + response 1 + latency 1.
constexpr std::uint32_t kBusAccessCycles = 5;

Reference runReference(const Program& p, MisalignedMode mode = MisalignedMode::kTrap) {
  FlatMemory mem;
  mem.addRam("sram", GLEANMER_SRAM_BASE, GLEANMER_SRAM_SIZE, kBusAccessCycles);
  mem.addRam("glb", GLEANMER_GLB_BASE, GLEANMER_GLB_SIZE, kBusAccessCycles);
  std::unique_ptr<Hart> hart;
  std::uint32_t code = 0xFFFFFFFF;
  mem.addDevice(
      "simctrl", GLEANMER_SIMCTRL_BASE, 4, nullptr,
      [&](std::uint32_t, unsigned, std::uint32_t v) {
        code = v;
        hart->requestBreak();
        return true;
      },
      kBusAccessCycles);
  mem.write(p.base(), p.bytes().data(), p.bytes().size());
  hart = std::make_unique<Hart>(CpuTiming{}, mem);
  hart->setMisalignedMode(mode);
  mem.connect(*hart, true);
  while (code == 0xFFFFFFFF)
    hart->run(hart->cycle() + 1'000'000);
  return Reference{hart->cycle(), hart->instret(), code};
}

class CpuCoreInvariance : public ::testing::TestWithParam<std::tuple<bool, std::uint64_t>> {};

TEST_P(CpuCoreInvariance, CyclesEqualTheKernelFreeReference) {
  const auto [dmi, quantum] = GetParam();
  const Program p = invarianceProgram();
  const Reference ref = runReference(p);
  TestbenchConfig cfg;
  cfg.cpu.dmi = dmi;
  cfg.cpu.quantum_cycles = quantum;
  Testbench tb("tb", cfg);
  loadProgram(tb, p);
  std::ostringstream trace;  // the transactions that passed the router
  tb.router().setTrace(&trace);
  sc_core::sc_start();
  ASSERT_EQ(tb.cpu().stopReason(), StopReason::kExitRegister);
  EXPECT_EQ(static_cast<std::uint32_t>(tb.cpu().exitCode()), ref.code);
  EXPECT_EQ(tb.cpu().stats().cycles, ref.cycles);
  EXPECT_EQ(tb.cpu().stats().instructions, ref.instructions);
  EXPECT_EQ(sc_core::sc_time_stamp(), tb.clock().cycles(ref.cycles));
  const std::string lines = trace.str();
  const auto passed = static_cast<std::uint64_t>(std::count(lines.begin(), lines.end(), '\n'));
  const auto& bus = tb.router().masterStats(0);
  // The statistics count every SRAM and GLB data access, DMI or not: the figures do not
  // depend on DMI.
  EXPECT_GE(bus.transactions, 150u * 6u);
  if (dmi) {
    // Only the first SRAM fetch/load/store and the GLB (no DMI) accesses used the router.
    EXPECT_LT(passed, 150u * 5u);
  } else {
    EXPECT_EQ(passed, bus.transactions);
  }
}

INSTANTIATE_TEST_SUITE_P(DmiAndQuanta, CpuCoreInvariance,
                         ::testing::Combine(::testing::Bool(),
                                            ::testing::Values(1, 7, 100, 12500, 125000)),
                         [](const auto& param_info) {
                           return std::string(std::get<0>(param_info.param) ? "dmi" : "nodmi") +
                                  "_q" + std::to_string(std::get<1>(param_info.param));
                         });

// Misaligned loads and stores split into pieces (CpuConfig::misaligned = split), to the SRAM
// (DMI) and the GLB (transport only), with pieces that are byte-enable lanes (bytes 1..3 of a
// word) and naturally aligned halfwords: the cycles must equal the kernel-free reference's for
// DMI on/off and any quantum. With `pmp`, a locked all-RWX NAPOT entry first makes the PMP enforce
// (every access checked, the DMI fast path off): the same invariance must hold.
Program splitInvarianceProgram(bool pmp) {
  Program p;
  if (pmp) {
    p.li(t0, 0xFFFFFFFF);
    p << csrw(csr::kPmpaddr0, t0);
    p.li(t0, pmp::kL | pmp::kNapot | pmp::kR | pmp::kW | pmp::kX);
    p << csrw(csr::kPmpcfg0, t0);
  }
  p.li(s0, 0x2001);
  p.li(s1, GLEANMER_GLB_BASE + 0x102);
  p.li(t0, 120);
  const std::uint32_t loop = p.here();
  p << lw(a0, 0, s0) << addi(a0, a0, 5) << sw(a0, 0, s0)    // SRAM 0x2001..4: lanes 1..3 + byte
    << lw(a1, 0, s1) << add(a1, a1, a0) << sw(a1, 4, s1)    // GLB 0x102..5, 0x106..9: halfwords
    << lh(a2, 5, s1) << sh(a2, 3, s1)                       // GLB 0x107..8 bytes; 0x105..6 lanes
    << lhu(a3, 2, s0) << add(a4, a4, a3) << sw(a4, 7, s1);  // SRAM 0x2003..4; GLB 0x109..C
  p << addi(t0, t0, -1);
  p << bne(t0, zero, p.to(loop));
  p << andi(a5, a4, 0x7f);
  exitWith(p, a5);
  return p;
}

class CpuCoreSplitInvariance
    : public ::testing::TestWithParam<std::tuple<bool, std::uint64_t, bool>> {};

TEST_P(CpuCoreSplitInvariance, CyclesEqualTheKernelFreeReference) {
  const auto [dmi, quantum, pmp] = GetParam();
  const Program p = splitInvarianceProgram(pmp);
  const Reference ref = runReference(p, MisalignedMode::kSplit);
  ASSERT_NE(ref.code, 0xFFFFFFFFu);
  TestbenchConfig cfg;
  cfg.cpu.dmi = dmi;
  cfg.cpu.quantum_cycles = quantum;
  cfg.cpu.misaligned = MisalignedMode::kSplit;
  Testbench tb("tb", cfg);
  loadProgram(tb, p);
  sc_core::sc_start();
  ASSERT_EQ(tb.cpu().stopReason(), StopReason::kExitRegister);
  EXPECT_EQ(static_cast<std::uint32_t>(tb.cpu().exitCode()), ref.code);
  EXPECT_EQ(tb.cpu().stats().cycles, ref.cycles);
  EXPECT_EQ(tb.cpu().stats().instructions, ref.instructions);
  EXPECT_EQ(tb.cpu().stats().traps, 0u);
  EXPECT_EQ(sc_core::sc_time_stamp(), tb.clock().cycles(ref.cycles));
  // The values the pieces wrote, through the bus as well.
  std::uint32_t sram_word = 0;
  tb.read(0x2001, &sram_word, 4);
  EXPECT_EQ(sram_word, 120u * 5u);
  EXPECT_EQ(tb.cpu().hart().pmpEnforcing(), pmp);
}

INSTANTIATE_TEST_SUITE_P(DmiAndQuanta, CpuCoreSplitInvariance,
                         ::testing::Combine(::testing::Bool(), ::testing::Values(1, 7, 100, 125000),
                                            ::testing::Bool()),
                         [](const auto& param_info) {
                           return std::string(std::get<0>(param_info.param) ? "dmi" : "nodmi") +
                                  "_q" + std::to_string(std::get<1>(param_info.param)) +
                                  (std::get<2>(param_info.param) ? "_pmp" : "");
                         });

// A self-checking program in the riscv-tests convention: misaligned accesses, then tohost =
// (code << 1) | 1; its trap handler reports code 5. It passes with split and fails with trap.
Program misalignedTohostProgram() {
  Program p;
  p.li(t0, kHandler);
  p << csrw(csr::kMtvec, t0);
  p.li(s0, 0x2001);
  p.li(s1, 0x1000);  // tohost
  p.li(a0, 0x12345678);
  p << sw(a0, 0, s0) << lw(a1, 0, s0) << bne(a0, a1, 28)  // -> fail
    << lhu(a2, 2, s0);                                    // bytes 0x34 0x12
  p.li(a3, 0x1234);
  p << bne(a2, a3, 16);  // -> fail
  p << addi(t1, zero, 1) << sw(t1, 0, s1) << jal(zero, 0);
  // fail: code 3
  p << addi(t1, zero, (3 << 1) | 1) << sw(t1, 0, s1) << jal(zero, 0);
  return p;
}

class CpuCoreMisalignedTohost : public ::testing::TestWithParam<MisalignedMode> {};

TEST_P(CpuCoreMisalignedTohost, SelfCheckPassesOnlyWhenSplit) {
  const MisalignedMode mode = GetParam();
  TestbenchConfig cfg;
  cfg.cpu.misaligned = mode;
  Testbench tb("tb", cfg);
  loadProgram(tb, misalignedTohostProgram());
  Program h(kHandler);
  h << csrr(s2, csr::kMcause) << addi(t1, zero, (5 << 1) | 1) << sw(t1, 0, s1) << jal(zero, 0);
  loadProgram(tb, h);
  tb.cpu().setTohostAddress(0x1000);
  sc_core::sc_start();
  ASSERT_EQ(tb.cpu().stopReason(), StopReason::kTohost);
  EXPECT_EQ(tb.cpu().exitCode(), mode == MisalignedMode::kSplit ? 0 : 5);
  EXPECT_EQ(tb.cpu().hart().reg(s2), mode == MisalignedMode::kSplit ? 0u : cause::kStoreMisaligned);
}

INSTANTIATE_TEST_SUITE_P(Modes, CpuCoreMisalignedTohost,
                         ::testing::Values(MisalignedMode::kSplit, MisalignedMode::kTrap),
                         [](const auto& param_info) {
                           return param_info.param == MisalignedMode::kSplit ? "split" : "trap";
                         });

TEST(CpuCore, MaxCyclesStopsAnInfiniteLoop) {
  TestbenchConfig cfg;
  cfg.cpu.max_cycles = 100'000;
  cfg.cpu.quantum_cycles = 1000;
  Testbench tb("tb", cfg);
  Program p;
  p << jal(zero, 0);
  loadProgram(tb, p);
  sc_core::sc_start();
  EXPECT_EQ(tb.cpu().stopReason(), StopReason::kMaxCycles);
  EXPECT_GE(tb.cpu().stats().cycles, 100'000u);
  EXPECT_LT(tb.cpu().stats().cycles, 100'000u + 4u);
  EXPECT_EQ(sc_core::sc_time_stamp(), tb.clock().cycles(tb.cpu().stats().cycles));
}

TEST(CpuCore, MaxSecondsStopsAnInfiniteLoop) {
  TestbenchConfig cfg;
  cfg.cpu.max_seconds = 0.2;
  Testbench tb("tb", cfg);
  Program p;
  p << jal(zero, 0);
  loadProgram(tb, p);
  sc_core::sc_start();
  EXPECT_EQ(tb.cpu().stopReason(), StopReason::kMaxSeconds);
  EXPECT_GT(tb.cpu().stats().cycles, 1000u);
}

TEST(CpuCore, TrapLoopAtAnUnmappedVectorIsRunaway) {
  TestbenchConfig cfg;
  Testbench tb("tb", cfg);
  Program p;
  p.li(t0, 0x40000000);
  p << csrw(csr::kMtvec, t0) << 0xFFFFFFFFu;
  loadProgram(tb, p);
  sc_core::sc_start();
  EXPECT_EQ(tb.cpu().stopReason(), StopReason::kRunaway);
  EXPECT_NE(tb.cpu().fatalMessage().find("trap vector 0x40000000"), std::string::npos)
      << tb.cpu().fatalMessage();
}

TEST(CpuCore, BusErrorsAreAccessFaultsWithTheFaultingAddress) {
  TestbenchConfig cfg;
  Testbench tb("tb", cfg);
  Program p;
  p.li(t0, kHandler);
  p << csrw(csr::kMtvec, t0);
  p.li(s0, 0x40000000);  // unmapped: DECERR
  p << lw(a0, 0, s0);
  p.li(s0, GLEANMER_CONSOLE_BASE + 0x100);  // no register there: SLVERR
  p << sw(a0, 0, s0);
  p.li(s0, GLEANMER_SIMCTRL_BASE);
  p << sw(s3, 0, s0) << jal(zero, 0);  // exit code: number of traps
  loadProgram(tb, p);
  Program h(kHandler);
  h << csrr(t1, csr::kMcause) << csrr(t2, csr::kMtval);
  h.li(t3, 0x2000);
  h << slli(t4, s3, 3) << add(t3, t3, t4) << sw(t1, 0, t3) << sw(t2, 4, t3) << addi(s3, s3, 1)
    << csrr(t1, csr::kMepc) << addi(t1, t1, 4) << csrw(csr::kMepc, t1) << mret();
  loadProgram(tb, h);
  sc_core::sc_start();
  ASSERT_EQ(tb.cpu().stopReason(), StopReason::kExitRegister);
  EXPECT_EQ(tb.cpu().exitCode(), 2);
  EXPECT_EQ(tb.readWord(0x2000), cause::kLoadAccess);
  EXPECT_EQ(tb.readWord(0x2004), 0x40000000u);
  EXPECT_EQ(tb.readWord(0x2008), cause::kStoreAccess);
  EXPECT_EQ(tb.readWord(0x200C), GLEANMER_CONSOLE_BASE + 0x100);
}

// Firmware that arms the interrupt generator and sleeps in WFI; the handler records mcycle.
Program wfiProgram(std::uint32_t fire_after) {
  Program p;
  p.li(t0, kHandler);
  p << csrw(csr::kMtvec, t0);
  p.li(t0, irq::kMeip);
  p << csrw(csr::kMie, t0) << csrrsi(zero, csr::kMstatus, 8);
  p.li(s0, testbench::kIrqGenBase);
  p.li(a0, fire_after);
  p << csrr(s4, csr::kMcycle) << sw(a0, testbench::kIrqGenFireAfter, s0) << wfi() << nop();
  p << sub(a1, s5, s4);
  p.li(s1, 0x2000);
  p << sw(a1, 0, s1);
  exitWith(p, zero);
  return p;
}

void loadWfi(Testbench& tb, std::uint32_t fire_after) {
  loadProgram(tb, wfiProgram(fire_after));
  Program h(kHandler);
  h << csrr(s5, csr::kMcycle) << sw(zero, testbench::kIrqGenFireAfter, s0) << mret();
  loadProgram(tb, h);
}

class CpuCoreWfi : public ::testing::TestWithParam<std::uint64_t> {};

TEST_P(CpuCoreWfi, SleepsUntilTheExternalInterruptWhateverTheQuantum) {
  TestbenchConfig cfg;
  cfg.cpu.quantum_cycles = GetParam();
  // The count below is worked for a bus without arbitration and response cycles.
  cfg.bus.arbitration_cycles = 0;
  cfg.bus.response_cycles = 0;
  Testbench tb("tb", cfg);
  loadWfi(tb, 5000);
  sc_core::sc_start();
  ASSERT_EQ(tb.cpu().stopReason(), StopReason::kExitRegister);
  const CpuStats& s = tb.cpu().stats();
  EXPECT_GT(s.sleep_cycles, 4900u);
  EXPECT_LT(s.sleep_cycles, 5000u);
  EXPECT_EQ(s.interrupts, 1u);
  // mcycle in the handler - mcycle before arming, the same for every quantum. From the first
  // csrr's read: its own cost (1 + fetch stall 1), the store's decode miss (3: the SRAM's fetch
  // latency, router 2 + memory 1), then the device write arms the line for 5000 bus cycles; the
  // wake-up, trap entry (3) and the handler's decode miss (3) precede its csrr.
  const CpuTiming t;
  EXPECT_EQ(tb.readWord(0x2000), (t.csr + 1u) + 3u + 5000u + t.trap_entry + 3u);
}

INSTANTIATE_TEST_SUITE_P(Quanta, CpuCoreWfi, ::testing::Values(1, 10, 1000, 125000));

TEST(CpuCore, WfiWithNothingToWakeItEndsTheSimulationAsleep) {
  TestbenchConfig cfg;
  Testbench tb("tb", cfg);
  Program p;
  p << wfi() << jal(zero, 0);
  loadProgram(tb, p);
  sc_core::sc_start();
  EXPECT_EQ(tb.cpu().stopReason(), StopReason::kNone);
  EXPECT_TRUE(tb.cpu().asleep());
}

TEST(CpuCore, TohostEndsTheRun) {
  TestbenchConfig cfg;
  Testbench tb("tb", cfg);
  Program p;
  p.li(s0, 0x1000);
  p.li(a0, (3u << 1) | 1u);
  p << sw(a0, 0, s0) << jal(zero, 0);
  loadProgram(tb, p);
  tb.cpu().setTohostAddress(0x1000);
  sc_core::sc_start();
  EXPECT_EQ(tb.cpu().stopReason(), StopReason::kTohost);
  EXPECT_EQ(tb.cpu().exitCode(), 3);
}

// Timer interrupts from the CLINT through the signal path only (no connectClint): still taken,
// just not quantum-exact while the CPU runs ahead.
TEST(CpuCore, TimerInterruptThroughTheSignalPath) {
  TestbenchConfig cfg;
  cfg.connect_clint = false;
  cfg.cpu.quantum_cycles = 100;
  Testbench tb("tb", cfg);
  Program p;
  p.li(t0, kHandler);
  p << csrw(csr::kMtvec, t0);
  p.li(s0, GLEANMER_CLINT_BASE);
  p.li(t1, kClintMtime);
  p << add(t1, s0, t1) << lw(a0, 0, t1) << addi(a0, a0, 50);  // mtime + 50 ticks (5 us)
  p.li(t1, kClintMtimecmp);
  p << add(t1, s0, t1) << sw(zero, 4, t1) << sw(a0, 0, t1);
  p.li(t0, irq::kMtip);
  p << csrw(csr::kMie, t0) << csrrsi(zero, csr::kMstatus, 8);
  const std::uint32_t spin = p.here();
  p << beq(s5, zero, p.to(spin) - 0);
  exitWith(p, s5);
  loadProgram(tb, p);
  Program h(kHandler);
  h << addi(s5, zero, 7);
  h.li(t2, 0xFFFFFFFF);
  h << sw(t2, 4, t1) << mret();  // mtimecmp high = all ones: no more interrupts
  loadProgram(tb, h);
  sc_core::sc_start();
  ASSERT_EQ(tb.cpu().stopReason(), StopReason::kExitRegister);
  EXPECT_EQ(tb.cpu().exitCode(), 7);
  EXPECT_EQ(tb.cpu().stats().interrupts, 1u);
}

}  // namespace
}  // namespace gleanmer::cpu
