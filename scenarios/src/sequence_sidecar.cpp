#include "sequence_sidecar.h"

#include <filesystem>
#include <sstream>

#include "gleanmer/scenarios/gmmap_params_json.h"
#include "gleanmer/scenarios/input_error.h"
#include "json_reader.h"
#include "text_io.h"

namespace gleanmer::scenarios::detail {

void writeSidecar(const std::string& dir, const std::string& layout, const SequenceSidecar& s) {
  nlohmann::json j;
  j["format"] = "gleanmer-sequence";
  j["version"] = 1;
  j["layout"] = layout;
  j["name"] = s.name;
  const auto& k = s.intrinsics;
  j["intrinsics"] = {{"width", k.width},      {"height", k.height},    {"fx", jsonFloat(k.fx)},
                     {"fy", jsonFloat(k.fy)}, {"cx", jsonFloat(k.cx)}, {"cy", jsonFloat(k.cy)}};
  j["depth_scale"] = jsonFloat(s.depth_scale);
  j["gmmap"] = gmmapParamsToJson(s.params);
  if (!s.timestamps_s.empty()) j["timestamps_s"] = s.timestamps_s;
  if (!s.scenario.empty()) {
    const auto v = [](const Eigen::Vector3f& x) {
      return nlohmann::json::array({jsonFloat(x.x()), jsonFloat(x.y()), jsonFloat(x.z())});
    };
    j["scenario"] = s.scenario;
    j["scene"] = {{"primitives", s.scene.primitives},
                  {"ground_planes", s.scene.ground_planes},
                  {"bounds_min", v(s.scene.bounds_min)},
                  {"bounds_max", v(s.scene.bounds_max)}};
  }
  writeTextFile((std::filesystem::path(dir) / kSidecarName).string(), j.dump(2) + "\n");
}

std::optional<SequenceSidecar> readSidecar(const std::string& dir, const std::string& layout,
                                           const gmmap::GmmapParams& default_params) {
  const std::string path = (std::filesystem::path(dir) / kSidecarName).string();
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) return std::nullopt;
  const nlohmann::json j = parseJsonText(readJsonFileText(path, "sequence description"), path);
  const JsonObject o(j, path, "");
  SequenceSidecar s;
  if (o.string("format") != "gleanmer-sequence") o.fail("format", "expected 'gleanmer-sequence'");
  o.integer("version", 1, 1);
  const std::string lay = o.string("layout");
  if (lay != layout) o.fail("layout", "is '" + lay + "', but the folder is read as " + layout);
  s.name = o.string("name", "");
  const JsonObject k = o.object("intrinsics");
  s.intrinsics.width = k.integer("width", 1, 16384);
  s.intrinsics.height = k.integer("height", 1, 16384);
  s.intrinsics.fx = static_cast<float>(k.number("fx", 1e-3, 1e6));
  s.intrinsics.fy = static_cast<float>(k.number("fy", 1e-3, 1e6));
  s.intrinsics.cx = static_cast<float>(k.number("cx", -1e5, 1e5));
  s.intrinsics.cy = static_cast<float>(k.number("cy", -1e5, 1e5));
  k.finish();
  s.depth_scale = static_cast<float>(o.number("depth_scale", 1e-3, 65535.0));
  s.params = default_params;
  applyGmmapParamsJson(s.params, o.raw("gmmap"), path, "gmmap");
  if (o.has("timestamps_s")) {
    const auto ts = o.numbers("timestamps_s", 0, 100000000);
    for (std::size_t i = 1; i < ts.size(); ++i) {
      if (!(ts[i] > ts[i - 1])) {
        std::ostringstream m;
        m << std::fixed << '[' << i << "] = " << ts[i] << " is not after [" << i - 1
          << "] = " << ts[i - 1] << " (timestamps must increase strictly)";
        o.fail("timestamps_s", m.str());
      }
    }
    s.timestamps_s = ts;
  }
  if (o.has("scenario")) {
    s.scenario = o.string("scenario");
    if (s.scenario.empty()) o.fail("scenario", "is empty");
    const JsonObject sc = o.object("scene");
    s.scene.primitives = static_cast<std::size_t>(sc.integer("primitives", 0, 100000000));
    s.scene.ground_planes = static_cast<std::size_t>(sc.integer("ground_planes", 0, 100000000));
    s.scene.bounds_min = sc.vec3("bounds_min");
    s.scene.bounds_max = sc.vec3("bounds_max");
    sc.finish();
  }
  o.finish();
  return s;
}

}  // namespace gleanmer::scenarios::detail
