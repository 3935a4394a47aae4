// The accelerator with its depth decoder on the SystemC kernel, fed by the host link through the
// IO depth FIFO and driven by a reactive "firmware" master: points bit-identical to the golden
// back-projection (synthetic frames and a rendered room frame), exact frame timing in the
// decoder-bound and the IO-bound regime, back-pressure from the SS side, and every error path of
// the top page (bad config, input timeout, stream abort, row mismatch, no query engine, start
// while busy, unmapped pages).
#include "gleanmer/accel/accelerator.h"

#include <gtest/gtest.h>

#include <bit>
#include <memory>
#include <systemc>

#include "gleanmer/accel_regs.h"
#include "gleanmer/bus/axi_router.h"
#include "gleanmer/bus/global_buffer.h"
#include "gleanmer/gmmap/depth_decoder.h"
#include "gleanmer/io/host_link.h"
#include "gleanmer/io_regs.h"
#include "gleanmer/scenarios/source_options.h"
#include "reactive_master.h"
#include "synthetic_source.h"

using namespace gleanmer;
using gleanmer::testing::ReactiveMaster;
using gleanmer::testing::SyntheticSource;

namespace {

constexpr std::uint64_t kTop = GLEANMER_ACCEL_BASE;
constexpr std::uint64_t kDec = GLEANMER_ACCEL_PAGE_ADDR(GLEANMER_ACCEL_PAGE_DECODER);
constexpr std::uint64_t kDepth = GLEANMER_DEPTH_BASE;
constexpr std::uint64_t kPose = GLEANMER_POSE_BASE;

std::uint32_t bits(float f) {
  return std::bit_cast<std::uint32_t>(f);
}

struct Options {
  double link_bytes_per_second = 2e9;
  std::uint64_t watchdog = 0;
  std::uint64_t input_timeout = 0;
  accel::SsEngineConfig ss;
  accel::FusionCostParams fusion;
  io::HostFault fault;
  std::uint32_t frame_pipeline_depth = 1;
  std::uint32_t glb_capacity_bytes = 0;  // 0: the default
};

struct Bench {
  bus::Clock clock{"construction", 125e6};
  bus::AxiRouter router{"router", clock, bus::RouterConfig{}};
  io::DepthInput depth{"depth", clock, 1, io::DepthInputConfig{4}};
  io::PoseMailbox pose{"pose", clock, 1};
  io::QueryInput qin{"qin", clock, 1, 2};
  io::QueryOutput qout{"qout", clock, 1, 2};
  bus::GlobalBuffer glb{"glb", clock, bus::GlobalBufferConfig{}};
  std::unique_ptr<io::HostLink> host;
  std::unique_ptr<accel::Accelerator> acc;
  ReactiveMaster fw{"fw", clock};
  const io::FrameSource& source;

