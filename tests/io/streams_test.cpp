// The IO stream pages and the host link (HostLink): frames of a FrameSource arrive as header,
// pose, frame-ready and rows at the link bandwidth (exact cycles), with flow control against
// the firmware and the consumer; faults (short/oversize payload, double pose, a stream that
// stops, a watchdog) end with a clear error; the query streams loop back with back-pressure.
// The "firmware" is a reactive bus master; the "decoder" a consumer thread of the depth FIFO.
#include <gtest/gtest.h>

#include <systemc>
#include <vector>

#include "gleanmer/bus/axi_router.h"
#include "gleanmer/intc_regs.h"
#include "gleanmer/io/depth_input.h"
#include "gleanmer/io/host_link.h"
#include "gleanmer/io/pose_mailbox.h"
#include "gleanmer/io/query_streams.h"
#include "gleanmer/io_regs.h"
#include "reactive_master.h"
#include "synthetic_source.h"

using namespace gleanmer;
using gleanmer::testing::ReactiveMaster;
using gleanmer::testing::SyntheticSource;

namespace {

constexpr std::uint64_t kDepth = GLEANMER_DEPTH_BASE;
constexpr std::uint64_t kPose = GLEANMER_POSE_BASE;

struct Bench : sc_core::sc_module {
  bus::Clock clock{"io", 125e6};
  bus::AxiRouter router{"router", clock, bus::RouterConfig{}};
  io::DepthInput depth;
  io::PoseMailbox pose{"pose", clock, 1};
  io::QueryInput qin;
  io::QueryOutput qout;
  io::HostLink host;
  ReactiveMaster fw{"fw", clock};
  SyntheticSource source;

  // The consumer ("decoder"): pops rows, optionally slowly.
  std::uint64_t consume_cycles_per_row = 0;
  bool consume = true;
  std::vector<io::DepthRow> rows;
  std::vector<std::uint64_t> row_cycles;
  // The query loopback engine.
  bool loopback = false;

