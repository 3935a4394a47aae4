#pragma once
// HostLink: the testbench that plays the host on the SoC's external link (docs/architecture.md "SoC
// platform").
//
// Frames (from a FrameSource: a scenario, a TUM or a TartanAir sequence), one after
// the other, each as:
//   1. the 16-byte frame header (index, width, height, payload bytes) -> DepthInput;
//   2. the camera pose (12 float32 words + the frame index) -> PoseMailbox;
//   3. the frame-ready announcement (DepthInput FRAME_VALID, interrupt FRAME_READY);
//   4. the 16-bit depth pixels, row by row, into the depth FIFO (each row enters the FIFO when
//      its last byte has crossed the link; a full FIFO holds the link: flow control).
// The link moves `bytes_per_second` inbound and `out_bytes_per_second` outbound, in cycles of
// the IO clock (LinkTiming).
// Before frame N+1 the host waits until the firmware has acknowledged frame N's header and
// consumed its pose. After the last frame it signals the end of the stream.
// Queries: queued batches of coordinates are streamed into the QueryInput FIFO over the same
// inbound link; result batches are drained from the QueryOutput FIFO over the outbound link and
// collected (results()). With a query generator, the stream starts when the firmware requests it
// (CONTROL.REQUEST of the query input page) and the generator makes the batches then.
// Watchdog: if the host is held (FIFO full, frame not taken) for more than `watchdog_cycles`,
// the fatal handler is called with a one-line message and the host stops; nothing hangs.
// Fault injection (tests, `gleanmer-vp run --fault`): short or oversize payload, a pose written
// twice, the stream stopping in the middle of a frame.
#include <cstdint>
#include <functional>
#include <string>
#include <systemc>
#include <vector>

#include "gleanmer/config/fields.h"
#include "gleanmer/core/clock.h"
#include "gleanmer/io/depth_input.h"
#include "gleanmer/io/frame_source.h"
#include "gleanmer/io/link_timing.h"
#include "gleanmer/io/pose_mailbox.h"
#include "gleanmer/io/query_streams.h"
#include "gleanmer/io/streams.h"

namespace gleanmer::io {

enum class HostFaultKind { kNone, kShortPayload, kOversizePayload, kDoublePose, kStopMidFrame };
struct HostFault {
  HostFaultKind kind = HostFaultKind::kNone;
  int frame = 0;  // the frame the fault hits
};
// "short-payload", "oversize-payload", "double-pose", "stop-mid-frame", optionally "@FRAME"
// (default frame 0). Throws std::invalid_argument naming the text.
HostFault parseHostFault(const std::string& text);
const char* hostFaultName(HostFaultKind kind);

struct HostLinkConfig {
  double bytes_per_second = 400e6;           // host -> SoC (frames, poses, queries)
  double out_bytes_per_second = 0;           // SoC -> host (results); 0 = bytes_per_second
  std::uint64_t watchdog_cycles = 10000000;  // 0 = wait forever
  HostFault fault;

  // link.bytes_per_second, link.out_bytes_per_second, host.watchdog_cycles (the fault is a
  // run option, not a configuration key).
  static const config::Fields<HostLinkConfig>& fields();
};

struct HostFrameRecord {
  int index = 0;
  std::uint64_t header_cycle = 0;    // header arrived at the depth input
  std::uint64_t ready_cycle = 0;     // frame announced (FRAME_READY)
  std::uint64_t last_row_cycle = 0;  // last row queued in the depth FIFO
  std::uint32_t rows = 0;            // rows sent
};

class HostLink : public sc_core::sc_module {
 public:
  SC_HAS_PROCESS(HostLink);
  HostLink(sc_core::sc_module_name name, const bus::Clock& io_clock, const HostLinkConfig& config,
           DepthInput& depth, PoseMailbox& pose, QueryInput& query_in, QueryOutput& query_out);

  // Before sc_start. The source must outlive the simulation.
  void setFrameSource(const FrameSource* source) { source_ = source; }
  // Called once on a host-side failure (watchdog, unreadable frame); default: sc_stop().
  void setFatalHandler(std::function<void(const std::string&)> handler) {
    on_fatal_ = std::move(handler);
  }
  void queueQueries(std::vector<QueryBatch> batches) { queries_ = std::move(batches); }
  // The query stream made when the firmware asks for it (QueryInput CONTROL.REQUEST), e.g. from
  // the map the accelerator has built by then; replaces queueQueries' batches. Before sc_start.
  void setQueryGenerator(std::function<std::vector<QueryBatch>()> generator) {
    query_generator_ = std::move(generator);
  }

  const std::vector<HostFrameRecord>& frames() const { return frames_; }
  bool framesFinished() const { return frames_finished_; }  // end of stream signalled
  const std::vector<ResultBatch>& results() const { return results_; }
  const std::string& fatalMessage() const { return fatal_message_; }
  const LinkTiming& inLink() const { return in_link_; }
  const LinkTiming& outLink() const { return out_link_; }
  const HostLinkConfig& config() const { return config_; }

  static PoseWords poseWords(const gmmap::Pose& pose);

 private:
  void framesThread();
  void queriesThread();
  void resultsThread();
  void waitCycle(std::uint64_t cycle);
  sc_core::sc_time watchdog() const;
  bool waitFrameTaken(int index);
  bool sendFrame(const Frame& frame, int index);
  void fatal(const std::string& message);

  const bus::Clock& clock_;
  HostLinkConfig config_;
  DepthInput& depth_;
  PoseMailbox& pose_;
  QueryInput& query_in_;
  QueryOutput& query_out_;
  LinkTiming in_link_;
  LinkTiming out_link_;
  const FrameSource* source_ = nullptr;
  std::function<void(const std::string&)> on_fatal_;
  std::vector<QueryBatch> queries_;
  std::function<std::vector<QueryBatch>()> query_generator_;
  std::vector<HostFrameRecord> frames_;
  std::vector<ResultBatch> results_;
  std::uint64_t ready_ = 0;  // earliest cycle the frame stream may use the link (last hold)
  bool frames_finished_ = false;
  bool failed_ = false;
  std::string fatal_message_;
};

}  // namespace gleanmer::io
