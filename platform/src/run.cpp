// gleanmer-vp run: build the SoC, load the ELF, (with a frame source) fill the firmware's config
// block and stream the frames, run, print the summary, map the stop reason to the process exit
// code (exit_codes.h).
#include <fmt/format.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <string>

#include "gleanmer/cpu/elf_loader.h"
#include "gleanmer/gmmap/map_file.h"
#include "gleanmer/gmmap/query_workload.h"
#include "gleanmer/output_file/output_file.h"
#include "gleanmer/platform/config_block.h"
#include "gleanmer/platform/exit_codes.h"
#include "gleanmer/platform/cpu_profile.h"
#include "gleanmer/platform/firmware_diagnosis.h"
#include "gleanmer/platform/power_architecture.h"
#include "gleanmer/platform/run_options.h"
#include "gleanmer/platform/run_report.h"
#include "gleanmer/platform/soc.h"
#include "gleanmer/platform/vcd.h"
#include "gleanmer/platform/workload_config.h"
#include "gleanmer/power/gmmap_activity.h"
#include "gleanmer/report/progress_bar.h"
#include "gleanmer/scenarios/explored_waypoints.h"
#include "gleanmer/scenarios/prefetch_source.h"

#if defined(__SANITIZE_ADDRESS__)
#include <pthread.h>
#include <sanitizer/common_interface_defs.h>
#endif

namespace {

// AddressSanitizer tracks the stack it unpoisons when an exception is thrown. The kernel's
// coroutines switch stacks without telling it (the distribution's SystemC is not built with
// the sanitizer's fiber hooks), so after sc_start it can take a coroutine's stack for the main
// one: it then skips the unpoisoning on the next throw and reports a false stack overflow.
// Declaring a switch back onto the main thread's own stack puts its bounds right again.
// Nothing happens in builds without the sanitizer.
void resyncSanitizerStack() {
#if defined(__SANITIZE_ADDRESS__)
  pthread_attr_t attr;
  if (pthread_getattr_np(pthread_self(), &attr) != 0) return;
  void* bottom = nullptr;
  std::size_t size = 0;
  if (pthread_attr_getstack(&attr, &bottom, &size) == 0 && bottom != nullptr && size > 0) {
    __sanitizer_start_switch_fiber(nullptr, bottom, size);
    __sanitizer_finish_switch_fiber(nullptr, nullptr, nullptr);
  }
  pthread_attr_destroy(&attr);
#endif
}

}  // namespace

