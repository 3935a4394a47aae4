#include "gleanmer/scenarios/scenario.h"

#include <fstream>
#include <sstream>
#include <stdexcept>

#include "gleanmer/scenarios/input_error.h"
#include "json_reader.h"
#include "text_io.h"

namespace gleanmer::scenarios {

Scenario::Scenario(ScenarioDefinition def)
    : def_(std::move(def)), renderer_(def_.scene, def_.sensor, def_.seed) {
  const std::string where = def_.source.empty() ? "scenario '" + def_.name + "'" : def_.source;
  for (int i = 0; i < frameCount(); ++i) {
    const Eigen::Vector3f c = pose(i).translation;
    if (def_.scene.occupied(c)) {
      std::ostringstream s;
      s << where << ": trajectory: the camera is inside an obstacle at frame " << i
        << " (t = " << def_.trajectory.frameTime(i) << " s, position " << c.x() << " " << c.y()
        << " " << c.z() << ")";
      throw InputError(s.str());
    }
  }
}

std::unique_ptr<Scenario> Scenario::fromJson(const std::string& text, const std::string& file) {
  return std::make_unique<Scenario>(parseScenarioDefinition(text, file));
}

std::unique_ptr<Scenario> Scenario::fromFile(const std::string& path) {
  return fromJson(detail::readJsonFileText(path, "scenario file"), path);
}

void Scenario::checkIndex(int index) const {
  if (index < 0 || index >= frameCount()) {
    throw std::out_of_range("scenario '" + def_.name + "': frame " + std::to_string(index) +
                            " out of range [0, " + std::to_string(frameCount()) + ")");
  }
}

gmmap::Pose Scenario::pose(int index) const {
  checkIndex(index);
  gmmap::Pose p = def_.trajectory.framePose(index);
  if (def_.follow_ground) {
    const auto g = def_.scene.groundHeight(p.translation.x(), p.translation.y());
    if (g) p.translation.z() += *g;
  }
  return p;
}

double Scenario::timestamp(int index) const {
  checkIndex(index);
  return def_.trajectory.timestamp(index);
}

Frame Scenario::frame(int index) const {
  Frame f;
  f.index = index;
  f.pose = pose(index);
  f.timestamp_s = timestamp(index);
  f.depth = renderer_.render(f.pose, index);
  return f;
}

}  // namespace gleanmer::scenarios

namespace gleanmer::scenarios {

std::optional<FrameCacheKey> Scenario::frameCacheKey() const {
  if (def_.canonical_json.empty()) return std::nullopt;
  const SensorModel& s = def_.sensor;
  const gmmap::CameraIntrinsics& k = s.intrinsics;
  FrameCacheKeyBuilder b;
  b.text("gleanmer-frame").u64(DepthRenderer::kVersion).text(def_.canonical_json).u64(def_.seed);
  b.u64(static_cast<std::uint64_t>(k.width)).u64(static_cast<std::uint64_t>(k.height));
  for (float v : {k.fx, k.fy, k.cx, k.cy, s.depth_scale, s.min_range_m, s.max_range_m,
                  s.noise_sigma_m, s.noise_sigma_per_m2, s.dropout_probability, s.edge_threshold,
                  s.edge_dropout_probability, s.disparity_step_per_m2, s.output_step_m,
                  s.projector_baseline_m, s.weak_far_start_m, s.weak_far_end_m,
                  s.grazing_start_deg, s.grazing_end_deg}) {
    b.f32(v);
  }
  b.u64(static_cast<std::uint64_t>(s.weak_blob_px)).u64(s.material_returns ? 1 : 0);
  b.u64(def_.follow_ground ? 1 : 0);
  return b.key();
}

}  // namespace gleanmer::scenarios