  SC_HAS_PROCESS(Bench);
  Bench(sc_core::sc_module_name n, const io::HostLinkConfig& link, int w = 16, int h = 8,
        int frames = 3, std::size_t fifo_rows = 4, std::size_t qfifo = 4)
      : sc_module(n),
        depth("depth", clock, 1, io::DepthInputConfig{fifo_rows}),
        qin("qin", clock, 1, qfifo),
        qout("qout", clock, 1, qfifo),
        host("host", clock, link, depth, pose, qin, qout),
        source(w, h, frames) {
    router.connectMaster(fw.socket, bus::MasterConfig{"fw", 0, 0});
    router.connectTarget(depth.socket, "depth", kDepth, GLEANMER_IO_PAGE_SIZE);
    router.connectTarget(pose.socket, "pose", kPose, GLEANMER_IO_PAGE_SIZE);
    router.connectTarget(qin.socket, "qin", GLEANMER_QIN_BASE, GLEANMER_IO_PAGE_SIZE);
    router.connectTarget(qout.socket, "qout", GLEANMER_QOUT_BASE, GLEANMER_IO_PAGE_SIZE);
    host.setFrameSource(&source);
    SC_THREAD(consumer);
    SC_THREAD(loop);
  }
  void consumer() {
    if (!consume) return;
    for (;;) {
      io::DepthRow r = depth.fifo().pop();
      row_cycles.push_back(clock.now());
      rows.push_back(std::move(r));
      if (consume_cycles_per_row != 0) wait(clock.cycles(consume_cycles_per_row));
    }
  }
  void loop() {
    for (;;) {
      io::QueryBatch b = qin.fifo().pop();
      if (!loopback) continue;
      io::ResultBatch r;
      r.index = b.index;
      for (const auto& c : b.coordinates)
        r.occupancy.push_back(c[0] + c[1] + c[2]);
      wait(clock.cycles(10));
      qout.fifo().push(std::move(r));
    }
  }
};

// Firmware stand-in: for each frame, wait for FRAME_VALID, read the header and the pose, check
// them, acknowledge both; stop at the end of the stream.
struct Seen {
  std::vector<std::uint32_t> frame_index, width, height, payload, pose_t0;
  bool end_of_stream = false;
};
void firmwareLoop(ReactiveMaster& m, Seen& seen, int max_frames = 100) {
  for (int f = 0; f < max_frames; ++f) {
    std::uint32_t st = 0;
    m.waitFor([&] {
      st = m.read32(kDepth + GLEANMER_DEPTH_STATUS);
      return (st & (GLEANMER_DEPTH_STATUS_FRAME_VALID | GLEANMER_DEPTH_STATUS_END_OF_STREAM)) != 0;
    });
    if ((st & GLEANMER_DEPTH_STATUS_FRAME_VALID) == 0) {
      seen.end_of_stream = true;
      return;
    }
    seen.frame_index.push_back(m.read32(kDepth + GLEANMER_DEPTH_FRAME_INDEX));
    seen.width.push_back(m.read32(kDepth + GLEANMER_DEPTH_WIDTH));
    seen.height.push_back(m.read32(kDepth + GLEANMER_DEPTH_HEIGHT));
    seen.payload.push_back(m.read32(kDepth + GLEANMER_DEPTH_PAYLOAD_BYTES));
    seen.pose_t0.push_back(m.read32(kPose + GLEANMER_POSE_DATA + 4 * 9));
    m.write32(kPose + GLEANMER_POSE_CONTROL, GLEANMER_POSE_CONTROL_ACK);
    m.write32(kDepth + GLEANMER_DEPTH_CONTROL, GLEANMER_DEPTH_CONTROL_ACK);
  }
}

io::HostLinkConfig link(double bw = 400e6, std::uint64_t watchdog = 100000) {
  io::HostLinkConfig c;
  c.bytes_per_second = bw;
  c.watchdog_cycles = watchdog;
  return c;
}

}  // namespace

TEST(HostLink, StreamsFramesRowByRowAtTheLinkBandwidth) {
  Bench b("b", link());
  Seen seen;
  b.fw.script = [&](ReactiveMaster& m) { firmwareLoop(m, seen); };
  sc_core::sc_start();
  ASSERT_TRUE(b.fw.finished);
  EXPECT_TRUE(seen.end_of_stream);
  EXPECT_TRUE(b.host.framesFinished());
  ASSERT_EQ(seen.frame_index.size(), 3u);
  for (std::uint32_t f = 0; f < 3; ++f) {
    EXPECT_EQ(seen.frame_index[f], f);
    EXPECT_EQ(seen.width[f], 16u);
    EXPECT_EQ(seen.height[f], 8u);
    EXPECT_EQ(seen.payload[f], 16u * 8u * 2u);
    EXPECT_EQ(seen.pose_t0[f], std::bit_cast<std::uint32_t>(0.1f * static_cast<float>(f)));
  }
  // Every pixel arrived, in order, tagged with its frame and row.
  ASSERT_EQ(b.rows.size(), 24u);
  for (std::size_t i = 0; i < b.rows.size(); ++i) {
    const int f = static_cast<int>(i / 8), v = static_cast<int>(i % 8);
    EXPECT_EQ(b.rows[i].frame_index, static_cast<std::uint32_t>(f));
    EXPECT_EQ(b.rows[i].v, static_cast<std::uint32_t>(v));
    const io::Frame ref = b.source.frame(f);
    const std::vector<std::uint16_t> expect(ref.depth.units.begin() + v * 16,
                                            ref.depth.units.begin() + (v + 1) * 16);
    EXPECT_EQ(b.rows[i].units, expect) << "frame " << f << " row " << v;
  }
  // Frame 0 timing at 3.2 bytes/cycle: header 16 B (5 cycles), pose 52 B (16.25 cycles), then
  // each 32-byte row 10 cycles; rows enter the FIFO when their last byte is in.
  EXPECT_EQ(b.host.frames()[0].header_cycle, 5u);
  EXPECT_EQ(b.host.frames()[0].ready_cycle, 22u);
  for (int v = 0; v < 8; ++v)
    EXPECT_EQ(b.row_cycles[static_cast<std::size_t>(v)], 32u + 10u * static_cast<unsigned>(v));
  EXPECT_EQ(b.depth.wordsIn(), 3u * 128u);
  EXPECT_EQ(b.pose.posesIn(), 3u);
  EXPECT_EQ(b.depth.errorCode(), 0u);
  EXPECT_EQ(b.depth.frameReadyLine().risingEdges(), 4u);  // 3 frames + end of stream
}

