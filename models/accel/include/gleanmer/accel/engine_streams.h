#pragma once
// What flows between the construction engines (after the decoder's PointRow, frame_config.h) and
// to and from the Gaussian management engine. One entry is one row, one row's clusters, one
// batch of Gaussians or one job: never one entry per pixel.
//
//   decoder --PointRow--> SS --SegmentRow--> SF --ClusterRow--> FGBG --FusionItem--> fusion
//   fusion --GmJob(kFuse)--> Gaussian management;  regression --GmJob(kQuery)--> Gaussian mgmt
//
// Every entry carries the frame's FrameSetup (shared, immutable): the configuration snapshot and
// the golden model's parameters the kernels of that frame use.
#include <cstdint>
#include <functional>
#include <memory>
#include <systemc>
#include <vector>

#include "gleanmer/accel/frame_config.h"
#include "gleanmer/core/stream_fifo.h"
#include "gleanmer/gmmap/counters.h"
#include "gleanmer/gmmap/free_space.h"
#include "gleanmer/gmmap/frame_processor.h"
#include "gleanmer/gmmap/gaussian.h"
#include "gleanmer/gmmap/params.h"
#include "gleanmer/gmmap/regression.h"
#include "gleanmer/gmmap/segment.h"

namespace gleanmer::accel {


// SS -> SF: the segments one row emitted (or the end-of-frame marker).
struct SegmentRow {
  enum class Kind : std::uint8_t { kRow, kEndOfFrame };
  Kind kind = Kind::kRow;
  std::uint32_t frame_index = 0;
  std::uint32_t v = 0;
  bool last_row = false;
  FrameSetupPtr setup;
  std::vector<gmmap::Segment> segments;
};
using SegmentFifo = bus::StreamFifo<SegmentRow>;

// SF -> FGBG: the kept clusters a row completed with their occupied Gaussians (camera frame),
// only for rows that completed one; then the end-of-frame marker.
struct ClusterRow {
  enum class Kind : std::uint8_t { kClusters, kEndOfFrame };
  Kind kind = Kind::kClusters;
  std::uint32_t frame_index = 0;
  FrameSetupPtr setup;
  std::vector<gmmap::Segment> clusters;
  std::vector<gmmap::Gaussian> gaussians;  // gaussians[i] from clusters[i]
};
using ClusterFifo = bus::StreamFifo<ClusterRow>;

// FGBG -> fusion: occupied Gaussians and their free bases, then the end-of-frame marker.
struct FusionItem {
  enum class Kind : std::uint8_t { kGaussians, kEndOfFrame };
  Kind kind = Kind::kGaussians;
  std::uint32_t frame_index = 0;
  FrameSetupPtr setup;
  std::vector<gmmap::Gaussian> occupied;
  std::vector<gmmap::FreeBasis> bases;
};
using FusionFifo = bus::StreamFifo<FusionItem>;

// A request to the Gaussian management engine (the only engine that touches the map).
struct GmJob {
  enum class Kind : std::uint8_t { kFuse, kQuery, kFlush };
  Kind kind = Kind::kFuse;
  std::uint32_t id = 0;  // frame index or query batch index
  // kFuse: the frame's local Gaussians (camera frame) and its setup.
  FrameSetupPtr setup;
  std::shared_ptr<const gmmap::FrameGaussians> local;
  // kFuse: cycles of the fusion engine's math the engines spend together with the R-tree work
  // (the fusion engine waits for the map, the R-tree engine for the fusion math).
  std::uint64_t fusion_math_cycles = 0;
  // kQuery: the coordinates of one regression batch.
  std::vector<gmmap::Vec3> coordinates;
  // Results, filled by the engine.
  std::uint32_t error = 0;  // GLEANMER_ACCEL_ERR_*
  std::uint32_t error_info = 0;
  gmmap::FrameCounters frame;  // kFuse: the counters of fuseLocal (fusion, R-trees, storage)
  gmmap::QueryCounters query;  // kQuery
  gmmap::RTreeCounters query_rtree;
  std::vector<gmmap::Occupancy> answers;
  std::uint64_t rtree_cycles = 0;   // R-tree engine compute
  std::uint64_t memory_cycles = 0;  // cache + AXI (the cache's cycle accumulator)
  sc_core::sc_time start_time;  // the engine's clock edge the job started at (local cycle 0)
  // Called by the Gaussian management engine's thread when the job is done (may wait, e.g. to
  // push the result into a FIFO).
  std::function<void(const std::shared_ptr<GmJob>&)> done;
  // kQuery: the last regression batch of a host batch (its result batch is complete).
  bool last_of_host_batch = false;
};
using GmJobPtr = std::shared_ptr<GmJob>;
using GmJobFifo = bus::StreamFifo<GmJobPtr>;

}  // namespace gleanmer::accel
