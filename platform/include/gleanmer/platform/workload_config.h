#pragma once
// WorkloadConfig: what the host of `gleanmer-vp run --scenario` asks of the SoC besides the
// frames (the query phase) and the frame-loop firmware's reporting: the query.* and firmware.*
// keys of the platform registry.
#include <cstdint>
#include <string>

#include "gleanmer/config/fields.h"

namespace gleanmer::platform {

struct WorkloadConfig {
  std::uint64_t query_coordinates = 20000;  // after the frames, 0 = no query phase
  std::uint64_t query_host_batch = 64;      // coordinates per host link batch
  std::uint64_t query_seed = 1;
  double query_step_m = 0.1;
  std::string query_mode = "explored";  // "explored" | "box"
  std::uint64_t query_waypoints = 512;
  std::uint64_t query_waypoint_frames = 32;
  double query_max_leg_m = 0;
  std::uint64_t query_nearest = 0;
  std::uint64_t firmware_report_every = 1;
  std::string firmware_wait = "wfi";  // "wfi" | "poll"

  static const config::Fields<WorkloadConfig>& fields();
};

}  // namespace gleanmer::platform