TEST(HostLink, BackPressureFromASlowConsumerHoldsTheLink) {
  Bench b("b", link());
  b.consume_cycles_per_row = 1000;
  Seen seen;
  b.fw.script = [&](ReactiveMaster& m) { firmwareLoop(m, seen); };
  sc_core::sc_start();
  ASSERT_EQ(b.rows.size(), 24u);
  // The consumer is the bottleneck: one row per 1000 cycles once the FIFO is full.
  for (std::size_t i = 1; i < b.rows.size(); ++i)
    EXPECT_EQ(b.row_cycles[i] - b.row_cycles[i - 1], 1000u) << i;
  EXPECT_EQ(b.depth.fifo().occupancy().maxLevel(), 4u);
  EXPECT_GT(b.depth.fifo().producerStallCycles(), 15000u);
  EXPECT_TRUE(seen.end_of_stream);
}

TEST(HostLink, ShortPayloadIsReportedAndTheFrameAborted) {
  io::HostLinkConfig c = link();
  c.fault = io::parseHostFault("short-payload@1");
  Bench b("b", c);
  Seen seen;
  b.fw.script = [&](ReactiveMaster& m) { firmwareLoop(m, seen); };
  sc_core::sc_start();
  EXPECT_EQ(b.depth.errorCode(), GLEANMER_IO_ERR_SHORT_PAYLOAD);
  EXPECT_EQ(b.depth.errorFrame(), 1u);
  EXPECT_EQ(b.depth.errorInfo(), 4u * 32u);  // 4 of 8 rows
  EXPECT_TRUE(b.depth.errorLine().level());
  // Frame 1: 4 rows, then the abort marker, then frame 2.
  ASSERT_EQ(b.rows.size(), 8u + 4u + 1u + 8u);
  EXPECT_EQ(b.rows[12].kind, io::DepthRow::Kind::kAbort);
  EXPECT_EQ(b.rows[12].frame_index, 1u);
  EXPECT_EQ(b.rows[12].v, 4u);
}

TEST(HostLink, OversizePayloadIsReportedAndDropped) {
  io::HostLinkConfig c = link();
  c.fault = io::parseHostFault("oversize-payload@2");
  Bench b("b", c);
  Seen seen;
  b.fw.script = [&](ReactiveMaster& m) { firmwareLoop(m, seen); };
  sc_core::sc_start();
  EXPECT_EQ(b.depth.errorCode(), GLEANMER_IO_ERR_OVERSIZE_PAYLOAD);
  EXPECT_EQ(b.depth.errorFrame(), 2u);
  EXPECT_EQ(b.depth.errorInfo(), 9u * 32u);
  EXPECT_EQ(b.rows.size(), 24u);  // the extra row never reaches the FIFO
  EXPECT_EQ(b.depth.rowsDropped(), 1u);
  EXPECT_TRUE(seen.end_of_stream);  // the error is raised before the end of the stream
}

