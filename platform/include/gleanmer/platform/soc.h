#pragma once
// Soc: the Gleanmer SoC top (docs/architecture.md "SoC platform"). Wires, at the addresses of
// sw-driver/include/gleanmer/memory_map.h:
//   CpuCore "cpu" (models/cpu, master 0 of the bus; MEIP from intc, MTIP/MSIP from the CLINT)
//   AxiRouter (shared AXI-4 bus) <- masters: the CPU, then extra masters (connectMaster)
//   0x0200_0000 Clint "clint" (models/cpu; mtime ticks with the timebase clock)
//   0x0000_0000 Sram "sram" (32 KB, DMI)         0x1000_0000 GlobalBuffer "glb" (512 KB, no DMI)
//   0x0C00_0000 InterruptController "intc"      0x2000_0000 Accelerator "accel" (models/accel)
//   0x3000_0000 SimControl "simctrl"            0x3000_1000 Console "console"
//   0x3000_2000 DepthInput "depth"              0x3000_3000 PoseMailbox "pose"
//   0x3000_4000 QueryInput "query_in"           0x3000_5000 QueryOutput "query_out"
//   HostLink "host" (the testbench host on the external link; streams a FrameSource)
// Interrupt controller sources: accelerator done (1) and error (2), frame ready (3), query
// ready (4), the CLINT timer (5), IO error (6: depth, pose or query input error).
//   extra Sram regions from SocOptions::extra_memories (e.g. 0x8000_0000 for riscv-tests)
// Clock domains (decision 0034): construction and query clocks exist side by side; the CPU, the
// bus, the memories and the devices run in the domain named by clocks.soc_domain
// (construction by default).
#include <cstdint>
#include <memory>
#include <ostream>
#include <string>
#include <systemc>
#include <vector>

#include "gleanmer/accel/accelerator.h"
#include "gleanmer/bus/axi_router.h"
#include "gleanmer/bus/global_buffer.h"
#include "gleanmer/bus/sram.h"
#include "gleanmer/platform/cpu_phase_activity.h"
#include "gleanmer/config/fields.h"
#include "gleanmer/core/clock.h"
#include "gleanmer/cpu/clint.h"
#include "gleanmer/cpu/cpu_config.h"
#include "gleanmer/cpu/cpu_core.h"
#include "gleanmer/cpu/extra_memory.h"
#include "gleanmer/io/console.h"
#include "gleanmer/io/depth_input.h"
#include "gleanmer/io/host_link.h"
#include "gleanmer/io/pose_mailbox.h"
#include "gleanmer/io/query_streams.h"
#include "gleanmer/io/sim_control.h"
#include "gleanmer/platform/config.h"
#include "gleanmer/platform/interrupt_controller.h"
#include "gleanmer/power/architecture.h"

namespace gleanmer::platform {

// The typed configuration the SoC is built from. Its fields (and those of the model structs it
// nests) are described once in SocConfig::fields(); the platform registry, fromConfig() and the
// reference page docs/configuration.md are derived from those descriptions.
struct SocConfig {
  double construction_hz = 125e6;
  double construction_vdd = 0.85;
  double query_hz = 250e6;
  double query_vdd = 0.95;
  std::string soc_domain = "construction";
  double timebase_hz = 10e6;
  bus::RouterConfig bus;
  cpu::CpuConfig cpu;  // reset_pc, quantum, DMI, timing, max_cycles (SoC cycles), max_seconds
  // The default cycle budget of `run` when sim.max_cycles is 0 (defaultCycleBudget()).
  std::uint64_t budget_cycles_per_frame = 100'000'000;
  std::uint64_t budget_cycles_per_coordinate = 10'000;
  bus::MasterConfig cpu_master{"cpu", 0, 0};
  // The Gaussian management engine's cache (or its uncached accesses) as bus master "gm".
  bus::MasterConfig gm_master{"gm", 1, 0};
  bus::SramConfig sram{32 * 1024, 1, 1, true};
  bus::GlobalBufferConfig glb;
  std::uint32_t extra_read_latency_cycles = 1;
  std::uint32_t extra_write_latency_cycles = 1;
  std::uint32_t register_latency_cycles = 1;
  io::HostLinkConfig host;  // bandwidth, watchdog (the fault is set by run --fault)
  std::size_t depth_fifo_rows = 4;
  std::size_t query_in_fifo_batches = 4;
  std::size_t query_out_fifo_batches = 4;
  accel::AcceleratorConfig accel;
  power::ArchitectureAssumptions power_arch;  // power.arch.*: the energy/area model's guesses

