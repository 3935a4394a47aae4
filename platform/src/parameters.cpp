// The platform's own configuration keys (clock domains, memories, devices, IO FIFOs, run limits,
// the query workload, the power model's assumptions) and the nesting of the models' config
// structs under their prefixes. The platform registry is derived from these descriptions: a key
// is added by describing a field here or in its model's struct, never in a second list.
#include "gleanmer/config/fields.h"
#include "gleanmer/gmmap/query_workload.h"
#include "gleanmer/memory_map.h"
#include "gleanmer/platform/config.h"
#include "gleanmer/platform/soc.h"
#include "gleanmer/platform/workload_config.h"

namespace gleanmer::platform {

namespace {

constexpr double kMaxCycles = 1e15;

}  // namespace

const config::Fields<SocConfig>& SocConfig::fields() {
  using S = SocConfig;
  using config::at;
  using config::nest;
  using config::number;
  auto latency = [](const char* key, auto member, const char* doc) {
    return number<S>(key, member, "cycles", 0, 1000, doc);
  };
  static const config::Fields<S> f = config::join<S>({
      {
          // Clock domains and operating corners (decision 0034).
          number<S>("clocks.construction_hz", &S::construction_hz, "Hz", 1e6, 2e9,
                    "construction-domain clock"),
          number<S>("clocks.construction_vdd", &S::construction_vdd, "V", 0.4, 1.5,
                    "construction-domain supply"),
          number<S>("clocks.query_hz", &S::query_hz, "Hz", 1e6, 2e9, "query-domain clock"),
          number<S>("clocks.query_vdd", &S::query_vdd, "V", 0.4, 1.5, "query-domain supply"),
          config::choice<S>("clocks.soc_domain", &S::soc_domain,
                            {{"construction", "construction"}, {"query", "query"}},
                            "domain the CPU, bus, memories and devices run in"),
          number<S>("clocks.timebase_hz", &S::timebase_hz, "Hz", 1e3, 1e9, "CLINT mtime tick rate"),
          // Run limits (the CLI options override them).
          number<S>("sim.max_cycles", at(&S::cpu, &cpu::CpuConfig::max_cycles), "cycles", 0,
                    kMaxCycles,
                    "end the run after N SoC cycles (exit 121), 0 = the default cycle budget "
                    "(sim.budget_cycles_per_frame)"),
          number<S>("sim.max_seconds", at(&S::cpu, &cpu::CpuConfig::max_seconds), "s", 0, 1e6,
                    "end the run after S host seconds, 0 = no limit"),
          number<S>("sim.budget_cycles_per_frame", &S::budget_cycles_per_frame, "cycles", 0,
                    kMaxCycles,
                    "with sim.max_cycles = 0, runaway firmware is stopped (exit 121) after "
                    "this many SoC cycles per frame plus one (--elf alone: one frame's worth) "
                    "and sim.budget_cycles_per_coordinate per query coordinate; the scenes "
                    "take under 1 million per frame; 0 = no default budget"),
          number<S>("sim.budget_cycles_per_coordinate", &S::budget_cycles_per_coordinate, "cycles",
                    0, 1e9,
                    "query part of the default cycle budget (see sim.budget_cycles_per_frame)"),
          // The CPU as bus master 0.
          number<S>("bus.cpu.outstanding_limit",
                    at(&S::cpu_master, &bus::MasterConfig::outstanding_limit), "transactions", 0,
                    256, "0 = unlimited"),
          number<S>("bus.cpu.qos", at(&S::cpu_master, &bus::MasterConfig::qos), "", 0, 15,
                    "AxQOS of CPU transactions"),
          number<S>("bus.gm.outstanding_limit",
                    at(&S::gm_master, &bus::MasterConfig::outstanding_limit), "transactions", 0,
                    256,
                    "transactions in flight of the accelerator's memory master (the Gaussian "
                    "cache), 0 = unlimited")
              .plausible(1, 4,
                         "the cache waits for each fill or word it needs before it goes on, so "
                         "one is in flight; a write buffer would allow a few more"),
          // Memories (windows fixed by memory_map.h).
          number<S>("memories.sram.size_bytes", at(&S::sram, &bus::SramConfig::size_bytes), "bytes",
                    1024, GLEANMER_SRAM_SIZE, "CPU SRAM size (window fixed by memory_map.h)"),
          latency("memories.sram.read_latency_cycles",
                  at(&S::sram, &bus::SramConfig::read_latency_cycles), "SRAM read latency"),
          latency("memories.sram.write_latency_cycles",
                  at(&S::sram, &bus::SramConfig::write_latency_cycles), "SRAM write latency"),
          number<S>("memories.glb.size_bytes", at(&S::glb, &bus::GlobalBufferConfig::size_bytes),
                    "bytes", 1024, GLEANMER_GLB_SIZE,
                    "global buffer size (window fixed by memory_map.h)"),
          latency("memories.glb.read_latency_cycles",
                  at(&S::glb, &bus::GlobalBufferConfig::read_latency_cycles), "global buffer read")
              .plausible(1, 2,
                         "a 32 KB 16 nm SRAM macro reads in one cycle at the chip's clock; two "
                         "with a registered output"),
          latency("memories.glb.write_latency_cycles",
                  at(&S::glb, &bus::GlobalBufferConfig::write_latency_cycles),
                  "global buffer write")
              .plausible(1, 2, "as the read: one macro write cycle, two if registered"),
          number<S>("memories.glb.word_bytes", at(&S::glb, &bus::GlobalBufferConfig::word_bytes),
                    "bytes", 1, 64,
                    "global buffer SRAM word (power of two): a bus beat wider than the word "
                    "takes ceil(bus.width_bytes / word) cycles")
              .pow2()
              .plausible(4, 32,
                         "16 nm SRAM macros come 32 to 256 bits wide; a 32 KB bank behind a "
                         "64-bit bus is built 64 bits wide"),
          latency("memories.extra.read_latency_cycles", &S::extra_read_latency_cycles,
                  "latency of --memory regions (test programs)"),
          latency("memories.extra.write_latency_cycles", &S::extra_write_latency_cycles,
                  "latency of --memory regions (test programs)"),
          // Devices.
          latency("devices.register_latency_cycles", &S::register_latency_cycles,
                  "access latency of device register pages (intc, console, simctrl, accel)"),
          // External IO (decision 0037: the IO pages and the host link run in the SoC clock).
          number<S>("io.depth.fifo_rows", &S::depth_fifo_rows, "rows", 1, 4096,
                    "depth input FIFO capacity"),
          number<S>("io.query_in.fifo_batches", &S::query_in_fifo_batches, "batches", 1, 4096,
                    "query input FIFO capacity"),
          number<S>("io.query_out.fifo_batches", &S::query_out_fifo_batches, "batches", 1, 4096,
                    "result output FIFO capacity"),
          // Assumptions of the energy and area model (docs/power.md).
          number<S>("power.arch.glb_banks",
                    at(&S::power_arch, &power::ArchitectureAssumptions::glb_banks), "banks", 1,
                    1024,
                    "global buffer SRAM banks (512 KB as 16 x 32 KB), selected by address: "
                    "they set the energy per access and the area, not the bandwidth"),
          number<S>("power.arch.bus_route_mm",
                    at(&S::power_arch, &power::ArchitectureAssumptions::bus_route_mm), "mm", 0, 100,
                    "average AXI route length"),
          number<S>("power.arch.image_width",
                    at(&S::power_arch, &power::ArchitectureAssumptions::image_width), "pixels", 1,
                    16384, "depth FIFO width: it holds one image row"),
          number<S>("power.arch.ss_segments_per_row",
                    at(&S::power_arch, &power::ArchitectureAssumptions::ss_segments_per_row),
                    "segments", 1, 4096, "SS segment buffer: segments per interleaved row"),
          number<S>("power.arch.sf_max_clusters",
                    at(&S::power_arch, &power::ArchitectureAssumptions::sf_max_clusters),
                    "clusters", 1, 65536, "SF incomplete-cluster list entries"),
          number<S>("power.arch.fusion_local_gaussians",
                    at(&S::power_arch, &power::ArchitectureAssumptions::fusion_local_gaussians),
                    "Gaussians", 1, 1 << 20, "fusion engine's local Gaussian buffer"),
          number<S>("power.arch.fusion_local_nodes",
                    at(&S::power_arch, &power::ArchitectureAssumptions::fusion_local_nodes),
                    "nodes", 1, 1 << 20, "fusion engine's local R-tree node buffer"),
          number<S>("power.arch.io_fifo_entries",
                    at(&S::power_arch, &power::ArchitectureAssumptions::io_fifo_entries), "entries",
                    1, 1 << 20, "query and result FIFO depth"),
          config::choice<S>(
              "power.arch.clock_gating",
              at(&S::power_arch, &power::ArchitectureAssumptions::clock_gating),
              {{"accelerator", power::ClockGating::kAccelerator},
               {"engine", power::ClockGating::kEngine}},
              "where the accelerator's clock is gated: accelerator = its clock runs through a "
              "whole construction or query phase (every engine's registers are clocked); "
              "engine = each engine's clock runs only while it is busy (docs/power.md)"),
      },
      nest<S>("cpu.", &S::cpu, cpu::CpuConfig::fields()),
      nest<S>("bus.", &S::bus, bus::RouterConfig::fields()),
      nest<S>("io.", &S::host, io::HostLinkConfig::fields()),
      nest<S>("accel.", &S::accel, accel::AcceleratorConfig::fields()),
  });
  return f;
}

const config::Fields<WorkloadConfig>& WorkloadConfig::fields() {
  using W = WorkloadConfig;
  using config::number;
  static const config::Fields<W> f = {
      // Query workload of `run --scenario` (host side).
      number<W>("query.coordinates", &W::query_coordinates, "coordinates", 0,
                static_cast<double>(gmmap::kMaxQueryCoordinates),
                "coordinates the host queries after the frames (0 = no query phase; the "
                "host holds 12 bytes per coordinate)"),
      number<W>("query.host_batch", &W::query_host_batch, "coordinates", 1, 256,
                "coordinates per host link batch (the regression unit cuts them into its "
                "batches)"),
      number<W>("query.seed", &W::query_seed, "", 0, 4294967295.0,
                "trajectory seed (gmmap::trajectoryQueries)"),
      number<W>("query.step_m", &W::query_step_m, "m", 1e-4, 100,
                "spacing of successive coordinates"),
      config::choice<W>("query.mode", &W::query_mode, {{"explored", "explored"}, {"box", "box"}},
                        "decision 0024: explored = paths between waypoints on observed rays of "
                        "the source (navigation-like, as gleanmer-ref); box = uniform waypoints "
                        "in the map's bounding box"),
      number<W>("query.waypoints", &W::query_waypoints, "waypoints", 1, 1e6,
                "explored mode: waypoint candidates (scenarios::sampleExploredWaypoints)"),
      number<W>("query.waypoint_frames", &W::query_waypoint_frames, "frames", 1, 1e5,
                "explored mode: frames the waypoints are drawn from"),
      number<W>("query.max_leg_m", &W::query_max_leg_m, "m", 0, 1e6,
                "explored mode: prefer next waypoints within this distance, 0 = off "
                "(query.nearest)"),
      number<W>("query.nearest", &W::query_nearest, "waypoints", 0, 4294967295.0,
                "explored mode without max_leg_m: next waypoint among the K nearest (a roadmap, "
                "decision 0024); 0 = PRM*'s k, 4294967295 = any"),
      // Frame-loop firmware (written into its config block by run --scenario).
      number<W>("firmware.report_every", &W::firmware_report_every, "frames", 0, 1e9,
                "one summary line every N frames, 0 = only the final line"),
      config::choice<W>("firmware.wait", &W::firmware_wait, {{"wfi", "wfi"}, {"poll", "poll"}},
                        "how the frame loop waits for its events: wfi sleeps until an interrupt "
                        "(the CPU's clock stops), poll reads the interrupt controller in a loop "
                        "(compare the CPU's energy of the two)"),
  };
  return f;
}

const ParamRegistry& platformRegistry() {
  static const ParamRegistry registry = [] {
    ParamRegistry r;
    r.add(config::specsOf(SocConfig::fields()));
    r.add(config::specsOf(WorkloadConfig::fields()));
    return r;
  }();
  return registry;
}

void writeConfigurationReference(std::ostream& os) {
  os << "# Configuration reference\n\n"
        "<!-- Generated by `gleanmer-vp --print-config-markdown`; the test "
        "platform.cli.ConfigurationReferenceUpToDate fails when this page differs. -->\n\n"
        "Every key of `gleanmer-vp` (`--config FILE`, `--set key=value`, `--print-config`), "
        "with its default. Ranges are inclusive; an integer marked \"power of two\" must be "
        "one. Combinations are checked when the configuration is loaded: the Gaussian cache "
        "geometry (`accel.cache.size_kb` a multiple of `accel.cache.line_bytes` x "
        "`accel.cache.ways`, `accel.cache.ways = 0` for fully associative), the global buffer "
        "a whole number of cache lines, `accel.fgbg.rays` 1, 6 or 7.\n\n";
  Config(platformRegistry()).printMarkdown(os);
}

}  // namespace gleanmer::platform
