// The scenario file format (docs/scenarios.md): strict parsing into a ScenarioDefinition.

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "gleanmer/scenarios/gmmap_params_json.h"
#include "gleanmer/scenarios/input_error.h"
#include "gleanmer/scenarios/scenario.h"
#include "json_reader.h"
#include "scenario_fields.h"
#include "value_noise.h"

namespace gleanmer::scenarios {
namespace {

using namespace detail;
using nlohmann::json;

constexpr int kMaxTemplateDepth = 8;
constexpr std::size_t kMaxPrimitives = 2000000;
constexpr long long kMaxCount = 100000;  // items per row / scatter
constexpr long long kMaxFrames = 1000000;

class ScenarioParser {
 public:
  ScenarioParser(const std::string& text, const std::string& file)
      : file_(file), root_json_(detail::parseJsonText(text, file)) {}

  ScenarioDefinition run() {
    const JsonObject root(root_json_, file_, "");
    ScenarioDefinition def;
    def.source = file_;
    def.canonical_json = root_json_.dump();
    root.integer("version", 1, 1, 1);
    def.name = root.string("name", std::filesystem::path(file_).stem().string());
    if (def.name.empty()) root.fail("name", "must not be empty");
    def.description = root.string("description", "");
    def.seed = root.unsignedInteger("seed", 0);
    root.string("comment", "");

    def.sensor = parseSensor(root.object("sensor"));

    const JsonObject g = root.object("gmmap");
    def.params_preset = g.string("preset");
    if (g.has("overrides")) {
      g.object("overrides");  // type check
      def.params_overrides = g.raw("overrides");
    }
    g.string("comment", "");
    g.finish();
    def.params = gmmapParamsFromPreset(def.params_preset, def.params_overrides, file_, "gmmap");

    // The trajectory's keyframe positions are needed by the scene (scatter can keep clear of
    // the path) and the ground by the trajectory (follow_ground), so: keyframes, ground, scene
    // objects, then orientations.
    const JsonObject traj = root.object("trajectory");
    parseKeyframes(traj);

    const JsonObject scene = root.object("scene");
    tile_cells_ = scene.integer("terrain_tile_cells", 1, 64, 4);
    scene.string("comment", "");
    if (scene.has("materials")) parseMaterials(scene);
    if (scene.has("templates")) parseTemplates(scene, scene.raw("templates"));
    const json& objects = scene.array("objects");
    parseGround(objects, scene.keyPath("objects"));
    for (std::size_t i = 0; i < objects.size(); ++i) {
      const JsonObject o(objects[i], file_,
                         scene.keyPath("objects") + "[" + std::to_string(i) + "]");
      if (isCommentOnly(o)) continue;
      const std::string type = o.string("type");
      if (type == "plane" || type == "terrain") continue;  // done by parseGround
      parseObject(o, Placement{}, 0, /*top_level=*/true);
    }
    scene.finish();
    for (auto& [name, t] : templates_) {
      if (!t.used) {
        throw InputError(file_ + ": scene.templates." + name + ": defined but never used");
      }
    }
    for (const auto& [name, m] : materials_) {
      if (!m.used) {
        throw InputError(file_ + ": scene.materials." + name + ": defined but never used");
      }
    }

    def.follow_ground = follow_ground_;
    def.trajectory = buildTrajectory(traj, def.seed);
    traj.finish();
    root.finish();

    if (builder_.size() == 0 && planes_.empty() && fields_.empty()) {
      throw InputError(file_ + ": scene.objects: the scene is empty");
    }
    for (float h : planes_)
      builder_.addGroundPlane(h);
    for (auto& f : fields_)
      builder_.addTerrain(std::move(f), tile_cells_);
    def.scene = std::move(builder_).build();
    return def;
  }

 private:
  struct PendingKeyframe {
    double t = 0.0;
    Eigen::Vector3f position;
    std::optional<Eigen::Vector3f> look_at;
    std::optional<Eigen::Quaternionf> quaternion;
    float yaw = 0.0f, pitch = 0.0f, roll = 0.0f;
  };
  struct Template {
    const json* items = nullptr;
    std::string path;
    bool used = false;
    bool expanding = false;
  };