  Bench(const io::FrameSource& src, const Options& o) : source(src) {
    io::HostLinkConfig hc;
    hc.bytes_per_second = o.link_bytes_per_second;
    hc.watchdog_cycles = o.watchdog;
    hc.fault = o.fault;
    host = std::make_unique<io::HostLink>("host", clock, hc, depth, pose, qin, qout);
    host->setFrameSource(&source);
    accel::AcceleratorConfig ac;
    ac.decoder.input_timeout_cycles = o.input_timeout;
    ac.ss = o.ss;
    ac.fusion.cost = o.fusion;
    ac.gm.fusion = o.fusion;  // the fusion math of fuseLocal runs on the same pool
    ac.construction_hz = clock.frequencyHz();
    ac.frame_pipeline_depth = o.frame_pipeline_depth;
    if (o.glb_capacity_bytes != 0) ac.gm.capacity_bytes = o.glb_capacity_bytes;
    acc = std::make_unique<accel::Accelerator>("accel", clock, ac, depth.fifo());
    acc->ss().setRecord(true);
    router.connectMaster(acc->gm().memory().socket, bus::MasterConfig{"gm", 0, 0});
    router.connectMaster(fw.socket, bus::MasterConfig{"fw", 0, 0});
    router.connectTarget(acc->registers().socket, "accel", GLEANMER_ACCEL_BASE,
                         GLEANMER_ACCEL_SIZE);
    router.connectTarget(depth.socket, "depth", kDepth, GLEANMER_IO_PAGE_SIZE);
    router.connectTarget(glb.socket, "glb", GLEANMER_GLB_BASE, GLEANMER_GLB_SIZE);
    router.connectTarget(pose.socket, "pose", kPose, GLEANMER_IO_PAGE_SIZE);
    router.connectTarget(qin.socket, "qin", GLEANMER_QIN_BASE, GLEANMER_IO_PAGE_SIZE);
    router.connectTarget(qout.socket, "qout", GLEANMER_QOUT_BASE, GLEANMER_IO_PAGE_SIZE);
  }
};

// The first `frames` frames of the built-in room scenario.
std::unique_ptr<scenarios::FrameSource> roomSource(int frames) {
  scenarios::SourceOptions so;
  so.scenario = "room";
  so.frames = frames;
  return scenarios::openSource(so);
}

// Firmware stand-in (what firmware/app/frame_loop.c does through the driver).
void configure(ReactiveMaster& m, const gmmap::CameraIntrinsics& k, float scale, float max_depth) {
  m.write32(kTop + GLEANMER_ACCEL_WIDTH, static_cast<std::uint32_t>(k.width));
  m.write32(kTop + GLEANMER_ACCEL_HEIGHT, static_cast<std::uint32_t>(k.height));
  m.write32(kTop + GLEANMER_ACCEL_FX, bits(k.fx));
  m.write32(kTop + GLEANMER_ACCEL_FY, bits(k.fy));
  m.write32(kTop + GLEANMER_ACCEL_CX, bits(k.cx));
  m.write32(kTop + GLEANMER_ACCEL_CY, bits(k.cy));
  m.write32(kTop + GLEANMER_ACCEL_DEPTH_SCALE, bits(scale));
  m.write32(kTop + GLEANMER_ACCEL_MAX_DEPTH, bits(max_depth));
  const auto thr = accel::thresholdRegisters(gmmap::presetTumRoom());
  for (std::uint32_t i = 0; i < GLEANMER_THR_COUNT; ++i)
    m.write32(kTop + GLEANMER_ACCEL_THRESHOLDS + 4 * i, thr[i]);
  m.write32(kTop + GLEANMER_ACCEL_IRQ_ENABLE, GLEANMER_ACCEL_IRQ_DONE | GLEANMER_ACCEL_IRQ_ERROR);
}

struct FrameResult {
  std::uint32_t status = 0, cycles = 0, pixels = 0, valid = 0, info = 0;
  std::uint64_t start_cycle = 0, end_cycle = 0;
};

// Waits (up to `wait_cycles`) for a frame's header, copies its pose, acknowledges header and
// pose and writes START_FRAME (at `*start_cycle`): the write's response, or
// TLM_INCOMPLETE_RESPONSE when no frame came.
tlm::tlm_response_status startNextFrame(ReactiveMaster& m, std::uint64_t wait_cycles = 100000,
                                        std::uint64_t* start_cycle = nullptr) {
  if (!m.waitFor([&] { return (m.read32(kDepth + GLEANMER_DEPTH_STATUS) & 1u) != 0; }, 5,
                 wait_cycles))
    return tlm::TLM_INCOMPLETE_RESPONSE;
  for (std::uint32_t i = 0; i < GLEANMER_POSE_WORDS; ++i) {
    m.write32(kTop + GLEANMER_ACCEL_POSE + 4 * i, m.read32(kPose + GLEANMER_POSE_DATA + 4 * i));
  }
  m.write32(kPose + GLEANMER_POSE_CONTROL, GLEANMER_POSE_CONTROL_ACK);
  m.write32(kDepth + GLEANMER_DEPTH_CONTROL, GLEANMER_DEPTH_CONTROL_ACK);
  if (start_cycle != nullptr) *start_cycle = m.now();
  return m.write32(kTop + GLEANMER_ACCEL_CONTROL, GLEANMER_ACCEL_CONTROL_START_FRAME);
}

// Waits for a frame, copies its pose, starts it, waits for DONE or ERROR.
bool runFrame(ReactiveMaster& m, FrameResult& r) {
  if (startNextFrame(m, 100000, &r.start_cycle) == tlm::TLM_INCOMPLETE_RESPONSE) return false;
  m.waitFor([&] { return m.read32(kTop + GLEANMER_ACCEL_IRQ_STATUS) != 0; }, 1, 100000000);
  r.status = m.read32(kTop + GLEANMER_ACCEL_STATUS);
  r.cycles = m.read32(kTop + GLEANMER_ACCEL_FRAME_CYCLES);
  r.pixels = m.read32(kTop + GLEANMER_ACCEL_FRAME_PIXELS);
  r.valid = m.read32(kTop + GLEANMER_ACCEL_FRAME_VALID);
  r.info = m.read32(kTop + GLEANMER_ACCEL_ERROR_INFO);
  m.write32(kTop + GLEANMER_ACCEL_IRQ_STATUS, 3);
  return (r.status & GLEANMER_ACCEL_STATUS_ERROR) == 0;
}

void expectGolden(const Bench& b, int frames) {
  const std::vector<accel::PointRow>& rows = b.acc->ss().recorded();
  const gmmap::CameraIntrinsics& k = b.source.intrinsics();
  const int h = k.height;
  ASSERT_EQ(rows.size(), static_cast<std::size_t>(frames * h));
  gmmap::DepthDecoder golden(k, b.source.params().max_depth);
  std::vector<gmmap::RowPoint> expect;
  for (int f = 0; f < frames; ++f) {
    const scenarios::Frame frame = b.source.frame(f);
    for (int v = 0; v < h; ++v) {
      gmmap::DecodeCounters c;
      golden.decodeRow(frame.depth, v, expect, c);
      const accel::PointRow& got = rows[static_cast<std::size_t>(f * h + v)];
      ASSERT_EQ(got.frame_index, static_cast<std::uint32_t>(f));
      ASSERT_EQ(got.v, static_cast<std::uint32_t>(v));
      ASSERT_EQ(got.points.size(), expect.size()) << "frame " << f << " row " << v;
      for (std::size_t i = 0; i < expect.size(); ++i) {
        ASSERT_EQ(got.points[i].u, expect[i].u);
        // Bit-identical, not merely close.
        ASSERT_EQ(bits(got.points[i].p.x), bits(expect[i].p.x)) << f << ' ' << v << ' ' << i;
        ASSERT_EQ(bits(got.points[i].p.y), bits(expect[i].p.y));
        ASSERT_EQ(bits(got.points[i].p.z), bits(expect[i].p.z));
      }
    }
  }
}

}  // namespace

