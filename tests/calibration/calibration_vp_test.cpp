// Smoke test with gleanmer-vp itself: one real parameter (given a plausible range here, as a
// structural key declares one), 2 frames, a three-point budget; the fit writes its result and
// every point's run is a real report.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "gleanmer/calibration/calibration.h"

namespace gleanmer::calibration {
namespace {

namespace fs = std::filesystem;

TEST(CalibrateVp, FitsOneParameterOfTheRealModel) {
  const fs::path dir =
      fs::temp_directory_path() / ("gleanmer_calibration_vp_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  config::ParamRegistry reg;
  config::ParamSpec p =
      config::intParam("accel.regression.gating_test_cycles", 1, "cycles", 0, 1000000,
                       "per (Gaussian, coordinate) pair: the gating test");
  p.plausible_min = 1;
  p.plausible_max = 8;
  p.plausible_reason = "a time-interleaved pair unit";
  reg.add(p);
  std::ofstream(dir / "spec.json") << R"({"format": "gleanmer-calibration-spec/1",
    "parameters": ["accel.regression.gating_test_cycles"], "targets": ["room.cps"], "frames": 2,
    "max_points": 3})";
  CalibrateCommandOptions o;
  o.spec = (dir / "spec.json").string();
  o.out = dir / "fit";
  o.runner.command = {GLEANMER_VP, "run", "--scenario", "{scenario}", "--out", "{out}"};
  o.runner.jobs = 2;
  std::ostringstream out, err;
  ASSERT_EQ(runCalibrateCommand(o, reg, out, err), 0) << err.str() << out.str();
  std::ifstream in(o.out / "calibration.json");
  std::stringstream ss;
  ss << in.rdbuf();
  const auto j = nlohmann::json::parse(ss.str());
  EXPECT_EQ(j["points"].get<int>(), 3);
  EXPECT_EQ(j["runs_executed"].get<int>(), 3);
  // An integer inside the plausible range, and the model value is the real report's cps.
  EXPECT_TRUE(j["parameters"][0]["value"].is_number_integer());
  EXPECT_GE(j["parameters"][0]["value"].get<int>(), 1);
  EXPECT_LE(j["parameters"][0]["value"].get<int>(), 8);
  EXPECT_EQ(j["runs_failed"].get<int>(), 0);
  EXPECT_GT(j["targets"][0]["model"].get<double>(), 0);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace gleanmer::calibration