  SensorModel parseSensor(const JsonObject& s) const {
    SensorModel m;
    auto& k = m.intrinsics;
    k.width = s.integer("width", 1, 8192);
    k.height = s.integer("height", 1, 8192);
    k.fx = static_cast<float>(s.number("fx", 1e-3, 1e6));
    k.fy = static_cast<float>(s.number("fy", 1e-3, 1e6));
    k.cx = static_cast<float>(s.number("cx", -k.width, 2.0 * k.width));
    k.cy = static_cast<float>(s.number("cy", -k.height, 2.0 * k.height));
    m.depth_scale = static_cast<float>(s.number("depth_scale", 1e-3, 65535.0));
    m.max_range_m = static_cast<float>(s.number("max_range_m", 1e-3, 1e5));
    m.min_range_m = static_cast<float>(s.number("min_range_m", 0.0, 1e5, 0.0));
    if (m.min_range_m >= m.max_range_m) {
      s.fail("min_range_m", "must be below max_range_m");
    }
    if (static_cast<double>(m.max_range_m) * static_cast<double>(m.depth_scale) > 65535.0) {
      s.fail("max_range_m", "max_range_m * depth_scale must fit 16 bits (<= 65535), got " +
                                std::to_string(static_cast<double>(m.max_range_m) *
                                               static_cast<double>(m.depth_scale)));
    }
    if (const auto n = s.optionalObject("noise")) {
      m.noise_sigma_m = static_cast<float>(n->number("sigma_m", 0.0, 10.0, 0.0));
      m.noise_sigma_per_m2 = static_cast<float>(n->number("sigma_per_m2", 0.0, 10.0, 0.0));
      n->string("comment", "");
      n->finish();
    }
    if (const auto q = s.optionalObject("disparity")) {
      m.disparity_step_per_m2 = static_cast<float>(q->number("step_per_m2", 0.0, 1.0, 0.0));
      m.output_step_m = static_cast<float>(q->number("output_step_m", 0.0, 1.0, 0.0));
      q->string("comment", "");
      q->finish();
    }
    if (const auto pr = s.optionalObject("projector")) {
      m.projector_baseline_m = static_cast<float>(pr->number("baseline_m", -10.0, 10.0, 0.0));
      pr->string("comment", "");
      pr->finish();
    }
    if (const auto r = s.optionalObject("returns")) {
      m.material_returns = r->boolean("materials", false);
      m.weak_far_start_m = static_cast<float>(r->number("far_start_m", 0.0, 1e5, 0.0));
      m.weak_far_end_m = static_cast<float>(r->number("far_end_m", 0.0, 1e5, 0.0));
      if (r->has("far_end_m") && !(m.weak_far_end_m > m.weak_far_start_m)) {
        r->fail("far_end_m", "must exceed far_start_m");
      }
      m.grazing_start_deg = static_cast<float>(r->number("grazing_start_deg", 0.0, 90.0, 0.0));
      m.grazing_end_deg = static_cast<float>(r->number("grazing_end_deg", 0.0, 90.0, 0.0));
      if (r->has("grazing_end_deg") && !(m.grazing_end_deg > m.grazing_start_deg)) {
        r->fail("grazing_end_deg", "must exceed grazing_start_deg");
      }
      m.weak_blob_px = r->integer("blob_px", 1, 1024, 8);
      r->string("comment", "");
      r->finish();
    }
    if (const auto d = s.optionalObject("dropout")) {
      m.dropout_probability = static_cast<float>(d->number("probability", 0.0, 1.0, 0.0));
      m.edge_threshold = static_cast<float>(d->number("edge_threshold", 0.0, 100.0, 0.0));
      m.edge_dropout_probability = static_cast<float>(d->number("edge_probability", 0.0, 1.0, 0.0));
      d->string("comment", "");
      d->finish();
    }
    s.string("comment", "");
    s.finish();
    return m;
  }