TEST(Accelerator, DecodedPointsAreTheGoldenBackProjection) {
  SyntheticSource src(48, 20, 3);
  Bench b(src, Options{});
  std::vector<FrameResult> results(3);
  b.fw.script = [&](ReactiveMaster& m) {
    EXPECT_EQ(m.read32(kTop + GLEANMER_ACCEL_ID), GLEANMER_ACCEL_ID_VALUE);
    EXPECT_EQ(m.read32(kTop + GLEANMER_ACCEL_VERSION), GLEANMER_ACCEL_VERSION_VALUE);
    configure(m, src.intrinsics(), 5000.0f, src.params().max_depth);
    for (auto& r : results)
      ASSERT_TRUE(runFrame(m, r)) << std::hex << r.status << " info " << r.info;
  };
  sc_core::sc_start();
  ASSERT_TRUE(b.fw.finished);
  expectGolden(b, 3);
  for (int f = 0; f < 3; ++f) {
    const FrameResult& r = results[static_cast<std::size_t>(f)];
    EXPECT_EQ(r.status, GLEANMER_ACCEL_STATUS_DONE | GLEANMER_ACCEL_STATUS_READY);
    EXPECT_EQ(r.pixels, 48u * 20u);
    gmmap::DecodeCounters c;
    gmmap::DepthDecoder golden(src.intrinsics(), src.params().max_depth);
    std::vector<gmmap::RowPoint> pts;
    const scenarios::Frame frame = src.frame(f);
    for (int v = 0; v < 20; ++v)
      golden.decodeRow(frame.depth, v, pts, c);
    EXPECT_EQ(r.valid, c.valid_pixels);
    EXPECT_EQ(b.acc->frames()[static_cast<std::size_t>(f)].decode.invalid_far, c.invalid_far);
    EXPECT_GT(c.invalid_far, 0u);  // the pattern exercises both validity rules
    EXPECT_GT(c.invalid_zero, 0u);
  }
  EXPECT_EQ(b.acc->decoder().framesDone(), 3u);
}

TEST(Accelerator, RoomFrameIsBitIdenticalToTheGoldenBackProjection) {
  const std::unique_ptr<scenarios::FrameSource> src = roomSource(1);
  const scenarios::Frame f0 = src->frame(0);
  Bench b(*src, Options{});
  FrameResult r;
  b.fw.script = [&](ReactiveMaster& m) {
    configure(m, src->intrinsics(), f0.depth.scale, src->params().max_depth);
    ASSERT_TRUE(runFrame(m, r));
  };
  sc_core::sc_start();
  expectGolden(b, 1);
  EXPECT_EQ(r.pixels, 640u * 480u);
  EXPECT_GT(r.valid, 100000u);
}

