// gleanmer-vp run --scenario end to end, in process (platform::run with the built-in frame-loop
// firmware): every frame completes; the decoded points equal the golden back-projection; the
// simulated time per frame matches the analytic bound of the decoder's 1 pixel per construction
// cycle (decoder-bound link) and of the link bandwidth (IO-bound link); the summary's numbers
// agree with the models.
#include <gtest/gtest.h>

#include <bit>
#include <map>

#include "gleanmer/gmmap/depth_decoder.h"
#include "gleanmer/io/link_timing.h"
#include "gleanmer/io_regs.h"
#include "gleanmer/platform/config.h"
#include "gleanmer/platform/run_options.h"

using namespace gleanmer;
using namespace gleanmer::platform;

namespace {

RunOptions roomOptions(int frames) {
  RunOptions o;
  scenarios::SourceOptions s;
  s.scenario = "room";
  s.frames = frames;
  o.source = s;
  return o;
}

constexpr std::uint64_t kW = 640, kH = 480;
// Bytes the host link moves per frame: header, pose (12 words + index), pixels.
constexpr std::uint64_t kFrameBytes = GLEANMER_DEPTH_HEADER_BYTES + 52 + kW * kH * 2;

}  // namespace

// The pipeline's tail of a frame: FRAME_CYCLES minus the decoder's part (one cycle per pixel,
// plus its input and output stalls): the last rows through SS/SF/FGBG, the free-space build and
// the fusion into the map after the decoder's last row.
std::uint64_t tailCycles(const FrameSummary& fr) {
  return fr.cycles - kW * kH - fr.stall_in_cycles - fr.stall_out_cycles;
}

TEST(Scenario, RoomTwentyFramesAreDecoderBound) {
  // Default link: 400 MB/s = 3.2 bytes per construction cycle, more than the decoder's
  // 2 bytes (one pixel) per cycle: the decoder is the bottleneck, then the frame's tail. One frame
  // in flight: each frame's tail runs before the next frame's pixels.
  Config c;
  c.set("query.coordinates=0");  // frames only
  c.set("accel.frame_pipeline_depth=1");
  RunSummary s;
  std::uint64_t last_tail_min = 0;
  RunOptions o = roomOptions(20);
  o.after_end = [&](Soc& soc) {
    // What the engines spent after the last frame's end-of-frame marker reached fusion: the
    // free-space build, the R-tree engine and its memory time, the fusion math (serial).
    const accel::FusionFrameRecord& r = soc.accelerator().fusion().lastFrame();
    last_tail_min = r.free_space_cycles + r.rtree_cycles + r.memory_cycles + r.fusion_math_cycles;
  };
  const int code = run(c, o, &s);
  ASSERT_EQ(code, 0) << s.message;
  ASSERT_EQ(s.frames.size(), 20u);
  EXPECT_EQ(s.framesDone(), 20u);
  for (std::size_t f = 0; f < s.frames.size(); ++f) {
    const FrameSummary& fr = s.frames[f];
    EXPECT_EQ(fr.index, f);
    EXPECT_EQ(fr.pixels, kW * kH);
    // The FIFO is full when the frame starts and the link refills it faster than the decoder
    // drains it: no input stall; the decoder's part is one cycle per pixel (+ output stalls).
    EXPECT_EQ(fr.stall_in_cycles, 0u);
    ASSERT_GT(fr.cycles, kW * kH + fr.stall_out_cycles) << f;
    // The decoder's pixel stream is the larger part of the frame: the pipeline overlaps SS, SF
    // and FGBG with it; what remains, serially after the last pixel, is the frame's free-space
    // build and fusion on the fusion engine's shared units and the fusion's record accesses
    // through the cache arrays and the bus (about half the decoder's time at the structural
    // defaults; docs/validation.md compares it with the paper's frame budget).
    EXPECT_LT(tailCycles(fr), kW * kH * 3 / 4) << f;
    if (f > 0) {
      // Frame period = the frame + the firmware's handshake (DONE -> next START): the status,
      // interrupt status, the frame's counters and FRAMES_DONE, then the next header and pose,
      // some fifty register accesses: bounded by 2% of the decoder's time.
      const std::uint64_t period = fr.end_cycle - s.frames[f - 1].end_cycle;
      EXPECT_GE(period, fr.cycles);
      EXPECT_LE(period, fr.cycles + kW * kH / 50) << f;
    }
  }
  EXPECT_GE(tailCycles(s.frames.back()), last_tail_min);
  EXPECT_GT(last_tail_min, 0u);
  EXPECT_EQ(s.link_in_bytes, 20 * kFrameBytes);
  EXPECT_EQ(s.depth_fifo_max_level, 4u);
  EXPECT_EQ(s.decoder_busy_cycles, 20 * kW * kH);
  // Simulated fps: 20 frames over the frames' periods (the run ends with the cache flush).
  std::uint64_t frame_cycles = 0;
  for (const FrameSummary& fr : s.frames)
    frame_cycles += fr.cycles;
  EXPECT_LT(s.simulatedFps(), 125e6 * 20 / static_cast<double>(frame_cycles));
  EXPECT_GT(s.simulatedFps(), 0.95 * 125e6 * 20 / static_cast<double>(frame_cycles));
  EXPECT_NEAR(s.linkInUtilisation(),
              static_cast<double>(20 * kFrameBytes) / 3.2 / static_cast<double>(s.soc_cycles),
              1e-3);
}

