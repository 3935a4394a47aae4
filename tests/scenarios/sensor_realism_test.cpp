// The structured-light sensor model (sensor_model.h steps 3, 4, 7, 8; decision 0023) against
// hand-computed values, and the scenario-file keys that configure it (materials included).

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>

#include "gleanmer/scenarios/input_error.h"
#include "gleanmer/scenarios/scenario.h"

namespace gs = gleanmer::scenarios;
using Eigen::Vector3f;
using nlohmann::json;

namespace {

gs::SensorModel smallSensor() {
  gs::SensorModel s;
  s.intrinsics.width = 160;
  s.intrinsics.height = 120;
  s.intrinsics.fx = s.intrinsics.fy = 131.25f;
  s.intrinsics.cx = 79.5f;
  s.intrinsics.cy = 59.5f;
  s.depth_scale = 5000.0f;
  s.max_range_m = 10.0f;
  return s;
}

// A camera at the origin looking along world +x (camera +x = world -y, camera +y = world -z)
// at the primitives added by `fill`, for frames 0..9.
std::unique_ptr<gs::Scenario> scenarioOf(const gs::SensorModel& sensor,
                                         const std::function<void(gs::SceneBuilder&)>& fill,
                                         std::uint64_t seed = 5) {
  gs::ScenarioDefinition def;
  def.name = "test";
  def.seed = seed;
  gs::SceneBuilder b;
  fill(b);
  def.scene = std::move(b).build();
  def.sensor = sensor;
  gs::Keyframe k0;
  k0.rotation = gs::lookAtRotation(Vector3f::Zero(), Vector3f::UnitX());
  gs::Keyframe k1 = k0;
  k1.t_s = 0.9;
  def.trajectory = gs::Trajectory({k0, k1}, 10.0);
  def.params = gleanmer::gmmap::presetByName("tum");
  def.params_preset = "tum";
  return std::make_unique<gs::Scenario>(std::move(def));
}

// A wall facing the camera at x = distance, with material `material`.
std::function<void(gs::SceneBuilder&)> wall(float distance, std::uint16_t material = 0) {
  return [=](gs::SceneBuilder& b) {
    gs::Primitive p = gs::makeBox(Vector3f(distance, -100, -100), Vector3f(distance + 1, 100, 100));
    p.material = material;
    b.add(p);
  };
}

double validFraction(const gs::Scenario& sc, int frames) {
  std::size_t valid = 0, total = 0;
  for (int i = 0; i < frames; ++i) {
    for (std::uint16_t u : sc.frame(i).depth.units) {
      valid += u != 0;
      ++total;
    }
  }
  return static_cast<double>(valid) / static_cast<double>(total);
}

}  // namespace

TEST(StructuredLight, DisparityQuantisationHandValues) {
  gs::SensorModel s;
  s.disparity_step_per_m2 = 2.85e-3f;
  // z = 1 / (k d) with d = round(1 / (k z)): 1 m -> d = 351, 2 m -> 175, 4 m -> 88.
  EXPECT_NEAR(s.quantiseDisparity(1.0f), 1.0 / (2.85e-3 * 351), 1e-6);  // 0.999650 m
  EXPECT_NEAR(s.quantiseDisparity(2.0f), 1.0 / (2.85e-3 * 175), 2e-6);  // 2.005013 m
  EXPECT_NEAR(s.quantiseDisparity(4.0f), 1.0 / (2.85e-3 * 88), 4e-6);   // 3.987241 m
  // The step between disparity levels grows with z^2: about 2.85 mm at 1 m and 45.6 mm at 4 m.
  const double step1 = 1.0 / (2.85e-3 * 350) - 1.0 / (2.85e-3 * 351);
  const double step4 = 1.0 / (2.85e-3 * 87) - 1.0 / (2.85e-3 * 88);
  EXPECT_NEAR(step1, 2.85e-3, 0.05e-3);
  EXPECT_NEAR(step4, 2.85e-3 * 16, 1.0e-3);
  // Depths in between snap to a level; off leaves z alone.
  EXPECT_FLOAT_EQ(s.quantiseDisparity(0.9999f), s.quantiseDisparity(1.0f));
  gs::SensorModel off;
  EXPECT_EQ(off.quantiseDisparity(1.2345f), 1.2345f);
  // Output step (OpenNI millimetres).
  s.output_step_m = 0.001f;
  EXPECT_NEAR(s.roundToOutputStep(2.0050125f), 2.005, 1e-6);
  EXPECT_NEAR(s.roundToOutputStep(0.99965f), 1.000, 1e-6);
}