TEST(Accelerator, SharedUnitInitiationIntervalShowsInTheFusionEngineBusyCycles) {
  // Multipliers that accept an operation every 2 cycles: the fusion engine is busy for exactly
  // its bases (counted by FGBG), the free-space math and the fusion math the structural model gives
  // for the frame's counters with II 2, which is more than with pipelined multipliers.
  const std::unique_ptr<scenarios::FrameSource> src = roomSource(1);
  const scenarios::Frame f0 = src->frame(0);
  Options o;
  o.fusion.units[accel::UnitKind::kMul].ii = 2;
  Bench b(*src, o);
  FrameResult r;
  b.fw.script = [&](ReactiveMaster& m) {
    configure(m, src->intrinsics(), f0.depth.scale, src->params().max_depth);
    ASSERT_TRUE(runFrame(m, r));
  };
  sc_core::sc_start();
  const accel::FusionFrameRecord& rec = b.acc->fusion().lastFrame();
  const gmmap::FrameCounters& fs = rec.free_space_counters;
  const gmmap::FrameCounters& fu = rec.fusion_counters;
  const accel::FusionCostParams pipelined;
  ASSERT_GT(fs.hellinger.point_evaluations, 0u);
  EXPECT_EQ(rec.free_space_cycles,
            accel::freeSpaceCycles(o.fusion, fs.free_space, fs.hellinger, fs.gaussians));
  EXPECT_GT(rec.free_space_cycles,
            accel::freeSpaceCycles(pipelined, fs.free_space, fs.hellinger, fs.gaussians));
  EXPECT_EQ(rec.fusion_math_cycles,
            accel::fusionCycles(o.fusion, fu.fusion_free, fu.fusion_occupied, fu.hellinger,
                                fu.gaussians));
  EXPECT_GT(rec.fusion_math_cycles,
            accel::fusionCycles(pipelined, fu.fusion_free, fu.fusion_occupied, fu.hellinger,
                                fu.gaussians));
  const std::uint64_t basis_cycles = accel::FusionEngineConfig{}.basis_cycles;
  EXPECT_EQ(
      b.acc->fusion().cycles(accel::EngineState::kBusy),
      b.acc->fgbg().totals().bases * basis_cycles + rec.free_space_cycles + rec.fusion_math_cycles);
}

TEST(Accelerator, DecoderBoundFrameTakesOneCyclePerPixel) {
  // A 2 GB/s link delivers a 128-byte row in 8 cycles: the decoder (64 cycles per row) is the
  // bottleneck, and the FIFO is full when the frame starts.
  SyntheticSource src(64, 16, 2);
  Bench b(src, Options{});
  std::vector<FrameResult> results(2);
  b.fw.script = [&](ReactiveMaster& m) {
    configure(m, src.intrinsics(), 5000.0f, 6.0f);
    for (auto& r : results)
      ASSERT_TRUE(runFrame(m, r)) << std::hex << r.status << " info " << r.info;
  };
  sc_core::sc_start();
  // The decoder works exactly one cycle per pixel; the frame ends when SS, SF, FGBG and fusion
  // behind it are done too.
  for (const FrameResult& r : results)
    EXPECT_GE(r.cycles, 16u * 64u);
  EXPECT_EQ(b.acc->decoder().cycles(accel::EngineState::kBusy), 2u * 16u * 64u);
  EXPECT_EQ(b.acc->frames()[0].stall_in_cycles, 0u);
}

TEST(Accelerator, IoBoundFrameEndsOneRowAfterTheLastRowArrives) {
  // 100 MB/s at 125 MHz: a 128-byte row takes 160 cycles on the link, the decoder 64.
  SyntheticSource src(64, 16, 2);
  Options o;
  o.link_bytes_per_second = 100e6;
  Bench b(src, o);
  std::vector<FrameResult> results(2);
  b.fw.script = [&](ReactiveMaster& m) {
    configure(m, src.intrinsics(), 5000.0f, 6.0f);
    for (auto& r : results)
      ASSERT_TRUE(runFrame(m, r)) << std::hex << r.status << " info " << r.info;
  };
  sc_core::sc_start();
  for (int f = 0; f < 2; ++f) {
    const accel::AccelFrameRecord& rec = b.acc->frames()[static_cast<std::size_t>(f)];
    const io::HostFrameRecord& host = b.host->frames()[static_cast<std::size_t>(f)];
    EXPECT_GE(rec.end_cycle, host.last_row_cycle + 64u) << f;
    // Analytic bound: never faster than the link delivers the rows after the start.
    EXPECT_GE(rec.cycles, (host.last_row_cycle - rec.start_cycle) + 64u);
    EXPECT_GT(rec.stall_in_cycles, 15u * (160u - 64u) - 160u);
  }
}

TEST(Accelerator, BackPressureFromTheSsSideStallsTheDecoder) {
  SyntheticSource src(32, 8, 1);
  Options o;
  o.ss.cost.row_overhead_cycles = 400;  // a slow SS unit: 400 cycles per row + its pixels
  Bench b(src, o);
  FrameResult r;
  b.fw.script = [&](ReactiveMaster& m) {
    configure(m, src.intrinsics(), 5000.0f, 6.0f);
    ASSERT_TRUE(runFrame(m, r));
  };
  sc_core::sc_start();
  expectGolden(b, 1);
  EXPECT_GT(b.acc->frames()[0].stall_out_cycles, 0u);
  EXPECT_GT(r.cycles, 8u * 400u);  // SS is the bottleneck
  EXPECT_GE(b.acc->ss().cycles(accel::EngineState::kBusy), 8u * (400u + 32u));
}

