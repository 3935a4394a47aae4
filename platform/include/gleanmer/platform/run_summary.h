#pragma once
// RunSummary: what one `gleanmer-vp run` produced, as a plain struct (printed at the end of the
// run, written as summary.json with --out DIR). power::RunReport (the run's report) is built from
// it: every field is a number or a string measured by the models, nothing is derived here except
// ratios (utilisations, means, fps).
#include <cstdint>
#include <nlohmann/json.hpp>
#include <ostream>
#include <string>
#include <tuple>
#include <vector>

namespace gleanmer::platform {

struct FrameSummary {
  std::uint32_t index = 0;
  std::uint64_t ready_soc_cycle = 0;  // SoC cycles: frame announced by the host
  std::uint64_t start_cycle = 0;      // construction cycles: START_FRAME ...
  std::uint64_t end_cycle = 0;        // ... DONE or ERROR
  std::uint64_t cycles = 0;           // end - start (FRAME_CYCLES)
  std::uint64_t pixels = 0;
  std::uint64_t valid_pixels = 0;
  std::uint64_t stall_in_cycles = 0;
  std::uint64_t stall_out_cycles = 0;
  std::uint32_t error = 0;
};

// One engine's residency in one phase (accelerator clock cycles of that phase's corner).
struct EngineSummary {
  std::string name;   // power vocabulary component: depth_decoder, ss, sf, fgbg, fusion, rtree,
                      // regression
  std::string phase;  // construction | query
  std::uint64_t busy_cycles = 0, stall_in_cycles = 0, stall_out_cycles = 0, idle_cycles = 0;
  double utilisation = 0;  // busy / phase cycles
};

// The Gaussian cache's counters for one requester (fusion, regression, firmware).
struct CacheSummary {
  std::string requester;
  std::uint64_t accesses = 0, hits = 0, misses = 0, evictions = 0, fills = 0, write_backs = 0;
  std::uint64_t bytes_from_memory = 0, bytes_to_memory = 0, cycles = 0;
  double hit_rate = 0;
};

// summary.json's rows (nlohmann::json: keys sorted, so the field order here is free).
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(FrameSummary, index, ready_soc_cycle, start_cycle, end_cycle,
                                   cycles, pixels, valid_pixels, stall_in_cycles, stall_out_cycles,
                                   error)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(EngineSummary, name, phase, busy_cycles, stall_in_cycles,
                                   stall_out_cycles, idle_cycles, utilisation)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(CacheSummary, requester, accesses, hits, misses, evictions,
                                   fills, write_backs, bytes_from_memory, bytes_to_memory, cycles,
                                   hit_rate)

// What the accelerator did: construction and query throughput in simulated time, the map.
struct AccelSummary {
  std::string options;  // "float19, gaussians, approximate, batch 16, cache 44 KB"
  double construction_hz = 0, query_hz = 0;
  std::uint64_t frames_done = 0;
  std::uint64_t frame_cycles = 0;         // sum of FRAME_CYCLES (construction corner)
  std::uint64_t construction_cycles = 0;  // accelerator clock in the construction phase
  double construction_fps = 0;            // frames / (frame cycles / construction_hz)
  std::uint64_t query_coordinates = 0;
  std::uint64_t query_cycles = 0;  // START_QUERY .. DONE (query corner)
  double query_cps = 0;            // coordinates / (query cycles / query_hz)
  double cycles_per_coordinate = 0;
  std::uint64_t query_batches = 0, query_evaluations = 0, query_gaussians_fetched = 0;
  std::uint64_t query_node_visits = 0;
  std::uint32_t error = 0;  // last accelerator error code
  // The map.
  std::uint64_t occupied = 0, free = 0, rtree_nodes = 0, rtree_entries = 0;
  int rtree_height = 0;
  std::uint64_t map_high_water_bytes = 0;  // bytes in the global buffer (arena high-water mark)
  std::uint64_t map_live_bytes = 0;
  std::uint64_t map_metric_bytes = 0;  // 88 B per Gaussian + 40 B per R-tree entry
  std::uint64_t glb_capacity_bytes = 0;
  std::vector<EngineSummary> engines;
  std::vector<CacheSummary> cache;
  std::uint64_t gm_memory_cycles_construction = 0, gm_memory_cycles_query = 0;
  // Host.
  double host_seconds_construction = 0, host_seconds_query = 0;
  // Of host_seconds_query: generating the coordinate stream on the host (the explored workload
  // samples waypoints from up to query.waypoint_frames frames of the source: rendering).
  double host_seconds_query_workload = 0;
  double hostFramesPerSecond() const;
  double hostCoordinatesPerSecond() const;  // over host_seconds_query
  // Over the simulation of the query phase only (host_seconds_query - ..._workload).
  double hostSimulatedCoordinatesPerSecond() const;
};

struct RunSummary {
  // What ran.
  std::string firmware;  // ELF path
  std::string source;    // "scenario room", "tum DIR", ... (empty for --elf only)
  // How it ended.
  std::string stop_reason;
  int firmware_exit_code = 0;
  int exit_code = 0;
  std::string message;  // fatal or host-link message, if any
  // Time.
  double simulated_seconds = 0;
  double soc_hz = 0;
  double construction_hz = 0;
  std::uint64_t soc_cycles = 0;
  // CPU.
  std::uint64_t instructions = 0;
  std::uint64_t cpu_sleep_cycles = 0;
  std::uint64_t cpu_stall_cycles = 0;
  std::uint64_t interrupts = 0;
  // Frames.
  int frames_in_source = 0;
  int frames_in_sequence = 0;  // of the whole sequence under --frames and the other wrappers
  int frames_sent = 0;
  std::vector<FrameSummary> frames;
  // IO.
  std::uint64_t link_in_bytes = 0;
  std::uint64_t link_in_busy_cycles = 0;
  std::uint64_t link_out_bytes = 0;
  std::uint64_t depth_fifo_capacity = 0;
  std::uint64_t depth_fifo_max_level = 0;
  double depth_fifo_mean_level = 0;
  std::uint64_t host_held_cycles = 0;  // link held by a full depth FIFO
  // Bus.
  std::uint64_t bus_transactions = 0;
  std::uint64_t bus_read_busy_cycles = 0;
  std::uint64_t bus_write_busy_cycles = 0;
  // Depth decoder residency (construction cycles).
  std::uint64_t decoder_busy_cycles = 0;
  std::uint64_t decoder_stall_in_cycles = 0;
  std::uint64_t decoder_stall_out_cycles = 0;
  std::uint64_t decoder_idle_cycles = 0;
  // Activity for the energy model: (component, action, count) in the power vocabulary.
  std::vector<std::tuple<std::string, std::string, std::uint64_t>> activity;
  // Host.
  double host_seconds = 0;
  // The accelerator engines (construction, query, map, cache).
  AccelSummary accel;

  // Derived.
  std::uint64_t framesDone() const;  // frames without error
  double meanFrameCycles() const;
  double linkInUtilisation() const;  // busy / SoC cycles
  double busReadUtilisation() const;
  double busWriteUtilisation() const;
  double simulatedFps() const;  // frames done / simulated time
  double hostMsPerFrame() const;

  nlohmann::json toJson() const;
  void print(std::ostream& os) const;  // the end-of-run lines (after the CPU summary)
};

}  // namespace gleanmer::platform