TEST(StructuredLight, RenderedWallIsQuantisedToDisparityLevelsAndMillimetres) {
  gs::SensorModel s = smallSensor();
  s.disparity_step_per_m2 = 2.85e-3f;
  s.output_step_m = 0.001f;
  // 2 m -> 2.005013 m -> 2.005 m -> 10025 units (TUM: 5000 per metre); 1 m -> 1.000 m.
  for (std::uint16_t u : scenarioOf(s, wall(2.0f))->frame(0).depth.units)
    ASSERT_EQ(u, 10025);
  for (std::uint16_t u : scenarioOf(s, wall(1.0f))->frame(0).depth.units)
    ASSERT_EQ(u, 5000);
  // 3 m: d = round(116.959) = 117 -> 2.998950 m -> 2.999 m -> 14995 units.
  for (std::uint16_t u : scenarioOf(s, wall(3.0f))->frame(0).depth.units)
    ASSERT_EQ(u, 14995);
}

TEST(StructuredLight, NoiseFreeSensorKeepsTheTrueDepthAndThePixelLosses) {
  gs::SensorModel s = smallSensor();
  s.noise_sigma_m = 0.002f;
  s.noise_sigma_per_m2 = 0.002f;
  s.disparity_step_per_m2 = 2.85e-3f;
  s.output_step_m = 0.001f;
  s.dropout_probability = 0.2f;
  s.edge_threshold = 0.04f;
  s.edge_dropout_probability = 0.5f;
  s.weak_far_start_m = 2.0f;
  s.weak_far_end_m = 5.0f;
  s.projector_baseline_m = 0.075f;
  const gs::SensorModel n = s.noiseFree();
  EXPECT_EQ(n.noiseSigma(4.0f), 0.0f);
  EXPECT_EQ(n.quantiseDisparity(3.0f), 3.0f);
  EXPECT_EQ(n.roundToOutputStep(2.0005f), 2.0005f);
  EXPECT_EQ(n.dropout_probability, 0.0f);
  EXPECT_EQ(n.edge_dropout_probability, 0.0f);
  EXPECT_EQ(n.projector_baseline_m, s.projector_baseline_m);  // losses that move no pixel stay
  EXPECT_EQ(n.farFactor(3.5f), s.farFactor(3.5f));
  // A wall at 3 m: every valid pixel is exactly 15000 units (the full sensor gives 14995 and
  // noise), and the weak-return patches (range factor 2/3) are still lost.
  const auto sc = scenarioOf(n, wall(3.0f));
  std::size_t valid = 0;
  for (std::uint16_t u : sc->frame(2).depth.units) {
    if (u == 0) continue;
    ASSERT_EQ(u, 15000);
    ++valid;
  }
  EXPECT_GT(valid, 0u);
  EXPECT_LT(valid, sc->frame(2).depth.units.size());
}

TEST(StructuredLight, RenderedPatchesFollowTheWeakReturnNoiseField) {
  // The renderer evaluates the noise field from a per-frame lattice table; it must agree with
  // weakReturnNoise pixel for pixel. A frontal wall at 5 m with far 4..6 m has s = 0.5 everywhere.
  gs::SensorModel s = smallSensor();
  s.weak_far_start_m = 4.0f;
  s.weak_far_end_m = 6.0f;
  s.weak_blob_px = 7;  // cells that do not divide the image
  const auto sc = scenarioOf(s, wall(5.0f));
  const float sig = s.farFactor(5.0f);
  for (int f : {0, 3}) {
    const gs::Frame fr = sc->frame(f);
    const int w = s.intrinsics.width;
    std::size_t lost = 0;
    for (int v = 0; v < s.intrinsics.height; ++v) {
      for (int u = 0; u < w; ++u) {
        const bool valid = fr.depth.units[static_cast<std::size_t>(v) * w + u] != 0;
        ASSERT_EQ(valid, sc->renderer().weakReturnNoise(u, v, f) < sig) << u << "," << v;
        lost += !valid;
      }
    }
    EXPECT_GT(lost, 0u);
  }
  EXPECT_EQ(sc->renderer().weakLattice(2, 3, 1), sc->renderer().weakReturnNoise(14, 21, 1));
}

