#pragma once
// CpuProfile: where the CPU's cycles went, per function (flat) and per call stack, from the
// executed instructions (CpuCore::setInstructionTrace). An instruction's cycles run from its start
// to the next one's, so stalls, device latencies and WFI sleep count for the function that waited;
// the last instruction runs to the end of the run. The cycles of all functions add up to the
// run's CPU cycles. Calls and returns are read from the instructions (jal/jalr linking ra or t0,
// ret, c.jal/c.jalr/c.jr; a trap enters its handler as a call, mret returns). Kernel-free.
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "gleanmer/cpu/elf_loader.h"

namespace gleanmer::platform {

class CpuProfile {
 public:
  explicit CpuProfile(const cpu::ElfImage& image);

  // One executed instruction: the cycle it started at, its pc and encoding, whether it retired
  // (false: a trap or an interrupt was taken instead) and the pc after it.
  void onInstruction(std::uint64_t cycle, std::uint32_t pc, std::uint32_t encoding,
                     std::uint32_t next_pc, bool retired);
  // The run ended at CPU cycle `end_cycle`: closes the last instruction.
  void finish(std::uint64_t end_cycle);

  struct Entry {
    std::string function;
    std::uint64_t cycles = 0;
    std::uint64_t instructions = 0;
  };
  std::vector<Entry> flat() const;  // most cycles first, then by name
  // "caller;callee;...;function" -> cycles spent in the last function with that stack.
  const std::map<std::string, std::uint64_t>& stacks() const { return stacks_; }
  std::uint64_t totalCycles() const { return total_; }
  std::uint64_t totalInstructions() const { return instructions_; }

  // The flat table and the stacks in the folded format flame-graph tools read.
  std::string text() const;

  // The function of an address (nearest symbol at or below it, "0x…" if none).
  std::string functionAt(std::uint32_t pc) const;

 private:
  void close(std::uint64_t end_cycle);

  std::vector<std::pair<std::uint32_t, std::string>> symbols_;  // by address
  std::vector<std::string> stack_;  // callers of the current function
  bool open_ = false;               // an instruction waits for its end
  std::uint64_t open_cycle_ = 0;
  std::string open_function_;
  std::string open_key_;
  std::map<std::string, Entry> flat_;
  std::map<std::string, std::uint64_t> stacks_;
  std::uint64_t total_ = 0;
  std::uint64_t instructions_ = 0;
};

}  // namespace gleanmer::platform
