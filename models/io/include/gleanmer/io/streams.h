#pragma once
// What travels on the SoC's external IO streams (docs/architecture.md "SoC platform"): frame
// headers and rows of 16-bit depth pixels (host -> depth input FIFO -> depth decoder), camera poses
// (host -> pose mailbox), query coordinates (host -> query input FIFO -> regression engine) and
// occupancy results (regression engine -> query output FIFO -> host). One FIFO entry is one row or
// one batch: the streams never cost one event per pixel or per coordinate.
#include <array>
#include <cstdint>
#include <vector>

#include "gleanmer/core/stream_fifo.h"

namespace gleanmer::io {

// The 16-byte frame header the host sends before a frame's pixels (GLEANMER_DEPTH_* registers).
struct FrameHeader {
  std::uint32_t frame_index = 0;
  std::uint32_t width = 0;          // pixels per row
  std::uint32_t height = 0;         // rows
  std::uint32_t payload_bytes = 0;  // bytes of 16-bit pixels that follow (width * height * 2)
};

// One row of a frame in the depth FIFO, or the marker the depth input queues when the frame it
// was receiving is cut short (the decoder then ends that frame with an error instead of waiting
// for rows that will not come or taking the next frame's rows).
struct DepthRow {
  enum class Kind : std::uint8_t { kRow, kAbort };
  Kind kind = Kind::kRow;
  std::uint32_t frame_index = 0;
  std::uint32_t v = 0;               // row index in the frame
  std::vector<std::uint16_t> units;  // depth units (scale per metre), 0 = no return
};
using DepthFifo = bus::StreamFifo<DepthRow>;

// 12 float32 words: rotation row-major r00..r22, then translation t0..t2 (camera-to-world).
using PoseWords = std::array<std::uint32_t, 12>;

using QueryCoordinate = std::array<float, 3>;  // world frame, metres
struct QueryBatch {
  std::uint32_t index = 0;
  std::vector<QueryCoordinate> coordinates;
};
struct ResultBatch {
  std::uint32_t index = 0;       // of the query batch it answers
  std::vector<float> occupancy;  // one probability per coordinate
  std::vector<float> variance;   // its variance (empty if the producer gives none)
};
using QueryFifo = bus::StreamFifo<QueryBatch>;
using ResultFifo = bus::StreamFifo<ResultBatch>;

}  // namespace gleanmer::io
