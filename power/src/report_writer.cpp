#include "gleanmer/power/report_writer.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>

#include "gleanmer/output_file/output_file.h"
#include "gleanmer/report/html.h"
#include "gleanmer/report/svg.h"

namespace gleanmer::power {

namespace {

// Every caller passes a literal format with one double conversion.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wformat-nonliteral"
std::string f(const char* fmt, double v) {
  if (!std::isfinite(v)) return "-";
  char buf[64];
  std::snprintf(buf, sizeof buf, fmt, v);
  return buf;
}
#pragma GCC diagnostic pop

std::string f(const char* fmt, const std::optional<double>& v) {
  return v ? f(fmt, *v) : std::string("-");
}

std::string percent(const std::optional<double>& v) {
  return v ? f("%.1f %%", 100 * *v) : std::string("-");
}

// 1320000 -> "1320K", 540000 -> "540K"; small values as they are.
std::string cpsText(const std::optional<double>& v) {
  if (!v) return "-";
  if (*v >= 1e4) return f("%.0fK", *v / 1e3);
  return f("%.1f", *v);
}

const EngineLine* engine(const PhaseReport& p, const std::string& name) {
  for (const EngineLine& e : p.engines)
    if (e.component == name) return &e;
  return nullptr;
}

void phaseTables(std::ostringstream& md, const PhaseReport& p, const RunReport& r) {
  md << "\n## Power breakdown per engine: " << p.corner << "\n\n";
  md << "| engine | mW | % | energy µJ | dynamic µJ | clock µJ | leakage µJ |";
  if (r.area) md << " area mm² |";
  md << "\n|---|---|---|---|---|---|---|" << (r.area ? "---|" : "") << "\n";
  for (const EngineLine& e : p.engines) {
    md << "| " << e.component << " | " << f("%.4f", e.mw) << " | " << f("%.1f", e.percent) << " | "
       << f("%.4f", e.energy_uj) << " | " << f("%.4f", e.dynamic_uj) << " | "
       << f("%.4f", e.clock_uj) << " | " << f("%.4f", e.leakage_uj) << " |";
    if (r.area) {
      double mm2 = std::numeric_limits<double>::quiet_NaN();
      for (const AreaLine& a : r.area->components)
        if (a.component == e.component) mm2 = a.logic_mm2 + a.sram_mm2;
      md << " " << f("%.4f", mm2) << " |";
    }
    md << "\n";
  }
  md << "| **chip** | **" << f("%.4f", p.total_mw) << "** | 100.0 | **" << f("%.4f", p.energy_uj)
     << "** | | | |" << (r.area ? " |" : "") << "\n";
  md << "\nDynamic " << f("%.4f", p.dynamic_mw) << " mW, clock " << f("%.4f", p.clock_mw)
     << " mW, leakage " << f("%.4f", p.leakage_mw) << " mW over " << f("%.6g", p.seconds)
     << " s simulated (" << p.cycles << " cycles at " << f("%.0f", p.freq_hz / 1e6)
     << " MHz). Calibration: " << p.calibration_status << " (factor "
     << f("%.4g", p.calibration_factor) << (p.calibration_source.empty() ? "" : ", ")
     << p.calibration_source << ").\n";
  if (!p.actions.empty()) {
    md << "\n### Energy per action: " << p.corner << "\n\n";
    md << "| component | action | count | pJ/action | µJ | % |\n|---|---|---|---|---|---|\n";
    for (const ActionLine& a : p.actions) {
      md << "| " << a.component << " | " << a.action << " | " << a.count << " | "
         << f("%.4g", a.pj_each) << " | " << f("%.4f", a.energy_uj) << " | " << f("%.1f", a.percent)
         << " |\n";
    }
  }
}

}  // namespace

std::string reportMarkdown(const RunReport& r) {
  std::ostringstream md;
  md << "# Run report: " << (r.scenario.empty() ? "(no scenario)" : r.scenario) << "\n\n";
  md << r.tool << " " << r.tool_version;
  if (!r.label.empty()) md << " · " << r.label;
  md << "\n";

  md << "\n## Throughput and power (16 nm)\n\n";
  md << "| | Map construction | Map query |\n|---|---|---|\n";
  md << "| Throughput | " << f("%.1f fps", r.fps()) << " | " << cpsText(r.cps()) << " cps |\n";
  md << "| Power (mW) | "
     << (r.construction
             ? f("%.3f", r.construction->total_mw) + " (" + r.construction->calibration_status + ")"
             : "-")
     << " | "
     << (r.query ? f("%.3f", r.query->total_mw) + " (" + r.query->calibration_status + ")" : "-")
     << " |\n";
  md << "| Energy | " << f("%.3f µJ/frame", r.energyPerFrameUj()) << " | "
     << f("%.3f nJ/query", r.energyPerQueryNj()) << " |\n";
  md << "| Work | " << r.throughput.frames << " frames | " << r.throughput.queries
     << " coordinates |\n";
  md << "| Simulated time | " << (r.construction ? f("%.6g s", r.construction->seconds) : "-")
     << " | " << (r.query ? f("%.6g s", r.query->seconds) : "-") << " |\n";
  md << "| Corner | "
     << (r.construction ? f("%.0f MHz", r.construction->freq_hz / 1e6) + ", " +
                              f("%.2f V", r.construction->vdd_v)
                        : "-")
     << " | "
     << (r.query ? f("%.0f MHz", r.query->freq_hz / 1e6) + ", " + f("%.2f V", r.query->vdd_v) : "-")
     << " |\n";
  md << "| Peripheral idle (separate) | "
     << (r.construction ? f("%.0f mW", r.construction->peripheral_idle_mw) : "-") << " | "
     << (r.query ? f("%.0f mW", r.query->peripheral_idle_mw) : "-") << " |\n";
  md << "\nPower is the chip's power; the peripheral overhead (I/Os, PLL) is reported separately, "
        "as in the paper (Fig. 8, note 2), and never added to it.\n";

  if (!r.paper.empty()) {
    md << "\n## Compared with the paper (Fig. 8)\n\n";
    md << "| metric | model | paper | error | status |\n|---|---|---|---|---|\n";
    for (const PaperRow& p : r.paper) {
      const std::string u = p.unit.empty() ? "" : " " + p.unit;
      md << "| " << p.metric << " | " << f("%.4g", p.model) << u << " | " << f("%.4g", p.paper) << u
         << " | " << f("%+.1f %%", p.errorPercent()) << " | " << p.status << " |\n";
    }
    md << "\n\"calibrated\": the scene the corner's factor was fitted on; \"predicted\": not "
          "fitted on this scene.\n";
    if (const std::string caveat = paperCaveat(r); !caveat.empty()) md << "\n" << caveat << "\n";
  }

  if (r.construction) phaseTables(md, *r.construction, r);
  if (r.query) phaseTables(md, *r.query, r);

  if (!r.caches.empty() || !r.buses.empty()) {
    md << "\n## Cache and bus\n\n";
    md << "| phase | cache reads | read hit rate | cache writes | write hit rate | hit rate | "
          "bus utilisation |\n|---|---|---|---|---|---|---|\n";
    std::vector<std::string> phases;
    for (const CacheReport& c : r.caches)
      phases.push_back(c.phase);
    for (const BusReport& b : r.buses)
      if (std::find(phases.begin(), phases.end(), b.phase) == phases.end())
        phases.push_back(b.phase);
    for (const std::string& ph : phases) {
      const CacheReport* c = nullptr;
      const BusReport* b = nullptr;
      for (const CacheReport& x : r.caches)
        if (x.phase == ph) c = &x;
      for (const BusReport& x : r.buses)
        if (x.phase == ph) b = &x;
      md << "| " << ph << " | " << (c ? std::to_string(c->read_hits + c->read_misses) : "-")
         << " | " << (c ? percent(c->readHitRate()) : "-") << " | "
         << (c ? std::to_string(c->write_hits + c->write_misses) : "-") << " | "
         << (c ? percent(c->writeHitRate()) : "-") << " | " << (c ? percent(c->hitRate()) : "-")
         << " | " << (b ? percent(b->utilisation()) : "-") << " |\n";
    }
  }

  if (!r.utilisation.empty()) {
    md << "\n## Engine utilisation\n\n";
    md << "| engine | phase | busy cycles | stall in | stall out | idle | utilisation |\n"
          "|---|---|---|---|---|---|---|\n";
    for (const UtilisationLine& u : r.utilisation) {
      md << "| " << u.component << " | " << u.phase << " | " << u.busy << " | " << u.stall_in
         << " | " << u.stall_out << " | " << u.idle << " | "
         << percent(std::optional<double>(u.utilisation)) << " |\n";
    }
  }

  md << "\n## Map and accuracy\n\n";
  md << "| map in buffer | metric (88 B + 40 B) | occupied Gaussians | free Gaussians | R-tree "
        "entries | ROC-AUC (ray labels) | ROC-AUC (exact) |\n|---|---|---|---|---|---|---|\n";
  if (r.map) {
    md << "| " << f("%.1f KB", static_cast<double>(r.map->buffer_bytes) / 1024) << " | "
       << f("%.1f KB", static_cast<double>(r.map->metricBytes()) / 1024) << " | "
       << r.map->gaussians_occupied << " | " << r.map->gaussians_free << " | "
       << r.map->rtree_entries << " | ";
  } else {
    md << "| - | - | - | - | - | ";
  }
  md << f("%.4f", r.accuracy.auc_ray) << " | " << f("%.4f", r.accuracy.auc_exact) << " |\n";

  if (r.area) {
    md << "\n## Area (16 nm estimate)\n\n";
    md << "| component | logic mm² | SRAM KB | SRAM mm² | total mm² |\n|---|---|---|---|---|\n";
    for (const AreaLine& a : r.area->components) {
      md << "| " << a.component << (a.accelerator ? " (accelerator)" : "") << " | "
         << f("%.4f", a.logic_mm2) << " | " << f("%.2f", a.sram_kb) << " | "
         << f("%.4f", a.sram_mm2) << " | " << f("%.4f", a.logic_mm2 + a.sram_mm2) << " |\n";
    }
    md << "| **total** | | " << f("%.2f", r.area->sram_kb) << " | | **"
       << f("%.4f", r.area->total_mm2) << "** |\n";
    md << "\nAccelerator " << f("%.4f", r.area->accelerator_mm2) << " mm². Logic "
       << f("%.4f", r.area->logic_mm2) << " mm², " << f("%.2f", r.area->logic_gates / 1e6)
       << " M gates (NAND2 equivalents); on-chip SRAM " << f("%.1f", r.area->sram_kb)
       << " KB.\n";
  }

  md << "\n## Host\n\n| wall time | simulation speed |\n|---|---|\n";
  md << "| " << f("%.3f s", r.host.wall_seconds) << " | "
     << f("%.4g simulated cycles/s", r.host.simulated_cycles_per_second) << " |\n";

  md << "\n## Plots\n\n";
  if (r.construction || r.query) md << "![power per engine](power_per_engine.svg)\n";
  if (!r.frame_cycles.empty()) md << "![per-frame construction time](frame_time.svg)\n";
  if (!r.caches.empty()) md << "![cache hit rate](cache_hit_rate.svg)\n";
  if (!r.cross_section_png.empty()) {
    md << "![occupancy cross-section](" << r.cross_section_png << ")\n";
  }

  if (!r.notes.empty()) {
    md << "\n## Notes\n\n";
    for (const std::string& n : r.notes)
      md << "- " << n << "\n";
  }
  md << "\n## Versions\n\n| component | version |\n|---|---|\n";
  for (const auto& [k, v] : r.versions)
    md << "| " << k << " | " << v << " |\n";
  md << "\n## Effective configuration\n\n```json\n" << r.config.dump(2) << "\n```\n";
  return md.str();
}

std::string reportJsonText(const RunReport& r) {
  return toJson(r).dump(2) + "\n";
}

std::string powerPerEngineSvg(const RunReport& r) {
  report::BarChart c;
  c.title = "Power per engine (" + (r.scenario.empty() ? std::string("run") : r.scenario) + ")";
  c.y_label = "mW";
  c.value_digits = 3;
  std::vector<const PhaseReport*> phases;
  if (r.construction) phases.push_back(&*r.construction);
  if (r.query) phases.push_back(&*r.query);
  for (const PhaseReport* p : phases)
    for (const EngineLine& e : p->engines)
      if (std::find(c.categories.begin(), c.categories.end(), e.component) == c.categories.end()) {
        c.categories.push_back(e.component);
      }
  for (const PhaseReport* p : phases) {
    report::BarSeries s;
    s.name = p->corner + " (" + f("%.3f", p->total_mw) + " mW)";
    for (const std::string& name : c.categories) {
      const EngineLine* e = engine(*p, name);
      s.values.push_back(e ? e->mw : std::numeric_limits<double>::quiet_NaN());
    }
    c.series.push_back(s);
  }
  return report::barChartSvg(c);
}

std::string frameTimeSvg(const RunReport& r) {
  report::LineChart c;
  c.title = "Construction time per frame";
  c.x_label = "frame";
  c.y_label = "ms";
  c.integer_x = true;
  report::LineSeries s;
  s.name = f("%.0f MHz", r.frame_clock_hz / 1e6);
  for (std::size_t i = 0; i < r.frame_cycles.size(); ++i) {
    s.x.push_back(static_cast<double>(i));
    s.y.push_back(static_cast<double>(r.frame_cycles[i]) / r.frame_clock_hz * 1e3);
  }
  c.series.push_back(s);
  return report::lineChartSvg(c);
}

std::string cacheHitRateSvg(const RunReport& r) {
  report::BarChart c;
  c.title = "Gaussian cache hit rate";
  c.y_label = "hit rate (%)";
  c.value_digits = 3;
  c.categories = {"reads", "writes", "all"};
  for (const CacheReport& cr : r.caches) {
    report::BarSeries s;
    s.name = cr.phase;
    auto v = [](const std::optional<double>& x) {
      return x ? 100 * *x : std::numeric_limits<double>::quiet_NaN();
    };
    s.values = {v(cr.readHitRate()), v(cr.writeHitRate()), v(cr.hitRate())};
    c.series.push_back(s);
  }
  return report::barChartSvg(c);
}

namespace {

// The file's bytes, or nullopt when it cannot be read.
std::optional<std::string> readBytes(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return std::nullopt;
  std::ostringstream bytes;
  bytes << in.rdbuf();
  return bytes.str();
}

// The plots of the report by file name: the same bytes as the .svg files beside report.md.
std::map<std::string, std::string> reportPlots(const RunReport& r) {
  std::map<std::string, std::string> plots;
  if (r.construction || r.query) plots["power_per_engine.svg"] = powerPerEngineSvg(r);
  if (!r.frame_cycles.empty()) plots["frame_time.svg"] = frameTimeSvg(r);
  if (!r.caches.empty()) plots["cache_hit_rate.svg"] = cacheHitRateSvg(r);
  return plots;
}

std::string reportHtml(const RunReport& r, const std::filesystem::path& dir,
                       const std::map<std::string, std::string>& plots) {
  const report::ImageResolver pictures = [&](const std::string& src, const std::string& alt) {
    if (const auto it = plots.find(src); it != plots.end()) return it->second;
    // Pictures written by others into the folder (the occupancy cross-section), by file name
    // only: a report never embeds a file from elsewhere.
    if (dir.empty() || src.empty() || src.find('/') != std::string::npos) return std::string();
    const std::optional<std::string> bytes = readBytes(dir / src);
    if (!bytes) return std::string();
    const std::string ext = std::filesystem::path(src).extension().string();
    if (ext == ".png") return report::pngImage(*bytes, alt);
    if (ext == ".svg" && bytes->rfind("<svg", 0) == 0) return *bytes;
    return std::string();
  };
  // The page shows the plots right after the headline tables, before the long per-engine and
  // per-action tables; report.md keeps them at the end.
  std::string md = reportMarkdown(r);
  const std::size_t plot_section = md.find("\n## Plots\n");
  const std::size_t engines = md.find("\n## Power breakdown per engine");
  if (plot_section != std::string::npos && engines != std::string::npos && engines < plot_section) {
    const std::size_t end = md.find("\n## ", plot_section + 1);
    const std::string section =
        md.substr(plot_section, end == std::string::npos ? end : end - plot_section);
    md.erase(plot_section, section.size());
    md.insert(engines, section);
  }
  return report::htmlPage(
      "Run report: " + (r.scenario.empty() ? std::string("(no scenario)") : r.scenario),
      report::markdownToHtml(md, pictures));
}

}  // namespace

std::string reportHtml(const RunReport& r, const std::filesystem::path& dir) {
  return reportHtml(r, dir, reportPlots(r));
}

void writeTextFile(const std::filesystem::path& path, const std::string& text) {
  output_file::OutputFile::writeFile(path.string(), text);
}

std::vector<std::filesystem::path> writeReport(const RunReport& r,
                                               const std::filesystem::path& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw std::runtime_error("cannot create " + dir.string() + ": " + ec.message());
  std::vector<std::filesystem::path> files;
  auto put = [&](const char* name, const std::string& text) {
    writeTextFile(dir / name, text);
    files.push_back(dir / name);
  };
  const std::map<std::string, std::string> plots = reportPlots(r);
  put("report.json", reportJsonText(r));
  put("report.md", reportMarkdown(r));
  put("report.html", reportHtml(r, dir, plots));
  for (const char* name : {"power_per_engine.svg", "frame_time.svg", "cache_hit_rate.svg"})
    if (const auto it = plots.find(name); it != plots.end()) put(name, it->second);
  return files;
}

}  // namespace gleanmer::power
