#pragma once
// A small SoC for the CPU's SystemC tests (tests/cpu, tests/firmware, tests/bench/cpu) until
// the platform's Soc instantiates CpuCore: the real AxiRouter, Sram, SimControl and Console from
// models/bus and models/io, plus this folder's Clint wiring and a test-only interrupt generator.
//   0x0000_0000  32 KB  sram      (DMI)
//   0x0200_0000  64 KB  clint
//   0x1000_0000 512 KB  glb       (plain memory without DMI: exercises the transport path)
//   0x2000_F000   4 KB  irqgen    (test-only: raises irq_external after N bus cycles)
//   0x3000_0000   4 KB  simctrl   (EXIT -> CpuCore::requestStop)
//   0x3000_1000   4 KB  console
//   extra memories (e.g. 0x8000_0000 for riscv-tests)
#include <cstdint>
#include <memory>
#include <string>
#include <systemc>
#include <utility>
#include <vector>

#include "gleanmer/bus/axi_router.h"
#include "gleanmer/bus/sram.h"
#include "gleanmer/core/clock.h"
#include "gleanmer/core/register_device.h"
#include "gleanmer/cpu/clint.h"
#include "gleanmer/cpu/cpu_core.h"
#include "gleanmer/cpu/elf_loader.h"
#include "gleanmer/io/console.h"
#include "gleanmer/io/sim_control.h"

namespace gleanmer::cpu::testbench {

inline constexpr std::uint32_t kIrqGenBase = 0x2000F000u;
inline constexpr std::uint32_t kIrqGenFireAfter = 0x0;  // W: raise the line after N bus cycles
                                                        //    (0: lower it now)
inline constexpr std::uint32_t kIrqGenLevel = 0x4;      // R: current line level

// Test-only device driving the CPU's external interrupt line.
class IrqGenerator : public bus::RegisterDevice {
 public:
  sc_core::sc_out<bool> irq;
  IrqGenerator(sc_core::sc_module_name name, const bus::Clock& clock);

 private:
  void drive();
  const bus::Clock& clock_;
  bool level_ = false;
  bool target_level_ = false;
  sc_core::sc_event change_;
};

struct TestbenchConfig {
  double cpu_hz = 125e6;      // CPU and bus clock
  double timebase_hz = 10e6;  // mtime tick
  CpuConfig cpu;
  bus::RouterConfig bus;
  std::uint32_t sram_latency_cycles = 1;
  std::uint32_t device_latency_cycles = 1;
  bool connect_clint = true;  // CpuCore::connectClint (exact timer interrupts)
  std::vector<std::pair<std::uint64_t, std::uint64_t>> extra_memories;  // base, size
  io::Console::LineSink console_sink;  // nullptr: collect lines (consoleLines())
};

class Testbench : public sc_core::sc_module {
 public:
  Testbench(sc_core::sc_module_name name, const TestbenchConfig& config);
  ~Testbench() override;

  // Loads an ELF into the memories (backdoor), sets the reset pc to its entry and, if the
  // image has a `tohost` symbol, the tohost watch. Throws ElfError.
  const ElfImage& load(const std::string& path);
  const ElfImage& image() const { return image_; }

  CpuCore& cpu() { return *cpu_; }
  Clint& clint() { return *clint_; }
  bus::AxiRouter& router() { return *router_; }
  bus::Clock& clock() { return clock_; }
  const std::vector<std::string>& consoleLines() const { return lines_; }
  io::Console& console() { return *console_; }

  // Backdoor access to the memories.
  void read(std::uint64_t addr, void* data, std::size_t len) const;
  void write(std::uint64_t addr, const void* data, std::size_t len);
  std::uint32_t readWord(std::uint64_t addr) const;
  std::uint32_t readSymbolWord(const std::string& symbol, std::size_t index = 0) const;

 private:
  struct Memory {
    std::uint64_t base;
    std::unique_ptr<bus::Sram> sram;
  };
  const Memory* memoryFor(std::uint64_t addr, std::size_t len) const;

  TestbenchConfig config_;
  bus::Clock clock_;
  bus::Clock timebase_;
  std::unique_ptr<bus::AxiRouter> router_;
  std::vector<Memory> memories_;
  std::unique_ptr<Clint> clint_;
  std::unique_ptr<io::SimControl> simctrl_;
  std::unique_ptr<io::Console> console_;
  std::unique_ptr<IrqGenerator> irqgen_;
  std::unique_ptr<CpuCore> cpu_;
  sc_core::sc_signal<bool> irq_external_{"irq_external"};
  sc_core::sc_signal<bool> irq_timer_{"irq_timer"};
  sc_core::sc_signal<bool> irq_software_{"irq_software"};
  std::vector<std::string> lines_;
  ElfImage image_;
};

// One line a test or a script can parse:
// "result: stop=<reason> exit=<code> cycles=<n> instret=<n> sleep=<n> time_ps=<n>"
std::string resultLine(const CpuCore& cpu);

}  // namespace gleanmer::cpu::testbench