TEST(StructuredLight, ProjectorShadowBesideForegroundHandComputed) {
  // Background wall at 3 m; a panel at 1 m covering the right half of the image (camera x >= 0,
  // world y <= 0). fx b = 131.25 * 0.075 = 9.84375 px. A background pixel u is lit only if
  // u - fx b / 3 is left of the panel's leftmost projector column 80 - fx b / 1 = 70.16:
  // u < 73.44, so u = 74..79 are in the shadow (6 px = fx b (1/1 - 1/3) rounded down).
  gs::SensorModel s = smallSensor();
  s.projector_baseline_m = 0.075f;
  auto scene = [](bool panel_right) {
    return [=](gs::SceneBuilder& b) {
      b.add(gs::makeBox(Vector3f(3, -100, -100), Vector3f(4, 100, 100)));
      if (panel_right) {
        b.add(gs::makeBox(Vector3f(1, -100, -100), Vector3f(1.1f, 0, 100)));
      } else {
        b.add(gs::makeBox(Vector3f(1, 0, -100), Vector3f(1.1f, 100, 100)));
      }
    };
  };
  const gs::Frame f = scenarioOf(s, scene(true))->frame(0);
  const int w = s.intrinsics.width;
  for (int v = 0; v < s.intrinsics.height; ++v) {
    for (int u = 0; u < w; ++u) {
      const std::uint16_t d = f.depth.units[static_cast<std::size_t>(v) * w + u];
      const bool shadow = u >= 74 && u <= 79;
      ASSERT_EQ(d == 0, shadow) << u << "," << v;
      if (!shadow) {
        ASSERT_EQ(d, u >= 80 ? 5000 : 15000) << u << "," << v;
      }
    }
  }
  // Projector on the other side (b < 0): the shadow falls right of a panel on the left half:
  // background u is lit only if u + fx b / 3 > 79 + fx b = 88.84, so u = 80..85 are dark.
  s.projector_baseline_m = -0.075f;
  const gs::Frame g = scenarioOf(s, scene(false))->frame(0);
  for (int v = 0; v < s.intrinsics.height; ++v) {
    for (int u = 0; u < w; ++u) {
      const bool shadow = u >= 80 && u <= 85;
      ASSERT_EQ(g.depth.units[static_cast<std::size_t>(v) * w + u] == 0, shadow) << u << "," << v;
    }
  }
}

TEST(StructuredLight, MaterialReturnProbability) {
  gs::SensorModel s = smallSensor();
  s.material_returns = true;
  s.weak_blob_px = 4;
  for (const float p : {0.0f, 0.5f, 1.0f}) {
    gs::Material m;
    m.name = "m";
    m.return_probability = p;
    const auto sc = scenarioOf(s, [&](gs::SceneBuilder& b) {
      const std::uint16_t id = b.addMaterial(m);
      wall(2.0f, id)(b);
    });
    const double valid = validFraction(*sc, 10);
    if (p == 0.0f) {
      EXPECT_EQ(valid, 0.0);
    }
    if (p == 1.0f) {
      EXPECT_EQ(valid, 1.0);
    }
    // The noise field is symmetric about 0.5: half the pixels of a p = 0.5 surface return.
    if (p == 0.5f) {
      EXPECT_NEAR(valid, 0.5, 0.05);
    }
  }
  // A sensor without material returns ignores the material.
  gs::SensorModel passive = smallSensor();
  const auto sc = scenarioOf(passive, [&](gs::SceneBuilder& b) {
    gs::Material m;
    m.return_probability = 0.0f;
    wall(2.0f, b.addMaterial(m))(b);
  });
  EXPECT_EQ(validFraction(*sc, 2), 1.0);
}

TEST(StructuredLight, WeakReturnsFadeWithRange) {
  gs::SensorModel s = smallSensor();
  s.weak_far_start_m = 4.0f;
  s.weak_far_end_m = 6.0f;
  EXPECT_EQ(s.farFactor(3.9f), 1.0f);
  EXPECT_NEAR(s.farFactor(5.0f), 0.5f, 1e-6f);
  EXPECT_NEAR(s.farFactor(5.5f), 0.25f, 1e-6f);
  EXPECT_EQ(s.farFactor(6.0f), 0.0f);
  EXPECT_EQ(validFraction(*scenarioOf(s, wall(3.9f)), 3), 1.0);
  EXPECT_NEAR(validFraction(*scenarioOf(s, wall(5.0f)), 10), 0.5, 0.05);
  EXPECT_EQ(validFraction(*scenarioOf(s, wall(6.5f)), 3), 0.0);
}