  void parseKeyframes(const JsonObject& traj) {
    fps_ = traj.number("fps", 1e-3, 1e4);
    start_time_ = traj.number("start_time_s", 0.0, 1e10, 0.0);
    follow_ground_ = traj.boolean("follow_ground", false);
    traj.string("comment", "");
    const json& keys = traj.array("keyframes");
    if (keys.empty()) traj.fail("keyframes", "needs at least one keyframe");
    for (std::size_t i = 0; i < keys.size(); ++i) {
      const JsonObject k(keys[i], file_, traj.keyPath("keyframes") + "[" + std::to_string(i) + "]");
      PendingKeyframe p;
      p.t = k.number("t", 0.0, 1e7);
      if (!keyframes_.empty() && !(p.t > keyframes_.back().t)) {
        k.fail("t", "keyframe times must increase strictly (previous " +
                        std::to_string(keyframes_.back().t) + ")");
      }
      p.position = point(k, "position");
      const int ways = (k.has("look_at") ? 1 : 0) + (k.has("quaternion") ? 1 : 0) +
                       ((k.has("yaw_deg") || k.has("pitch_deg")) ? 1 : 0);
      if (ways != 1) {
        k.failHere("give exactly one orientation: look_at, quaternion, or yaw_deg/pitch_deg");
      }
      if (k.has("look_at")) {
        p.look_at = point(k, "look_at");
        if ((*p.look_at - p.position).norm() < 1e-6f) k.fail("look_at", "equals the position");
      } else if (k.has("quaternion")) {
        p.quaternion = unitQuaternion(k, "quaternion");
      } else {
        p.yaw = deg(k.number("yaw_deg", -3600, 3600, 0.0));
        p.pitch = deg(k.number("pitch_deg", -90, 90, 0.0));
      }
      p.roll = deg(k.number("roll_deg", -3600, 3600, 0.0));
      if (p.quaternion && k.has("roll_deg")) k.fail("roll_deg", "not allowed with a quaternion");
      k.string("comment", "");
      k.finish();
      keyframes_.push_back(p);
    }
    const double span = keyframes_.back().t - keyframes_.front().t;
    if (span * fps_ + 1.0 > static_cast<double>(kMaxFrames)) {
      traj.fail("fps", "more than 1e6 frames");
    }
  }

  Trajectory buildTrajectory(const JsonObject& traj, std::uint64_t seed) const {
    CameraShake shake;
    if (const auto s = traj.optionalObject("shake")) {
      shake.position_m = static_cast<float>(s->number("position_m", 0.0, 10.0, 0.0));
      shake.rotation_deg = static_cast<float>(s->number("rotation_deg", 0.0, 45.0, 0.0));
      shake.frequency_hz = static_cast<float>(s->number("frequency_hz", 1e-3, 100.0, 1.0));
      s->string("comment", "");
      s->finish();
    }
    std::vector<Keyframe> keys;
    for (const PendingKeyframe& p : keyframes_) {
      Keyframe k;
      k.t_s = p.t;
      k.position = p.position;
      if (p.quaternion) {
        k.rotation = *p.quaternion;
      } else if (p.look_at) {
        Eigen::Vector3f eye = p.position;
        Eigen::Vector3f target = *p.look_at;
        if (follow_ground_) {
          eye.z() += groundAt(eye.x(), eye.y());
          target.z() += groundAt(target.x(), target.y());
        }
        k.rotation = lookAtRotation(eye, target, p.roll);
      } else {
        k.rotation = yawPitchRollRotation(p.yaw, p.pitch, p.roll);
      }
      keys.push_back(k);
    }
    return Trajectory(std::move(keys), fps_, start_time_, shake, seed);
  }