TEST(Accelerator, BadConfigIsAnErrorNamingTheRegister) {
  SyntheticSource src(16, 4, 1);
  Bench b(src, Options{});
  std::uint32_t status = 0, info = 0;
  bool error_line = false;
  b.fw.script = [&](ReactiveMaster& m) {
    gmmap::CameraIntrinsics k = src.intrinsics();
    configure(m, k, 5000.0f, 6.0f);
    m.write32(kTop + GLEANMER_ACCEL_FY, bits(-1.0f));
    m.write32(kTop + GLEANMER_ACCEL_CONTROL, GLEANMER_ACCEL_CONTROL_START_FRAME);
    m.waitCycles(2);
    status = m.read32(kTop + GLEANMER_ACCEL_STATUS);
    info = m.read32(kTop + GLEANMER_ACCEL_ERROR_INFO);
    error_line = b.acc->errorLine().level();
    m.write32(kTop + GLEANMER_ACCEL_CONTROL, GLEANMER_ACCEL_CONTROL_RESET);
    EXPECT_EQ(m.read32(kTop + GLEANMER_ACCEL_STATUS), GLEANMER_ACCEL_STATUS_READY);
    EXPECT_FALSE(b.acc->errorLine().level());
  };
  sc_core::sc_start(sc_core::sc_time(1, sc_core::SC_MS));
  EXPECT_EQ(status, GLEANMER_ACCEL_STATUS_ERROR | GLEANMER_ACCEL_STATUS_READY |
                        (GLEANMER_ACCEL_ERR_BAD_CONFIG << 8));
  EXPECT_EQ(info, GLEANMER_ACCEL_FY);
  EXPECT_TRUE(error_line);
}

TEST(Accelerator, StreamStoppingMidFrameEndsWithAnInputTimeout) {
  SyntheticSource src(16, 8, 2);
  Options o;
  o.input_timeout = 5000;
  o.fault = io::parseHostFault("stop-mid-frame@0");
  Bench b(src, o);
  FrameResult r;
  bool ok = true;
  b.fw.script = [&](ReactiveMaster& m) {
    configure(m, src.intrinsics(), 5000.0f, 6.0f);
    ok = runFrame(m, r);
  };
  sc_core::sc_start();
  EXPECT_FALSE(ok);
  EXPECT_EQ(r.status >> 8 & 0xFF, GLEANMER_ACCEL_ERR_INPUT_TIMEOUT);
  EXPECT_EQ(r.status >> 16 & 0xFF, GLEANMER_ACCEL_PAGE_DECODER);
  EXPECT_EQ(r.info, 4u);  // the row that never came
  EXPECT_EQ(b.acc->frames()[0].error, GLEANMER_ACCEL_ERR_INPUT_TIMEOUT);
}

TEST(Accelerator, ShortPayloadAbortsTheFrame) {
  SyntheticSource src(16, 8, 2);
  Options o;
  o.fault = io::parseHostFault("short-payload@0");
  Bench b(src, o);
  FrameResult r;
  bool ok = true;
  b.fw.script = [&](ReactiveMaster& m) {
    configure(m, src.intrinsics(), 5000.0f, 6.0f);
    ok = runFrame(m, r);
  };
  sc_core::sc_start(sc_core::sc_time(10, sc_core::SC_MS));
  EXPECT_FALSE(ok);
  EXPECT_EQ(r.status >> 8 & 0xFF, GLEANMER_ACCEL_ERR_STREAM_ABORT);
  EXPECT_EQ(r.info, 4u);
  EXPECT_EQ(b.depth.errorCode(), GLEANMER_IO_ERR_SHORT_PAYLOAD);
}

TEST(Accelerator, RowsOfAnotherSizeAreARowMismatch) {
  SyntheticSource src(16, 8, 1);
  Bench b(src, Options{});
  FrameResult r;
  bool ok = true;
  b.fw.script = [&](ReactiveMaster& m) {
    gmmap::CameraIntrinsics k = src.intrinsics();
    k.width = 20;  // the firmware believes in another camera
    configure(m, k, 5000.0f, 6.0f);
    ok = runFrame(m, r);
  };
  sc_core::sc_start(sc_core::sc_time(10, sc_core::SC_MS));
  EXPECT_FALSE(ok);
  EXPECT_EQ(r.status >> 8 & 0xFF, GLEANMER_ACCEL_ERR_ROW_MISMATCH);
  EXPECT_EQ(r.info, 0u);
}

