#include "gleanmer/platform/cpu_profile.h"

#include <algorithm>

#include <fmt/format.h>

namespace gleanmer::platform {

namespace {

constexpr std::size_t kMaxDepth = 64;  // deeper stacks keep their innermost frames only
constexpr std::uint32_t kMret = 0x30200073u;

bool isLink(unsigned r) { return r == 1 || r == 5; }  // ra, t0 (the RISC-V calling convention)

enum class Flow { kNone, kCall, kReturn };

Flow flowOf(std::uint32_t enc) {
  if ((enc & 3u) == 3u) {
    const std::uint32_t opcode = enc & 0x7fu;
    const unsigned rd = (enc >> 7) & 31u;
    const unsigned rs1 = (enc >> 15) & 31u;
    if (opcode == 0x6fu) return isLink(rd) ? Flow::kCall : Flow::kNone;  // jal
    if (opcode == 0x67u) {                                                // jalr
      if (isLink(rd)) return Flow::kCall;
      if (rd == 0 && isLink(rs1)) return Flow::kReturn;
    }
    if (enc == kMret) return Flow::kReturn;
    return Flow::kNone;
  }
  const std::uint32_t c = enc & 0xffffu;
  const unsigned op = c & 3u;
  const unsigned funct3 = (c >> 13) & 7u;
  if (op == 1 && funct3 == 1) return Flow::kCall;  // c.jal (RV32)
  if (op == 2 && funct3 == 4 && ((c >> 2) & 31u) == 0) {
    const unsigned rs1 = (c >> 7) & 31u;
    const bool link = ((c >> 12) & 1u) != 0;
    if (rs1 == 0) return Flow::kNone;              // c.ebreak / reserved
    if (link) return Flow::kCall;                  // c.jalr
    return isLink(rs1) ? Flow::kReturn : Flow::kNone;  // c.jr ra = ret
  }
  return Flow::kNone;
}

}  // namespace

CpuProfile::CpuProfile(const cpu::ElfImage& image) {
  // Code only, in an executable segment: absolute symbols (linker-script values) and data
  // objects name no instruction.
  auto executable = [&image](std::uint32_t a) {
    return std::any_of(image.segments.begin(), image.segments.end(), [a](const cpu::Segment& s) {
      return (s.flags & 1u) != 0 && a >= s.vaddr && a - s.vaddr < s.mem_size;
    });
  };
  for (const auto& [name, sym] : image.symbols)
    if (sym.code && executable(sym.value)) symbols_.emplace_back(sym.value, name);
  std::sort(symbols_.begin(), symbols_.end());
}

std::string CpuProfile::functionAt(std::uint32_t pc) const {
  auto it = std::upper_bound(symbols_.begin(), symbols_.end(), pc,
                             [](std::uint32_t a, const auto& s) { return a < s.first; });
  if (it == symbols_.begin()) return fmt::format("0x{:08x}", pc);
  return std::prev(it)->second;
}

void CpuProfile::close(std::uint64_t end_cycle) {
  if (!open_) return;
  const std::uint64_t n = end_cycle >= open_cycle_ ? end_cycle - open_cycle_ : 0;
  Entry& e = flat_[open_function_];
  e.function = open_function_;
  e.cycles += n;
  stacks_[open_key_] += n;
  total_ += n;
  open_ = false;
}

void CpuProfile::onInstruction(std::uint64_t cycle, std::uint32_t pc, std::uint32_t encoding,
                               std::uint32_t next_pc, bool retired) {
  close(cycle);
  const std::string function = functionAt(pc);
  open_ = true;
  open_cycle_ = cycle;
  open_function_ = function;
  open_key_.clear();
  for (const std::string& f : stack_)
    open_key_ += f + ";";
  open_key_ += function;
  ++flat_[function].instructions;
  ++instructions_;
  // The stack after it: a call (or a trap into its handler) pushes the caller, a return pops.
  const Flow flow = retired ? flowOf(encoding) : Flow::kCall;
  if (flow == Flow::kCall && functionAt(next_pc) != function) {
    stack_.push_back(function);
    if (stack_.size() > kMaxDepth) stack_.erase(stack_.begin());
  } else if (flow == Flow::kReturn && !stack_.empty()) {
    stack_.pop_back();
  }
}

void CpuProfile::finish(std::uint64_t end_cycle) { close(end_cycle); }

std::vector<CpuProfile::Entry> CpuProfile::flat() const {
  std::vector<Entry> out;
  for (const auto& [name, e] : flat_) {
    Entry x = e;
    x.function = name;
    out.push_back(x);
  }
  std::stable_sort(out.begin(), out.end(),
                   [](const Entry& a, const Entry& b) { return a.cycles > b.cycles; });
  return out;
}

std::string CpuProfile::text() const {
  std::string s = fmt::format(
      "# CPU profile: {} cycles, {} instructions (an instruction's cycles run to the next one's "
      "start: stalls and WFI sleep count for the function that waited)\n"
      "# flat: cycles, % of cycles, instructions, function\n",
      total_, instructions_);
  for (const Entry& e : flat()) {
    s += fmt::format("{:>12} {:>6.2f}% {:>10} {}\n", e.cycles,
                     total_ > 0 ? 100.0 * static_cast<double>(e.cycles) / static_cast<double>(total_)
                                : 0.0,
                     e.instructions, e.function);
  }
  s += "# stacks (folded: caller;...;function cycles)\n";
  for (const auto& [key, cycles] : stacks_)
    s += fmt::format("{} {}\n", key, cycles);
  return s;
}

}  // namespace gleanmer::platform
