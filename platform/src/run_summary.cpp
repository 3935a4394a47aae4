#include "gleanmer/platform/run_summary.h"

#include <algorithm>
#include <iomanip>

namespace gleanmer::platform {

namespace {
double ratio(double a, double b) {
  return b > 0 ? a / b : 0.0;
}
}  // namespace

double AccelSummary::hostFramesPerSecond() const {
  return ratio(static_cast<double>(frames_done), host_seconds_construction);
}
double AccelSummary::hostSimulatedCoordinatesPerSecond() const {
  return ratio(static_cast<double>(query_coordinates),
               host_seconds_query - host_seconds_query_workload);
}

double AccelSummary::hostCoordinatesPerSecond() const {
  return ratio(static_cast<double>(query_coordinates), host_seconds_query);
}

std::uint64_t RunSummary::framesDone() const {
  return static_cast<std::uint64_t>(std::count_if(
      frames.begin(), frames.end(), [](const FrameSummary& f) { return f.error == 0; }));
}

double RunSummary::meanFrameCycles() const {
  double sum = 0;
  std::uint64_t n = 0;
  for (const FrameSummary& f : frames) {
    if (f.error != 0) continue;
    sum += static_cast<double>(f.cycles);
    n++;
  }
  return n ? sum / static_cast<double>(n) : 0.0;
}

double RunSummary::linkInUtilisation() const {
  return ratio(static_cast<double>(link_in_busy_cycles), static_cast<double>(soc_cycles));
}
double RunSummary::busReadUtilisation() const {
  return ratio(static_cast<double>(bus_read_busy_cycles), static_cast<double>(soc_cycles));
}
double RunSummary::busWriteUtilisation() const {
  return ratio(static_cast<double>(bus_write_busy_cycles), static_cast<double>(soc_cycles));
}
double RunSummary::simulatedFps() const {
  return ratio(static_cast<double>(framesDone()), simulated_seconds);
}
double RunSummary::hostMsPerFrame() const {
  return ratio(host_seconds * 1e3, static_cast<double>(frames.size()));
}

nlohmann::json RunSummary::toJson() const {
  const nlohmann::json frames_json = frames;
  nlohmann::json act = nlohmann::json::array();
  for (const auto& [c, a, n] : activity)
    act.push_back({{"component", c}, {"action", a}, {"count", n}});
  const AccelSummary& x = accel;
  const nlohmann::json accel_json = {
      {"options", x.options},
      {"construction_hz", x.construction_hz},
      {"query_hz", x.query_hz},
      {"frames_done", x.frames_done},
      {"frame_cycles", x.frame_cycles},
      {"construction_cycles", x.construction_cycles},
      {"construction_fps", x.construction_fps},
      {"query_coordinates", x.query_coordinates},
      {"query_cycles", x.query_cycles},
      {"query_cps", x.query_cps},
      {"cycles_per_coordinate", x.cycles_per_coordinate},
      {"query_batches", x.query_batches},
      {"query_evaluations", x.query_evaluations},
      {"query_gaussians_fetched", x.query_gaussians_fetched},
      {"query_node_visits", x.query_node_visits},
      {"error", x.error},
      {"map",
       {{"occupied", x.occupied},
        {"free", x.free},
        {"rtree_nodes", x.rtree_nodes},
        {"rtree_entries", x.rtree_entries},
        {"rtree_height", x.rtree_height},
        {"high_water_bytes", x.map_high_water_bytes},
        {"live_bytes", x.map_live_bytes},
        {"metric_bytes", x.map_metric_bytes},
        {"glb_capacity_bytes", x.glb_capacity_bytes}}},
      {"engines", x.engines},
      {"cache", x.cache},
      {"gm_memory_cycles",
       {{"construction", x.gm_memory_cycles_construction}, {"query", x.gm_memory_cycles_query}}},
      {"host",
       {{"construction_s", x.host_seconds_construction},
        {"query_s", x.host_seconds_query},
        {"frames_per_s", x.hostFramesPerSecond()},
        {"coordinates_per_s", x.hostCoordinatesPerSecond()},
        {"query_workload_s", x.host_seconds_query_workload},
        {"simulated_coordinates_per_s", x.hostSimulatedCoordinatesPerSecond()}}}};
  return {
      {"accelerator", accel_json},
      {"firmware", firmware},
      {"source", source},
      {"stop_reason", stop_reason},
      {"firmware_exit_code", firmware_exit_code},
      {"exit_code", exit_code},
      {"message", message},
      {"time",
       {{"simulated_s", simulated_seconds},
        {"soc_hz", soc_hz},
        {"construction_hz", construction_hz},
        {"soc_cycles", soc_cycles},
        {"host_s", host_seconds},
        {"host_ms_per_frame", hostMsPerFrame()}}},
      {"cpu",
       {{"instructions", instructions},
        {"sleep_cycles", cpu_sleep_cycles},
        {"stall_cycles", cpu_stall_cycles},
        {"interrupts", interrupts}}},
      {"frames",
       {{"in_source", frames_in_source},
        {"in_sequence", frames_in_sequence},
        {"sent", frames_sent},
        {"done", framesDone()},
        {"mean_cycles", meanFrameCycles()},
        {"simulated_fps", simulatedFps()},
        {"per_frame", frames_json}}},
      {"io",
       {{"link_in_bytes", link_in_bytes},
        {"link_in_busy_cycles", link_in_busy_cycles},
        {"link_in_utilisation", linkInUtilisation()},
        {"link_out_bytes", link_out_bytes},
        {"depth_fifo_capacity_rows", depth_fifo_capacity},
        {"depth_fifo_max_rows", depth_fifo_max_level},
        {"depth_fifo_mean_rows", depth_fifo_mean_level},
        {"host_held_cycles", host_held_cycles}}},
      {"bus",
       {{"transactions", bus_transactions},
        {"read_busy_cycles", bus_read_busy_cycles},
        {"write_busy_cycles", bus_write_busy_cycles},
        {"read_utilisation", busReadUtilisation()},
        {"write_utilisation", busWriteUtilisation()}}},
      {"depth_decoder",
       {{"busy_cycles", decoder_busy_cycles},
        {"stall_in_cycles", decoder_stall_in_cycles},
        {"stall_out_cycles", decoder_stall_out_cycles},
        {"idle_cycles", decoder_idle_cycles}}},
      {"activity", act},
  };
}

void RunSummary::print(std::ostream& os) const {
  const auto flags = os.flags();
  os << std::fixed << std::setprecision(1);
  if (!source.empty()) {
    std::uint64_t lo = ~std::uint64_t{0}, hi = 0;
    for (const FrameSummary& f : frames) {
      if (f.error != 0) continue;
      lo = std::min(lo, f.cycles);
      hi = std::max(hi, f.cycles);
    }
    os << "  " << source << ": " << frames_sent << " of " << frames_in_source << " frames sent, "
       << framesDone() << " done";
    if (framesDone() > 0) {
      os << "; per frame " << meanFrameCycles() << " cycles (min " << lo << ", max " << hi
         << ") = " << std::setprecision(3) << meanFrameCycles() / construction_hz * 1e3 << " ms at "
         << std::setprecision(1) << construction_hz / 1e6 << " MHz; " << simulatedFps()
         << " fps simulated";
    }
    os << '\n';
    os << "  io: link in " << link_in_bytes << " bytes, " << 100.0 * linkInUtilisation()
       << "% busy; depth FIFO max " << depth_fifo_max_level << " / mean " << std::setprecision(2)
       << depth_fifo_mean_level << " of " << depth_fifo_capacity << " rows; host held "
       << host_held_cycles << " cycles\n"
       << std::setprecision(1);
    const double dec_total = static_cast<double>(decoder_busy_cycles + decoder_stall_in_cycles +
                                                 decoder_stall_out_cycles + decoder_idle_cycles);
    os << "  depth decoder: busy "
       << 100.0 * ratio(static_cast<double>(decoder_busy_cycles), dec_total) << "%, stall in "
       << 100.0 * ratio(static_cast<double>(decoder_stall_in_cycles), dec_total) << "%, stall out "
       << 100.0 * ratio(static_cast<double>(decoder_stall_out_cycles), dec_total) << "%\n";
  }
  os << "  bus: " << bus_transactions << " transactions, read channel " << std::setprecision(3)
     << 100.0 * busReadUtilisation() << "% busy, write channel " << 100.0 * busWriteUtilisation()
     << "% busy\n";
  const AccelSummary& a = accel;
  if (a.frames_done > 0) {
    os << "  accelerator (" << a.options << "):\n"
       << "    construction: " << a.frames_done << " frames, " << std::setprecision(0)
       << static_cast<double>(a.frame_cycles) / static_cast<double>(a.frames_done)
       << " cycles/frame at " << a.construction_hz / 1e6 << " MHz = " << std::setprecision(1)
       << a.construction_fps << " fps (" << std::setprecision(3)
       << static_cast<double>(a.frame_cycles) / static_cast<double>(a.frames_done) /
              (frames.empty() ? 1.0
                              : static_cast<double>(std::max<std::uint64_t>(frames[0].pixels, 1)))
       << " cycles/pixel)\n";
    if (a.query_coordinates > 0) {
      os << std::setprecision(1) << "    query: " << a.query_coordinates << " coordinates, "
         << a.cycles_per_coordinate << " cycles/coordinate at " << a.query_hz / 1e6
         << " MHz = " << std::setprecision(0) << a.query_cps << " cps; " << a.query_batches
         << " batches, " << a.query_gaussians_fetched << " Gaussians fetched, "
         << a.query_evaluations << " evaluations, " << a.query_node_visits << " node visits\n";
    }
    os << std::setprecision(1) << "    map: " << a.occupied << " occupied + " << a.free
       << " free Gaussians, R-tree " << a.rtree_nodes << " nodes / " << a.rtree_entries
       << " entries / height " << a.rtree_height << "; " << a.map_high_water_bytes
       << " bytes in the global buffer (" << a.map_live_bytes << " live, "
       << 100.0 * ratio(static_cast<double>(a.map_high_water_bytes),
                        static_cast<double>(a.glb_capacity_bytes))
       << "% of " << a.glb_capacity_bytes << "); 88/40 metric " << a.map_metric_bytes << " bytes\n";
    for (const EngineSummary& e : a.engines) {
      if (e.busy_cycles + e.stall_in_cycles + e.stall_out_cycles == 0) continue;
      os << "    " << std::left << std::setw(14) << e.name << std::setw(13) << e.phase << std::right
         << " busy " << std::setw(11) << e.busy_cycles << " (" << std::setw(5)
         << 100.0 * e.utilisation << "%), stall in " << e.stall_in_cycles << ", stall out "
         << e.stall_out_cycles << "\n";
    }
    for (const CacheSummary& c : a.cache) {
      if (c.accesses == 0) continue;
      os << "    cache " << std::left << std::setw(11) << c.requester << std::right << " "
         << c.accesses << " line accesses, hit rate " << std::setprecision(2) << 100.0 * c.hit_rate
         << "%, " << c.misses << " misses, " << c.evictions << " evictions, " << c.write_backs
         << " write-backs, " << c.bytes_from_memory << " B from / " << c.bytes_to_memory
         << " B to the buffer\n"
         << std::setprecision(1);
    }
    os << "    host: construction " << std::setprecision(2) << a.host_seconds_construction << " s ("
       << std::setprecision(1) << a.hostFramesPerSecond() << " simulated frames/s)";
    if (a.query_coordinates > 0) {
      os << ", query " << std::setprecision(3) << a.host_seconds_query << " s ("
         << std::setprecision(0) << a.hostCoordinatesPerSecond() << " coordinates/s; "
         << std::setprecision(3) << a.host_seconds_query_workload
         << " s of it generating the workload, " << std::setprecision(0)
         << a.hostSimulatedCoordinatesPerSecond() << " coordinates/s simulated)";
    }
    os << '\n';
  }
  if (!frames.empty()) {
    os << "  host: " << std::setprecision(3) << host_seconds << " s wall, " << hostMsPerFrame()
       << " ms per frame\n";
  }
  os.flags(flags);
}

}  // namespace gleanmer::platform
