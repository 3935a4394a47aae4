// Firmware on the CPU test bench (SystemC): the C programs' results against host computations,
// the trap and interrupt programs' own checks, the per-instruction tests (tohost convention) on
// the full SystemC path, and bad firmware (unmapped jump, executing zeros, endless loop, an ELF
// that overlaps MMIO).
#include <gtest/gtest.h>

#include <cstdio>
#include <string>
#include <systemc>
#include <vector>

#include "cpu_testbench.h"
#include "firmware_host.h"

namespace gleanmer::cpu {
namespace {

using firmware_test::firmwarePath;
using testbench::Testbench;
using testbench::TestbenchConfig;

struct Outcome {
  StopReason stop;
  int exit_code;
  std::vector<std::string> console;
};

Outcome run(Testbench& tb, const std::string& program) {
  tb.load(firmwarePath(program));
  sc_core::sc_start();
  tb.console().flush();
  return Outcome{tb.cpu().stopReason(), tb.cpu().exitCode(), tb.consoleLines()};
}

std::string hex8(std::uint32_t v) {
  char buf[16];
  std::snprintf(buf, sizeof(buf), "0x%08x", v);
  return buf;
}

TEST(Firmware, HelloPrintsThroughPicolibc) {
  Testbench tb("tb", TestbenchConfig{});
  const Outcome r = run(tb, "hello");
  EXPECT_EQ(r.stop, StopReason::kExitRegister);
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_EQ(r.console, (std::vector<std::string>{"hello from rv32: misa=0x40001104 mhartid=0"}));
}

TEST(Firmware, Crc32MatchesTheHost) {
  Testbench tb("tb", TestbenchConfig{});
  const Outcome r = run(tb, "crc32");
  ASSERT_EQ(r.stop, StopReason::kExitRegister);
  EXPECT_EQ(r.exit_code, 0);  // the firmware's own check value
  const std::uint32_t expected = firmware_test::crc32Expected();
  EXPECT_EQ(tb.readSymbolWord("crc32_result"), expected);
  EXPECT_EQ(r.console, (std::vector<std::string>{"crc32 " + hex8(expected)}));
}

TEST(Firmware, QuicksortMatchesTheHost) {
  Testbench tb("tb", TestbenchConfig{});
  const Outcome r = run(tb, "qsort");
  ASSERT_EQ(r.stop, StopReason::kExitRegister);
  EXPECT_EQ(r.exit_code, 0);
  const auto expected = firmware_test::qsortExpected();
  for (std::size_t i = 0; i < expected.size(); ++i) {
    ASSERT_EQ(tb.readSymbolWord("sort_data", i), expected[i]) << "index " << i;
  }
}

TEST(Firmware, MatmulMatchesTheHost) {
  Testbench tb("tb", TestbenchConfig{});
  const Outcome r = run(tb, "matmul");
  ASSERT_EQ(r.stop, StopReason::kExitRegister);
  const auto expected = firmware_test::matmulExpected();
  std::int32_t trace = 0;
  for (std::size_t i = 0; i < expected.size(); ++i) {
    ASSERT_EQ(static_cast<std::int32_t>(tb.readSymbolWord("matmul_c", i)), expected[i]) << i;
  }
  for (int i = 0; i < 20; ++i)
    trace += expected[static_cast<std::size_t>(i * 21)];
  EXPECT_EQ(r.console, (std::vector<std::string>{"matmul trace " + std::to_string(trace)}));
}

TEST(Firmware, PreciseTrapsIncludingNested) {
  Testbench tb("tb", TestbenchConfig{});
  const Outcome r = run(tb, "traps");
  ASSERT_EQ(r.stop, StopReason::kExitRegister);
  EXPECT_EQ(r.exit_code, 0) << ::testing::PrintToString(r.console);
  ASSERT_FALSE(r.console.empty());
  EXPECT_EQ(r.console.back().rfind("traps: ", 0), 0u);
}

TEST(Firmware, TimerCadenceWfiAndSoftwareInterrupts) {
  Testbench tb("tb", TestbenchConfig{});
  const Outcome r = run(tb, "timer");
  ASSERT_EQ(r.stop, StopReason::kExitRegister);
  EXPECT_EQ(r.exit_code, 0) << ::testing::PrintToString(r.console);
  // 200 mtime ticks of the 10 MHz timebase = 20 us = 2500 cycles at 125 MHz, exactly.
  for (std::size_t i = 2; i < 8; ++i) {
    EXPECT_EQ(tb.readSymbolWord("tick_mcycle", i) - tb.readSymbolWord("tick_mcycle", i - 1), 2500u)
        << "tick " << i;
  }
  // The ticks were waited for in WFI: most of each 2500-cycle period (the handler's bus
  // accesses take the rest).
  EXPECT_GT(tb.cpu().stats().sleep_cycles, 7u * 1250u);
}

TEST(Firmware, ExternalInterruptWakesWfiAndHasPriority) {
  Testbench tb("tb", TestbenchConfig{});
  const Outcome r = run(tb, "irq_external");
  ASSERT_EQ(r.stop, StopReason::kExitRegister);
  EXPECT_EQ(r.exit_code, 0) << ::testing::PrintToString(r.console);
}

TEST(Firmware, JumpIntoUnmappedMemoryIsAFetchAccessFault) {
  Testbench tb("tb", TestbenchConfig{});
  const Outcome r = run(tb, "bad_unmapped");
  ASSERT_EQ(r.stop, StopReason::kExitRegister);
  EXPECT_EQ(r.exit_code, 0x81);
  EXPECT_EQ(r.console,
            (std::vector<std::string>{"unexpected exception: mcause=0x00000001 mepc=0x0f000000 "
                                      "mtval=0x0f000000"}));
}

TEST(Firmware, ExecutingZerosIsAnIllegalInstruction) {
  Testbench tb("tb", TestbenchConfig{});
  const Outcome r = run(tb, "bad_zeros");
  ASSERT_EQ(r.stop, StopReason::kExitRegister);
  EXPECT_EQ(r.exit_code, 0x82);
  ASSERT_EQ(r.console.size(), 1u);
  EXPECT_EQ(r.console[0].rfind("unexpected exception: mcause=0x00000002", 0), 0u) << r.console[0];
  EXPECT_NE(r.console[0].find("mtval=0x00000000"), std::string::npos);
}

TEST(Firmware, EndlessLoopStopsAtTheCycleLimit) {
  TestbenchConfig cfg;
  cfg.cpu.max_cycles = 2'000'000;
  Testbench tb("tb", cfg);
  const Outcome r = run(tb, "bad_loop");
  EXPECT_EQ(r.stop, StopReason::kMaxCycles);
  EXPECT_GE(tb.cpu().stats().cycles, 2'000'000u);
  EXPECT_LT(tb.cpu().stats().cycles, 2'000'010u);
}

TEST(Firmware, SleepingForeverEndsTheSimulationAsleep) {
  Testbench tb("tb", TestbenchConfig{});
  const Outcome r = run(tb, "bad_sleep");
  EXPECT_EQ(r.stop, StopReason::kNone);  // the kernel ran out of events: sc_start returned
  EXPECT_TRUE(tb.cpu().asleep());
}

TEST(Firmware, ElfOverlappingMmioIsRejected) {
  Testbench tb("tb", TestbenchConfig{});
  try {
    tb.load(firmwarePath("bad_mmio"));
    FAIL() << "loaded an ELF with a segment in the IO window";
  } catch (const ElfError& e) {
    EXPECT_NE(std::string(e.what()).find("[0x30000000, 0x30000004) is outside the memories"),
              std::string::npos)
        << e.what();
  }
}

// The per-instruction tests on the SystemC CPU (the kernel-free runs are in isa_test.cpp).
class FirmwareIsa : public ::testing::TestWithParam<const char*> {};

TEST_P(FirmwareIsa, PassesThroughTohost) {
  TestbenchConfig cfg;
  cfg.cpu.max_cycles = 10'000'000;
  Testbench tb("tb", cfg);
  const Outcome r = run(tb, GetParam());
  ASSERT_EQ(r.stop, StopReason::kTohost) << stopReasonName(r.stop);
  EXPECT_EQ(r.exit_code, 0) << "failed test case " << r.exit_code;
  EXPECT_EQ(tb.cpu().hart().tohostValue(), 1u);  // (0 << 1) | 1: passed
}

INSTANTIATE_TEST_SUITE_P(Programs, FirmwareIsa,
                         ::testing::Values("isa_alu", "isa_shift", "isa_branch", "isa_loadstore",
                                           "isa_muldiv", "isa_compressed", "isa_compressed_illegal",
                                           "isa_csr", "isa_traps", "isa_fence_i"),
                         [](const auto& param_info) { return std::string(param_info.param); });

}  // namespace
}  // namespace gleanmer::cpu
