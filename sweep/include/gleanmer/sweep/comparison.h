#pragma once
// Comparison of two or more run reports side by side, with ratios against a baseline column
// (docs/power.md "Sweeps and comparisons"): comparison.md (table), comparison.json,
// comparison.svg (one group per metric, bars = value / baseline value), pareto.svg (energy against
// throughput, the Pareto front marked) and comparison.html (all of it on one self-contained page).
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "gleanmer/sweep/sweep.h"

namespace gleanmer::sweep {

// A headline figure of report.json, found by a JSON pointer.
struct Metric {
  std::string key;      // "energy_per_frame_uj"
  std::string label;    // "construction energy per frame"
  std::string unit;     // "µJ"
  std::string pointer;  // "/throughput/energy_per_frame_uj"
  double scale = 1;     // value = scale * json value
  bool higher_is_better = false;
  // A property of the host, not of the model (wall time): differs between any two runs of the
  // same point, so it is compared only when asked for by key (decision 0056).
  bool host = false;
};

const std::vector<Metric>& headlineMetrics();
// The metrics for the keys, in the given order; when `keys` is empty, every headline metric that
// is not a host metric (so a comparison is the same bytes for the same points, wherever they ran).
// Throws SweepError naming an unknown key.
std::vector<Metric> selectMetrics(const std::vector<std::string>& keys);
std::optional<double> metricValue(const nlohmann::json& report, const Metric& metric);

// A claim of the paper as a range of ratios to the baseline (a sweep file's paper.ratio_range:
// {"fps": [4, 7]}), checked per column.
struct RatioRange {
  std::string metric;  // a headline metric key
  double low = 0;
  double high = 0;
};

struct Comparison {
  std::string title;
  std::string paper_claim;         // the sweep file's paper.claim, printed under the title
  std::vector<std::string> names;  // one column per report
  std::vector<std::vector<Setting>> settings;  // per column (sweeps; empty for compare)
  std::vector<std::string> errors;             // per column, empty when the run succeeded
  std::size_t baseline = 0;
  std::vector<Metric> metrics;
  std::vector<std::vector<std::optional<double>>> values;  // [metric][column]
  // Non-empty when some points have no result yet (a Slurm sweep that was cancelled, timed out
  // or lost its cluster): printed at the top of every output, so a partial table is never
  // mistaken for a whole one. Empty for complete sweeps (local and Slurm give the same bytes).
  std::string partial;
  std::vector<RatioRange> paper_ranges;  // checked and printed under the claim
  // value / baseline value, absent when either is absent or the baseline is 0.
  std::optional<double> ratio(std::size_t metric, std::size_t column) const;
  // The ratio of `column` for a range's metric (absent: no value, or the metric not compared).
  std::optional<double> rangeRatio(const RatioRange& range, std::size_t column) const;
};

// paper.ratio_range of a sweep file ({metric: [low, high]}); throws SweepError for a malformed
// entry or an unknown metric key. An absent or null member gives no ranges.
std::vector<RatioRange> parseRatioRanges(const nlohmann::json& paper);

// `reports[i]` absent = the run failed (errors[i] says why). Throws SweepError if baseline is
// out of range or there are fewer than one report.
Comparison compareReports(const std::string& title, const std::vector<std::string>& names,
                          const std::vector<std::optional<nlohmann::json>>& reports,
                          const std::vector<std::string>& errors, std::size_t baseline,
                          const std::vector<Metric>& metrics);
Comparison compareSweep(const std::string& title, const std::vector<PointResult>& results,
                        std::size_t baseline, const std::vector<Metric>& metrics);

// Per report, the configuration values (report.json's "config", as dotted keys) that are not the
// same in every report: the settings column of a comparison of runs made apart. A report without
// a config gives an empty list.
std::vector<std::vector<Setting>> differingSettings(
    const std::vector<std::optional<nlohmann::json>>& reports);

std::string comparisonMarkdown(const Comparison& c);
nlohmann::ordered_json comparisonJson(const Comparison& c);
// Per column, what the plots call it: its settings that differ between columns, each key
// shortened to the last dotted part(s) that tell it from the others ("size_kb=16, batch=4"), or
// its name when it has none.
std::vector<std::string> columnLabels(const Comparison& c);
std::string comparisonSvg(const Comparison& c);
// Energy (or power) against throughput, one point per column labelled with columnLabels: fps
// against energy per frame (else construction mW), else cps against energy per query (else query
// mW). "" when the comparison has no such pair of metrics.
std::string paretoSvg(const Comparison& c);
std::string comparisonHtml(const Comparison& c);
// Writes comparison.md, comparison.json, comparison.svg, pareto.svg (when paretoSvg has one) and
// comparison.html into dir; returns the paths.
std::vector<std::filesystem::path> writeComparison(const Comparison& c,
                                                   const std::filesystem::path& dir);

}  // namespace gleanmer::sweep