TEST(Accelerator, ControlRulesAndUnmappedPages) {
  SyntheticSource src(64, 16, 1);
  Bench b(src, Options{});
  b.fw.script = [&](ReactiveMaster& m) {
    configure(m, src.intrinsics(), 5000.0f, 6.0f);
    // START_QUERY before any frame: there is no map to query.
    EXPECT_EQ(m.write32(kTop + GLEANMER_ACCEL_CONTROL, GLEANMER_ACCEL_CONTROL_START_QUERY),
              tlm::TLM_OK_RESPONSE);
    EXPECT_EQ(m.read32(kTop + GLEANMER_ACCEL_STATUS),
              GLEANMER_ACCEL_STATUS_ERROR | GLEANMER_ACCEL_STATUS_READY |
                  (GLEANMER_ACCEL_ERR_NO_MAP << 8) | (GLEANMER_ACCEL_PAGE_REGRESSION << 16));
    m.write32(kTop + GLEANMER_ACCEL_CONTROL, GLEANMER_ACCEL_CONTROL_RESET);
    // Two commands at once, unknown bits, status writes: SLVERR.
    EXPECT_EQ(m.write32(kTop + GLEANMER_ACCEL_CONTROL, 3), tlm::TLM_GENERIC_ERROR_RESPONSE);
    EXPECT_EQ(m.write32(kTop + GLEANMER_ACCEL_CONTROL, 16), tlm::TLM_GENERIC_ERROR_RESPONSE);
    EXPECT_EQ(m.write32(kTop + GLEANMER_ACCEL_STATUS, 0), tlm::TLM_GENERIC_ERROR_RESPONSE);
    EXPECT_EQ(m.write32(kTop + GLEANMER_ACCEL_IRQ_ENABLE, 4), tlm::TLM_GENERIC_ERROR_RESPONSE);
    // Reserved engine pages answer SLVERR.
    m.read32(GLEANMER_ACCEL_PAGE_ADDR(GLEANMER_ACCEL_PAGE_REGRESSION + 1) + GLEANMER_ENGINE_ID);
    EXPECT_EQ(m.lastResponse(), tlm::TLM_GENERIC_ERROR_RESPONSE);
    EXPECT_EQ(m.read32(kDec + GLEANMER_ENGINE_ID),
              GLEANMER_ENGINE_ID_TAG | GLEANMER_ACCEL_PAGE_DECODER);
    // The engines need a camera pose: the reset pose (all zero) is not a rotation.
    m.waitFor([&] { return (m.read32(kDepth + GLEANMER_DEPTH_STATUS) & 1u) != 0; });
    EXPECT_EQ(m.write32(kTop + GLEANMER_ACCEL_CONTROL, GLEANMER_ACCEL_CONTROL_START_FRAME),
              tlm::TLM_OK_RESPONSE);
    EXPECT_EQ(m.read32(kTop + GLEANMER_ACCEL_STATUS), GLEANMER_ACCEL_STATUS_ERROR |
                                                          GLEANMER_ACCEL_STATUS_READY |
                                                          (GLEANMER_ACCEL_ERR_BAD_CONFIG << 8));
    EXPECT_EQ(m.read32(kTop + GLEANMER_ACCEL_ERROR_INFO), GLEANMER_ACCEL_POSE);
    m.write32(kTop + GLEANMER_ACCEL_IRQ_STATUS, GLEANMER_ACCEL_IRQ_ERROR);
    // Start with the frame's pose, then START again while busy: refused.
    for (std::uint32_t i = 0; i < GLEANMER_POSE_WORDS; ++i)
      m.write32(kTop + GLEANMER_ACCEL_POSE + 4 * i, m.read32(kPose + GLEANMER_POSE_DATA + 4 * i));
    m.write32(kPose + GLEANMER_POSE_CONTROL, GLEANMER_POSE_CONTROL_ACK);
    m.write32(kTop + GLEANMER_ACCEL_CONTROL, GLEANMER_ACCEL_CONTROL_START_FRAME);
    m.waitCycles(100);
    EXPECT_EQ(m.read32(kTop + GLEANMER_ACCEL_STATUS), GLEANMER_ACCEL_STATUS_BUSY);
    EXPECT_EQ(m.read32(kDec + GLEANMER_ENGINE_STATUS) & 7u, GLEANMER_ENGINE_STATUS_BUSY);
    EXPECT_EQ(m.write32(kTop + GLEANMER_ACCEL_CONTROL, GLEANMER_ACCEL_CONTROL_START_FRAME),
              tlm::TLM_GENERIC_ERROR_RESPONSE);
    EXPECT_EQ(m.write32(kTop + GLEANMER_ACCEL_CONTROL, GLEANMER_ACCEL_CONTROL_RESET),
              tlm::TLM_GENERIC_ERROR_RESPONSE);
    m.waitFor([&] { return m.read32(kTop + GLEANMER_ACCEL_IRQ_STATUS) != 0; });
    EXPECT_EQ(m.read32(kTop + GLEANMER_ACCEL_STATUS),
              GLEANMER_ACCEL_STATUS_DONE | GLEANMER_ACCEL_STATUS_READY);
    EXPECT_EQ(m.read32(kDec + GLEANMER_DECODER_ROWS), 16u);
    EXPECT_EQ(m.read32(kDec + GLEANMER_DECODER_PIXELS), 16u * 64u);
    EXPECT_EQ(m.read32(kDec + GLEANMER_ENGINE_FRAMES), 1u);
    EXPECT_EQ(m.read32(kDec + GLEANMER_ENGINE_BUSY_CYCLES), 16u * 64u);
    EXPECT_EQ(m.read32(kTop + GLEANMER_ACCEL_FRAMES_DONE), 1u);
    EXPECT_TRUE(b.acc->doneLine().level());
    m.write32(kTop + GLEANMER_ACCEL_IRQ_STATUS, GLEANMER_ACCEL_IRQ_DONE);
    EXPECT_FALSE(b.acc->doneLine().level());
  };
  sc_core::sc_start(sc_core::sc_time(10, sc_core::SC_MS));
  EXPECT_TRUE(b.fw.finished);
  std::uint64_t pixels = 0;
  b.acc->forEachActivity([&](const char* c, const char* a, std::uint64_t n) {
    if (std::string(c) == "depth_decoder" && std::string(a) == "pixel_decoded") pixels = n;
  });
  EXPECT_EQ(pixels, 16u * 64u);
  // The refused query, the frame refused for its pose, then the frame.
  ASSERT_EQ(b.acc->frames().size(), 3u);
  EXPECT_EQ(b.acc->frames()[0].kind, accel::AccelFrameRecord::Kind::kQuery);
  EXPECT_EQ(b.acc->frames()[0].error, GLEANMER_ACCEL_ERR_NO_MAP);
  EXPECT_EQ(b.acc->frames()[1].error, GLEANMER_ACCEL_ERR_BAD_CONFIG);
  EXPECT_EQ(b.acc->frames()[2].kind, accel::AccelFrameRecord::Kind::kFrame);
  EXPECT_EQ(b.acc->frames()[2].error, 0u);
  // The frame went through every engine into the map.
  EXPECT_TRUE(b.acc->gm().hasMap());
  EXPECT_EQ(b.acc->ss().totals().points, b.acc->frames()[2].decode.valid_pixels);
}