  void parseMaterials(const JsonObject& scene) {
    const json& all = scene.raw("materials");
    if (!all.is_object()) {
      scene.fail("materials", "expected an object {name: {return_probability}}, got " +
                                  detail::describeJsonType(all));
    }
    const JsonObject mats(all, file_, scene.keyPath("materials"));
    for (auto it = all.begin(); it != all.end(); ++it) {
      if (it.key() == "comment") {
        mats.string("comment");
        continue;
      }
      const JsonObject m = mats.object(it.key());
      Material mat;
      mat.name = it.key();
      mat.return_probability = static_cast<float>(m.number("return_probability", 0.0, 1.0, 1.0));
      m.string("comment", "");
      m.finish();
      materials_[it.key()] = NamedMaterial{builder_.addMaterial(mat), false};
    }
    mats.finish();
  }

  // Material of a primitive or of a generator's contents: its "material" key, else inherited.
  std::uint16_t materialOf(const JsonObject& o) {
    if (!o.has("material")) return inherited_material_;
    const std::string name = o.string("material");
    const auto it = materials_.find(name);
    if (it == materials_.end()) {
      std::string known;
      for (const auto& [n, m] : materials_)
        known += (known.empty() ? "" : ", ") + n;
      o.fail("material", "unknown material '" + name + "'" +
                             (known.empty() ? std::string(" (no scene.materials defined)")
                                            : " (defined: " + known + ")"));
    }
    it->second.used = true;
    return it->second.index;
  }

  void parseTemplates(const JsonObject& scene, const json& t) {
    if (!t.is_object()) {
      scene.fail("templates",
                 "expected an object {name: [objects...]}, got " + detail::describeJsonType(t));
    }
    for (auto it = t.begin(); it != t.end(); ++it) {
      const std::string path = scene.keyPath("templates") + "." + it.key();
      if (!it.value().is_array()) {
        throw InputError(file_ + ": " + path + ": expected an array of objects, got " +
                         detail::describeJsonType(it.value()));
      }
      templates_[it.key()] = Template{&it.value(), path, false, false};
    }
  }

  // Ground: planes and terrains, which objects can stand on (on_ground) and the camera follow.
  void parseGround(const json& objects, const std::string& path) {
    for (std::size_t i = 0; i < objects.size(); ++i) {
      const JsonObject o(objects[i], file_, path + "[" + std::to_string(i) + "]");
      if (isCommentOnly(o)) continue;
      const std::string type = o.string("type");
      if (type == "plane") {
        planes_.push_back(static_cast<float>(o.number("height", -kCoord, kCoord, 0.0)));
        o.string("comment", "");
        o.string("name", "");
        o.finish();
      } else if (type == "terrain") {
        fields_.push_back(parseTerrain(o));
      }
    }
  }

  float groundAt(float x, float y) const {
    std::optional<float> best;
    for (float h : planes_) {
      if (!best || h > *best) best = h;
    }
    for (const auto& f : fields_) {
      const auto h = f.heightAt(x, y);
      if (h && (!best || *h > *best)) best = h;
    }
    return best.value_or(0.0f);
  }