namespace gleanmer::platform {

namespace {

int exitCodeFor(cpu::StopReason reason, int firmware_code) {
  switch (reason) {
    case cpu::StopReason::kExitRegister:
    case cpu::StopReason::kTohost:
      // Outside the pass-through range a code would collide with the VP's own codes, wrap to 0
      // (256) or look like a signal to a shell (128 and above).
      return firmware_code >= 0 && firmware_code <= kMaxPassThroughExitCode
                 ? firmware_code
                 : kExitFirmwareCodeOutOfRange;
    case cpu::StopReason::kMaxCycles:
      return kExitMaxCycles;
    case cpu::StopReason::kMaxSeconds:
      return kExitMaxSeconds;
    case cpu::StopReason::kGdbDetach:
      return kExitGdbDetach;
    case cpu::StopReason::kRunaway:
      return kExitRunaway;
    case cpu::StopReason::kFatal:
    case cpu::StopReason::kNone:
      return kExitFatal;
  }
  return kExitFatal;
}

std::string hex32(std::uint32_t v) {
  char buf[16];
  std::snprintf(buf, sizeof(buf), "0x%08x", v);
  return buf;
}

// Writes the config block into the firmware's `gleanmer_config_block` (before reset).
void fillConfigBlock(Soc& soc, const cpu::ElfImage& image, const std::string& elf,
                     const gleanmer_config_block& block) {
  const std::optional<std::uint32_t> addr = image.symbol(GLEANMER_CONFIG_SYMBOL);
  if (!addr) {
    spdlog::warn("{}: no '{}' symbol: the firmware gets no configuration from the frame source",
                 elf, GLEANMER_CONFIG_SYMBOL);
    return;
  }
  // Outside the file-backed part of a segment (.bss, NOLOAD) the start code zeroes the block
  // after the VP filled it.
  const bool initialised =
      std::any_of(image.segments.begin(), image.segments.end(), [&](const cpu::Segment& s) {
        return *addr >= s.paddr && *addr + sizeof(block) <= s.paddr + s.data.size();
      });
  if (!initialised) {
    spdlog::warn(
        "{}: '{}' at {} is not in an initialised section (.bss?): the start code zeroes it "
        "after the VP filled it; put it in .data (the SDK's gleanmer_fw::config_block does)",
        elf, GLEANMER_CONFIG_SYMBOL, hex32(*addr));
  }
  for (const Soc::MemoryView& m : soc.programMemories()) {
    if (*addr >= m.base && *addr + sizeof(block) <= m.base + m.memory->size()) {
      m.memory->load(*addr - m.base, &block, sizeof(block));
      return;
    }
  }
  throw ConfigError(elf + ": symbol '" GLEANMER_CONFIG_SYMBOL "' is not inside a memory");
}

void addProbes(VcdTracer& vcd, Soc& soc) {
  cpu::CpuCore& cpu = soc.cpu();
  vcd.add("cpu", "sleeping", 1, [&cpu] { return cpu.asleep() ? 1u : 0u; });
  vcd.add("cpu", "meip", 1, [&soc] { return soc.externalIrq().read() ? 1u : 0u; });
  InterruptController& intc = soc.intc();
  const std::pair<unsigned, const char*> lines[] = {{kIntcAccelDone, "accel_done"},
                                                    {kIntcAccelError, "accel_error"},
                                                    {kIntcFrameReady, "frame_ready"},
                                                    {kIntcQueryReady, "query_ready"},
                                                    {kIntcTimer, "timer"},
                                                    {kIntcIoError, "io_error"}};
  for (const auto& [source, name] : lines) {
    vcd.add("intc", name, 1, [&intc, s = source] { return (intc.level() >> s) & 1u; });
  }
  vcd.add("intc", "pending", 8, [&intc] { return intc.pending() & 0xFFu; });
  accel::Accelerator& acc = soc.accelerator();
  vcd.add("accel", "busy", 1, [&acc] { return acc.busy() ? 1u : 0u; });
  vcd.add("accel", "decoder_busy", 1, [&acc] { return acc.decoder().busy() ? 1u : 0u; });
  vcd.add("accel", "decoder_state", 2,
          [&acc] { return static_cast<std::uint64_t>(acc.decoder().state()); });
  vcd.add("accel", "decoder_out_fifo", 16, [&acc] { return acc.decoderOutput().size(); });
  io::DepthInput& depth = soc.depthInput();
  vcd.add("io", "depth_fifo", 16, [&depth] { return depth.fifo().size(); });
  vcd.add("io", "frame_valid", 1, [&depth] { return depth.frameValid() ? 1u : 0u; });
  vcd.add("io", "streaming", 1, [&depth] { return depth.streaming() ? 1u : 0u; });
  io::PoseMailbox& pose = soc.poseMailbox();
  vcd.add("io", "pose_full", 1, [&pose] { return pose.full() ? 1u : 0u; });
  io::QueryInput& qin = soc.queryInput();
  vcd.add("io", "query_in_fifo", 16, [&qin] { return qin.fifo().size(); });
  io::QueryOutput& qout = soc.queryOutput();
  vcd.add("io", "query_out_fifo", 16, [&qout] { return qout.fifo().size(); });
}

void fillSummary(RunSummary& s, Soc& soc, const scenarios::FrameSource* source) {
  const bus::Clock& soc_clock = soc.socClock();
  const cpu::CpuStats& st = soc.cpu().stats();
  s.simulated_seconds = sc_core::sc_time_stamp().to_seconds();
  s.soc_hz = soc_clock.frequencyHz();
  s.construction_hz = soc.constructionClock().frequencyHz();
  s.soc_cycles = soc_clock.now();
  s.instructions = st.instructions;
  s.cpu_sleep_cycles = st.sleep_cycles;
  s.cpu_stall_cycles = st.stall_cycles;
  s.interrupts = st.interrupts;
  io::HostLink& host = soc.hostLink();
  s.frames_in_source = source != nullptr ? source->frameCount() : 0;
  s.frames_in_sequence = source != nullptr ? source->innermost().frameCount() : 0;
  s.frames_sent = static_cast<int>(host.frames().size());
  for (const accel::AccelFrameRecord& r : soc.accelerator().frames()) {
    if (r.kind != accel::AccelFrameRecord::Kind::kFrame) continue;  // queries, flushes
    FrameSummary f;
    f.index = r.frame_index;
    for (const io::HostFrameRecord& h : host.frames()) {
      if (static_cast<std::uint32_t>(h.index) == r.frame_index) f.ready_soc_cycle = h.ready_cycle;
    }
    f.start_cycle = r.start_cycle;
    f.end_cycle = r.end_cycle;
    f.cycles = r.cycles;
    f.pixels = r.decode.pixels;
    f.valid_pixels = r.decode.valid_pixels;
    f.stall_in_cycles = r.stall_in_cycles;
    f.stall_out_cycles = r.stall_out_cycles;
    f.error = r.error;
    if (f.error == 0 && f.pixels > 0 && f.valid_pixels == 0) {
      // Valid input that adds nothing to the map, as in gleanmer-ref (docs/scenarios.md).
      spdlog::warn(
          "frame {}: no valid depth pixel (all {} pixels are 0 or beyond max_depth); it "
          "adds nothing to the map",
          f.index, f.pixels);
    }
    s.frames.push_back(f);
  }
  s.link_in_bytes = host.inLink().bytes();
  s.link_in_busy_cycles = host.inLink().busyCycles();
  s.link_out_bytes = host.outLink().bytes();
  const io::DepthFifo& fifo = soc.depthInput().fifo();
  s.depth_fifo_capacity = fifo.capacity();
  s.depth_fifo_max_level = fifo.occupancy().maxLevel();
  s.depth_fifo_mean_level = fifo.occupancy().averageLevel(fifo.clock().now());
  s.host_held_cycles = fifo.producerStallCycles();
  bus::AxiRouter& router = soc.router();
  for (std::size_t m = 0; m < router.numMasters(); ++m)
    s.bus_transactions += router.masterStats(m).transactions;
  const bool crossbar = router.config().topology == bus::BusTopology::kCrossbar;
  for (std::size_t t = 0; t < (crossbar ? router.numTargets() : 1); ++t) {
    s.bus_read_busy_cycles += router.readChannelBusyCycles(t);
    s.bus_write_busy_cycles += router.writeChannelBusyCycles(t);
  }
  const accel::DepthDecoderEngine& dec = soc.accelerator().decoder();
  s.decoder_busy_cycles = dec.cycles(accel::EngineState::kBusy);
  s.decoder_stall_in_cycles = dec.cycles(accel::EngineState::kStallIn);
  s.decoder_stall_out_cycles = dec.cycles(accel::EngineState::kStallOut);
  s.decoder_idle_cycles = dec.cycles(accel::EngineState::kIdle);
  for (std::size_t c = 0; c < cpu::kInstrClassCount; ++c) {
    s.activity.emplace_back(
        "cpu", std::string("instr_") + cpu::instrClassName(static_cast<cpu::InstrClass>(c)),
        st.per_class[c]);
  }
  soc.accelerator().forEachActivity(
      [&s](const char* c, const char* a, std::uint64_t n) { s.activity.emplace_back(c, a, n); });
  s.activity.emplace_back("io", "depth_word_in", soc.depthInput().wordsIn());
  s.activity.emplace_back("io", "pose_in", soc.poseMailbox().posesIn());
  s.activity.emplace_back("io", "query_coordinate_in", soc.queryInput().coordinatesIn());
  s.activity.emplace_back("io", "result_out", soc.queryOutput().resultsOut());
}

const char* requesterName(cache::RequesterId id) {
  switch (id) {
    case cache::requester::kRTreeEngine:
      return "rtree";
    case cache::requester::kFusionEngine:
      return "fusion";
    case cache::requester::kRegressionUnit:
      return "regression";
    case cache::requester::kFirmware:
      return "flush";
    default:
      return "other";
  }
}

// The golden model's counters of everything the construction engines did.
gmmap::FrameCounters constructionCounters(const accel::Accelerator& acc_const) {
  auto& acc = const_cast<accel::Accelerator&>(acc_const);
  gmmap::FrameCounters c = acc.fusion().totals();  // fusion, R-trees, storage, free space
  c.decode = acc.decoder().totals();
  c.ss = acc.ss().totals();
  c.sf = acc.sf().totals();
  c.gaussians += acc.sf().gaussianTotals();
  c.free_space += acc.fgbg().totals();
  c.frames = acc.fusion().framesDone();
  return c;
}

// Cache, buffer and bus actions from the real cache counters (instead of the golden model's
// no-cache traffic).
void addCacheTraffic(power::Activity& a, const cache::CacheCounters& c, std::uint32_t line_bytes,
                     std::uint32_t bus_bytes, std::uint32_t word_bytes) {
  // Data-array words of accel.cache.data_width_bytes (the energy table's word).
  auto words = [word_bytes](std::uint64_t bytes) { return (bytes + word_bytes - 1) / word_bytes; };
  a.add(power::vocab::kCacheReadHit, c.read_hits);
  a.add(power::vocab::kCacheReadMiss, c.read_misses);
  a.add(power::vocab::kCacheWriteHit, c.write_hits);
  a.add(power::vocab::kCacheWriteMiss, c.write_misses);
  a.add(power::vocab::kCacheReadWord, words(c.read_bytes));
  a.add(power::vocab::kCacheWriteWord, words(c.write_bytes));
  a.add(power::vocab::kCacheFillWord, words(std::uint64_t{c.fills} * line_bytes));
  a.add(power::vocab::kCacheWritebackWord, words(std::uint64_t{c.write_backs} * line_bytes));
  const std::uint64_t rbeats = (c.bytes_from_memory + bus_bytes - 1) / bus_bytes;
  const std::uint64_t wbeats = (c.bytes_to_memory + bus_bytes - 1) / bus_bytes;
  a.add(power::vocab::kGlbReadBeat, rbeats);
  a.add(power::vocab::kGlbWriteBeat, wbeats);
  a.add(power::vocab::kInterconnectReadBeat, rbeats);
  a.add(power::vocab::kInterconnectWriteBeat, wbeats);
  a.add(power::vocab::kInterconnectBurst,
        c.fills + c.write_backs + c.write_throughs + c.uncached_reads + c.uncached_writes);
}

// Copies an activity without its memory traffic (glb, interconnect): the VP counts those itself.
power::Activity withoutMemoryTraffic(const power::Activity& in) {
  power::Activity out(in.domain(), in.elapsedCycles());
  for (const auto& [key, n] : in.counts()) {
    if (key.component == power::vocab::kGlb || key.component == power::vocab::kInterconnect)
      continue;
    out.add(key.component, key.action, n);
  }
  return out;
}

void addResidency(power::Activity& a, const accel::Accelerator& acc, accel::AccelPhase phase) {
  const auto engines = acc.engines();
  for (std::size_t e = 0; e < engines.size(); ++e) {
    const std::uint64_t busy = acc.phaseResidency(phase, e, accel::EngineState::kBusy);
    std::uint64_t other = 0;
    for (accel::EngineState st :
         {accel::EngineState::kIdle, accel::EngineState::kStallIn, accel::EngineState::kStallOut})
      other += acc.phaseResidency(phase, e, st);
    a.addResidency(engines[e].first, power::PowerState::kActive, busy);
    a.addResidency(engines[e].first, power::PowerState::kIdle, other);
  }
  a.setElapsedCycles(acc.phaseCycles(phase));
}

void fillAccelSummary(AccelSummary& x, Soc& soc) {
  accel::Accelerator& acc = soc.accelerator();
  const accel::AcceleratorConfig& ac = acc.config();
  x.options =
      std::string(gmmap::toString(ac.options.number_format)) + ", " +
      (ac.options.free_bases == gmmap::FreeBasesMethod::kPixelRays ? "segments" : "gaussians") +
      ", " + gmmap::toString(ac.options.slope) + ", batch " +
      std::to_string(acc.regression().batchSize()) + ", cache " +
      std::to_string(ac.gm.cache.capacity_bytes / 1024) + " KB";
  x.construction_hz = ac.construction_hz;
  x.query_hz = ac.query_hz;
  for (const accel::AccelFrameRecord& r : acc.frames()) {
    if (r.error != 0) x.error = r.error;
    if (r.kind == accel::AccelFrameRecord::Kind::kFrame && r.error == 0) {
      x.frames_done++;
      x.frame_cycles += r.cycles;
    } else if (r.kind == accel::AccelFrameRecord::Kind::kQuery && r.error == 0) {
      x.query_cycles += r.cycles;
    }
  }
  x.construction_cycles = acc.phaseCycles(accel::AccelPhase::kConstruction);
  x.construction_fps = x.frame_cycles > 0 ? static_cast<double>(x.frames_done) * x.construction_hz /
                                                static_cast<double>(x.frame_cycles)
                                          : 0.0;
  const gmmap::QueryCounters& q = acc.regression().totals();
  x.query_coordinates = q.coordinates;
  x.query_batches = q.batches;
  x.query_evaluations = q.evaluations;
  x.query_gaussians_fetched = q.gaussians_fetched;
  const gmmap::RTreeCounters& qr = acc.regression().rtreeTotals();
  x.query_node_visits = qr.search_node_visits;
  if (x.query_cycles > 0 && x.query_coordinates > 0) {
    x.cycles_per_coordinate =
        static_cast<double>(x.query_cycles) / static_cast<double>(x.query_coordinates);
    x.query_cps = x.query_hz / x.cycles_per_coordinate;
  }
  accel::GaussianManagementEngine& gm = acc.gm();
  x.glb_capacity_bytes = gm.config().capacity_bytes;
  if (gm.hasMap()) {
    const gmmap::MapSize m = gm.map().size();
    x.occupied = m.occupied;
    x.free = m.free;
    x.rtree_nodes = m.rtree_nodes;
    x.rtree_entries = m.rtree_entries;
    x.rtree_height = m.rtree_height;
    x.map_high_water_bytes = m.arena_high_water;
    x.map_live_bytes = m.arena_live_bytes;
    x.map_metric_bytes = m.metricBytes();
  }
  x.gm_memory_cycles_construction = gm.construction().memory_cycles;
  x.gm_memory_cycles_query = gm.query().memory_cycles;
  const auto engines = acc.engines();
  for (accel::AccelPhase phase : {accel::AccelPhase::kConstruction, accel::AccelPhase::kQuery}) {
    const std::uint64_t total = acc.phaseCycles(phase);
    for (std::size_t e = 0; e < engines.size(); ++e) {
      EngineSummary es;
      es.name = engines[e].first;
      es.phase = accel::accelPhaseName(phase);
      es.busy_cycles = acc.phaseResidency(phase, e, accel::EngineState::kBusy);
      es.stall_in_cycles = acc.phaseResidency(phase, e, accel::EngineState::kStallIn);
      es.stall_out_cycles = acc.phaseResidency(phase, e, accel::EngineState::kStallOut);
      es.idle_cycles = acc.phaseResidency(phase, e, accel::EngineState::kIdle);
      es.utilisation =
          total > 0 ? static_cast<double>(es.busy_cycles) / static_cast<double>(total) : 0.0;
      x.engines.push_back(es);
    }
  }
  const cache::GaussianCache& gc = gm.cache();
  for (cache::RequesterId id = 0; id < gc.requesterCount(); ++id) {
    const cache::CacheCounters& c = gc.counters(id);
    if (c.accesses() == 0 && c.write_backs == 0) continue;
    x.cache.push_back(CacheSummary{requesterName(id), c.accesses(), c.hits(), c.misses(),
                                   c.evictions, c.fills, c.write_backs, c.bytes_from_memory,
                                   c.bytes_to_memory, c.cycles, c.hitRate()});
  }
}

// The power vocabulary's activity of each phase (construction, query) from the engines' counters.
PhaseActivities phaseActivities(Soc& soc, const Config& config) {
  accel::Accelerator& acc = soc.accelerator();
  const power::Architecture arch = architectureOf(SocConfig::fromConfig(config));
  const accel::AcceleratorConfig& ac = acc.config();
  const std::uint32_t line = ac.gm.cache.line_bytes;
  const std::uint32_t word = ac.gm.cache.data_width_bytes;
  const std::uint32_t bus_bytes = soc.router().config().width_bytes;
  const cache::GaussianCache& gc = acc.gm().cache();
  power::Activity cons =
      withoutMemoryTraffic(power::constructionActivity(constructionCounters(acc), arch));
  addCacheTraffic(cons, gc.counters(cache::requester::kFusionEngine), line, bus_bytes, word);
  addCacheTraffic(cons, gc.counters(cache::requester::kFirmware), line, bus_bytes, word);
  addResidency(cons, acc, accel::AccelPhase::kConstruction);
  const double cpu_hz = soc.socClock().frequencyHz();
  if (const CpuPhaseActivity* cpu = soc.cpuActivity()) {
    cpu->addTo(cons, accel::AccelPhase::kConstruction, cpu_hz, ac.construction_hz);
  }
  const accel::GaussianManagementEngine& gm = acc.gm();
  power::Activity qry = withoutMemoryTraffic(power::queryActivity(
      acc.regression().totals(), acc.regression().rtreeTotals(), gm.query().storage, arch));
  addCacheTraffic(qry, gc.counters(cache::requester::kRegressionUnit), line, bus_bytes, word);
  addResidency(qry, acc, accel::AccelPhase::kQuery);
  if (const CpuPhaseActivity* cpu = soc.cpuActivity()) {
    cpu->addTo(qry, accel::AccelPhase::kQuery, cpu_hz, ac.query_hz);
  }
  return PhaseActivities{std::move(cons), std::move(qry)};
}

void writeActivity(const std::filesystem::path& dir, const PhaseActivities& acts) {
  for (const auto& [name, a] : {std::pair<const char*, const power::Activity*>{
                                    "activity_construction.json", &acts.construction},
                                {"activity_query.json", &acts.query}}) {
    output_file::OutputFile::writeFile((dir / name).string(), power::toJson(*a).dump(2) + "\n");
  }
}
}  // namespace

std::string builtinFirmware() {
  namespace fs = std::filesystem;
  std::vector<fs::path> candidates;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    candidates.push_back(exe.parent_path() / "frame_loop.elf");
    candidates.push_back(exe.parent_path().parent_path() / "firmware" / "frame_loop.elf");
  }
#ifdef GLEANMER_FRAME_LOOP_ELF
  candidates.emplace_back(GLEANMER_FRAME_LOOP_ELF);
#endif
  std::string looked;
  for (const fs::path& p : candidates) {
    if (fs::is_regular_file(p, ec)) return p.string();
    looked += (looked.empty() ? "" : ", ") + p.string();
  }
  throw ConfigError("no built-in frame-loop firmware (looked for " + looked +
                    "); build the firmware or pass --elf");
}

