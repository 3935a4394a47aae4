#pragma once
// One-at-a-time sensitivity (docs/sensitivity.md): each parameter is moved, alone, to -50 % and
// +100 % of its default (integers rounded and at least 1 away from the default, clamped to the
// parameter's valid range; a move that cannot be made is reported as impossible), every point runs
// as its own `gleanmer-vp run` through the sweep runner, and the change of each headline figure
// against the shared default point is reported per parameter and direction: a Markdown table
// sorted by the largest effect per figure, JSON, and one tornado chart per figure.
// The outputs hold no host time and no paths: the same inputs give the same bytes.
#include <cstddef>
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "gleanmer/config/config.h"
#include "gleanmer/sweep/comparison.h"
#include "gleanmer/sweep/sweep.h"

namespace gleanmer::sensitivity {

class SensitivityError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

enum class Direction { kDown, kUp };
inline constexpr double kDownFactor = 0.5;  // -50 %
inline constexpr double kUpFactor = 2.0;    // +100 %

// One move of one parameter away from its default.
struct Move {
  Direction direction = Direction::kDown;
  double requested = 0;  // default x factor, before rounding and clamping
  bool possible = false;
  double value = 0;       // the value the point runs with (when possible)
  std::string text;       // the value as --set gets it
  bool clamped = false;   // the requested value was outside the valid range
  std::string note;       // why it was clamped or is impossible; empty otherwise
};

struct Parameter {
  std::string key;
  std::string unit;
  bool integer = false;
  double base = 0;        // the default point's value (registry default, or --set)
  std::string base_text;
  double valid_min = 0, valid_max = 0;  // may be infinite
  bool has_plausible = false;
  double plausible_min = 0, plausible_max = 0;
  Move down, up;
  const Move& move(Direction d) const { return d == Direction::kDown ? down : up; }
};

// The move of a numeric parameter from `base` in one direction. Throws SensitivityError for a
// bool or string parameter.
Move planMove(const config::ParamSpec& spec, double base, Direction direction);
Parameter planParameter(const config::ParamSpec& spec, const nlohmann::json& base);

// The keys of every parameter that declares a plausible range, in key order.
std::vector<std::string> plausibleKeys(const config::ParamRegistry& registry);

// The figures compared: fps, cps, construction_mw, query_mw, accelerator_mm2.
std::vector<sweep::Metric> sensitivityFigures();

struct SensitivityPlan {
  std::string scenario;
  int frames = -1;  // -1: the runs' default
  std::vector<sweep::Setting> fixed;  // --set pairs given to every point
  std::vector<Parameter> parameters;
  std::vector<sweep::SweepPoint> points;  // point 0 is the default point
  // point index of parameters[i]'s move; 0 (the default point) when the move is impossible
  std::vector<std::size_t> down_point, up_point;
  std::size_t pointOf(std::size_t parameter, Direction d) const {
    return d == Direction::kDown ? down_point[parameter] : up_point[parameter];
  }
};

// The plan for `keys` (empty: every parameter with a plausible range) with the `sets`
// ("key=value", applied to every point and giving the default point's values). Throws
// SensitivityError (unknown or non-numeric key, repeated key, bad --set, nothing to move).
SensitivityPlan makePlan(const config::ParamRegistry& registry, std::vector<std::string> keys,
                         const std::vector<std::string>& sets, const std::string& scenario,
                         int frames);

// One point's outcome as the outputs show it.
struct PointOutcome {
  bool ran = false;  // false: impossible move, no point
  bool ok = false;
  std::string status;  // "ok", "failed: ...", "impossible: ..."
  std::vector<std::optional<double>> values;  // per figure
};

struct SensitivityResult {
  SensitivityPlan plan;
  std::vector<sweep::Metric> figures;
  PointOutcome base;
  std::vector<PointOutcome> down, up;  // per parameter
  const PointOutcome& outcome(std::size_t parameter, Direction d) const {
    return d == Direction::kDown ? down[parameter] : up[parameter];
  }
  // Change of figure f in %, against the default point; absent when either value is absent or
  // the default's is 0.
  std::optional<double> changePercent(std::size_t parameter, Direction d, std::size_t f) const;
  // Parameter indices for figure f, largest |change| of either direction first (ties: key order;
  // parameters without any change last).
  std::vector<std::size_t> ranking(std::size_t f) const;
  std::size_t failedPoints() const;
};

// The results of the sweep runner's points (in plan order) as a sensitivity result.
SensitivityResult collectResult(SensitivityPlan plan,
                                const std::vector<sweep::PointResult>& results);

std::string sensitivityMarkdown(const SensitivityResult& r);
nlohmann::ordered_json sensitivityJson(const SensitivityResult& r);
std::string tornadoSvg(const SensitivityResult& r, std::size_t figure);
// Writes sensitivity.md, sensitivity.json and tornado_<figure>.svg into dir; returns the paths.
std::vector<std::filesystem::path> writeSensitivity(const SensitivityResult& r,
                                                    const std::filesystem::path& dir);

}  // namespace gleanmer::sensitivity
