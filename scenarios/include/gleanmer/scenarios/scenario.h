#pragma once
// A synthetic scenario: scene + camera trajectory + sensor model + the GMMap parameters of the
// dataset it imitates. Frames are rendered on demand, deterministically (docs/scenarios.md).

#include <cstdint>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "gleanmer/gmmap/params.h"
#include "gleanmer/scenarios/depth_renderer.h"
#include "gleanmer/scenarios/frame_cache.h"
#include "gleanmer/scenarios/frame_source.h"
#include "gleanmer/scenarios/scene.h"
#include "gleanmer/scenarios/sensor_model.h"
#include "gleanmer/scenarios/trajectory.h"

namespace gleanmer::scenarios {

// Everything a scenario is made of; filled by the JSON loader or by code (tests, tools).
struct ScenarioDefinition {
  std::string name;
  std::string description;
  std::string source;  // file it came from (for messages); "" when built in code
  std::uint64_t seed = 0;
  Scene scene;
  SensorModel sensor;
  Trajectory trajectory;
  // Trajectory z is height above the ground (Scene::groundHeight) at the camera's (x, y).
  bool follow_ground = false;
  gmmap::GmmapParams params;
  std::string params_preset;  // presetByName name the params came from
  nlohmann::json params_overrides = nlohmann::json::object();
  // The parsed scenario file, compact (no comments or layout): what the frame cache keys on.
  // Empty for a definition built in code.
  std::string canonical_json;
};

// Parses a scenario file (JSON, comments allowed). Throws InputError naming `file` and the key.
ScenarioDefinition parseScenarioDefinition(const std::string& text, const std::string& file);

class Scenario : public FrameSource {
 public:
  // Throws InputError if the camera is inside an obstacle at some frame.
  explicit Scenario(ScenarioDefinition def);
  Scenario(const Scenario&) = delete;
  Scenario& operator=(const Scenario&) = delete;

  static std::unique_ptr<Scenario> fromJson(const std::string& text, const std::string& file);
  static std::unique_ptr<Scenario> fromFile(const std::string& path);

  std::string name() const override { return def_.name; }
  const gmmap::CameraIntrinsics& intrinsics() const override { return def_.sensor.intrinsics; }
  const gmmap::GmmapParams& params() const override { return def_.params; }
  int frameCount() const override { return def_.trajectory.frameCount(); }
  Frame frame(int index) const override;
  const Scene* scene() const override { return &def_.scene; }

  const std::string& description() const { return def_.description; }
  const std::string& source() const { return def_.source; }
  std::uint64_t seed() const { return def_.seed; }
  const SensorModel& sensor() const { return def_.sensor; }
  const Trajectory& trajectory() const { return def_.trajectory; }
  const std::string& paramsPreset() const { return def_.params_preset; }
  const nlohmann::json& paramsOverrides() const { return def_.params_overrides; }
  gmmap::Pose pose(int index) const;  // camera-to-world of frame `index`
  double timestamp(int index) const;  // s
  const DepthRenderer& renderer() const { return renderer_; }
  // What determines the pixels of every frame: the renderer version, the canonical scenario file
  // (scene, trajectory, sensor model, seed) and the sensor fields and seed as used. Nothing for
  // a definition built in code (its frames are not cached).
  std::optional<FrameCacheKey> frameCacheKey() const;

 private:
  void checkIndex(int index) const;

  ScenarioDefinition def_;
  DepthRenderer renderer_;
};

}  // namespace gleanmer::scenarios