TEST(HostLink, PoseWrittenTwiceIsAnOverrun) {
  io::HostLinkConfig c = link();
  c.fault = io::parseHostFault("double-pose@0");
  Bench b("b", c);
  std::uint32_t status = 0;
  b.fw.script = [&](ReactiveMaster& m) {
    m.waitFor([&] { return (m.read32(kDepth + GLEANMER_DEPTH_STATUS) & 1u) != 0; });
    status = m.read32(kPose + GLEANMER_POSE_STATUS);
  };
  b.consume = false;
  sc_core::sc_start(sc_core::sc_time(1, sc_core::SC_MS));
  EXPECT_EQ(status, GLEANMER_POSE_STATUS_FULL | GLEANMER_POSE_STATUS_ERROR |
                        (GLEANMER_IO_ERR_POSE_OVERRUN << GLEANMER_IO_STATUS_ERROR_SHIFT));
  EXPECT_TRUE(b.pose.errorLine().level());
  EXPECT_EQ(b.pose.posesIn(), 1u);  // the first pose is kept
}

TEST(HostLink, StreamStoppingMidFrameLeavesNoEndOfStream) {
  io::HostLinkConfig c = link();
  c.fault = io::parseHostFault("stop-mid-frame@1");
  Bench b("b", c);
  Seen seen;
  b.fw.script = [&](ReactiveMaster& m) { firmwareLoop(m, seen, 2); };
  sc_core::sc_start();
  EXPECT_FALSE(b.host.framesFinished());
  EXPECT_EQ(b.rows.size(), 8u + 4u);
  EXPECT_TRUE(b.depth.streaming());  // still waiting for the rest of frame 1
  EXPECT_EQ(b.depth.errorCode(), 0u);
}

TEST(HostLink, WatchdogEndsARunWhoseFramesNobodyTakes) {
  Bench b("b", link(400e6, 20000));
  b.consume = false;  // nobody drains the depth FIFO
  std::string message;
  std::uint64_t at = 0;
  b.host.setFatalHandler([&](const std::string& m) {
    message = m;
    at = b.clock.now();
    sc_core::sc_stop();
  });
  sc_core::sc_start();
  EXPECT_EQ(message,
            "host link: frame 0 row 4: the depth FIFO stayed full for 20000 cycles (the frame is "
            "not being consumed)");
  EXPECT_EQ(at, 72u + 20000u);  // row 4 arrived at cycle 72
}

TEST(HostLink, WatchdogWhenTheFirmwareNeverTakesAFrame) {
  Bench b("b", link(400e6, 30000));
  std::string message;
  b.host.setFatalHandler([&](const std::string& m) {
    message = m;
    sc_core::sc_stop();
  });
  sc_core::sc_start();  // no firmware script: frame 0 is never acknowledged
  EXPECT_EQ(message,
            "host link: the firmware did not take frame 0 within 30000 cycles (header not "
            "acknowledged)");
}

TEST(DepthInput, BadHeaderDropsTheFrame) {
  Bench b("b", link());
  b.host.setFrameSource(nullptr);
  io::DepthInput::PushResult r1{}, r2{};
  b.fw.script = [&](ReactiveMaster& m) {
    r1 = b.depth.receiveHeader(io::FrameHeader{7, 16, 8, 100}, b.clock.cycles(10));
    io::DepthRow row;
    row.units.assign(16, 1);
    r2 = b.depth.pushRow(row, b.clock.cycles(10));
    // Reserved control bits and writes to read-only registers answer SLVERR.
    EXPECT_EQ(m.write32(kDepth + GLEANMER_DEPTH_CONTROL, 0x10), tlm::TLM_GENERIC_ERROR_RESPONSE);
    EXPECT_EQ(m.write32(kDepth + GLEANMER_DEPTH_STATUS, 0), tlm::TLM_GENERIC_ERROR_RESPONSE);
    EXPECT_EQ(m.read32(kDepth + GLEANMER_DEPTH_ERROR_INFO), 100u);
    EXPECT_EQ(m.read32(kDepth + GLEANMER_DEPTH_STATUS) >> 8, GLEANMER_IO_ERR_BAD_HEADER);
    m.write32(kDepth + GLEANMER_DEPTH_CONTROL, GLEANMER_DEPTH_CONTROL_CLEAR_ERROR);
    EXPECT_EQ(m.read32(kDepth + GLEANMER_DEPTH_STATUS), 0u);
    EXPECT_EQ(m.read32(kDepth + GLEANMER_DEPTH_FIFO_CAPACITY), 4u);
  };
  sc_core::sc_start();
  EXPECT_EQ(r1, io::DepthInput::PushResult::kDropped);
  EXPECT_EQ(r2, io::DepthInput::PushResult::kDropped);
  EXPECT_TRUE(b.rows.empty());
  EXPECT_FALSE(b.depth.errorLine().level());
  EXPECT_TRUE(b.fw.finished);
}