  // Every SoC key: clocks.*, cpu.*, sim.*, bus.*, memories.*, devices.*, io.*, accel.*,
  // power.arch.*.
  static const config::Fields<SocConfig>& fields();
  // The typed configuration of `config`'s effective values, with the derived fields filled in
  // (the accelerator's clocks and register latency, the SS interleave, the global buffer the
  // map may use) and checked across fields: a ConfigError naming the keys, their values and
  // where they came from, before anything is simulated.
  static SocConfig fromConfig(const config::Config& config);
};

// --memory BASE:SIZE, shared with gleanmer-cpu-tb (one size limit: cpu::kMaxExtraMemoryBytes).
using cpu::ExtraMemory;
using cpu::parseExtraMemory;

struct SocOptions {
  io::Console::LineSink console_sink;       // nullptr = stdout with "[fw] "
  std::vector<ExtraMemory> extra_memories;  // --memory BASE:SIZE
  // false: no CpuCore and no Clint (tests that drive the bus with their own masters).
  bool with_cpu = true;
};

class Soc : public sc_core::sc_module {
 public:
  Soc(sc_core::sc_module_name name, const SocConfig& config, const SocOptions& options = {});
  ~Soc() override;

  const SocConfig& config() const { return config_; }
  bus::Clock& socClock() {
    return config_.soc_domain == "query" ? query_clock_ : construction_clock_;
  }
  bus::Clock& constructionClock() { return construction_clock_; }
  bus::Clock& queryClock() { return query_clock_; }
  bus::Clock& timebase() { return timebase_; }

  bus::AxiRouter& router() { return *router_; }
  bus::Sram& sram() { return *sram_; }
  bus::GlobalBuffer& globalBuffer() { return *glb_; }
  InterruptController& intc() { return *intc_; }
  bool hasCpu() const { return cpu_ != nullptr; }
  cpu::CpuCore& cpu() { return *cpu_; }  // only if hasCpu()
  // The CPU's work per accelerator phase (nullptr without a CPU).
  const CpuPhaseActivity* cpuActivity() const { return cpu_activity_.get(); }
  cpu::Clint& clint() { return *clint_; }
  io::Console& console() { return *console_; }
  io::SimControl& simControl() { return *simctrl_; }
  accel::Accelerator& accelerator() { return *accel_; }
  io::DepthInput& depthInput() { return *depth_; }
  io::PoseMailbox& poseMailbox() { return *pose_; }
  io::QueryInput& queryInput() { return *query_in_; }
  io::QueryOutput& queryOutput() { return *query_out_; }
  io::HostLink& hostLink() { return *host_; }
  // The host link's fatal message (watchdog, unreadable frame), empty if none.
  const std::string& hostFault() const { return host_->fatalMessage(); }
  // The MEIP line driven by the interrupt controller.
  sc_core::sc_signal<bool>& externalIrq() { return irq_external_; }

  // Connects a further bus master (tests' traffic generators; later the accelerator engines).
  template <typename InitiatorSocket>
  std::uint32_t connectMaster(InitiatorSocket& socket, bus::MasterConfig master) {
    return router_->connectMaster(socket, std::move(master));
  }

  // Memories that hold program images (for the ELF loader): base, size, backdoor.
  struct MemoryView {
    std::string name;
    std::uint64_t base;
    bus::Sram* memory;
  };
  std::vector<MemoryView> programMemories();

  // Writes the bus and memory statistics.
  void printStats(std::ostream& os) const;

 private:
  SocConfig config_;
  bus::Clock construction_clock_;
  bus::Clock query_clock_;
  bus::Clock timebase_;
  std::unique_ptr<bus::AxiRouter> router_;
  std::unique_ptr<cpu::CpuCore> cpu_;
  std::uint32_t cpu_master_id_ = 0;
  std::unique_ptr<CpuPhaseActivity> cpu_activity_;
  std::unique_ptr<cpu::Clint> clint_;
  std::unique_ptr<bus::Sram> sram_;
  std::unique_ptr<bus::GlobalBuffer> glb_;
  std::unique_ptr<InterruptController> intc_;
  std::unique_ptr<io::DepthInput> depth_;
  std::unique_ptr<io::PoseMailbox> pose_;
  std::unique_ptr<io::QueryInput> query_in_;
  std::unique_ptr<io::QueryOutput> query_out_;
  std::unique_ptr<accel::Accelerator> accel_;
  std::unique_ptr<io::HostLink> host_;
  std::unique_ptr<io::SimControl> simctrl_;
  std::unique_ptr<io::Console> console_;
  std::vector<std::unique_ptr<bus::Sram>> extra_;
  sc_core::sc_signal<bool> irq_external_{"irq_external"};
  sc_core::sc_signal<bool> irq_timer_{"irq_timer"};
  sc_core::sc_signal<bool> irq_software_{"irq_software"};
};

}  // namespace gleanmer::platform