TEST(Accelerator, TwoFramesInFlightOverlapAFramesFusionWithTheNextFramesPixels) {
  // Two frame slots: START_FRAME of frame 1 is taken while frame 0 is in flight, a third START
  // is refused until a frame ends; frame 1's pixels are decoded while frame 0 is fused, and the
  // frames still end in order and go into the map one after the other.
  const std::unique_ptr<scenarios::FrameSource> src = roomSource(3);
  const scenarios::Frame f0 = src->frame(0);
  Options o;
  o.frame_pipeline_depth = 2;
  Bench b(*src, o);
  std::vector<std::uint32_t> status_after_start;
  tlm::tlm_response_status third_start = tlm::TLM_INCOMPLETE_RESPONSE;
  std::uint32_t frames_done = 0;
  b.fw.script = [&](ReactiveMaster& m) {
    configure(m, src->intrinsics(), f0.depth.scale, src->params().max_depth);
    EXPECT_EQ(m.read32(kTop + GLEANMER_ACCEL_STATUS), GLEANMER_ACCEL_STATUS_READY);
    auto start = [&] {
      EXPECT_EQ(startNextFrame(m, 100000000), tlm::TLM_OK_RESPONSE);
      status_after_start.push_back(m.read32(kTop + GLEANMER_ACCEL_STATUS));
    };
    start();
    start();
    third_start = m.write32(kTop + GLEANMER_ACCEL_CONTROL, GLEANMER_ACCEL_CONTROL_START_FRAME);
    // Frame 0 ends: a slot is free again.
    m.waitFor([&] { return m.read32(kTop + GLEANMER_ACCEL_IRQ_STATUS) != 0; }, 1, 100000000);
    EXPECT_NE(m.read32(kTop + GLEANMER_ACCEL_STATUS) & GLEANMER_ACCEL_STATUS_READY, 0u);
    m.write32(kTop + GLEANMER_ACCEL_IRQ_STATUS, GLEANMER_ACCEL_IRQ_DONE);
    start();
    m.waitFor([&] { return m.read32(kTop + GLEANMER_ACCEL_FRAMES_DONE) == 3u; }, 1, 100000000);
    frames_done = m.read32(kTop + GLEANMER_ACCEL_FRAMES_DONE);
    m.waitFor([&] { return (m.read32(kTop + GLEANMER_ACCEL_STATUS) & 1u) == 0; }, 1, 1000);
  };
  sc_core::sc_start();
  ASSERT_EQ(status_after_start.size(), 3u);
  EXPECT_EQ(status_after_start[0], GLEANMER_ACCEL_STATUS_BUSY | GLEANMER_ACCEL_STATUS_READY);
  EXPECT_EQ(status_after_start[1], GLEANMER_ACCEL_STATUS_BUSY);
  EXPECT_EQ(third_start, tlm::TLM_GENERIC_ERROR_RESPONSE);
  EXPECT_EQ(frames_done, 3u);
  const std::vector<accel::AccelFrameRecord>& f = b.acc->frames();
  ASSERT_EQ(f.size(), 3u);
  for (std::uint32_t i = 0; i < 3; ++i) {
    EXPECT_EQ(f[i].error, 0u);
    EXPECT_EQ(f[i].frame_index, i);  // in order, with each frame's own decoder counters
    EXPECT_EQ(f[i].decode.pixels, 640u * 480u);
  }
  // Frame 1 started before frame 0 ended; its FRAME_CYCLES are what it added to the busy time.
  EXPECT_LT(f[1].start_cycle, f[0].end_cycle);
  EXPECT_EQ(f[1].cycles, f[1].end_cycle - f[0].end_cycle);
  EXPECT_EQ(f[1].latency_cycles, f[1].end_cycle - f[1].start_cycle);
  EXPECT_LT(f[1].cycles, f[1].latency_cycles);
  // Frame 1's pixels streamed under frame 0's fusion: it ends less than a whole frame of pixels
  // after frame 0 (the decoder needs 640 x 480 cycles for it alone).
  EXPECT_LT(f[1].end_cycle - f[0].end_cycle, f[1].latency_cycles);
  EXPECT_EQ(b.acc->fusion().framesDone(), 3u);
}

