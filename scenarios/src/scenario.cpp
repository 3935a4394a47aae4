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
