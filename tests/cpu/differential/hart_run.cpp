// The Hart side of the differential (model_runs.h).
#include <cstring>
#include <exception>

#include "gleanmer/cpu/decoder.h"
#include "gleanmer/cpu/elf_loader.h"
#include "gleanmer/cpu/flat_memory.h"
#include "gleanmer/cpu/hart.h"
#include "model_runs.h"
#include "random_program.h"

namespace gleanmer::cpu::differential {

namespace {

constexpr std::uint32_t kUartThr = 0, kUartLsr = 5;
constexpr std::uint32_t kLsrIdle = 0x60;  // THR empty, transmitter idle
// A bound far above any image (a program is a few thousand cycles): a hang is reported, not waited
// on.
constexpr std::uint64_t kMaxCycles = 2'000'000'000ull;

std::vector<std::string> splitLines(const std::string& text) {
  std::vector<std::string> lines;
  std::string cur;
  for (char c : text) {
    if (c == '\n') {
      lines.push_back(cur);
      cur.clear();
    } else if (c != '\r') {
      cur.push_back(c);
    }
  }
  if (!cur.empty()) lines.push_back(cur);
  return lines;
}

std::uint32_t mulhsu(std::uint32_t a, std::uint32_t b) {
  const auto p = static_cast<std::int64_t>(static_cast<std::int32_t>(a)) *
                 static_cast<std::int64_t>(static_cast<std::uint64_t>(b));
  return static_cast<std::uint32_t>(static_cast<std::uint64_t>(p) >> 32);
}

}  // namespace

RunOutput runOnHart(const std::string& elf, InjectedFault fault, const TraceRequest& trace) {
  RunOutput out;
  try {
    FlatMemory mem;
    mem.addRam("ram", kImageBase, kRamSize);
    std::string uart;
    bool finished = false;
    std::uint32_t finish_value = 0;
    Hart* hart_ptr = nullptr;
    mem.addDevice(
        "uart", kUartBase, 0x100,
        [](std::uint32_t off, unsigned, std::uint32_t& v) {
          v = off == kUartLsr ? kLsrIdle : 0;
          return true;
        },
        [&uart](std::uint32_t off, unsigned, std::uint32_t v) {
          if (off == kUartThr) uart.push_back(static_cast<char>(v & 0xFF));
          return true;
        });
    mem.addDevice(
        "finisher", kFinisherBase, 0x1000,
        [](std::uint32_t, unsigned, std::uint32_t& v) {
          v = 0;
          return true;
        },
        [&](std::uint32_t, unsigned, std::uint32_t v) {
          finished = true;
          finish_value = v;
          hart_ptr->requestBreak();
          return true;
        });
    const ElfImage image =
        loadElf(elf, {LoadTarget{"ram", kImageBase, kRamSize,
                                 [&mem](std::uint64_t a, const std::uint8_t* d, std::size_t n) {
                                   mem.write(static_cast<std::uint32_t>(a), d, n);
                                 }}});
    const CpuTiming timing;
    Hart hart(timing, mem, 0, image.entry);
    hart_ptr = &hart;
    mem.connect(hart, true);

    const bool stepping = fault != InjectedFault::kNone || trace.states != nullptr;
    bool tracing = trace.states != nullptr;
    while (!finished && hart.cycle() < kMaxCycles) {
      if (!stepping) {
        const HartExit e = hart.run(hart.cycle() + 100'000'000);
        if (e == HartExit::kFatal) throw std::runtime_error(hart.fatalMessage());
        continue;
      }
      const std::uint32_t pc = hart.pc();
      if (tracing) {
        ArchState s;
        s.pc = pc;
        for (unsigned i = 0; i < 32; ++i)
          s.x[i] = hart.reg(i);
        trace.states->push_back(s);
        if (pc == trace.stop_pc) {
          tracing = false;
          if (fault == InjectedFault::kNone) break;
        }
      }
      std::uint8_t raw[4] = {};
      mem.debugRead(pc, raw, 4);
      std::uint32_t word = 0;
      std::memcpy(&word, raw, 4);
      const DecodedInsn d = decode(word);
      const std::uint32_t a = hart.reg(d.rs1), b = hart.reg(d.rs2);
      const HartExit e = hart.step();
      if (e == HartExit::kFatal) throw std::runtime_error(hart.fatalMessage());
      if (fault == InjectedFault::kMulhSign && d.op == Op::kMulh && hart.pc() == pc + d.len)
        hart.setReg(d.rd, mulhsu(a, b));
    }
    out.lines = splitLines(uart);
    if (!finished && !(trace.states && !tracing)) {
      out.error = "the hart did not reach the finisher";
    } else if (finished && finish_value != kFinisherPass) {
      out.error = "the image wrote " + std::to_string(finish_value) + " to the finisher";
    }
  } catch (const std::exception& e) {
    out.error = std::string("hart: ") + e.what();
  }
  return out;
}

}  // namespace gleanmer::cpu::differential
