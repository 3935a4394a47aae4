#pragma once
// Report writers (docs/power.md "Reports"): report.json, report.md (tables in the paper's style),
// report.html and the SVG plots, for any RunReport whatever produced it. Output is deterministic:
// the same report gives the same bytes (no timestamps; host wall time is a field of the report).
//
//   power_per_engine.svg   bar chart of mW per engine, construction and query
//   frame_time.svg         line chart of the per-frame construction time (ms)
//   cache_hit_rate.svg     bar chart of the Gaussian-cache hit rates per phase
//   report.html            report.md as one self-contained page: the same text and numbers, the
//                          plots inline, no scripts, nothing fetched
// The occupancy cross-section picture is written by others and only linked from report.md;
// report.html embeds it (SVG inline, PNG as a data: URI) when it is in the report's folder.
#include <filesystem>
#include <string>
#include <vector>

#include "gleanmer/power/run_report.h"

namespace gleanmer::power {

std::string reportMarkdown(const RunReport& report);
std::string reportJsonText(const RunReport& report);  // toJson(report).dump(2) + '\n'
std::string powerPerEngineSvg(const RunReport& report);
std::string frameTimeSvg(const RunReport& report);
std::string cacheHitRateSvg(const RunReport& report);
// report.md as a self-contained HTML page; pictures not drawn from `report` (the cross-section)
// are read from `dir` (by file name), or named as missing.
std::string reportHtml(const RunReport& report, const std::filesystem::path& dir);

// Writes report.json, report.md, report.html and the plots that have data into `dir` (created if
// needed).
// Returns the files written. Throws std::runtime_error naming the file on an I/O error.
std::vector<std::filesystem::path> writeReport(const RunReport& report,
                                               const std::filesystem::path& dir);

// Writes `text` to `path`, whole or not at all (gleanmer::output_file); throws a
// std::runtime_error naming the file on failure and leaves no partial file.
void writeTextFile(const std::filesystem::path& path, const std::string& text);

}  // namespace gleanmer::power