TEST(Scenario, SlowLinkMakesTheFramePeriodTheLinkTime) {
  // 100 MB/s = 0.8 bytes per cycle: a row of 1280 bytes takes 1600 cycles on the link and 640 in
  // the decoder. The link is busy for the whole decoding; during the frame's tail it can only
  // fill the depth FIFO (4 rows) ahead of the next START_FRAME, so the frame period is the link
  // time of a frame plus the part of the tail the FIFO does not cover.
  Config c;
  c.set("io.link.bytes_per_second=100e6");
  c.set("query.coordinates=0");
  c.set("accel.frame_pipeline_depth=1");  // one frame in flight: the tail is not hidden
  RunSummary s;
  ASSERT_EQ(run(c, roomOptions(4), &s), 0) << s.message;
  ASSERT_EQ(s.framesDone(), 4u);
  const io::LinkTiming link(100e6, 125e6);
  const std::uint64_t link_cycles = link.cyclesFor(kFrameBytes);
  EXPECT_EQ(link_cycles, 768085u);
  const std::uint64_t fifo_cycles = 4 * link.cyclesFor(kW * 2);
  std::uint64_t tails = 0;
  for (std::size_t f = 1; f < 4; ++f) {
    const FrameSummary& fr = s.frames[f];
    const std::uint64_t period = fr.end_cycle - s.frames[f - 1].end_cycle;
    // Frame f starts with its first 4 rows already in the FIFO (sent during frame f-1's tail);
    // the link delivers the rest, the decoder ends one row after the last, then frame f's tail.
    const std::uint64_t tail = tailCycles(fr);
    tails += tail;
    EXPECT_GE(period + 1, link_cycles) << f;
    EXPECT_LE(period, link_cycles + tail + kW * kH / 100) << f;
    EXPECT_GE(period + fifo_cycles + kW * kH / 100, link_cycles + tail) << f;
    // Analytic lower bound of one frame: what the link still has to deliver after the start
    // (all but the FIFO's rows) plus the decoder's last row.
    EXPECT_GE(fr.cycles, (kH - 5) * link.cyclesFor(kW * 2) + kW);
    EXPECT_GT(fr.stall_in_cycles, 0u);
  }
  EXPECT_GT(tails, 0u);
  // The link is busy exactly for the frames' bytes.
  EXPECT_NEAR(s.linkInUtilisation(),
              static_cast<double>(4 * link_cycles) / static_cast<double>(s.soc_cycles), 1e-3);
  // (How busy it is over the run follows from the period bounds above: it idles only during the
  // parts of the tails the FIFO does not cover.)
}