TEST(Accelerator, AnErrorCancelsTheOtherFrameInFlightAndTheMapKeepsItsFrames) {
  // Two frames in flight and a global buffer too small for the first frame's map: frame 0 ends
  // with BUFFER_FULL, frame 1 (already started) is cancelled: it still streams through the
  // engines, is dropped before its fusion, and never reaches the map. A FLUSH is taken while it
  // streams; nothing else is until it has gone.
  const std::unique_ptr<scenarios::FrameSource> src = roomSource(2);
  const scenarios::Frame f0 = src->frame(0);
  Options o;
  o.frame_pipeline_depth = 2;
  o.glb_capacity_bytes = 2048;
  Bench b(*src, o);
  std::uint32_t status = 0, flush = 0, reset_while_cancelled = 0, done_after = 0;
  bool busy_after_flush = false;
  b.fw.script = [&](ReactiveMaster& m) {
    configure(m, src->intrinsics(), f0.depth.scale, src->params().max_depth);
    for (int f = 0; f < 2; ++f)
      EXPECT_EQ(startNextFrame(m, 100000000), tlm::TLM_OK_RESPONSE);
    m.waitFor([&] { return m.read32(kTop + GLEANMER_ACCEL_IRQ_STATUS) != 0; }, 1, 100000000);
    status = m.read32(kTop + GLEANMER_ACCEL_STATUS);
    m.write32(kTop + GLEANMER_ACCEL_IRQ_STATUS, GLEANMER_ACCEL_IRQ_ERROR);
    reset_while_cancelled = m.write32(kTop + GLEANMER_ACCEL_CONTROL, GLEANMER_ACCEL_CONTROL_RESET);
    flush = m.write32(kTop + GLEANMER_ACCEL_CONTROL, GLEANMER_ACCEL_CONTROL_FLUSH);
    busy_after_flush = (m.read32(kTop + GLEANMER_ACCEL_STATUS) & GLEANMER_ACCEL_STATUS_BUSY) != 0;
    m.waitFor([&] { return (m.read32(kTop + GLEANMER_ACCEL_STATUS) & 1u) == 0; }, 10, 100000000);
    done_after = m.read32(kTop + GLEANMER_ACCEL_FRAMES_DONE);
  };
  sc_core::sc_start();
  EXPECT_TRUE(b.fw.finished);
  EXPECT_EQ((status >> GLEANMER_ACCEL_STATUS_ERROR_SHIFT) & GLEANMER_ACCEL_STATUS_ERROR_MASK,
            GLEANMER_ACCEL_ERR_BUFFER_FULL);
  EXPECT_EQ(reset_while_cancelled, static_cast<std::uint32_t>(tlm::TLM_GENERIC_ERROR_RESPONSE));
  EXPECT_EQ(flush, static_cast<std::uint32_t>(tlm::TLM_OK_RESPONSE));
  EXPECT_TRUE(busy_after_flush);
  EXPECT_EQ(done_after, 0u);
  // Frame 1 was decoded whole (the stream stays aligned) and dropped: the fusion engine fused
  // no frame, and the records are frame 0's error and the flush.
  EXPECT_EQ(b.acc->decoder().framesDone(), 2u);
  EXPECT_EQ(b.acc->fusion().framesDone(), 0u);
  ASSERT_EQ(b.acc->frames().size(), 2u);
  EXPECT_EQ(b.acc->frames()[0].error, GLEANMER_ACCEL_ERR_BUFFER_FULL);
  EXPECT_EQ(b.acc->frames()[0].frame_index, 0u);
  EXPECT_EQ(b.acc->frames()[1].kind, accel::AccelFrameRecord::Kind::kFlush);
}
