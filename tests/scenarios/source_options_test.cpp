// The shared source options (--scenario, --tum, --tartanair, --frames, ...) and openSource.

#include "gleanmer/scenarios/source_options.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <utility>

#include "gleanmer/apps/source_options_cli.h"
#include "gleanmer/scenarios/builtin_scenarios.h"
#include "gleanmer/scenarios/input_error.h"
#include "gleanmer/scenarios/prefetch_source.h"
#include "gleanmer/scenarios/tartanair.h"
#include "gleanmer/scenarios/tum.h"
#include "parse_source_options.h"

namespace gs = gleanmer::scenarios;
namespace fs = std::filesystem;

namespace {

gs::SourceOptions parse(std::vector<std::string> args) {
  return gleanmer::testing::parseSourceOptions(std::move(args));
}

struct TempDir {
  fs::path path = fs::temp_directory_path() / ("gleanmer_scen_opts_" + std::to_string(::getpid()));
  TempDir() { fs::create_directories(path); }
  ~TempDir() { fs::remove_all(path); }
};

}  // namespace

TEST(SourceOptions, DefaultIsRoom) {
  const auto src = gs::openSource(parse({}));
  EXPECT_EQ(src->name(), "room");
  EXPECT_EQ(src->frameCount(), gs::loadScenario("room")->frameCount());
  ASSERT_NE(src->scene(), nullptr);
  EXPECT_EQ(gs::describeSource(parse({})), "scenario room");
}

TEST(SourceOptions, ScenarioAndFrameLimit) {
  const auto src = gs::openSource(parse({"--scenario", "city", "--frames", "7"}));
  EXPECT_EQ(src->name(), "city");
  EXPECT_EQ(src->frameCount(), 7);
  EXPECT_NE(src->scene(), nullptr);  // ground truth survives the limit
  EXPECT_EQ(src->frame(6).depth.units, gs::loadScenario("city")->frame(6).depth.units);
  EXPECT_THROW(src->frame(7), std::out_of_range);
  // More frames than there are: all of them.
  EXPECT_EQ(gs::openSource(parse({"--frames", "100000"}))->frameCount(),
            gs::loadScenario("room")->frameCount());
}

TEST(SourceOptions, BackAndForthIndexWalksTheTrajectoryBothWays) {
  // room: 1360 frames, period 2 * 1359 = 2718.
  EXPECT_EQ(gs::backAndForthIndex(0, 1360), 0);
  EXPECT_EQ(gs::backAndForthIndex(1359, 1360), 1359);
  EXPECT_EQ(gs::backAndForthIndex(1360, 1360), 1358);
  EXPECT_EQ(gs::backAndForthIndex(2717, 1360), 1);
  EXPECT_EQ(gs::backAndForthIndex(2718, 1360), 0);
  EXPECT_EQ(gs::backAndForthIndex(2721, 1360), 3);
  EXPECT_EQ(gs::backAndForthIndex(9999, 1360), 873);  // 9999 = 3 * 2718 + 1845, 1845 back to 873
  for (int i = 0; i < 6; ++i)
    EXPECT_EQ(gs::backAndForthIndex(i, 2), i % 2);
  EXPECT_EQ(gs::backAndForthIndex(5, 1), 0);
}

TEST(SourceOptions, BackAndForthYieldsTheWalkedFrames) {
  const auto room = gs::loadScenario("room");
  const int n = room->frameCount();
  const auto src = gs::openSource(parse({"--frames", "2722", "--back-and-forth"}));
  ASSERT_EQ(src->frameCount(), 2722);
  EXPECT_NE(src->scene(), nullptr);
  EXPECT_THROW(src->frame(2722), std::out_of_range);
  double previous = -1.0;
  for (const int i : {0, n - 2, n - 1, n, n + 1, 2 * n - 3, 2 * n - 2, 2721}) {
    const gs::Frame f = src->frame(i);
    const gs::Frame expected = room->frame(gs::backAndForthIndex(i, n));
    EXPECT_EQ(f.index, i);
    EXPECT_EQ(f.depth.units, expected.depth.units) << "frame " << i;
    EXPECT_EQ(f.pose.translation, expected.pose.translation) << "frame " << i;
    EXPECT_GT(f.timestamp_s, previous) << "frame " << i;
    previous = f.timestamp_s;
  }
  // Frame n (back from the end) is frame n - 2 again; frame 2 * (n - 1) is frame 0 again.
  EXPECT_EQ(src->frame(n).pose.translation, room->frame(n - 2).pose.translation);
  EXPECT_EQ(src->frame(2 * n - 2).pose.translation, room->frame(0).pose.translation);
  // Without the flag the walk stops at the end.
  EXPECT_EQ(gs::openSource(parse({"--frames", "2722"}))->frameCount(), n);
}

