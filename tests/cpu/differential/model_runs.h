#pragma once
// Running a differential image on the two models: the project's Hart (kernel-free, FlatMemory
// with the UART and finisher of QEMU's virt machine) and qemu-system-riscv32. Both return the
// UART lines; with a trace, the architectural state before every instruction up to `stop_pc`.

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace gleanmer::cpu::differential {

struct ArchState {
  std::uint32_t pc = 0;
  std::array<std::uint32_t, 32> x{};
};

struct RunOutput {
  std::vector<std::string> lines;  // UART output, one entry per line
  std::string error;               // non-empty: the run did not finish normally
};

// A deliberate ISS fault for checking that the differential catches one (test binary only: it
// patches the result after the Hart executed the instruction, the Hart itself is unchanged).
enum class InjectedFault {
  kNone,
  kMulhSign,  // mulh treats rs2 as unsigned (computes mulhsu)
};

struct TraceRequest {
  std::vector<ArchState>* states = nullptr;  // nullptr: no trace
  std::uint32_t stop_pc = 0;                 // the trace ends at the first state with this pc
};

RunOutput runOnHart(const std::string& elf, InjectedFault fault, const TraceRequest& trace = {});

// `qemu`: the qemu-system-riscv32 executable; `log_path`: where QEMU writes its trace.
RunOutput runOnQemu(const std::string& qemu, const std::string& elf, const TraceRequest& trace = {},
                    const std::string& log_path = {});

// The QEMU command line used (for reports and for users re-running by hand).
std::string qemuCommand(const std::string& qemu, const std::string& elf, bool trace,
                        const std::string& log_path);

}  // namespace gleanmer::cpu::differential
