#include "differential.h"

#include <cstring>
#include <iomanip>
#include <sstream>

#include "elf_writer.h"
#include "gleanmer/cpu/decoder.h"
#include "random_program.h"

namespace gleanmer::cpu::differential {

namespace {

const char* opMnemonic(Op op) {
  static constexpr const char* kNames[] = {
      "(not decoded)", "illegal", "lui",    "auipc",        "jal",  "jalr",  "beq",   "bne",
      "blt",           "bge",     "bltu",   "bgeu",         "lb",   "lh",    "lw",    "lbu",
      "lhu",           "sb",      "sh",     "sw",           "addi", "slti",  "sltiu", "xori",
      "ori",           "andi",    "slli",   "srli",         "srai", "add",   "sub",   "sll",
      "slt",           "sltu",    "xor",    "srl",          "sra",  "or",    "and",   "mul",
      "mulh",          "mulhsu",  "mulhu",  "div",          "divu", "rem",   "remu",  "fence",
      "fence.i",       "ecall",   "ebreak", "mret",         "wfi",  "csrrw", "csrrs", "csrrc",
      "csrrwi",        "csrrsi",  "csrrci", "(debug break)"};
  static_assert(std::size(kNames) == static_cast<std::size_t>(Op::kCount));
  return kNames[static_cast<std::size_t>(op)];
}

std::string hex(std::uint32_t v) {
  std::ostringstream os;
  os << std::hex << std::setw(8) << std::setfill('0') << v;
  return os.str();
}

std::vector<std::uint32_t> parseLine(const std::string& line) {
  std::vector<std::uint32_t> words;
  if (line.size() != 8 * kLineWords) return words;
  for (unsigned i = 0; i < kLineWords; ++i)
    words.push_back(static_cast<std::uint32_t>(std::stoul(line.substr(8 * i, 8), nullptr, 16)));
  return words;
}

std::string describeInsn(const TestImage& image, std::uint32_t pc) {
  if (pc < image.base || pc - image.base + 4 > image.bytes.size()) return "(outside the image)";
  std::uint32_t word = 0;
  std::memcpy(&word, &image.bytes[pc - image.base], 4);
  const DecodedInsn d = decode(word);
  std::ostringstream os;
  os << (d.len == 2 ? hex(word & 0xFFFF).substr(4) : hex(word)) << " " << opMnemonic(d.op)
     << (d.len == 2 ? " (compressed)" : "") << " rd=x" << unsigned{d.rd} << " rs1=x"
     << unsigned{d.rs1} << " rs2=x" << unsigned{d.rs2} << " imm=" << d.imm;
  return os.str();
}

// Re-runs program `index` alone with traces and reports the first divergence.
void traceProgram(const DiffOptions& o, std::uint64_t index, std::ostream& report) {
  const TestImage image = generateImage(o.seed, index, 1);
  const std::string elf = o.workdir + "/trace.elf";
  writeElf(elf, image.base, image.entry, image.bytes);
  std::vector<ArchState> q, h;
  const RunOutput qo =
      runOnQemu(o.qemu, elf, TraceRequest{&q, image.dump}, o.workdir + "/qemu.log");
  const RunOutput ho = runOnHart(elf, o.fault, TraceRequest{&h, image.dump});
  if (!qo.error.empty() || !ho.error.empty()) {
    report << "  trace: " << qo.error << " " << ho.error << "\n";
    return;
  }
  // Compare from the body: before it, the models' start-up registers differ (QEMU's reset
  // vector leaves a0, a1, t0 set) until the program's set-up has written them all.
  auto from_body = [&](std::vector<ArchState>& t) {
    std::size_t i = 0;
    while (i < t.size() && t[i].pc != image.programs[0].body)
      ++i;
    t.erase(t.begin(), t.begin() + static_cast<std::ptrdiff_t>(i));
  };
  from_body(q);
  from_body(h);
  const std::size_t n = std::min(q.size(), h.size());
  for (std::size_t i = 0; i < n; ++i) {
    std::ostringstream diff;
    if (q[i].pc != h[i].pc) diff << " pc qemu=" << hex(q[i].pc) << " hart=" << hex(h[i].pc);
    for (unsigned r = 1; r < 32; ++r) {
      if (q[i].x[r] != h[i].x[r])
        diff << " x" << r << " qemu=" << hex(q[i].x[r]) << " hart=" << hex(h[i].x[r]);
    }
    if (diff.str().empty()) continue;
    if (i == 0) {
      report << "  first divergence: at the body's start:" << diff.str() << "\n";
    } else {
      report << "  first divergence: instruction " << i - 1 << " at pc " << hex(q[i - 1].pc) << ": "
             << describeInsn(image, q[i - 1].pc) << " ->" << diff.str() << "\n";
    }
    return;
  }
  if (q.size() != h.size()) {
    report << "  first divergence: the traces end differently (qemu " << q.size()
           << " instructions, hart " << h.size() << ")\n";
  } else {
    report << "  registers agree at every instruction (" << n
           << "); the difference is in memory or CSRs\n";
  }
}

}  // namespace

DiffResult runDifferential(const DiffOptions& o, std::ostream& report) {
  DiffResult result;
  unsigned traced = 0, reported = 0;
  const std::uint64_t per_image = std::max<std::uint64_t>(1, o.per_image);
  for (std::uint64_t first = o.first; first < o.first + o.count; first += per_image) {
    const std::uint64_t count = std::min(per_image, o.first + o.count - first);
    const TestImage image = generateImage(o.seed, first, count);
    const std::string elf = o.workdir + "/image.elf";
    writeElf(elf, image.base, image.entry, image.bytes);
    const RunOutput q = runOnQemu(o.qemu, elf);
    const RunOutput h = runOnHart(elf, o.fault);
    ++result.images;
    const std::string where = "seed " + std::to_string(o.seed) + " programs " +
                              std::to_string(first) + ".." + std::to_string(first + count - 1);
    if (!q.error.empty() || !h.error.empty()) {
      result.error = where + ": " + (q.error.empty() ? "" : "qemu: " + q.error + " ") + h.error;
      return result;
    }
    for (std::uint64_t k = 0; k < count; ++k) {
      const auto qw = k < q.lines.size() ? parseLine(q.lines[k]) : std::vector<std::uint32_t>{};
      const auto hw = k < h.lines.size() ? parseLine(h.lines[k]) : std::vector<std::uint32_t>{};
      if (qw.empty() || hw.empty()) {
        result.error = where + ": malformed dump line " + std::to_string(k) + " (qemu '" +
                       (k < q.lines.size() ? q.lines[k] : "") + "')";
        return result;
      }
      ++result.programs;
      if (qw == hw) continue;
      ++result.mismatches;
      if (reported >= o.reports) continue;
      ++reported;
      report << "mismatch: seed " << o.seed << " program " << first + k << ":";
      unsigned shown = 0;
      for (unsigned i = 0; i < kLineWords && shown < 8; ++i) {
        if (qw[i] == hw[i]) continue;
        report << " " << lineWordName(i) << " qemu=" << hex(qw[i]) << " hart=" << hex(hw[i]);
        ++shown;
      }
      report << "\n";
      if (traced < o.traces) {
        ++traced;
        traceProgram(o, first + k, report);
      }
    }
  }
  return result;
}

}  // namespace gleanmer::cpu::differential