TEST(SourceOptions, SourcesExcludeEachOther) {
  EXPECT_THROW(parse({"--scenario", "room", "--tum", "/tmp"}), CLI::ExcludesError);
  EXPECT_THROW(parse({"--tum", "/a", "--tartanair", "/b"}), CLI::ExcludesError);
  EXPECT_THROW(parse({"--frames", "0"}), CLI::ValidationError);
  gs::SourceOptions both;
  both.scenario = "room";
  both.tum_dir = "/tmp";
  EXPECT_THROW(gs::openSource(both), gs::InputError);  // also when set in code
  gs::SourceOptions bad_preset;
  bad_preset.dataset_preset = "gascola";  // a scenario has its own parameters
  EXPECT_THROW(gs::openSource(bad_preset), gs::InputError);
  gs::SourceOptions bad_scale;
  bad_scale.depth_scale = 5000.0f;
  EXPECT_THROW(gs::openSource(bad_scale), gs::InputError);
}

TEST(SourceOptions, RecordedSequences) {
  TempDir dir;
  const auto room = gs::loadScenario("room");
  gs::writeTum(*room, (dir.path / "tum").string(), 3);
  gs::writeTartanAir(*room, (dir.path / "ta").string(), 3);

  const auto tum = gs::openSource(parse({"--tum", (dir.path / "tum").string(), "--frames", "2"}));
  EXPECT_EQ(tum->frameCount(), 2);
  EXPECT_EQ(tum->frame(1).depth.units, room->frame(1).depth.units);
  // A TUM export of a scenario has the scenario's scene, through the --frames limit too; a
  // TartanAir export has none (its NED world is not the scene's).
  ASSERT_NE(tum->scene(), nullptr);
  EXPECT_EQ(tum->scene()->primitiveCount(), room->scene()->primitiveCount());

  // TartanAir takes the depth scale of gleanmer.json (room: 5000) unless --depth-scale is given.
  const auto ta = gs::openSource(parse({"--tartanair", (dir.path / "ta").string()}));
  EXPECT_EQ(ta->frame(0).depth.scale, 5000.0f);
  EXPECT_EQ(ta->frame(0).depth.units, room->frame(0).depth.units);
  EXPECT_EQ(ta->scene(), nullptr);
  const auto ta1000 =
      gs::openSource(parse({"--tartanair", (dir.path / "ta").string(), "--depth-scale", "1000"}));
  EXPECT_EQ(ta1000->frame(0).depth.scale, 1000.0f);

  // --dataset-preset replaces the GMMap parameters of a recorded sequence.
  const auto g =
      gs::openSource(parse({"--tum", (dir.path / "tum").string(), "--dataset-preset", "gascola"}));
  EXPECT_EQ(g->params().noise_floor, gleanmer::gmmap::presetByName("gascola").noise_floor);
  EXPECT_EQ(g->frameCount(), 3);
  gs::SourceOptions unknown;
  unknown.tum_dir = (dir.path / "tum").string();
  unknown.dataset_preset = "kitti";
  EXPECT_THROW(gs::openSource(unknown), gs::InputError);
}

TEST(Prefetch, SameFramesInAnyOrder) {
  const auto plain = gs::loadScenario("room");
  for (int workers : {1, 2, 3}) {
    const auto pre = gs::prefetch(gs::openScenario("room"), 3, workers);
    EXPECT_EQ(pre->frameCount(), plain->frameCount());
    EXPECT_NE(pre->scene(), nullptr);
    const int last = plain->frameCount() - 1;
    ASSERT_GT(last, 11);
    for (int i : {0, 1, 2, 3, 4, 5, 9, 2, 10, 11, last, 0}) {
      const gs::Frame a = pre->frame(i);
      const gs::Frame b = plain->frame(i);
      EXPECT_EQ(a.index, i);
      EXPECT_EQ(a.depth.units, b.depth.units) << "frame " << i << ", " << workers << " workers";
      EXPECT_EQ(a.pose.translation, b.pose.translation);
      EXPECT_EQ(a.timestamp_s, b.timestamp_s);
    }
    EXPECT_THROW(pre->frame(last + 1), std::out_of_range);
  }
}

TEST(Prefetch, ErrorsReachTheCaller) {
  TempDir dir;
  gs::writeTum(*gs::loadScenario("room"), (dir.path / "tum").string(), 3);
  // Corrupt frame 1's image: the worker fails on it quietly, the caller gets the InputError.
  std::vector<fs::path> pngs;
  for (const auto& e : fs::directory_iterator(dir.path / "tum" / "depth"))
    pngs.push_back(e.path());
  std::sort(pngs.begin(), pngs.end());
  std::ofstream(pngs[1], std::ios::binary | std::ios::trunc) << "not a png";
  const auto pre = gs::prefetch(gs::openTum((dir.path / "tum").string()));
  EXPECT_NO_THROW(pre->frame(0));
  EXPECT_THROW(pre->frame(1), gs::InputError);
  EXPECT_NO_THROW(pre->frame(2));
}