TEST(StructuredLight, GrazingIncidenceHasNoReturn) {
  // A wall turned 65 degrees about the vertical: the incidence angle varies across the image.
  gs::SensorModel s = smallSensor();
  s.grazing_start_deg = 60.0f;
  s.grazing_end_deg = 75.0f;
  const float yaw = 65.0f * 3.14159265f / 180.0f;
  const Eigen::Matrix3f rot = Eigen::AngleAxisf(yaw, Vector3f::UnitZ()).toRotationMatrix();
  const auto sc = scenarioOf(s, [&](gs::SceneBuilder& b) {
    b.add(gs::makeOrientedBox(Vector3f(4, 0, 0), Vector3f(0.1f, 50, 50), rot));
  });
  const gs::Frame f = sc->frame(0);
  const Vector3f normal = rot.col(0);
  const int w = s.intrinsics.width;
  int lit = 0, dark = 0;
  for (int v = 1; v + 1 < s.intrinsics.height; ++v) {
    for (int u = 1; u + 1 < w; ++u) {
      const auto r = sc->renderer().pixelRay(f.pose, u, v);
      const float c = std::fabs(normal.dot(r.dir));
      const std::uint16_t d = f.depth.units[static_cast<std::size_t>(v) * w + u];
      if (c > std::cos(60.0f * 3.14159265f / 180.0f) + 0.01f) {
        ASSERT_NE(d, 0) << u << "," << v << " cos " << c;
        ++lit;
      } else if (c < std::cos(75.0f * 3.14159265f / 180.0f) - 0.01f) {
        ASSERT_EQ(d, 0) << u << "," << v << " cos " << c;
        ++dark;
      }
    }
  }
  EXPECT_GT(lit, 1000);
  EXPECT_GT(dark, 1000);
}

TEST(StructuredLight, FramesStayDeterministicWithEveryEffect) {
  gs::SensorModel s = smallSensor();
  s.noise_sigma_m = 0.002f;
  s.noise_sigma_per_m2 = 0.002f;
  s.disparity_step_per_m2 = 2.85e-3f;
  s.output_step_m = 0.001f;
  s.projector_baseline_m = 0.075f;
  s.weak_far_start_m = 2.0f;
  s.weak_far_end_m = 5.0f;
  s.grazing_start_deg = 60.0f;
  s.grazing_end_deg = 85.0f;
  s.dropout_probability = 0.01f;
  s.edge_threshold = 0.04f;
  s.edge_dropout_probability = 0.5f;
  auto fill = [](gs::SceneBuilder& b) {
    b.add(gs::makeBox(Vector3f(3, -100, -100), Vector3f(4, 100, 100)));
    b.add(gs::makeSphere(Vector3f(1.5f, 0.2f, 0), 0.3f));
  };
  const auto a = scenarioOf(s, fill);
  const auto b = scenarioOf(s, fill);
  const gs::Frame a7 = a->frame(7);
  const gs::Frame a3 = a->frame(3);
  EXPECT_EQ(a3.depth.units, b->frame(3).depth.units);
  EXPECT_EQ(a7.depth.units, b->frame(7).depth.units);
  EXPECT_EQ(a7.depth.units, a->frame(7).depth.units);
  EXPECT_NE(a3.depth.units, a7.depth.units);  // same pose, other frame: other noise and patches
  EXPECT_NE(scenarioOf(s, fill, 6)->frame(3).depth.units, a3.depth.units);  // other seed
}

// --- The scenario-file keys ---