  HeightField parseTerrain(const JsonObject& o) const {
    HeightField f;
    const Eigen::Vector2f lo = o.vec2("min");
    f.origin = lo;
    f.cell = static_cast<float>(o.number("cell", 0.01, 1000.0));
    const float base = static_cast<float>(o.number("height", -kCoord, kCoord, 0.0));
    constexpr long long kMaxVertices = 4000000;
    if (o.has("heights")) {
      if (o.has("max")) o.fail("max", "not allowed with heights (the grid size sets the extent)");
      if (o.has("relief")) o.fail("relief", "not allowed with heights");
      const json& rows = o.array("heights");
      if (rows.size() < 2) o.fail("heights", "needs at least 2 rows");
      f.ny = static_cast<int>(std::min<std::size_t>(rows.size(), kMaxVertices));
      for (std::size_t j = 0; j < rows.size(); ++j) {
        const std::string where = "heights[" + std::to_string(j) + "]";
        if (!rows[j].is_array()) o.fail(where, "expected an array of numbers");
        if (j == 0) f.nx = static_cast<int>(rows[j].size());
        if (static_cast<int>(rows[j].size()) != f.nx || f.nx < 2) {
          o.fail(where, "every row needs the same number (>= 2) of heights");
        }
        if (static_cast<long long>(f.nx) * f.ny > kMaxVertices)
          o.fail("heights", "too many vertices");
        for (std::size_t i = 0; i < rows[j].size(); ++i) {
          const json& v = rows[j][i];
          if (!v.is_number() || !std::isfinite(v.get<double>()) ||
              std::fabs(v.get<double>()) > kCoord) {
            o.fail(where + "[" + std::to_string(i) + "]", "expected a finite height");
          }
          f.heights.push_back(base + static_cast<float>(v.get<double>()));
        }
      }
    } else {
      const Eigen::Vector2f hi = o.vec2("max");
      if (!(hi.x() > lo.x() && hi.y() > lo.y())) o.fail("max", "must exceed min in x and y");
      const double nx = std::ceil(static_cast<double>((hi.x() - lo.x()) / f.cell)) + 1.0;
      const double ny = std::ceil(static_cast<double>((hi.y() - lo.y()) / f.cell)) + 1.0;
      if (nx * ny > static_cast<double>(kMaxVertices)) {
        o.fail("cell", "too many vertices (more than 4e6): use a larger cell");
      }
      f.nx = static_cast<int>(nx);
      f.ny = static_cast<int>(ny);
      float amplitude = 0.0f, wavelength = 10.0f;
      int octaves = 1;
      std::uint64_t seed = 0;
      if (const auto r = o.optionalObject("relief")) {
        amplitude = static_cast<float>(r->number("amplitude", 0.0, 1e4));
        wavelength = static_cast<float>(r->number("wavelength", 1e-2, 1e6));
        octaves = r->integer("octaves", 1, 8, 3);
        seed = r->unsignedInteger("seed", 0);
        r->string("comment", "");
        r->finish();
      }
      f.heights.resize(static_cast<std::size_t>(f.nx) * f.ny);
      for (int j = 0; j < f.ny; ++j) {
        for (int i = 0; i < f.nx; ++i) {
          const float x = f.origin.x() + f.cell * static_cast<float>(i);
          const float y = f.origin.y() + f.cell * static_cast<float>(j);
          const float h = amplitude > 0.0f
                              ? amplitude * fbm(seed, x / wavelength, y / wavelength, octaves)
                              : 0.0f;
          f.heights[static_cast<std::size_t>(j) * f.nx + i] = base + h;
        }
      }
    }
    const float lowest = *std::min_element(f.heights.begin(), f.heights.end());
    f.bottom = static_cast<float>(o.number("bottom", -kCoord, static_cast<double>(lowest),
                                           static_cast<double>(lowest) - 1.0));
    o.string("comment", "");
    o.string("name", "");
    o.finish();
    return f;
  }

  void addPrimitive(const JsonObject& o, const Primitive& p) {
    if (builder_.size() >= kMaxPrimitives) o.failHere("more than 2e6 primitives in the scene");
    Primitive q = p;
    q.material = materialOf(o);
    builder_.add(q);
  }

  // Expands a generator's template with its "material" (if any) as the contents' default.
  void expandWithMaterial(std::uint16_t material, const JsonObject& o, const std::string& key,
                          const std::string& name, const Placement& place, int depth) {
    const std::uint16_t outer = inherited_material_;
    inherited_material_ = material;
    expandTemplate(o, key, name, place, depth);
    inherited_material_ = outer;
  }

  Template& useTemplate(const JsonObject& o, const std::string& key, const std::string& name) {
    const auto it = templates_.find(name);
    if (it == templates_.end()) {
      std::string known;
      for (const auto& [n, t] : templates_)
        known += (known.empty() ? "" : ", ") + n;
      o.fail(key, "unknown template '" + name + "'" +
                      (known.empty() ? std::string(" (no templates defined)")
                                     : " (defined: " + known + ")"));
    }
    it->second.used = true;
    return it->second;
  }

