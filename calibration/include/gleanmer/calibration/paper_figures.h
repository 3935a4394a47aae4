#pragma once
// The paper's published figures, declared once in a data file (calibration/paper_figures.json,
// format "gleanmer-paper-figures/1", docs/calibration.md): each is a headline metric of one run of
// a scene, or the ratio of a metric between two runs of it, with the paper's value or range.
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "gleanmer/sweep/comparison.h"
#include "gleanmer/sweep/sweep.h"

namespace gleanmer::calibration {

// The scene the structural calibration fits (the other scenes are predictions).
inline constexpr const char* kCalibrationScene = "room";

// Bad input (a figures or spec file, an unknown id): one line naming the file and the key.
class InputError : public std::runtime_error {
 public:
  InputError(const std::string& file, const std::string& key, const std::string& message)
      : std::runtime_error(file + ": " + (key.empty() ? std::string() : key + ": ") + message) {}
  // A message that already names the file (the JSON reader's).
  explicit InputError(const std::string& message) : std::runtime_error(message) {}
};

// One run a figure needs: a scene and the settings on top of the configuration under test,
// sorted by key so that two figures needing the same run share it.
struct RunSpec {
  std::string scene;
  std::vector<sweep::Setting> settings;
  std::string name() const;  // "room__default", "room__accel.cache.size_kb-0"
  bool operator<(const RunSpec& o) const;
  bool operator==(const RunSpec& o) const = default;
};

struct PaperFigure {
  std::string id;  // "room.fps"
  std::string scene;
  bool ratio = false;  // metric(run `set`) / metric(run `over`)
  sweep::Metric metric;
  std::vector<sweep::Setting> set;   // the measured run (ratio: the numerator)
  std::vector<sweep::Setting> over;  // ratio only: the denominator's run
  double paper_min = 0;              // a single value: paper_min == paper_max
  double paper_max = 0;
  std::string unit;
  std::string source;  // the paper's figure or table
  std::string description;

  std::vector<RunSpec> runs() const;  // one, or two for a ratio
  std::string paperText() const;      // "331 fps", "4–7 x"
};

struct PaperFigures {
  std::string path;
  std::vector<PaperFigure> figures;
  static PaperFigures load(const std::filesystem::path& file);  // throws InputError
  const PaperFigure* find(const std::string& id) const;
};

// $GLEANMER_PAPER_FIGURES if set; else the installed copy beside an installed tool
// (share/gleanmer-vp/calibration/paper_figures.json); else the source tree's.
std::filesystem::path defaultPaperFiguresFile();

// A figure's model value from the reports of its runs (absent: a run failed or the metric is
// missing, `error` says which).
std::optional<double> figureValue(const PaperFigure& figure,
                                  const std::map<RunSpec, const nlohmann::json*>& reports,
                                  std::string& error);

// The log-ratio error against the paper: log(model / paper), 0 inside a range, measured to the
// nearer end outside it.
double logError(double model, double paper_min, double paper_max);
// The relative error in percent to the nearer end (0 inside a range).
double percentError(double model, double paper_min, double paper_max);

// Formats a number for tables: 4 significant digits, no exponent for ordinary magnitudes.
std::string formatNumber(double v);

}  // namespace gleanmer::calibration
