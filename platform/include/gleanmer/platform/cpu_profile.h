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
#include <unordered_map>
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
  std::map<std::string, std::uint64_t> stacks() const;
  std::uint64_t totalCycles() const { return total_; }
  std::uint64_t totalInstructions() const { return instructions_; }

  // The flat table and the stacks in the folded format flame-graph tools read.
  std::string text() const;

  // The function of an address (nearest symbol at or below it, "0x…" if none).
  std::string functionAt(std::uint32_t pc) const;

 private:
  // Functions and call stacks are numbered as they are first seen, so an instruction costs a
  // symbol search and two hash lookups, not strings; the names are built for the output only.
  struct StackNode {
    int parent = -1;  // -1: the root (no caller)
    int function = -1;
    std::uint64_t cycles = 0;
    bool closed = false;  // an instruction of it ended: it is a stack of the output
  };
  void close(std::uint64_t end_cycle);
  int symbolIndex(std::uint32_t pc) const;  // nearest symbol at or below pc; -1 if none
  int functionIdAt(std::uint32_t pc);
  int nodeOf(int parent, int function);  // the stack `parent`, then `function`
  std::string stackKey(int node) const;

  std::vector<std::pair<std::uint32_t, std::string>> symbols_;  // by address; id = index
  std::vector<std::string> names_;                              // by function id (symbols first)
  std::unordered_map<std::uint32_t, int> unnamed_;              // pc below every symbol -> id
  std::vector<Entry> flat_;                                     // by function id
  std::vector<StackNode> nodes_;
  std::unordered_map<std::uint64_t, int> children_;  // (parent + 1) << 32 | function -> node
  std::vector<int> stack_;        // callers of the current function (function ids)
  std::vector<int> stack_nodes_;  // the node of each prefix of stack_
  bool open_ = false;             // an instruction waits for its end
  std::uint64_t open_cycle_ = 0;
  int open_function_ = -1;
  int open_node_ = -1;
  std::uint64_t total_ = 0;
  std::uint64_t instructions_ = 0;
};

}  // namespace gleanmer::platform