  void expandTemplate(const JsonObject& o, const std::string& key, const std::string& name,
                      const Placement& place, int depth) {
    Template& t = useTemplate(o, key, name);
    if (depth >= kMaxTemplateDepth || t.expanding) {
      o.fail(key, "template '" + name + "' nests deeper than 8 levels (is it recursive?)");
    }
    t.expanding = true;
    for (std::size_t i = 0; i < t.items->size(); ++i) {
      const JsonObject item((*t.items)[i], file_, t.path + "[" + std::to_string(i) + "]");
      if (isCommentOnly(item)) continue;
      parseObject(item, place, depth + 1, /*top_level=*/false);
    }
    t.expanding = false;
  }

  Placement placementAt(const JsonObject& o, const Placement& parent, Eigen::Vector3f position,
                        float yaw, float scale, bool on_ground) const {
    Placement local;
    local.rot = Eigen::AngleAxisf(yaw, Eigen::Vector3f::UnitZ()).toRotationMatrix();
    local.t = position;
    local.scale = scale;
    Placement p = parent.then(local);
    if (on_ground) {
      (void)o;
      p.t.z() += groundAt(p.t.x(), p.t.y());
    }
    return p;
  }

  void parseObject(const JsonObject& o, const Placement& place, int depth, bool top_level) {
    const std::string type = o.string("type");
    o.string("comment", "");
    o.string("name", "");
    if (type == "box") {
      Primitive p;
      if (o.has("min") || o.has("max")) {
        const Eigen::Vector3f lo = point(o, "min");
        const Eigen::Vector3f hi = point(o, "max");
        const Eigen::Vector3f ext = hi - lo;
        if (ext.minCoeff() < static_cast<float>(kMinSize)) {
          o.fail("max", "must exceed min by at least 1e-4 m on every axis");
        }
        p = makeBox(lo, hi);
      } else {
        p = makeOrientedBox(point(o, "center"), 0.5f * sizes(o, "size"),
                            Eigen::Matrix3f::Identity());
      }
      addPrimitive(o, p.transformed(place.rot, place.t, place.scale));
    } else if (type == "oriented_box") {
      const Primitive p =
          makeOrientedBox(point(o, "center"), 0.5f * sizes(o, "size"), parseRotation(o));
      addPrimitive(o, p.transformed(place.rot, place.t, place.scale));
    } else if (type == "sphere") {
      const Primitive p = makeSphere(point(o, "center"), size(o, "radius"));
      addPrimitive(o, p.transformed(place.rot, place.t, place.scale));
    } else if (type == "ellipsoid") {
      const Primitive p = makeEllipsoid(point(o, "center"), sizes(o, "radii"), parseRotation(o));
      addPrimitive(o, p.transformed(place.rot, place.t, place.scale));
    } else if (type == "cylinder" || type == "cone") {
      const bool cyl = type == "cylinder";
      const Eigen::Vector3f a = point(o, "base");
      const Eigen::Vector3f b = point(o, cyl ? "top" : "apex");
      if ((b - a).norm() < static_cast<float>(kMinSize)) {
        o.fail(cyl ? "top" : "apex", "must be at least 1e-4 m from base");
      }
      const float r = size(o, "radius");
      const Primitive p = cyl ? makeCylinder(a, b, r) : makeCone(a, b, r);
      addPrimitive(o, p.transformed(place.rot, place.t, place.scale));
    } else if (type == "plane" || type == "terrain") {
      o.failHere("'" + type + "' is only allowed in scene.objects, not in a template");
    } else if (type == "instance") {
      const std::string name = o.string("template");
      const Placement p = placementAt(
          o, place, point(o, "position"), deg(o.number("yaw_deg", -3600, 3600, 0.0)),
          static_cast<float>(o.number("scale", 1e-3, 1e3, 1.0)), o.boolean("on_ground", false));
      const std::uint16_t material = materialOf(o);
      o.finish();
      expandWithMaterial(material, o, "template", name, p, depth);
      return;
    } else if (type == "row") {
      const std::string name = o.string("template");
      const Eigen::Vector3f start = point(o, "start");
      const Eigen::Vector3f step = point(o, "step");
      const int count = o.integer("count", 1, kMaxCount);
      const float yaw = deg(o.number("yaw_deg", -3600, 3600, 0.0));
      const float scale = static_cast<float>(o.number("scale", 1e-3, 1e3, 1.0));
      const bool on_ground = o.boolean("on_ground", false);
      const std::uint16_t material = materialOf(o);
      o.finish();
      for (int i = 0; i < count; ++i) {
        const Placement p =
            placementAt(o, place, start + static_cast<float>(i) * step, yaw, scale, on_ground);
        expandWithMaterial(material, o, "template", name, p, depth);
      }
      return;
    } else if (type == "scatter") {
      if (!top_level) o.failHere("'scatter' is only allowed in scene.objects");
      parseScatter(o, depth);
      return;
    } else {
      o.fail("type", "unknown object type '" + type +
                         "' (expected box, oriented_box, sphere, ellipsoid, cylinder, cone, "
                         "plane, terrain, instance, row, scatter)");
    }
    o.finish();
  }

