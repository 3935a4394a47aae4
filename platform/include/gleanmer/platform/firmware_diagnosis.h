#pragma once
// FirmwareDiagnosis: the VP's own explanation of a firmware fault or hang, as a board's debug
// probe would give it (docs/firmware.md "Faults and hangs"), from the SoC's state only: it reads
// registers through their side-effect-free peek and adds no simulated time.
//   - busError(): one line per bus error of the CPU (DECERR, SLVERR): the access (load, store or
//     fetch, size), the address, the target device and register, the reason the device refused
//     it (a read-only register written, a write-only one read, a width it does not take, no
//     register there, a value refused) and the PC as function and source line;
//   - hang(): at the end of a run that did not exit (deadlock, max-cycles, max-seconds, host link
//     watchdog): one "diagnosis:" line naming the cause, then one "waiting:" line per master
//     (CPU, accelerator, depth input and host link) with the state it is in.
#include <cstdint>
#include <string>
#include <vector>

#include "gleanmer/cpu/cpu_core.h"
#include "gleanmer/cpu/elf_loader.h"
#include "gleanmer/cpu/source_locator.h"

namespace gleanmer::bus {
class RegisterDevice;
}

namespace gleanmer::platform {

class Soc;

class FirmwareDiagnosis {
 public:
  // `image` must outlive this object.
  FirmwareDiagnosis(Soc& soc, const cpu::ElfImage& image);

  std::string busError(const cpu::BusErrorEvent& e) const;
  std::vector<std::string> hang() const;
  // The named registers of a device ("clint" or a register device's bus region: "accel",
  // "intc", "console", ...) with their values, read without side effects; empty if there is no
  // such device. For gdb's `monitor regs DEVICE`.
  std::vector<std::string> deviceRegisters(const std::string& device) const;
  // "function+0xoff at file:line" of a firmware address.
  std::string where(std::uint32_t pc) const { return source_.describe(pc); }

 private:
  struct Target {
    std::string name;  // the bus region, e.g. "accel"
    std::uint64_t offset = 0;
    const bus::RegisterDevice* device = nullptr;  // nullptr: a memory or the CLINT
  };
  Target targetAt(std::uint32_t address) const;
  std::string registerName(const Target& t) const;
  std::string cpuState() const;
  bool inWfi() const;  // asleep now, or the run was stopped while it slept
  // The innermost return address on the stack that leaves the current function (a caller), or
  // 0: a heuristic (no unwind tables), for "called from".
  std::uint32_t callerOf(std::uint32_t pc) const;

  Soc& soc_;
  const cpu::ElfImage& image_;
  cpu::SourceLocator source_;
};

}  // namespace gleanmer::platform
