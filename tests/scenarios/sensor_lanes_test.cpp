// The sensor steps (3-9) in SSE2 lanes give the pixels of the one-pixel-at-a-time pass: the
// built-in scenes at trajectory poses, and small scenes with every effect on at the cases the
// lanes treat apart (row ends, both projector sides, disparity levels beyond the table, noise
// below zero, materials).

#include <gtest/gtest.h>

#include <functional>
#include <string>
#include <vector>

#include "gleanmer/scenarios/builtin_scenarios.h"
#include "gleanmer/scenarios/scenario.h"

namespace gs = gleanmer::scenarios;
using Eigen::Vector3f;

namespace {

// Lanes (eight wide where the CPU has AVX, compiled for AVX-512 where it has that) on one and two
// threads, the AVX passes, and four-wide lanes, against one pixel at a time; the number of pixels
// that differ, and the returns of the reference image.
struct Comparison {
  int differ = 0;
  int returns = 0;
};

Comparison compareLanes(const gs::Scenario& sc, int frame) {
  const gs::DepthRenderer& r = sc.renderer();
  const auto ref = r.render(sc.pose(frame), frame, {.threads = 1, .packets = true, .lanes = false});
  Comparison c;
  for (std::uint16_t u : ref.units)
    c.returns += u != 0;
  for (const gs::RenderExecution e :
       {gs::RenderExecution{.threads = 1}, gs::RenderExecution{.threads = 2},
        gs::RenderExecution{.threads = 1, .packets = true, .lanes = true, .wide_lanes = false},
        gs::RenderExecution{.threads = 1, .packets = true, .lanes = true, .avx512 = false}}) {
    const auto got = r.render(sc.pose(frame), frame, e);
    EXPECT_EQ(got.units.size(), ref.units.size());
    for (std::size_t i = 0; i < ref.units.size() && i < got.units.size(); ++i)
      c.differ += got.units[i] != ref.units[i];
  }
  return c;
}

// Every structured-light effect on, `width` x `height` pixels.
gs::SensorModel kinectLike(int width, int height) {
  gs::SensorModel s;
  s.intrinsics.width = width;
  s.intrinsics.height = height;
  s.intrinsics.fx = s.intrinsics.fy = 0.8f * static_cast<float>(width);
  s.intrinsics.cx = 0.5f * static_cast<float>(width) - 0.5f;
  s.intrinsics.cy = 0.5f * static_cast<float>(height) - 0.5f;
  s.depth_scale = 5000.0f;
  s.max_range_m = 10.0f;
  s.noise_sigma_m = 0.002f;
  s.noise_sigma_per_m2 = 0.002f;
  s.disparity_step_per_m2 = 2.85e-3f;
  s.output_step_m = 0.001f;
  s.projector_baseline_m = 0.075f;
  s.weak_far_start_m = 2.0f;
  s.weak_far_end_m = 5.0f;
  s.grazing_start_deg = 60.0f;
  s.grazing_end_deg = 85.0f;
  s.weak_blob_px = 5;
  s.material_returns = true;
  s.dropout_probability = 0.01f;
  s.edge_threshold = 0.04f;
  s.edge_dropout_probability = 0.5f;
  return s;
}

// A camera at the origin looking along world +x at a far wall (half of it a weak material), a
// wall seen at a grazing angle, a sphere and a small box 5 cm in front of the camera (nearer
// than the disparity table reaches). `extra_materials` more materials go to the upper far wall,
// the grazed wall and the sphere (the last ones first).
std::unique_ptr<gs::Scenario> testScene(const gs::SensorModel& sensor, int extra_materials = 0) {
  gs::ScenarioDefinition def;
  def.name = "lanes";
  def.seed = 11;
  gs::SceneBuilder b;
  gs::Material weak;
  weak.name = "weak";
  weak.return_probability = 0.4f;
  const std::uint16_t weak_id = b.addMaterial(weak);
  gs::Primitive far_wall = gs::makeBox(Vector3f(4.5f, -100, -100), Vector3f(5.5f, 100, 0));
  far_wall.material = weak_id;
  b.add(far_wall);
  std::vector<std::uint16_t> extra;
  for (int i = 0; i < extra_materials; ++i) {
    gs::Material m;
    m.name = "extra" + std::to_string(i);
    m.return_probability = 0.3f + 0.07f * static_cast<float>(i);
    extra.push_back(b.addMaterial(m));
  }
  auto next = [&](gs::Primitive p) {
    if (!extra.empty()) {
      p.material = extra.back();
      extra.pop_back();
    }
    return p;
  };
  b.add(next(gs::makeBox(Vector3f(4.5f, -100, 0), Vector3f(5.5f, 100, 100))));
  b.add(next(gs::makeBox(Vector3f(0.5f, 1.0f, -100), Vector3f(8.0f, 1.2f, 100))));  // grazed
  b.add(next(gs::makeSphere(Vector3f(1.5f, -0.3f, 0.1f), 0.3f)));
  b.add(gs::makeBox(Vector3f(0.05f, -0.01f, -0.01f), Vector3f(0.06f, 0.01f, 0.01f)));
  def.scene = std::move(b).build();
  def.sensor = sensor;
  gs::Keyframe k0;
  k0.rotation = gs::lookAtRotation(Vector3f::Zero(), Vector3f(1.0f, 0.05f, -0.02f));
  gs::Keyframe k1 = k0;
  k1.t_s = 0.9;
  def.trajectory = gs::Trajectory({k0, k1}, 10.0);
  def.params = gleanmer::gmmap::presetByName("tum");
  def.params_preset = "tum";
  return std::make_unique<gs::Scenario>(std::move(def));
}

TEST(SensorLanes, BuiltinScenesAtTrajectoryPoses) {
  for (const char* name : {"room", "city", "forest"}) {
    const auto sc = gs::loadScenario(name);
    for (int k : {0, sc->frameCount() / 3, 2 * sc->frameCount() / 3}) {
      const Comparison c = compareLanes(*sc, k);
      EXPECT_EQ(c.differ, 0) << name << " frame " << k;
      EXPECT_GT(c.returns, 10000) << name << " frame " << k;
    }
  }
}

TEST(SensorLanes, EveryEffectAtEveryRowEnd) {
  // Widths with 0, 1, 2 and 7 pixels beyond the last eight (0-3 beyond the last four of the
  // projector scan); both projector sides.
  for (const int width : {64, 65, 66, 71}) {
    for (const float baseline : {0.075f, -0.075f}) {
      gs::SensorModel s = kinectLike(width, 37);
      s.projector_baseline_m = baseline;
      const auto sc = testScene(s);
      for (int frame : {0, 3}) {
        const Comparison c = compareLanes(*sc, frame);
        EXPECT_EQ(c.differ, 0) << "width " << width << ", baseline " << baseline << ", frame "
                               << frame;
        EXPECT_GT(c.returns, width * 37 / 4);
      }
    }
  }
}

TEST(SensorLanes, MaterialsInRegistersAndBeyond) {
  // Eight materials (the eight-lane pass looks their probabilities up in registers, indices 5-7
  // in the upper half) and ten (it reads them one pixel at a time).
  for (const int extra : {6, 8}) {
    const auto sc = testScene(kinectLike(96, 48), extra);
    ASSERT_EQ(sc->scene()->materials().size(), static_cast<std::size_t>(2 + extra));
    for (int frame : {0, 5}) {
      const Comparison c = compareLanes(*sc, frame);
      EXPECT_EQ(c.differ, 0) << extra << " extra materials, frame " << frame;
      EXPECT_GT(c.returns, 96 * 48 / 4);
    }
  }
}

TEST(SensorLanes, NoiseBelowZeroAndBeyondTheTable) {
  // Noise of 30 cm: many depths of the near box and the sphere go below zero or very near it
  // (disparity levels beyond the table), the far ones beyond 16 bits.
  for (const float scale : {5000.0f, 20000.0f}) {
    gs::SensorModel s = kinectLike(80, 60);
    s.noise_sigma_m = 0.3f;
    s.depth_scale = scale;
    const auto sc = testScene(s);
    const Comparison c = compareLanes(*sc, 5);
    EXPECT_EQ(c.differ, 0) << "depth scale " << scale;
    EXPECT_GT(c.returns, 100);
  }
  // Without output rounding, and without disparity steps (no table).
  for (const bool disparity : {true, false}) {
    gs::SensorModel s = kinectLike(80, 60);
    s.output_step_m = 0.0f;
    if (!disparity) s.disparity_step_per_m2 = 0.0f;
    const auto sc = testScene(s);
    const Comparison c = compareLanes(*sc, 2);
    EXPECT_EQ(c.differ, 0) << "disparity " << disparity;
  }
}

}  // namespace
