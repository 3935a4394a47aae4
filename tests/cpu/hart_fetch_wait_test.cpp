// Kernel-free: a decode-miss fetch that waited for another bus master (BusResult::wait_cycles,
// decision 0049) pays the wait once; the instruction's steady-state fetch stall comes from the
// uncontended latency, as with DMI (which never waits).
#include <gtest/gtest.h>

#include <memory>

#include "gleanmer/cpu/flat_memory.h"
#include "gleanmer/cpu/hart.h"
#include "rv_asm.h"

namespace gleanmer::cpu {
namespace {

using namespace gleanmer::cpu::test;  // NOLINT: the encoder's mnemonics read like assembly

// Forwards to a FlatMemory; every instruction fetch waits `wait` extra cycles for "another master"
// and says so in wait_cycles.
class ContendedFetches : public MemoryInterface {
 public:
  ContendedFetches(FlatMemory& mem, std::uint32_t wait) : mem_(mem), wait_(wait) {}
  unsigned fetches = 0;

  BusResult read(std::uint32_t addr, unsigned size, std::uint32_t& value, AccessType type,
                 std::uint64_t cycle) override {
    BusResult r = mem_.read(addr, size, value, type, cycle);
    if (type == AccessType::kFetch) {
      ++fetches;
      r.latency_cycles += wait_;
      r.wait_cycles = wait_;
    }
    return r;
  }
  BusResult write(std::uint32_t addr, unsigned size, std::uint32_t value,
                  std::uint64_t cycle) override {
    return mem_.write(addr, size, value, cycle);
  }
  BusResult readLanes(std::uint32_t word_addr, unsigned lanes, std::uint32_t& value,
                      std::uint64_t cycle) override {
    return mem_.readLanes(word_addr, lanes, value, cycle);
  }
  BusResult writeLanes(std::uint32_t word_addr, unsigned lanes, std::uint32_t value,
                       std::uint64_t cycle) override {
    return mem_.writeLanes(word_addr, lanes, value, cycle);
  }
  std::size_t debugRead(std::uint32_t addr, std::uint8_t* data, std::size_t len) override {
    return mem_.debugRead(addr, data, len);
  }
  std::size_t debugWrite(std::uint32_t addr, const std::uint8_t* data, std::size_t len) override {
    return mem_.debugWrite(addr, data, len);
  }

 private:
  FlatMemory& mem_;
  std::uint32_t wait_;
};

struct LoopRun {
  std::uint64_t cycles = 0;
  unsigned fetches = 0;
};

LoopRun runLoop(std::uint32_t wait) {
  FlatMemory mem;
  mem.addRam("sram", 0, 0x8000, 3);
  Program p;
  p.li(t0, 50);
  p << addi(t0, t0, -1) << bne(t0, zero, -4) << ebreak();
  mem.write(p.base(), p.bytes().data(), p.bytes().size());
  ContendedFetches bus(mem, wait);
  CpuTiming timing;
  Hart hart(timing, bus, 0, 0);
  mem.connect(hart, false);  // memory regions (decode-cacheable), no DMI: every fetch on the bus
  hart.setEbreakToDebugger(true);
  HartExit e;
  do {
    e = hart.run(1'000'000);
  } while (e == HartExit::kBreak);
  EXPECT_EQ(e, HartExit::kEbreak);
  return {hart.cycle(), bus.fetches};
}

TEST(HartFetchWait, AContendedDecodeMissPaysItsWaitOnce) {
  const LoopRun plain = runLoop(0);
  const LoopRun contended = runLoop(7);
  ASSERT_EQ(contended.fetches, plain.fetches);
  ASSERT_GT(plain.fetches, 0u);
  // 50 passes of the loop: had the wait entered the steady-state fetch stall, every pass would
  // pay it again (at least 2 * 49 * 7 cycles more).
  EXPECT_EQ(contended.cycles, plain.cycles + 7u * contended.fetches);
}

}  // namespace
}  // namespace gleanmer::cpu