namespace {

json baseFile() {
  return json::parse(R"({
    "name": "t", "seed": 3,
    "sensor": {"width": 64, "height": 48, "fx": 50, "fy": 50, "cx": 31.5, "cy": 23.5,
               "depth_scale": 5000, "max_range_m": 10,
               "disparity": {"step_per_m2": 2.85e-3, "output_step_m": 0.001},
               "projector": {"baseline_m": 0.075},
               "returns": {"materials": true, "far_start_m": 3.5, "far_end_m": 8,
                           "grazing_start_deg": 70, "grazing_end_deg": 85, "blob_px": 6}},
    "gmmap": {"preset": "tum"},
    "trajectory": {"fps": 10, "keyframes": [
      {"t": 0, "position": [0, 0, 1], "look_at": [5, 0, 1]},
      {"t": 1, "position": [1, 0, 1], "yaw_deg": 10, "pitch_deg": -5}]},
    "scene": {
      "materials": {"comment": "IR returns", "screen": {"return_probability": 0.2},
                    "chrome": {"return_probability": 0.5, "comment": "specular"}},
      "templates": {"post": [
        {"type": "cylinder", "base": [0, 0, 0], "top": [0, 0, 2], "radius": 0.1},
        {"type": "box", "min": [-0.2, -0.2, 2], "max": [0.2, 0.2, 2.1], "material": "screen"}]},
      "objects": [
        {"type": "plane", "height": 0},
        {"type": "box", "min": [5, -3, 0], "max": [6, 3, 3]},
        {"type": "instance", "template": "post", "position": [3, 2, 0], "material": "chrome"}
      ]}
  })");
}

std::string errorOf(const json& j) {
  try {
    gs::Scenario::fromJson(j.dump(), "t.json");
  } catch (const gs::InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(StructuredLightJson, KeysAndMaterialsLoad) {
  const auto sc = gs::Scenario::fromJson(baseFile().dump(), "t.json");
  const gs::SensorModel& s = sc->sensor();
  EXPECT_FLOAT_EQ(s.disparity_step_per_m2, 2.85e-3f);
  EXPECT_FLOAT_EQ(s.output_step_m, 0.001f);
  EXPECT_FLOAT_EQ(s.projector_baseline_m, 0.075f);
  EXPECT_TRUE(s.material_returns);
  EXPECT_FLOAT_EQ(s.weak_far_start_m, 3.5f);
  EXPECT_FLOAT_EQ(s.weak_far_end_m, 8.0f);
  EXPECT_FLOAT_EQ(s.grazing_start_deg, 70.0f);
  EXPECT_FLOAT_EQ(s.grazing_end_deg, 85.0f);
  EXPECT_EQ(s.weak_blob_px, 6);
  const gs::Scene& scene = *sc->scene();
  ASSERT_EQ(scene.materials().size(), 3u);  // default + 2
  // The instance's material applies to the cylinder; the box keeps its own.
  std::map<std::string, int> seen;
  for (std::uint32_t i = 0; i < scene.primitiveCount(); ++i)
    ++seen[scene.materials()[scene.primitiveMaterial(i)].name];
  EXPECT_EQ(seen["chrome"], 1);
  EXPECT_EQ(seen["screen"], 1);
  EXPECT_EQ(seen["default"], 1);                                   // the wall
  EXPECT_FLOAT_EQ(scene.materials()[1].return_probability, 0.5f);  // map order: chrome, screen
}

TEST(StructuredLightJson, BadKeysNameTheFileAndKey) {
  auto expect = [](const json& j, const std::string& needle) {
    const std::string msg = errorOf(j);
    EXPECT_NE(msg.find("t.json: "), std::string::npos) << msg;
    EXPECT_NE(msg.find(needle), std::string::npos) << msg;
    EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
  };
  json j = baseFile();
  j["scene"]["objects"][2]["material"] = "glass";
  expect(j, "scene.objects[2].material: unknown material 'glass' (defined: chrome, screen)");
  j = baseFile();
  j["scene"]["materials"]["unused"] = {{"return_probability", 1.0}};
  expect(j, "scene.materials.unused: defined but never used");
  j = baseFile();
  j["scene"]["materials"]["screen"]["return_probability"] = 1.5;
  expect(j, "scene.materials.screen.return_probability");
  j = baseFile();
  j["scene"]["materials"]["screen"]["reflectance"] = 0.5;
  expect(j, "scene.materials.screen.reflectance: unknown key");
  j = baseFile();
  j["sensor"]["returns"]["far_end_m"] = 3.0;
  expect(j, "sensor.returns.far_end_m: must exceed far_start_m");
  j = baseFile();
  j["sensor"]["returns"]["grazing_end_deg"] = 95;
  expect(j, "sensor.returns.grazing_end_deg");
  j = baseFile();
  j["sensor"]["disparity"]["step"] = 0.1;
  expect(j, "sensor.disparity.step: unknown key");
  j = baseFile();
  j["sensor"]["projector"]["baseline_m"] = "far";
  expect(j, "sensor.projector.baseline_m");
}
