// CpuProfile, without the kernel: cycles per instruction run to the next one's start, calls and
// returns (jal/jalr ra, ret, compressed forms, traps and mret) build the folded stacks.
#include "gleanmer/platform/cpu_profile.h"

#include <gtest/gtest.h>

#include <algorithm>

using gleanmer::cpu::ElfImage;
using gleanmer::cpu::ElfSymbol;
using gleanmer::cpu::Segment;
using gleanmer::platform::CpuProfile;

namespace {

ElfImage image() {
  ElfImage im;
  Segment text;
  text.vaddr = 0;
  text.mem_size = 0x1000;
  text.flags = 1;  // PF_X
  im.segments.push_back(text);
  im.symbols["_start"] = ElfSymbol{0x000, 0, true};
  im.symbols["main"] = ElfSymbol{0x100, 0x100, true};
  im.symbols["leaf"] = ElfSymbol{0x200, 0x20, true};
  im.symbols["handler"] = ElfSymbol{0x300, 0x20, true};
  im.symbols["__stack_size"] = ElfSymbol{0x100, 0, false};  // absolute: names no code
  im.symbols["table"] = ElfSymbol{0x2000, 64, true};         // outside the code
  return im;
}

constexpr std::uint32_t kNop = 0x00000013;       // addi x0, x0, 0
constexpr std::uint32_t kJalRa = 0x000000ef;     // jal ra, +0 (the offset does not matter here)
constexpr std::uint32_t kRet = 0x00008067;       // jalr x0, 0(ra)
constexpr std::uint32_t kCJalr = 0x9082;         // c.jalr ra
constexpr std::uint32_t kCRet = 0x8082;          // c.jr ra
constexpr std::uint32_t kMret = 0x30200073;

}  // namespace

TEST(CpuProfile, CyclesAndStacksFollowCallsReturnsAndTraps) {
  CpuProfile p(image());
  EXPECT_EQ(p.functionAt(0x104), "main");  // not the absolute symbol at the same address
  EXPECT_EQ(p.functionAt(0x10), "_start");
  p.onInstruction(0, 0x000, kJalRa, 0x100, true);   // _start calls main        1 cycle
  p.onInstruction(1, 0x100, kNop, 0x104, true);     // main                     2
  p.onInstruction(3, 0x104, kCJalr, 0x200, true);   // main calls leaf          1
  p.onInstruction(4, 0x200, kNop, 0x300, false);    // leaf, an interrupt: trap 10 (a wait)
  p.onInstruction(14, 0x300, kMret, 0x200, true);   // handler returns          1
  p.onInstruction(15, 0x200, kCRet, 0x106, true);   // leaf returns             2
  p.onInstruction(17, 0x106, kRet, 0x004, true);    // main returns             3
  p.onInstruction(20, 0x004, kNop, 0x008, true);    // _start                   5 (to the end)
  p.finish(25);
  EXPECT_EQ(p.totalCycles(), 25u);
  EXPECT_EQ(p.totalInstructions(), 8u);
  const auto flat = p.flat();
  ASSERT_EQ(flat.size(), 4u);
  EXPECT_EQ(flat[0].function, "leaf");  // 10 + 2
  EXPECT_EQ(flat[0].cycles, 12u);
  EXPECT_EQ(flat[0].instructions, 2u);
  const auto& s = p.stacks();
  EXPECT_EQ(s.at("_start"), 6u);
  EXPECT_EQ(s.at("_start;main"), 6u);
  EXPECT_EQ(s.at("_start;main;leaf"), 12u);
  EXPECT_EQ(s.at("_start;main;leaf;handler"), 1u);
  EXPECT_NE(p.text().find("_start;main;leaf;handler 1\n"), std::string::npos);
}

// Call stacks deeper than the profile keeps lose their outermost callers, and the stacks still
// add up to the run's cycles; an address below every symbol is a function of its own address.
TEST(CpuProfile, DeepStacksKeepTheirInnermostFramesAndUnnamedCodeIsByAddress) {
  ElfImage im = image();
  im.symbols.erase("_start");
  im.symbols["a"] = ElfSymbol{0x400, 0x10, true};
  im.symbols["b"] = ElfSymbol{0x500, 0x10, true};
  CpuProfile p(im);
  std::uint64_t cycle = 0;
  p.onInstruction(cycle++, 0x010, kNop, 0x014, true);    // 0x00000010: no symbol below it
  p.onInstruction(cycle++, 0x014, kJalRa, 0x400, true);  // 0x00000014 calls a
  const int calls = 70;                                  // a -> b -> a -> ... 70 deep
  for (int i = 0; i < calls; ++i) {
    const std::uint32_t pc = i % 2 == 0 ? 0x400 : 0x500;
    p.onInstruction(cycle++, pc, kJalRa, i % 2 == 0 ? 0x500 : 0x400, true);
  }
  p.onInstruction(cycle++, 0x400, kNop, 0x404, true);  // the innermost function
  p.finish(cycle);
  std::uint64_t sum = 0;
  std::size_t deepest = 0;
  int trimmed = 0;  // stacks of the full depth that lost their outer frames
  for (const auto& [key, cycles] : p.stacks()) {
    sum += cycles;
    const auto names = static_cast<std::size_t>(std::count(key.begin(), key.end(), ';')) + 1;
    deepest = std::max(deepest, names);
    if (names == 65 && key.rfind("0x00000014;", 0) != 0) ++trimmed;
  }
  EXPECT_EQ(sum, p.totalCycles());
  EXPECT_EQ(p.totalCycles(), cycle);
  EXPECT_EQ(deepest, 65u);  // 64 callers and the function, never more
  // The stack reaches 64 callers at the 64th call; the 7 calls after it drop an outer frame each
  // (0x00000014, then a, b, ...), so the last 7 calls and the last instruction run in stacks
  // that start below 0x00000014: "a;b;..." and "b;a;..." alternately, 2 distinct keys.
  EXPECT_EQ(trimmed, 2);
  EXPECT_EQ(p.stacks().at("0x00000010"), 1u);
  EXPECT_EQ(p.stacks().at("0x00000014"), 1u);
  EXPECT_EQ(p.stacks().at("0x00000014;a"), 1u);
  const auto flat = p.flat();
  ASSERT_EQ(flat.size(), 4u);  // a, b and the two addresses
  EXPECT_EQ(flat[0].function, "a");
  EXPECT_EQ(flat[0].instructions, 36u);  // 35 calls and the last instruction
}