TEST(Scenario, TwoFramesInFlightHideTheTailBehindTheNextFramesPixels) {
  // Two frames in flight: the next frame's START_FRAME follows its header, its pixels stream
  // while this frame is fused, and on the slow link (768 085 cycles a frame, more than a frame's
  // tail) the frame period settles at the link's time of a frame, where one frame in flight adds
  // the part of the tail the depth FIFO does not cover to every period.
  Config c;
  c.set("io.link.bytes_per_second=100e6");
  c.set("query.coordinates=0");
  c.set("accel.frame_pipeline_depth=2");
  RunSummary s;
  ASSERT_EQ(run(c, roomOptions(6), &s), 0) << s.message;
  ASSERT_EQ(s.framesDone(), 6u);
  const io::LinkTiming link(100e6, 125e6);
  const std::uint64_t link_cycles = link.cyclesFor(kFrameBytes);
  for (std::size_t f = 1; f < 6; ++f) {
    const FrameSummary& fr = s.frames[f];
    const std::uint64_t period = fr.end_cycle - s.frames[f - 1].end_cycle;
    EXPECT_LT(fr.start_cycle, s.frames[f - 1].end_cycle) << f;  // started before f-1 ended
    EXPECT_EQ(fr.cycles, period) << f;  // FRAME_CYCLES: what the frame added to the busy time
    if (f >= 4) {  // after the first frames' transient: within 1 % of the link's time
      EXPECT_GE(period + kW, link_cycles) << f;
      EXPECT_LE(period, link_cycles + link_cycles / 100) << f;
    }
  }
}

TEST(Scenario, EndToEndPointsAreTheGoldenBackProjection) {
  RunOptions o = roomOptions(2);
  scenarios::SourceOptions so = *o.source;
  const std::unique_ptr<scenarios::FrameSource> golden_source = scenarios::openSource(so);
  std::size_t checked = 0;
  o.before_start = [](Soc& soc) { soc.accelerator().ss().setRecord(true); };
  o.after_end = [&](Soc& soc) {
    const auto& rows = soc.accelerator().ss().recorded();
    ASSERT_EQ(rows.size(), 2 * kH);
    const scenarios::FrameSource& src = *golden_source;
    gmmap::DepthDecoder golden(src.intrinsics(), src.params().max_depth);
    std::vector<gmmap::RowPoint> expect;
    for (int f = 0; f < 2; ++f) {
      const scenarios::Frame frame = src.frame(f);
      for (int v = 0; v < static_cast<int>(kH); ++v) {
        gmmap::DecodeCounters c;
        golden.decodeRow(frame.depth, v, expect, c);
        const accel::PointRow& got = rows[static_cast<std::size_t>(f) * kH + v];
        ASSERT_EQ(got.points.size(), expect.size());
        for (std::size_t i = 0; i < expect.size(); ++i) {
          ASSERT_EQ(got.points[i].u, expect[i].u);
          ASSERT_EQ(std::bit_cast<std::uint32_t>(got.points[i].p.x),
                    std::bit_cast<std::uint32_t>(expect[i].p.x));
          ASSERT_EQ(std::bit_cast<std::uint32_t>(got.points[i].p.y),
                    std::bit_cast<std::uint32_t>(expect[i].p.y));
          ASSERT_EQ(std::bit_cast<std::uint32_t>(got.points[i].p.z),
                    std::bit_cast<std::uint32_t>(expect[i].p.z));
        }
        checked += expect.size();
      }
    }
  };
  RunSummary s;
  ASSERT_EQ(run(Config{}, o, &s), 0) << s.message;
  EXPECT_GT(checked, 500000u);
  EXPECT_EQ(s.frames[0].valid_pixels + s.frames[1].valid_pixels, checked);
}

TEST(Scenario, SummaryActivityUsesThePowerVocabulary) {
  RunSummary s;
  ASSERT_EQ(run(Config{}, roomOptions(1), &s), 0);
  std::map<std::string, std::uint64_t> a;
  for (const auto& [c, act, n] : s.activity)
    a[c + "." + act] = n;
  EXPECT_EQ(a["depth_decoder.pixel_decoded"], kW * kH);
  EXPECT_EQ(a["depth_decoder.point_backprojected"], s.frames[0].valid_pixels);
  EXPECT_EQ(a["io.depth_word_in"], kW * kH);
  EXPECT_EQ(a["io.pose_in"], 1u);
  EXPECT_GT(a["cpu.instr_load"], 0u);
  const nlohmann::json j = s.toJson();
  EXPECT_EQ(j["frames"]["done"], 1);
  EXPECT_EQ(j["frames"]["per_frame"][0]["cycles"], s.frames[0].cycles);
  EXPECT_GT(s.frames[0].cycles, kW * kH);  // the decoder's cycle per pixel + the pipeline tail
}