  void parseScatter(const JsonObject& o, int depth) {
    std::vector<std::string> names;
    if (o.has("template")) {
      if (o.has("templates")) o.fail("templates", "give template or templates, not both");
      names.push_back(o.string("template"));
    } else {
      const json& list = o.array("templates");
      if (list.empty()) o.fail("templates", "must not be empty");
      for (std::size_t i = 0; i < list.size(); ++i) {
        if (!list[i].is_string()) o.fail("templates", "expected template names (strings)");
        names.push_back(list[i].get<std::string>());
      }
    }
    for (const auto& n : names)
      useTemplate(o, names.size() == 1 ? "template" : "templates", n);
    const int count = o.integer("count", 1, kMaxCount);
    const Eigen::Vector2f lo = o.vec2("min");
    const Eigen::Vector2f hi = o.vec2("max");
    if (!(hi.x() > lo.x() && hi.y() > lo.y())) o.fail("max", "must exceed min in x and y");
    const std::uint64_t seed = o.unsignedInteger("seed", 0);
    const float spacing = static_cast<float>(o.number("min_spacing", 0.0, kMaxSize, 0.0));
    float s_lo = 1.0f, s_hi = 1.0f;
    if (o.has("scale")) {
      const auto s = o.numbers("scale", 2, 2);
      if (!(s[0] >= 1e-3 && s[1] >= s[0] && s[1] <= 1e3)) {
        o.fail("scale", "expected [min, max] with 1e-3 <= min <= max <= 1e3");
      }
      s_lo = static_cast<float>(s[0]);
      s_hi = static_cast<float>(s[1]);
    }
    const bool random_yaw = o.boolean("random_yaw", true);
    const float z = static_cast<float>(o.number("z", -kCoord, kCoord, 0.0));
    const bool on_ground = o.boolean("on_ground", true);
    const float clear = static_cast<float>(o.number("avoid_trajectory_m", 0.0, kMaxSize, 0.0));
    const std::uint16_t material = materialOf(o);
    o.finish();

    // Rejection sampling, with a grid of cells of side `spacing` for the neighbour checks.
    Draws draw(seed);
    const float w = hi.x() - lo.x();
    const float h = hi.y() - lo.y();
    int gx = 1, gy = 1;
    if (spacing > 0.0f) {
      const double cells = static_cast<double>(std::ceil(w / spacing)) *
                           static_cast<double>(std::ceil(h / spacing));
      if (cells > 4e6) o.fail("min_spacing", "too small for the area (more than 4e6 cells)");
      gx = std::max(1, static_cast<int>(std::ceil(w / spacing)));
      gy = std::max(1, static_cast<int>(std::ceil(h / spacing)));
    }
    std::vector<std::vector<Eigen::Vector2f>> grid(static_cast<std::size_t>(gx) * gy);
    // Clamped in floating point before the conversion: with no spacing (one cell) the quotient
    // is unbounded, and converting an out-of-range float to int is undefined.
    auto cellOf = [&](const Eigen::Vector2f& p, int& cx, int& cy) {
      if (spacing <= 0.0f) {
        cx = cy = 0;
        return;
      }
      const auto cell = [&](float offset, int n) {
        return static_cast<int>(std::clamp(offset / spacing, 0.0f, static_cast<float>(n - 1)));
      };
      cx = cell(p.x() - lo.x(), gx);
      cy = cell(p.y() - lo.y(), gy);
    };
    auto tooClose = [&](const Eigen::Vector2f& p) {
      if (spacing <= 0.0f) return false;
      int cx, cy;
      cellOf(p, cx, cy);
      for (int y = std::max(0, cy - 1); y <= std::min(gy - 1, cy + 1); ++y) {
        for (int x = std::max(0, cx - 1); x <= std::min(gx - 1, cx + 1); ++x) {
          for (const auto& q : grid[static_cast<std::size_t>(y) * gx + x]) {
            if ((q - p).squaredNorm() < spacing * spacing) return true;
          }
        }
      }
      return false;
    };
    auto nearPath = [&](const Eigen::Vector2f& p) {
      if (clear <= 0.0f) return false;
      if (keyframes_.size() == 1) {
        return (keyframes_[0].position.head<2>() - p).norm() < clear;
      }
      for (std::size_t k = 1; k < keyframes_.size(); ++k) {
        const Eigen::Vector2f a = keyframes_[k - 1].position.head<2>();
        const Eigen::Vector2f b = keyframes_[k].position.head<2>();
        const Eigen::Vector2f ab = b - a;
        const float len2 = ab.squaredNorm();
        const float u = len2 > 0.0f ? std::clamp((p - a).dot(ab) / len2, 0.0f, 1.0f) : 0.0f;
        if ((a + u * ab - p).norm() < clear) return true;
      }
      return false;
    };
    int placed = 0;
    const long long max_attempts = 50ll * count;
    for (long long attempt = 0; attempt < max_attempts && placed < count; ++attempt) {
      const Eigen::Vector2f p(draw.uniform(lo.x(), hi.x()), draw.uniform(lo.y(), hi.y()));
      const float pick = draw.uniform();
      const float scale = draw.uniform(s_lo, s_hi);
      const float yaw = random_yaw ? draw.uniform(0.0f, static_cast<float>(2.0 * kPi)) : 0.0f;
      if (tooClose(p) || nearPath(p)) continue;
      int cx, cy;
      cellOf(p, cx, cy);
      grid[static_cast<std::size_t>(cy) * gx + cx].push_back(p);
      const auto which = std::min(
          names.size() - 1, static_cast<std::size_t>(pick * static_cast<float>(names.size())));
      const Placement place =
          placementAt(o, Placement{}, Eigen::Vector3f(p.x(), p.y(), z), yaw, scale, on_ground);
      expandWithMaterial(material, o, names.size() == 1 ? "template" : "templates", names[which],
                         place, depth);
      ++placed;
    }
    if (placed < count) {
      o.fail("count", "could place only " + std::to_string(placed) + " of " +
                          std::to_string(count) +
                          " items (min_spacing or avoid_trajectory_m too large for the area)");
    }
  }

  std::string file_;
  json root_json_;
  double fps_ = 30.0;
  double start_time_ = 0.0;
  bool follow_ground_ = false;
  int tile_cells_ = 4;
  std::vector<PendingKeyframe> keyframes_;
  std::map<std::string, Template> templates_;
  struct NamedMaterial {
    std::uint16_t index = 0;
    bool used = false;
  };
  std::map<std::string, NamedMaterial> materials_;
  std::uint16_t inherited_material_ = 0;  // of the enclosing instance / row / scatter
  std::vector<float> planes_;
  std::vector<HeightField> fields_;
  SceneBuilder builder_;
};

}  // namespace

ScenarioDefinition parseScenarioDefinition(const std::string& text, const std::string& file) {
  return ScenarioParser(text, file).run();
}

}  // namespace gleanmer::scenarios