TEST(QueryStreams, LoopbackDeliversResultsInOrderWithBackPressure) {
  // A slow outbound link (10 MB/s: 4 + 4*16 bytes take 850 cycles per batch; inbound 196 bytes
  // take 62 cycles at 400 MB/s) back-pressures the loopback engine through a 2-batch result FIFO.
  io::HostLinkConfig c = link(400e6, 0);
  c.out_bytes_per_second = 10e6;
  Bench b("b", c, 16, 8, 0, 4, 2);
  b.loopback = true;
  std::vector<io::QueryBatch> batches;
  for (std::uint32_t i = 0; i < 10; ++i) {
    io::QueryBatch q;
    q.index = i;
    for (int k = 0; k < 16; ++k)
      q.coordinates.push_back({static_cast<float>(i), static_cast<float>(k), 0.5f});
    batches.push_back(q);
  }
  b.host.queueQueries(batches);
  sc_core::sc_start();
  ASSERT_EQ(b.host.results().size(), 10u);
  for (std::uint32_t i = 0; i < 10; ++i) {
    const io::ResultBatch& r = b.host.results()[i];
    EXPECT_EQ(r.index, i);
    ASSERT_EQ(r.occupancy.size(), 16u);
    for (int k = 0; k < 16; ++k)
      EXPECT_EQ(r.occupancy[static_cast<std::size_t>(k)], static_cast<float>(i) + k + 0.5f);
  }
  EXPECT_EQ(b.qin.coordinatesIn(), 160u);
  EXPECT_EQ(b.qout.resultsOut(), 160u);
  EXPECT_GT(b.qout.fifo().producerStallCycles(), 0u);
  EXPECT_EQ(b.qout.fifo().occupancy().maxLevel(), 2u);
  EXPECT_EQ(b.host.outLink().busyCycles(), 10u * 850u);
  EXPECT_GE(b.qin.readyLine().risingEdges(), 1u);
}

TEST(QueryStreams, EmptyOrOversizeBatchIsABadBatch) {
  Bench b("b", link());
  b.host.setFrameSource(nullptr);
  io::QueryInput::PushResult r{};
  b.fw.script = [&](ReactiveMaster& m) {
    io::QueryBatch q;
    q.coordinates.resize(GLEANMER_QUERY_MAX_BATCH + 1);
    r = b.qin.pushBatch(q, b.clock.cycles(10));
    EXPECT_EQ(m.read32(GLEANMER_QIN_BASE + GLEANMER_QIN_STATUS),
              GLEANMER_QIN_STATUS_ERROR | (GLEANMER_IO_ERR_BAD_BATCH << 8));
  };
  sc_core::sc_start();
  EXPECT_EQ(r, io::QueryInput::PushResult::kDropped);
  EXPECT_TRUE(b.qin.errorLine().level());
}

TEST(HostFault, Parsing) {
  EXPECT_EQ(io::parseHostFault("double-pose").kind, io::HostFaultKind::kDoublePose);
  EXPECT_EQ(io::parseHostFault("short-payload@12").frame, 12);
  EXPECT_THROW(io::parseHostFault("bogus"), std::invalid_argument);
  EXPECT_THROW(io::parseHostFault("short-payload@x"), std::invalid_argument);
}