namespace {

using SteadyClock = std::chrono::steady_clock;

double secondsBetween(SteadyClock::time_point a, SteadyClock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

// The host's workload (config query.*, firmware.report_every): trajectory coordinates through the
// region the map covers, sent in host batches when the firmware asks for them (after the frames).
struct QueryStream {
  std::uint32_t coordinates = 0;
  std::size_t host_batch = 1;
  std::uint32_t report_every = 1;  // firmware.report_every: the frame loop's summary interval
  bool wait_poll = false;          // firmware.wait = poll
  gmmap::TrajectoryQueryParams trajectory;
  bool explored = true;
  std::size_t waypoints = 0;
  scenarios::WaypointSampling sampling;

  static QueryStream fromConfig(const Config& config) {
    WorkloadConfig w;
    config::readFields(config, WorkloadConfig::fields(), w);
    QueryStream q;
    q.coordinates = static_cast<std::uint32_t>(w.query_coordinates);
    q.host_batch = w.query_host_batch;
    q.trajectory.seed = w.query_seed;
    q.trajectory.step_m = static_cast<float>(w.query_step_m);
    q.trajectory.max_leg_m = static_cast<float>(w.query_max_leg_m);
    q.trajectory.nearest = static_cast<std::uint32_t>(w.query_nearest);
    q.explored = w.query_mode == "explored";
    q.waypoints = w.query_waypoints;
    q.sampling.frames = static_cast<int>(w.query_waypoint_frames);
    q.report_every = static_cast<std::uint32_t>(w.firmware_report_every);
    q.wait_poll = w.firmware_wait == "poll";
    return q;
  }
};

// One `gleanmer-vp run` as named steps: set up (frame source, firmware, SoC, host streams),
// observe (bus trace, VCD, progress), simulate (sc_start), report (stderr, files).
class PlatformRun {
 public:
  PlatformRun(const Config& config, const RunOptions& options)
      : config_(config), options_(options) {}

  int run(RunSummary* summary_out) {
    setUp();
    observe();
    simulate();
    if (!output_error_.empty()) {
      std::cerr << "gleanmer-vp: " << output_error_ << '\n';
      return kExitFatal;
    }
    report();
    if (options_.after_end) options_.after_end(*soc_);
    const int code = summary_.exit_code;
    if (summary_out != nullptr) *summary_out = std::move(summary_);
    return code;
  }

 private:
  void setUp() {
    checkOutputPaths();
    // The configuration's cross-field checks first: a bad combination is refused before the
    // source is opened or anything is built.
    soc_config_ = SocConfig::fromConfig(config_);
    openSource();  // bad source options are bad input before anything is built
    if (source_) queries_ = QueryStream::fromConfig(config_);
    applyCycleBudget();
    loadFirmware();
    buildSoc();
    if (source_) connectSource();
  }

  // Output paths are bad input before any frame is simulated, not errors after the run.
  void checkOutputPaths() const {
    auto check = [this](const char* option, const std::string& path, bool folder) {
      if (path.empty()) return;  // not asked for
      // A file directly in the --out folder is fine: that folder is created before the run.
      const std::string problem = folder ? output_file::outputFolderProblem(path)
                                         : output_file::outputFileProblem(path, options_.out_dir);
      if (!problem.empty()) throw ConfigError(std::string(option) + " " + path + ": " + problem);
    };
    check("--out", options_.out_dir, true);
    check("--save-map", options_.save_map, false);
    check("--vcd", options_.vcd, false);
    check("--trace-bus", options_.trace_bus, false);
    check("--trace-insn", options_.trace_insn, false);
    check("--profile", options_.profile, false);
  }

  void openSource() {
    source_ = options_.source_object;
    source_name_ = source_ != nullptr ? source_->name() : "";
    if (!options_.source || source_ != nullptr) return;
    owned_source_ = scenarios::openSource(*options_.source);
    source_name_ = scenarios::describeSource(*options_.source);
    // Frames are rendered/read on a second host thread ahead of the simulation (same bytes).
    owned_source_ = std::make_unique<scenarios::PrefetchSource>(std::move(owned_source_));
    source_ = owned_source_.get();
  }

  // Without sim.max_cycles a run still ends if the firmware runs away: after
  // sim.budget_cycles_per_frame per frame plus one and sim.budget_cycles_per_coordinate per
  // query coordinate (far above what the scenes need, so a legitimate run never reaches it).
  void applyCycleBudget() {
    cpu::CpuConfig& c = soc_config_.cpu;
    if (c.max_cycles != 0 || soc_config_.budget_cycles_per_frame == 0) return;
    const std::uint64_t frames =
        source_ != nullptr ? static_cast<std::uint64_t>(std::max(source_->frameCount(), 0)) : 0;
    // Saturating: the keys allow 1e15 cycles per frame.
    const auto mul = [](std::uint64_t a, std::uint64_t b) {
      return b != 0 && a > ~std::uint64_t{0} / b ? ~std::uint64_t{0} : a * b;
    };
    const std::uint64_t f = mul(soc_config_.budget_cycles_per_frame, frames + 1);
    const std::uint64_t q = mul(soc_config_.budget_cycles_per_coordinate, queries_.coordinates);
    c.cycle_budget = f > ~std::uint64_t{0} - q ? ~std::uint64_t{0} : f + q;
  }

  void loadFirmware() {
    elf_ = options_.elf;
    if (elf_.empty()) {
      if (!source_) throw ConfigError("run: give --elf FILE or a frame source (--scenario ...)");
      elf_ = builtinFirmware();
    }
    if (!options_.fault.empty()) soc_config_.host.fault = io::parseHostFault(options_.fault);
    // The ELF's entry point is the reset PC.
    image_ = cpu::readElf(elf_);
    soc_config_.cpu.reset_pc = image_.entry;
  }

  void buildSoc() {
    SocOptions soc_options;
    soc_options.extra_memories = options_.memories;
    soc_options.with_cpu = true;
    soc_ = std::make_unique<Soc>("soc", soc_config_, soc_options);
    std::vector<cpu::LoadTarget> targets;
    for (const Soc::MemoryView& m : soc_->programMemories()) {
      bus::Sram* mem = m.memory;
      const std::uint64_t base = m.base;
      targets.push_back(
          cpu::LoadTarget{m.name, base, mem->size(),
                          [mem, base](std::uint64_t addr, const std::uint8_t* data,
                                      std::size_t len) { mem->load(addr - base, data, len); }});
    }
    cpu::placeElf(image_, targets);
    diagnosis_ = std::make_unique<FirmwareDiagnosis>(*soc_, image_);
    // The VP's own line for every bus error of the CPU (the first kMaxBusErrorLines of them).
    soc_->cpu().setBusErrorObserver([this](const cpu::BusErrorEvent& e) {
      if (bus_errors_ < kMaxBusErrorLines) {
        spdlog::error("{}", diagnosis_->busError(e));
      } else if (bus_errors_ == kMaxBusErrorLines) {
        spdlog::error("further bus errors are not reported");
      }
      ++bus_errors_;
    });
    if (auto tohost = image_.symbol("tohost")) soc_->cpu().setTohostAddress(*tohost);
    soc_->cpu().setResetPc(image_.entry);
    if (options_.gdb_port) {
      soc_->cpu().enableGdb(*options_.gdb_port);
      soc_->cpu().setMonitorHandler(
          [this](const std::string& command) { return monitorCommand(command); },
          "  regs DEVICE      a device's registers (accel, intc, clint, console, ...), no side "
          "effects\n"
          "  diagnose         what the CPU and every master wait for (the hang diagnosis)\n");
      // The port gdb must connect to (the chosen one for --gdb 0), before the run waits for it.
      std::cout << "gdb: listening on port " << soc_->cpu().gdbPort() << std::endl;
    }
  }

  // gdb's `monitor` commands of the platform (CpuCore answers help and cycles itself).
  std::optional<std::string> monitorCommand(const std::string& command) {
    std::string text;
    if (command == "diagnose") {
      for (const std::string& line : diagnosis_->hang())
        text += line + "\n";
      return text;
    }
    if (command.rfind("regs", 0) == 0) {
      const std::string device = command.size() > 5 ? command.substr(5) : "";
      const std::vector<std::string> lines = diagnosis_->deviceRegisters(device);
      if (lines.empty())
        return "no device '" + device + "' with registers (try accel, intc, clint)\n";
      for (const std::string& line : lines)
        text += line + "\n";
      return text;
    }
    return std::nullopt;
  }

  // The firmware's config block, the frames and the query stream.
  void connectSource() {
    const float scale = source_->frameCount() > 0 ? source_->frame(0).depth.scale : 1.0f;
    gleanmer_config_block block =
        configBlockFor(*source_, scale, queries_.report_every, queries_.coordinates);
    applyChipOptions(block, soc_config_.accel.options);
    block.wait_mode = queries_.wait_poll ? GLEANMER_WAIT_POLL : GLEANMER_WAIT_WFI;
    fillConfigBlock(*soc_, image_, elf_, block);
    soc_->hostLink().setFrameSource(source_);
    soc_->hostLink().setQueryGenerator([this] { return queryBatches(); });
  }

  std::vector<io::QueryBatch> queryBatches() {
    query_host_start_ = SteadyClock::now();
    std::vector<io::QueryBatch> batches;
    accel::GaussianManagementEngine& gm = soc_->accelerator().gm();
    gmmap::Box3 region;
    if (queries_.coordinates == 0 || !gm.hasMap() || !gm.map().bounds(region)) return batches;
    // The navigation-like workload (decision 0024, the same as gleanmer-ref's default): paths
    // between waypoints on rays the source observed, i.e. through explored free space near
    // the surfaces; box mode: uniform waypoints in the map's bounding box.
    const QueryStream& q = queries_;
    // The simulation waits for this host work: it honours --max-seconds itself (the CPU's
    // wall-clock checks cannot run meanwhile).
    const gmmap::KeepGoing keep_going = [this] { return withinHostTime(); };
    const std::vector<gmmap::Vec3> xs =
        q.explored
            ? gmmap::trajectoryQueries(scenarios::sampleExploredWaypoints(
                                           *source_, q.waypoints, q.trajectory.seed, q.sampling),
                                       q.coordinates, q.trajectory, keep_going)
            : gmmap::trajectoryQueries(region, q.coordinates, q.trajectory, keep_going);
    if (!withinHostTime()) return batches;  // the CPU stops the run (max-seconds)
    for (std::size_t i = 0; i < xs.size(); i += q.host_batch) {
      io::QueryBatch b;
      b.index = static_cast<std::uint32_t>(batches.size());
      for (std::size_t j = i; j < std::min(xs.size(), i + q.host_batch); ++j)
        b.coordinates.push_back({xs[j].x, xs[j].y, xs[j].z});
      batches.push_back(std::move(b));
    }
    query_host_ready_ = SteadyClock::now();
    return batches;
  }

  // False once --max-seconds (sim.max_seconds) of host time have passed since the start of the
  // simulation; then the CPU is asked to stop.
  bool withinHostTime() {
    const double limit = soc_config_.cpu.max_seconds;
    if (limit <= 0.0 || secondsBetween(start_, SteadyClock::now()) < limit) return true;
    soc_->cpu().requestStop(cpu::StopReason::kMaxSeconds, 0);
    return false;
  }

  void observe() {
    // First: the trace files may be in it.
    if (!options_.out_dir.empty()) {
      std::error_code ec;
      std::filesystem::create_directories(options_.out_dir, ec);
      if (ec) throw ConfigError(options_.out_dir + ": cannot create the output folder");
    }
    if (!options_.trace_bus.empty()) {
      trace_ = std::make_unique<output_file::OutputFile>(options_.trace_bus);
      // A trace that cannot be written stops the run (the error follows sc_start).
      trace_->onFailure([] {
        if (sc_core::sc_is_running()) sc_core::sc_stop();
      });
      soc_->router().writeTraceHeader(trace_->stream());
      soc_->router().setTrace(&trace_->stream());
    }
    if (!options_.trace_insn.empty()) {
      insn_trace_ = std::make_unique<output_file::OutputFile>(options_.trace_insn);
      insn_trace_->onFailure([] {
        if (sc_core::sc_is_running()) sc_core::sc_stop();
      });
      insn_trace_->stream() << "# cycle pc function encoding next_pc written-registers\n";
    }
    if (!options_.profile.empty()) profile_ = std::make_unique<CpuProfile>(image_);
    if (insn_trace_ || profile_) {
      // The profile needs every instruction; the trace writes those of its window.
      const std::uint64_t start = profile_ ? 0 : options_.trace_insn_start;
      const std::uint64_t end = profile_ ? ~std::uint64_t{0} : options_.trace_insn_end;
      soc_->cpu().setInstructionTrace(
          [this](const cpu::TracedInstruction& t) {
            if (profile_) profile_->onInstruction(t.cycle, t.pc, t.encoding, t.next_pc, t.retired);
            if (!insn_trace_ || t.cycle < options_.trace_insn_start ||
                t.cycle >= options_.trace_insn_end)
              return;
            std::string line = fmt::format("{} {:08x} {} {:0{}x} -> {:08x}", t.cycle, t.pc,
                                           diagnosis_->where(t.pc), t.encoding,
                                           (t.encoding & 3u) == 3u ? 8 : 4, t.next_pc);
            if (!t.retired) line += " trap";
            for (const auto& [reg, value] : t.written)
              line += fmt::format(" x{}={:#x}", reg, value);
            insn_trace_->stream() << line << '\n';
          },
          start, end);
    }
    if (!options_.vcd.empty()) {
      vcd_ = std::make_unique<VcdTracer>(options_.vcd);
      addProbes(*vcd_, *soc_);
      vcd_->start();
    }
    run_start_ = SteadyClock::now();
    if (source_ && (options_.stats_every > 0 || report::ProgressBar::stderrIsTerminal())) {
      observeFrames();
    }
  }

  // Progress on a terminal and the --stats-every lines: when the accelerator completes a frame
  // (no polling process, so no extra events). The progress bar is silent when stderr is not a
  // terminal, and off with --stats-every (the lines would interleave).
  void observeFrames() {
    if (options_.stats_every == 0) {
      progress_ = std::make_unique<report::ProgressBar>(
          std::cerr, true, static_cast<std::uint64_t>(std::max(source_->frameCount(), 0)));
    }
    soc_->accelerator().setRecordObserver([this](const accel::AccelFrameRecord& r) {
      if (r.kind != accel::AccelFrameRecord::Kind::kFrame || r.error != 0) return;
      ++progress_frames_;
      const SteadyClock::time_point now = SteadyClock::now();
      if (progress_) {
        progress_->update(progress_frames_, sc_core::sc_time_stamp().to_seconds(),
                          secondsBetween(run_start_, now));
        // The last frame: end the line before the firmware's final console lines.
        if (static_cast<int>(progress_frames_) == source_->frameCount()) progress_->finish();
      }
      if (options_.stats_every > 0 && progress_frames_ % options_.stats_every == 0) {
        const double block_s = secondsBetween(stats_block_start_.value_or(run_start_), now);
        stats_block_start_ = now;
        // CPU time too: on a shared host the wall time per frame follows the load.
        const std::clock_t cpu = std::clock();
        const double block_cpu_s = static_cast<double>(cpu - stats_block_cpu_) / CLOCKS_PER_SEC;
        stats_block_cpu_ = cpu;
        const auto n = static_cast<double>(options_.stats_every);
        std::cerr << fmt::format(
            "stats: {} frames, {:.3f} host ms/frame ({:.3f} CPU ms/frame) over the last {}, RSS "
            "{}\n",
            progress_frames_, 1e3 * block_s / n, 1e3 * block_cpu_s / n, options_.stats_every,
            residentMemory());
      }
    });
  }

  // The process's resident set from /proc/self/statm, "N.N MB"; "unknown" where there is none.
  static std::string residentMemory() {
    std::ifstream statm("/proc/self/statm");
    std::uint64_t size_pages = 0;
    std::uint64_t resident_pages = 0;
    if (!(statm >> size_pages >> resident_pages)) return "unknown";
    const auto page = static_cast<double>(::sysconf(_SC_PAGESIZE));
    return fmt::format("{:.1f} MB", static_cast<double>(resident_pages) * page / 1e6);
  }

  void simulate() {
    if (options_.before_start) options_.before_start(*soc_);
    // The end of the run is reported by the summary, not by SystemC's info message.
    sc_core::sc_report_handler::set_actions("/OSCI/SystemC", sc_core::SC_INFO,
                                            sc_core::SC_DO_NOTHING);
    start_ = SteadyClock::now();
    run_start_ = start_;
    stats_block_cpu_ = std::clock();
    sc_core::sc_start();
    resyncSanitizerStack();
    end_ = SteadyClock::now();
    if (progress_) progress_->finish();
    wall_ = secondsBetween(start_, end_);
    soc_->console().flush();
    if (trace_) soc_->router().setTrace(nullptr);
    // A streamed write that failed during the run ends it here, without an exception: both
    // traces are removed and run() reports the error (exit 123). Exceptions thrown after the
    // kernel's coroutine switches also upset AddressSanitizer's stack bookkeeping.
    if (trace_ && trace_->failed()) output_error_ = trace_->error();
    if (insn_trace_ && insn_trace_->failed() && output_error_.empty())
      output_error_ = insn_trace_->error();
    if (vcd_ && vcd_->failed() && output_error_.empty()) output_error_ = vcd_->error();
    // The final flush, close or rename fails the same way (the partial file removed).
    auto keep = [this](bool ok, const std::string& error) {
      if (!ok && output_error_.empty()) output_error_ = error;
    };
    if (output_error_.empty() && trace_) keep(trace_->tryCommit(), trace_->error());
    if (output_error_.empty() && insn_trace_) keep(insn_trace_->tryCommit(), insn_trace_->error());
    if (output_error_.empty() && vcd_) keep(vcd_->tryClose(), vcd_->error());
    if (!output_error_.empty()) {
      if (trace_) trace_->discard();
      if (insn_trace_) insn_trace_->discard();
      if (vcd_) vcd_->discard();
    }
  }

  void report() {
    summarize();
    printEnd();
    if (!options_.out_dir.empty()) writeFiles();
    if (profile_) {
      profile_->finish(soc_->cpu().stats().cycles);
      output_file::OutputFile::writeFile(options_.profile, profile_->text());
    }
    if (!options_.save_map.empty()) {
      if (!soc_->accelerator().gm().hasMap()) {
        throw ConfigError("--save-map " + options_.save_map + ": the accelerator built no map");
      }
      gmmap::saveMap(soc_->accelerator().gm().map(), options_.save_map);
    }
  }

  void summarize() {
    cpu::CpuCore& cpu = soc_->cpu();
    const cpu::StopReason reason = cpu.stopReason();
    RunSummary& s = summary_;
    s.firmware = elf_;
    s.source = source_name_;
    s.stop_reason = cpu::stopReasonName(reason);
    s.firmware_exit_code = cpu.exitCode();
    s.host_seconds = wall_;
    s.exit_code = exitCodeFor(reason, cpu.exitCode());
    if (!soc_->hostFault().empty()) {
      s.exit_code = kExitHostLink;
      s.stop_reason = "host-link";
      s.message = soc_->hostFault();
    } else if (reason == cpu::StopReason::kFatal || reason == cpu::StopReason::kRunaway) {
      s.message = cpu.fatalMessage();
    } else if (reason == cpu::StopReason::kNone) {
      s.message = std::string("the simulation ended without an exit") +
                  (cpu.asleep() ? " (the CPU sleeps in WFI and nothing can wake it)" : "");
    }
    fillSummary(s, *soc_, source_);
    fillAccelSummary(s.accel, *soc_);
    addHostSeconds(s.accel);
  }

  // Host time of the phases: the query phase starts when the host link asks for the stream.
  void addHostSeconds(AccelSummary& a) const {
    if (query_host_start_ == SteadyClock::time_point{}) {
      a.host_seconds_construction = wall_;
      return;
    }
    a.host_seconds_construction = secondsBetween(start_, query_host_start_);
    a.host_seconds_query = secondsBetween(query_host_start_, end_);
    if (query_host_ready_ != SteadyClock::time_point{})
      a.host_seconds_query_workload = secondsBetween(query_host_start_, query_host_ready_);
  }

  void printEnd() const {
    const cpu::CpuStats& stats = soc_->cpu().stats();
    const int code = summary_.exit_code;
    const double mips = wall_ > 0 ? static_cast<double>(stats.instructions) / wall_ / 1e6 : 0.0;
    const cpu::StopReason reason = soc_->cpu().stopReason();
    const bool exited =
        reason == cpu::StopReason::kExitRegister || reason == cpu::StopReason::kTohost;
    std::cerr << std::fixed << std::setprecision(3) << "gleanmer-vp: " << summary_.stop_reason;
    if (exited) {
      std::cerr << ", firmware exit code " << soc_->cpu().exitCode();
      if (code == kExitFirmwareCodeOutOfRange)
        std::cerr << " (outside 0.." << kMaxPassThroughExitCode << ")";
    } else {
      std::cerr << ", the firmware did not exit";
    }
    std::cerr << " (process exit " << code << ")\n"
              << "  instructions " << stats.instructions << ", cycles " << stats.cycles
              << " (sleep " << stats.sleep_cycles << ", bus stalls " << stats.stall_cycles
              << "), traps " << stats.traps << ", interrupts " << stats.interrupts
              << ", simulated time " << sc_core::sc_time_stamp().to_seconds() * 1e3 << " ms at "
              << soc_->socClock().frequencyHz() / 1e6 << " MHz\n"
              << "  host " << wall_ << " s, " << std::setprecision(1) << mips << " MIPS\n";
    if (code == kExitHostLink) {
      std::cerr << "  " << summary_.message << '\n';
    } else if (!exited) {
      std::cerr << "  " << stopLine() << '\n';
    }
    // A run that hangs: what each master waits for (not for a trap loop or the debugger).
    if (code == kExitHostLink || reason == cpu::StopReason::kNone ||
        reason == cpu::StopReason::kMaxCycles || reason == cpu::StopReason::kMaxSeconds) {
      for (const std::string& line : diagnosis_->hang())
        std::cerr << "  " << line << '\n';
    }
    if (source_) summary_.print(std::cerr);
    if (spdlog::get_level() <= spdlog::level::info) soc_->printStats(std::cerr);
  }

  // Why a run that did not exit stopped, and where: one line with the reason, the PC and its
  // function (nearest ELF symbol), and for a fault the trap's mcause, mtval and mepc.
  std::string stopLine() const {
    const cpu::CpuCore& cpu = soc_->cpu();
    const cpu::Hart& hart = cpu.hart();
    const std::uint32_t pc = hart.pc();
    std::string line;
    switch (cpu.stopReason()) {
      case cpu::StopReason::kMaxCycles:
        line = cpu.cycleBudgetReached()
                   ? "max-cycles: the default cycle budget of " +
                         std::to_string(cpu.config().cycle_budget) +
                         " cycles (sim.budget_cycles_per_frame, sim.budget_cycles_per_coordinate; "
                         "--max-cycles N sets a limit instead)"
                   : "max-cycles: " + std::to_string(cpu.config().max_cycles) + " cycles";
        break;
      case cpu::StopReason::kMaxSeconds:
        line = (std::ostringstream()
                << "max-seconds: " << cpu.config().max_seconds << " s of host time")
                   .str();
        break;
      case cpu::StopReason::kRunaway:
        line = "runaway: " + summary_.message;
        break;
      case cpu::StopReason::kGdbDetach:
        line = "gdb-detach";
        break;
      default:
        line = summary_.message.empty() ? "fatal" : "fatal: " + summary_.message;
        break;
    }
    line += "; pc " + hex32(pc) + " in " + diagnosis_->where(pc);
    if (cpu.stopReason() == cpu::StopReason::kRunaway ||
        cpu.stopReason() == cpu::StopReason::kFatal) {
      const std::uint32_t mepc = hart.readCsr(cpu::csr::kMepc).value_or(0);
      line += ", mcause " + hex32(hart.readCsr(cpu::csr::kMcause).value_or(0)) + ", mtval " +
              hex32(hart.readCsr(cpu::csr::kMtval).value_or(0)) + ", mepc " + hex32(mepc) + " in " +
              diagnosis_->where(mepc);
    }
    return line;
  }

  // summary.json, the activity files, report.json, report.md and the plots (power's energy model
  // over the activities).
  void writeFiles() const {
    output_file::OutputFile::writeFile(
        (std::filesystem::path(options_.out_dir) / "summary.json").string(),
        summary_.toJson().dump(2) + "\n");
    const PhaseActivities acts = phaseActivities(*soc_, config_);
    writeActivity(options_.out_dir, acts);
    writeRunReport(options_.out_dir, summary_, acts, config_, *soc_);
  }

  const Config& config_;
  const RunOptions& options_;
  // Declared before the SoC, which streams from it: destroyed after it.
  std::unique_ptr<scenarios::FrameSource> owned_source_;
  const scenarios::FrameSource* source_ = nullptr;
  std::string source_name_;
  std::string elf_;
  SocConfig soc_config_;
  cpu::ElfImage image_;
  std::unique_ptr<Soc> soc_;
  std::unique_ptr<FirmwareDiagnosis> diagnosis_;  // reads the SoC and the image: after them
  static constexpr std::uint64_t kMaxBusErrorLines = 20;
  std::uint64_t bus_errors_ = 0;
  QueryStream queries_;
  // Observers (destroyed before the SoC, as they were taken after it).
  std::unique_ptr<output_file::OutputFile> trace_;
  std::unique_ptr<output_file::OutputFile> insn_trace_;  // --trace-insn
  std::unique_ptr<CpuProfile> profile_;                  // --profile
  std::unique_ptr<VcdTracer> vcd_;
  std::unique_ptr<report::ProgressBar> progress_;
  std::uint64_t progress_frames_ = 0;
  std::optional<SteadyClock::time_point> stats_block_start_;  // --stats-every: last line's time
  std::clock_t stats_block_cpu_ = 0;  // --stats-every: process CPU time at the last line
  // Host time.
  SteadyClock::time_point run_start_{};
  SteadyClock::time_point start_{};
  SteadyClock::time_point end_{};
  SteadyClock::time_point query_host_start_{};  // the query generator was called
  SteadyClock::time_point query_host_ready_{};  // the coordinates were ready
  double wall_ = 0.0;
  std::string output_error_;  // a trace file that could not be written during the run
  RunSummary summary_;
};

}  // namespace

int run(const Config& config, const RunOptions& options, RunSummary* summary_out) {
  return PlatformRun(config, options).run(summary_out);
}

std::string configurationProblem(const Config& config) {
  try {
    (void)SocConfig::fromConfig(config);
    (void)QueryStream::fromConfig(config);
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

}  // namespace gleanmer::platform
