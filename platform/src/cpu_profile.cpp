#include "gleanmer/platform/cpu_profile.h"

#include <fmt/format.h>

#include <algorithm>

namespace gleanmer::platform {

namespace {

constexpr std::size_t kMaxDepth = 64;  // deeper stacks keep their innermost frames only
constexpr std::uint32_t kMret = 0x30200073u;

bool isLink(unsigned r) {
  return r == 1 || r == 5;
}  // ra, t0 (the RISC-V calling convention)

enum class Flow { kNone, kCall, kReturn };

Flow flowOf(std::uint32_t enc) {
  if ((enc & 3u) == 3u) {
    const std::uint32_t opcode = enc & 0x7fu;
    const unsigned rd = (enc >> 7) & 31u;
    const unsigned rs1 = (enc >> 15) & 31u;
    if (opcode == 0x6fu) return isLink(rd) ? Flow::kCall : Flow::kNone;  // jal
    if (opcode == 0x67u) {                                               // jalr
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
    if (rs1 == 0) return Flow::kNone;                  // c.ebreak / reserved
    if (link) return Flow::kCall;                      // c.jalr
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
  for (const auto& [addr, name] : symbols_)
    names_.push_back(name);
  flat_.resize(names_.size());
}

int CpuProfile::symbolIndex(std::uint32_t pc) const {
  auto it = std::upper_bound(symbols_.begin(), symbols_.end(), pc,
                             [](std::uint32_t a, const auto& s) { return a < s.first; });
  return static_cast<int>(it - symbols_.begin()) - 1;
}

std::string CpuProfile::functionAt(std::uint32_t pc) const {
  const int symbol = symbolIndex(pc);
  if (symbol < 0) return fmt::format("0x{:08x}", pc);
  return symbols_[static_cast<std::size_t>(symbol)].second;
}

int CpuProfile::functionIdAt(std::uint32_t pc) {
  const int symbol = symbolIndex(pc);
  if (symbol >= 0) return symbol;
  auto [u, inserted] = unnamed_.try_emplace(pc, static_cast<int>(names_.size()));
  if (inserted) {
    names_.push_back(fmt::format("0x{:08x}", pc));
    flat_.emplace_back();
  }
  return u->second;
}

int CpuProfile::nodeOf(int parent, int function) {
  const std::uint64_t key =
      (static_cast<std::uint64_t>(parent + 1) << 32) | static_cast<std::uint32_t>(function);
  auto [it, inserted] = children_.try_emplace(key, static_cast<int>(nodes_.size()));
  if (inserted) nodes_.push_back({parent, function, 0, false});
  return it->second;
}

std::string CpuProfile::stackKey(int node) const {
  std::vector<int> path;
  for (int n = node; n >= 0; n = nodes_[static_cast<std::size_t>(n)].parent)
    path.push_back(nodes_[static_cast<std::size_t>(n)].function);
  std::string key;
  for (auto it = path.rbegin(); it != path.rend(); ++it) {
    if (!key.empty()) key += ';';
    key += names_[static_cast<std::size_t>(*it)];
  }
  return key;
}

void CpuProfile::close(std::uint64_t end_cycle) {
  if (!open_) return;
  const std::uint64_t n = end_cycle >= open_cycle_ ? end_cycle - open_cycle_ : 0;
  flat_[static_cast<std::size_t>(open_function_)].cycles += n;
  StackNode& node = nodes_[static_cast<std::size_t>(open_node_)];
  node.cycles += n;
  node.closed = true;
  total_ += n;
  open_ = false;
}

void CpuProfile::onInstruction(std::uint64_t cycle, std::uint32_t pc, std::uint32_t encoding,
                               std::uint32_t next_pc, bool retired) {
  close(cycle);
  const int function = functionIdAt(pc);
  open_ = true;
  open_cycle_ = cycle;
  open_function_ = function;
  open_node_ = nodeOf(stack_nodes_.empty() ? -1 : stack_nodes_.back(), function);
  ++flat_[static_cast<std::size_t>(function)].instructions;
  ++instructions_;
  // The stack after it: a call (or a trap into its handler) pushes the caller, a return pops.
  const Flow flow = retired ? flowOf(encoding) : Flow::kCall;
  // (By name, as the output: two symbols of one name are one function.)
  if (flow == Flow::kCall && names_[static_cast<std::size_t>(functionIdAt(next_pc))] !=
                                 names_[static_cast<std::size_t>(function)]) {
    stack_.push_back(function);
    stack_nodes_.push_back(open_node_);
    if (stack_.size() > kMaxDepth) {
      // The outermost caller is dropped: the remaining prefixes are other stacks.
      stack_.erase(stack_.begin());
      stack_nodes_.clear();
      for (int f : stack_)
        stack_nodes_.push_back(nodeOf(stack_nodes_.empty() ? -1 : stack_nodes_.back(), f));
    }
  } else if (flow == Flow::kReturn && !stack_.empty()) {
    stack_.pop_back();
    stack_nodes_.pop_back();
  }
}

void CpuProfile::finish(std::uint64_t end_cycle) {
  close(end_cycle);
}

std::vector<CpuProfile::Entry> CpuProfile::flat() const {
  std::vector<Entry> out;
  for (std::size_t id = 0; id < flat_.size(); ++id) {
    if (flat_[id].instructions == 0) continue;  // a symbol no instruction ran in
    Entry x = flat_[id];
    x.function = names_[id];
    out.push_back(x);
  }
  // Most cycles first, then by name (several symbols may share a name: their counts add up).
  std::sort(out.begin(), out.end(),
            [](const Entry& a, const Entry& b) { return a.function < b.function; });
  std::vector<Entry> merged;
  for (const Entry& e : out) {
    if (!merged.empty() && merged.back().function == e.function) {
      merged.back().cycles += e.cycles;
      merged.back().instructions += e.instructions;
    } else {
      merged.push_back(e);
    }
  }
  std::stable_sort(merged.begin(), merged.end(),
                   [](const Entry& a, const Entry& b) { return a.cycles > b.cycles; });
  return merged;
}

std::map<std::string, std::uint64_t> CpuProfile::stacks() const {
  std::map<std::string, std::uint64_t> out;
  for (std::size_t n = 0; n < nodes_.size(); ++n)
    if (nodes_[n].closed) out[stackKey(static_cast<int>(n))] += nodes_[n].cycles;
  return out;
}

std::string CpuProfile::text() const {
  std::string s = fmt::format(
      "# CPU profile: {} cycles, {} instructions (an instruction's cycles run to the next one's "
      "start: stalls and WFI sleep count for the function that waited)\n"
      "# flat: cycles, % of cycles, instructions, function\n",
      total_, instructions_);
  for (const Entry& e : flat()) {
    s += fmt::format(
        "{:>12} {:>6.2f}% {:>10} {}\n", e.cycles,
        total_ > 0 ? 100.0 * static_cast<double>(e.cycles) / static_cast<double>(total_) : 0.0,
        e.instructions, e.function);
  }
  s += "# stacks (folded: caller;...;function cycles)\n";
  for (const auto& [key, cycles] : stacks())
    s += fmt::format("{} {}\n", key, cycles);
  return s;
}

}  // namespace gleanmer::platform
