#include "gleanmer/io/host_link.h"

#include <bit>
#include <stdexcept>

#include "gleanmer/io_regs.h"

namespace gleanmer::io {

namespace {

constexpr std::uint64_t kPoseBytes = (GLEANMER_POSE_WORDS + 1) * 4;  // words + frame index

struct FaultName {
  HostFaultKind kind;
  const char* name;
};
constexpr FaultName kFaultNames[] = {{HostFaultKind::kShortPayload, "short-payload"},
                                     {HostFaultKind::kOversizePayload, "oversize-payload"},
                                     {HostFaultKind::kDoublePose, "double-pose"},
                                     {HostFaultKind::kStopMidFrame, "stop-mid-frame"}};

}  // namespace

HostFault parseHostFault(const std::string& text) {
  const auto at = text.find('@');
  const std::string kind = text.substr(0, at);
  HostFault fault;
  bool known = false;
  for (const FaultName& f : kFaultNames) {
    if (kind == f.name) {
      fault.kind = f.kind;
      known = true;
    }
  }
  if (!known) {
    throw std::invalid_argument("--fault " + text +
                                ": unknown fault (short-payload, oversize-payload, double-pose, "
                                "stop-mid-frame, optionally @FRAME)");
  }
  if (at != std::string::npos) {
    const std::string n = text.substr(at + 1);
    std::size_t used = 0;
    int frame = -1;
    try {
      frame = std::stoi(n, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (n.empty() || used != n.size() || frame < 0) {
      throw std::invalid_argument("--fault " + text + ": bad frame number '" + n + "'");
    }
    fault.frame = frame;
  }
  return fault;
}

const char* hostFaultName(HostFaultKind kind) {
  for (const FaultName& f : kFaultNames) {
    if (f.kind == kind) return f.name;
  }
  return "none";
}

HostLink::HostLink(sc_core::sc_module_name name, const bus::Clock& io_clock,
                   const HostLinkConfig& config, DepthInput& depth, PoseMailbox& pose,
                   QueryInput& query_in, QueryOutput& query_out)
    : sc_module(name),
      clock_(io_clock),
      config_(config),
      depth_(depth),
      pose_(pose),
      query_in_(query_in),
      query_out_(query_out),
      in_link_(config.bytes_per_second, io_clock.frequencyHz()),
      out_link_(
          config.out_bytes_per_second > 0 ? config.out_bytes_per_second : config.bytes_per_second,
          io_clock.frequencyHz()) {
  SC_THREAD(framesThread);
  SC_THREAD(queriesThread);
  SC_THREAD(resultsThread);
}

PoseWords HostLink::poseWords(const gmmap::Pose& pose) {
  PoseWords w{};
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c)
      w[static_cast<std::size_t>(3 * r + c)] = std::bit_cast<std::uint32_t>(pose.rotation(r, c));
  }
  for (int i = 0; i < 3; ++i)
    w[static_cast<std::size_t>(9 + i)] = std::bit_cast<std::uint32_t>(pose.translation(i));
  return w;
}

void HostLink::waitCycle(std::uint64_t cycle) {
  const sc_core::sc_time at = clock_.cycles(cycle);
  if (at > sc_core::sc_time_stamp()) wait(at - sc_core::sc_time_stamp());
}

sc_core::sc_time HostLink::watchdog() const {
  if (config_.watchdog_cycles == 0) return sc_core::sc_max_time() - sc_core::sc_time_stamp();
  return clock_.cycles(config_.watchdog_cycles);
}

void HostLink::fatal(const std::string& message) {
  if (failed_) return;
  failed_ = true;
  fatal_message_ = message;
  if (on_fatal_) {
    on_fatal_(message);
  } else {
    sc_core::sc_stop();
  }
}

bool HostLink::waitFrameTaken(int index) {
  // The firmware has taken the previous frame when it acknowledged its header and consumed its
  // pose; until then the header registers and the mailbox must not be overwritten.
  const sc_core::sc_time deadline = sc_core::sc_time_stamp() + watchdog();
  const std::uint64_t start = clock_.now();
  while (depth_.frameValid() || pose_.full()) {
    if (sc_core::sc_time_stamp() >= deadline) {
      fatal("host link: the firmware did not take frame " + std::to_string(index - 1) + " within " +
            std::to_string(config_.watchdog_cycles) + " cycles (" +
            (depth_.frameValid() ? "header not acknowledged" : "pose not consumed") + ")");
      return false;
    }
    wait(deadline - sc_core::sc_time_stamp(), depth_.changedEvent() | pose_.changedEvent());
  }
  if (clock_.now() != start) ready_ = clock_.now();
  return true;
}

bool HostLink::sendFrame(const Frame& frame, int index) {
  const HostFault& fault = config_.fault;
  const bool hit = fault.kind != HostFaultKind::kNone && fault.frame == index;
  const auto width = static_cast<std::uint32_t>(frame.depth.width);
  const auto height = static_cast<std::uint32_t>(frame.depth.height);
  HostFrameRecord rec;
  rec.index = index;

  FrameHeader header{static_cast<std::uint32_t>(index), width, height, width * height * 2};
  waitCycle(in_link_.transfer(ready_, GLEANMER_DEPTH_HEADER_BYTES));
  const std::uint64_t before = clock_.now();
  if (depth_.receiveHeader(header, watchdog()) == DepthInput::PushResult::kTimeout) {
    fatal("host link: frame " + std::to_string(index) +
          ": the depth FIFO stayed full (nobody consumes the previous frame)");
    return false;
  }
  if (clock_.now() != before) ready_ = clock_.now();  // held by a full FIFO
  rec.header_cycle = clock_.now();

  const PoseWords pose = poseWords(frame.pose);
  waitCycle(in_link_.transfer(ready_, kPoseBytes));
  pose_.write(header.frame_index, pose);
  if (hit && fault.kind == HostFaultKind::kDoublePose) {
    waitCycle(in_link_.transfer(ready_, kPoseBytes));
    pose_.write(header.frame_index, pose);  // overrun: the second write of the same frame
  }
  depth_.announce();
  rec.ready_cycle = clock_.now();

  std::uint32_t rows = height;
  if (hit &&
      (fault.kind == HostFaultKind::kShortPayload || fault.kind == HostFaultKind::kStopMidFrame)) {
    rows = height / 2;
  }
  if (hit && fault.kind == HostFaultKind::kOversizePayload) rows = height + 1;
  const std::uint16_t* units = frame.depth.units.data();
  for (std::uint32_t v = 0; v < rows; ++v) {
    DepthRow row;
    const std::uint32_t src = v < height ? v : height - 1;  // the extra row repeats the last
    row.units.assign(units + std::size_t{src} * width, units + std::size_t{src + 1} * width);
    waitCycle(in_link_.transfer(ready_, std::uint64_t{width} * 2));
    const std::uint64_t arrived = clock_.now();
    if (depth_.pushRow(row, watchdog()) == DepthInput::PushResult::kTimeout) {
      fatal("host link: frame " + std::to_string(index) + " row " + std::to_string(v) +
            ": the depth FIFO stayed full for " + std::to_string(config_.watchdog_cycles) +
            " cycles (the frame is not being consumed)");
      return false;
    }
    // A row held by a full FIFO holds the link: the next one starts when this one is in.
    if (clock_.now() != arrived) ready_ = clock_.now();
    rec.rows++;
    rec.last_row_cycle = clock_.now();
  }
  frames_.push_back(rec);
  // The stream stops here for good: no more rows, frames or end of stream.
  return !(hit && fault.kind == HostFaultKind::kStopMidFrame);
}

void HostLink::framesThread() {
  if (source_ == nullptr) return;
  const int n = source_->frameCount();
  for (int i = 0; i < n; ++i) {
    Frame frame;
    try {
      frame = source_->frame(i);  // host work: no simulated time
    } catch (const std::exception& e) {
      fatal(std::string("host link: frame ") + std::to_string(i) + ": " + e.what());
      return;
    }
    if (i > 0 && !waitFrameTaken(i)) return;
    if (!sendFrame(frame, i)) return;
  }
  if (!waitFrameTaken(n)) return;
  if (depth_.endOfStream(watchdog()) == DepthInput::PushResult::kTimeout) {
    fatal("host link: end of stream: the depth FIFO stayed full");
    return;
  }
  frames_finished_ = true;
}

void HostLink::queriesThread() {
  std::uint64_t ready = 0;
  if (query_generator_) {
    while (query_in_.requests() == 0)
      wait(query_in_.requestEvent());
    queries_ = query_generator_();
    ready = clock_.now();
  }
  for (QueryBatch& batch : queries_) {
    waitCycle(in_link_.transfer(ready, 4 + 12 * std::uint64_t{batch.coordinates.size()}));
    const std::uint64_t arrived = clock_.now();
    const QueryInput::PushResult r = query_in_.pushBatch(batch, watchdog());
    if (clock_.now() != arrived) ready = clock_.now();
    if (r == QueryInput::PushResult::kTimeout) {
      fatal("host link: query batch " + std::to_string(batch.index) +
            ": the query FIFO stayed full for " + std::to_string(config_.watchdog_cycles) +
            " cycles");
      return;
    }
  }
}

void HostLink::resultsThread() {
  for (;;) {
    ResultBatch r = query_out_.fifo().pop();  // the link is idle until a result is there
    waitCycle(out_link_.transfer(
        clock_.now(), 4 + 4 * std::uint64_t{r.occupancy.size() + r.variance.size()}));
    query_out_.delivered(r);
    results_.push_back(std::move(r));
  }
}

const config::Fields<HostLinkConfig>& HostLinkConfig::fields() {
  using H = HostLinkConfig;
  static const config::Fields<H> f = {
      config::number<H>("link.bytes_per_second", &H::bytes_per_second, "B/s", 1e3, 1e12,
                        "host link bandwidth host -> SoC (frame headers, depth pixels, poses, "
                        "queries)"),
      config::number<H>("link.out_bytes_per_second", &H::out_bytes_per_second, "B/s", 0, 1e12,
                        "host link bandwidth SoC -> host (query results), 0 = "
                        "io.link.bytes_per_second"),
      config::number<H>("host.watchdog_cycles", &H::watchdog_cycles, "cycles", 0, 1e15,
                        "the host gives up (exit 125) when held longer by a full FIFO or an "
                        "untaken frame, 0 = never"),
  };
  return f;
}

}  // namespace gleanmer::io
