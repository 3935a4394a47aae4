#include "gleanmer/platform/soc.h"

#include <iomanip>

#include "gleanmer/cache/cache_config.h"
#include "gleanmer/memory_map.h"

namespace gleanmer::platform {

namespace {

// "key = value (from source)" for an error message about a combination of values.
std::string settingOf(const config::Config& c, const std::string& key) {
  const nlohmann::json& v = c.valueOf(key);
  std::string text = key + " = " + (v.is_string() ? v.get<std::string>() : v.dump());
  const std::string& source = c.sourceOf(key);
  return text + (source == "default" ? " (default)" : " (from " + source + ")");
}

ConfigError combinationError(const config::Config& c, const std::vector<std::string>& keys,
                             const std::string& why) {
  std::string text;
  for (const std::string& k : keys)
    text += (text.empty() ? "" : ", ") + settingOf(c, k);
  return ConfigError(text + ": " + why);
}

// The checks no single key's range expresses; run when the configuration is loaded.
void checkCombinations(const config::Config& c, const SocConfig& s) {
  const accel::AcceleratorConfig& a = s.accel;
  const std::string why = cache::checkCacheConfig(a.gm.cache);
  if (!why.empty()) {
    // The keys the message is about: the data array's, or the geometry's.
    if (why.rfind("cache.data_width_bytes", 0) == 0 || why.rfind("cache.banks", 0) == 0) {
      throw combinationError(
          c, {"accel.cache.line_bytes", "accel.cache.data_width_bytes", "accel.cache.banks"}, why);
    }
    throw combinationError(c, {"accel.cache.size_kb", "accel.cache.line_bytes", "accel.cache.ways"},
                           why);
  }
  if (a.gm.cache.capacity_bytes != 0 && a.gm.capacity_bytes % a.gm.cache.line_bytes != 0) {
    throw combinationError(c, {"memories.glb.size_bytes", "accel.cache.line_bytes"},
                           "the global buffer must be a whole number of cache lines");
  }
  const int k = a.options.free_bases_rays;
  if (k != 1 && k != 6 && k != 7) {
    throw combinationError(c, {"accel.fgbg.rays"}, "K must be 1, 6 or 7 (the golden model's)");
  }
}

}  // namespace

SocConfig SocConfig::fromConfig(const config::Config& c) {
  SocConfig s;
  config::readFields(c, fields(), s);
  // Fields that follow others (one key each, copied where the models take them).
  s.sram.dmi = true;
  accel::AcceleratorConfig& a = s.accel;
  a.register_latency_cycles = s.register_latency_cycles;
  a.construction_hz = s.construction_hz;
  a.query_hz = s.query_hz;
  a.resolveInterleave();
  a.gm.fusion = a.fusion.cost;
  a.gm.glb_base = GLEANMER_GLB_BASE;
  a.gm.capacity_bytes = static_cast<std::uint32_t>(s.glb.size_bytes);
  a.gm.bus_width_bytes = s.bus.width_bytes;
  s.glb.bus_width_bytes = s.bus.width_bytes;
  checkCombinations(c, s);
  return s;
}

Soc::Soc(sc_core::sc_module_name name, const SocConfig& config, const SocOptions& options)
    : sc_module(name),
      config_(config),
      construction_clock_("construction", config.construction_hz),
      query_clock_("query", config.query_hz),
      timebase_("timebase", config.timebase_hz) {
  bus::Clock& clk = socClock();
  router_ = std::make_unique<bus::AxiRouter>("bus", clk, config_.bus);
  if (options.with_cpu) {
    // The CPU is master 0; it runs in the SoC clock (decision 0034).
    cpu_ = std::make_unique<cpu::CpuCore>("cpu", clk, config_.cpu);
    cpu_master_id_ = router_->connectMaster(cpu_->socket, config_.cpu_master);
  }
  sram_ = std::make_unique<bus::Sram>("sram", clk, config_.sram);
  glb_ = std::make_unique<bus::GlobalBuffer>("glb", clk, config_.glb);
  intc_ = std::make_unique<InterruptController>("intc", clk, config_.register_latency_cycles);
  depth_ = std::make_unique<io::DepthInput>("depth", clk, config_.register_latency_cycles,
                                            io::DepthInputConfig{config_.depth_fifo_rows});
  pose_ = std::make_unique<io::PoseMailbox>("pose", clk, config_.register_latency_cycles);
  query_in_ = std::make_unique<io::QueryInput>("query_in", clk, config_.register_latency_cycles,
                                               config_.query_in_fifo_batches);
  query_out_ = std::make_unique<io::QueryOutput>("query_out", clk, config_.register_latency_cycles,
                                                 config_.query_out_fifo_batches);
  // The accelerator's registers answer at the bus clock; its engines run in the construction
  // clock (decision 0034).
  accel_ = std::make_unique<accel::Accelerator>("accel", clk, config_.accel, depth_->fifo(),
                                                &query_in_->fifo(), &query_out_->fifo());
  if (cpu_) {
    cpu_activity_ =
        std::make_unique<CpuPhaseActivity>(*cpu_, *router_, cpu_master_id_, *accel_);
    accel_->setPhaseObserver(
        [meter = cpu_activity_.get()](accel::AccelPhase ending) { meter->close(ending); });
  }
  host_ = std::make_unique<io::HostLink>("host", clk, config_.host, *depth_, *pose_, *query_in_,
                                         *query_out_);
  simctrl_ = std::make_unique<io::SimControl>("simctrl", clk, config_.register_latency_cycles);
  console_ = std::make_unique<io::Console>("console", clk, config_.register_latency_cycles,
                                           options.console_sink);
  intc_->irq.bind(irq_external_);
  if (cpu_) {
    clint_ = std::make_unique<cpu::Clint>("clint", timebase_, clk,
                                          cpu::ClintConfig{config_.register_latency_cycles});
    clint_->timer_irq.bind(irq_timer_);
    clint_->software_irq.bind(irq_software_);
    cpu_->irq_external.bind(irq_external_);
    cpu_->irq_timer.bind(irq_timer_);
    cpu_->irq_software.bind(irq_software_);
    cpu_->connectClint(*clint_);
    intc_->connectSource(kIntcTimer, irq_timer_);
    // Firmware's EXIT write ends the run through the CPU (it syncs, then calls sc_stop()).
    simctrl_->setStopHandler(
        [cpu = cpu_.get()](int code) { cpu->requestStop(cpu::StopReason::kExitRegister, code); });
    // A host-side failure (watchdog) ends the run the same way; run reports the host's message.
    host_->setFatalHandler(
        [cpu = cpu_.get()](const std::string&) { cpu->requestStop(cpu::StopReason::kFatal, 0); });
  }
  // Interrupt lines of the accelerator and the IO pages into the interrupt controller.
  InterruptController* intc = intc_.get();
  accel_->doneLine().connect([intc](bool l) { intc->setLevel(kIntcAccelDone, l); });
  accel_->errorLine().connect([intc](bool l) { intc->setLevel(kIntcAccelError, l); });
  depth_->frameReadyLine().connect([intc](bool l) { intc->setLevel(kIntcFrameReady, l); });
  query_in_->readyLine().connect([intc](bool l) { intc->setLevel(kIntcQueryReady, l); });
  auto io_error = [this, intc](bool) {
    intc->setLevel(kIntcIoError, depth_->errorLine().level() || pose_->errorLine().level() ||
                                     query_in_->errorLine().level());
  };
  depth_->errorLine().connect(io_error);
  pose_->errorLine().connect(io_error);
  query_in_->errorLine().connect(io_error);

  // Targets at the memory map (memory_map.h is the single source of truth).
  // The Gaussian management engine reaches the global buffer as bus master "gm" (after the CPU).
  router_->connectMaster(accel_->gm().memory().socket, config_.gm_master);
  router_->connectTarget(sram_->socket, "sram", GLEANMER_SRAM_BASE, config_.sram.size_bytes);
  if (clint_) {
    router_->connectTarget(clint_->socket, "clint", GLEANMER_CLINT_BASE, GLEANMER_CLINT_SIZE);
  }
  router_->connectTarget(intc_->socket, "intc", GLEANMER_INTC_BASE, GLEANMER_INTC_SIZE);
  router_->connectTarget(glb_->socket, "glb", GLEANMER_GLB_BASE, config_.glb.size_bytes);
  router_->connectTarget(accel_->registers().socket, "accel", GLEANMER_ACCEL_BASE,
                         GLEANMER_ACCEL_SIZE);
  router_->connectTarget(simctrl_->socket, "simctrl", GLEANMER_SIMCTRL_BASE, GLEANMER_IO_PAGE_SIZE);
  router_->connectTarget(console_->socket, "console", GLEANMER_CONSOLE_BASE, GLEANMER_IO_PAGE_SIZE);
  router_->connectTarget(depth_->socket, "depth", GLEANMER_IO_BASE + GLEANMER_IO_DEPTH_OFFSET,
                         GLEANMER_IO_PAGE_SIZE);
  router_->connectTarget(pose_->socket, "pose", GLEANMER_IO_BASE + GLEANMER_IO_POSE_OFFSET,
                         GLEANMER_IO_PAGE_SIZE);
  router_->connectTarget(query_in_->socket, "query_in",
                         GLEANMER_IO_BASE + GLEANMER_IO_QUERY_IN_OFFSET, GLEANMER_IO_PAGE_SIZE);
  router_->connectTarget(query_out_->socket, "query_out",
                         GLEANMER_IO_BASE + GLEANMER_IO_QUERY_OUT_OFFSET, GLEANMER_IO_PAGE_SIZE);
  for (std::size_t i = 0; i < options.extra_memories.size(); ++i) {
    const ExtraMemory& m = options.extra_memories[i];
    const std::string mem_name = "mem" + std::to_string(i);
    extra_.push_back(
        std::make_unique<bus::Sram>(mem_name.c_str(), clk,
                                    bus::SramConfig{m.size, config_.extra_read_latency_cycles,
                                                    config_.extra_write_latency_cycles, true}));
    router_->connectTarget(extra_.back()->socket, mem_name, m.base, m.size);
  }
  if (cpu_) {
    // Memories: no sync on access, DMI where granted. Everything else is a device.
    cpu_->addMemoryRegion(GLEANMER_SRAM_BASE, config_.sram.size_bytes);
    cpu_->addMemoryRegion(GLEANMER_GLB_BASE, config_.glb.size_bytes);
    for (const ExtraMemory& m : options.extra_memories)
      cpu_->addMemoryRegion(m.base, m.size);
  }
}

Soc::~Soc() = default;

std::vector<Soc::MemoryView> Soc::programMemories() {
  std::vector<MemoryView> out{{"sram", GLEANMER_SRAM_BASE, sram_.get()},
                              {"glb", GLEANMER_GLB_BASE, glb_.get()}};
  for (std::size_t i = 0; i < extra_.size(); ++i) {
    for (const bus::Region& r : router_->addressMap().regions()) {
      if (r.name == "mem" + std::to_string(i)) out.push_back({r.name, r.base, extra_[i].get()});
    }
  }
  return out;
}

void Soc::printStats(std::ostream& os) const {
  router_->printStats(os);
  const bus::RequesterCounters t = glb_->total();
  os << "  glb: reads=" << t.reads << " writes=" << t.writes << " read_bytes=" << t.read_bytes
     << " write_bytes=" << t.write_bytes << " high_water=" << glb_->highWaterMark() << " bytes\n";
}

}  // namespace gleanmer::platform
