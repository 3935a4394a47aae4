// gleanmer-power-estimate: energy of the golden model's work under the energy tables, before the
// VP's engines exist (docs/validation.md "Energy per frame and per query from the golden model").
// It builds the map with the golden model (the same kernels the VP will run), maps its counters
// onto the activity vocabulary (gmmap_activity.h: no cache, every record access is a global-buffer
// access), and prints the dynamic energy per frame and per query coordinate by component. There
// is no timing model here: leakage and clock energy need simulated time, so they are shown only
// "at the paper's fps/cps" for the built-in scenes (an assumption, said in the output).
//   gleanmer-power-estimate [--scenario room|city|forest|FILE] [--frames N] [--set key=value]...
//                           [--queries N] [--json FILE]
#include <CLI/CLI.hpp>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <systemc>

#include "gleanmer/apps/source_options_cli.h"
#include "gleanmer/gmmap/host.h"
#include "gleanmer/gmmap/query_workload.h"
#include "gleanmer/output_file/output_file.h"
#include "gleanmer/platform/exit_codes.h"
#include "gleanmer/platform/power_architecture.h"
#include "gleanmer/power/energy_model.h"
#include "gleanmer/power/gmmap_activity.h"
#include "gleanmer/power/run_report.h"
#include "gleanmer/scenarios/source_options.h"

using namespace gleanmer;
using namespace gleanmer::power;

namespace {

nlohmann::ordered_json phaseJson(const EnergyBreakdown& b, double per) {
  nlohmann::ordered_json j;
  j["dynamic_pj_per_unit"] = b.dynamic_pj / per;
  nlohmann::ordered_json comps = nlohmann::ordered_json::object();
  for (const auto& [name, c] : b.components)
    if (c.dynamic_pj > 0) comps[name] = c.dynamic_pj / per;
  j["components_pj_per_unit"] = comps;
  nlohmann::ordered_json acts = nlohmann::ordered_json::object();
  for (const ActionEnergyLine& l : b.actions)
    if (l.count > 0)
      acts[l.component + "." + l.action] = {{"count_per_unit", l.count / per},
                                            {"pj_each", l.pj_each}};
  j["actions"] = acts;
  return j;
}

void printPhase(const char* title, const EnergyBreakdown& b, double per, const char* unit) {
  std::printf("\n%s: %.4g %s dynamic\n\n| component | %s | %% |\n|---|---|---|\n", title,
              b.dynamic_pj / per * (unit[0] == 'u' ? 1e-6 : 1e-3), unit, unit);
  for (const auto& [name, c] : b.components) {
    if (c.dynamic_pj <= 0) continue;
    std::printf("| %s | %.4g | %.1f |\n", name.c_str(),
                c.dynamic_pj / per * (unit[0] == 'u' ? 1e-6 : 1e-3),
                100 * c.dynamic_pj / b.dynamic_pj);
  }
}

}  // namespace

int sc_main(int argc, char** argv) {
  CLI::App app{"Energy of the golden model's work under the power tables (no timing model)"};
  scenarios::SourceOptions source;
  apps::addSourceOptions(app, source);
  std::vector<std::string> sets;
  std::size_t queries = 2000;
  std::string json_out;
  app.add_option("--set", sets,
                 "configuration key=value, as gleanmer-vp --set (accel.fgbg.method=segments, ...)");
  app.add_option("--queries", queries, "trajectory query coordinates (0 = none; at most 10000000)")
      ->check(CLI::Range(std::size_t{0}, gleanmer::gmmap::kMaxQueryCoordinates));
  app.add_option("--json", json_out, "also write the numbers as JSON to this file");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : gleanmer::platform::kExitBadInput;
  }
  try {
    // Checked before the model runs, not after.
    if (app.get_option("--json")->count() > 0) {
      if (const std::string p = gleanmer::output_file::outputFileProblem(json_out); !p.empty())
        throw std::invalid_argument("--json '" + json_out + "': " + p);
    }
    const Architecture arch = gleanmer::platform::architectureOfConfig("", sets);
    auto src = scenarios::openSource(source);
    gmmap::GmmapParams p = src->params();
    p.free_bases = arch.fgbg_method == FgbgMethod::kSegments
                       ? gmmap::FreeBasesMethod::kPixelRays
                       : gmmap::FreeBasesMethod::kOccupiedGaussians;
    p.free_bases_rays = arch.fgbg_rays;
    p.slope =
        arch.ss_interleave_rows == 1 ? gmmap::SlopeMode::kApproximate : gmmap::SlopeMode::kExact;
    p.number_format = arch.number_format;
    p.query_batch = arch.query_batch;
    gmmap::validateParams(p);
    gmmap::HostByteStorage storage(static_cast<std::size_t>(arch.glb_kb * 1024) * 8);
    gmmap::HostMap map(storage, src->intrinsics(), p);
    gmmap::HostMapBuilder builder(map);
    const int n = src->frameCount();
    for (int i = 0; i < n; ++i) {
      const scenarios::Frame f = src->frame(i);
      builder.integrate(f.depth, f.pose);
    }
    const EnergyTable ct = loadEnergyTable(defaultCornerFile("construction"), arch);
    const Activity ca = constructionActivity(builder.totals(), arch);
    const EnergyBreakdown cb = evaluateEnergy(ca, ct);
    const double frames = std::max(1, n);
    const gmmap::MapSize ms = map.size();
    std::printf("%s, %d frames, %s\n", scenarios::describeSource(source).c_str(), n,
                arch.toJson().dump().c_str());
    std::printf("map: %llu occupied + %llu free Gaussians, %llu R-tree entries\n",
                static_cast<unsigned long long>(ms.occupied),
                static_cast<unsigned long long>(ms.free),
                static_cast<unsigned long long>(ms.rtree_entries));
    printPhase("construction energy per frame", cb, frames, "uJ");
    nlohmann::ordered_json out;
    out["source"] = scenarios::describeSource(source);
    out["frames"] = n;
    out["architecture"] = arch.toJson();
    out["construction_per_frame"] = phaseJson(cb, frames);

    std::optional<EnergyBreakdown> qb;
    gmmap::Box3 bounds;
    if (queries > 0 && map.bounds(bounds)) {
      const std::vector<gmmap::Vec3> qs = gmmap::trajectoryQueries(bounds, queries, {});
      std::vector<gmmap::Occupancy> res(qs.size());
      gmmap::HostRegressor reg(map);
      const gmmap::StorageCounters before = map.store().counters();
      reg.queryAll(qs, arch.query_batch, res);
      gmmap::StorageCounters delta = map.store().counters();
      delta.gaussian_loads -= before.gaussian_loads;
      delta.node_loads -= before.node_loads;
      delta.bytes_read -= before.bytes_read;
      delta.gaussian_stores -= before.gaussian_stores;
      delta.node_stores -= before.node_stores;
      delta.bytes_written -= before.bytes_written;
      delta.freelist_reads -= before.freelist_reads;
      delta.freelist_writes -= before.freelist_writes;
      delta.header_writes -= before.header_writes;
      const EnergyTable qt = loadEnergyTable(defaultCornerFile("query"), arch);
      const Activity qa = queryActivity(reg.counters(), reg.rtreeCounters(), delta, arch);
      qb = evaluateEnergy(qa, qt);
      printPhase("query energy per coordinate", *qb, static_cast<double>(qs.size()), "nJ");
      out["queries"] = qs.size();
      out["query_per_coordinate"] = phaseJson(*qb, static_cast<double>(qs.size()));
    }
    // Power at the paper's throughput (an assumption: no timing model here).
    const std::string scene = source.scenario.empty() ? "room" : source.scenario;
    if (const auto paper = paperFigures(scene)) {
      Activity timed = ca;
      timed.setElapsedCycles(static_cast<Count>(frames / paper->fps * ct.corner.freq_hz));
      const EnergyBreakdown tb = evaluateEnergy(timed, ct);
      std::printf(
          "\nat the paper's %.0f fps (assumed, no timing model): construction %.3f mW "
          "(dynamic %.3f, leakage %.3f; clock not included: no residency) vs paper %.1f mW; "
          "energy per frame %.3f uJ vs paper %.2f uJ\n",
          paper->fps, tb.averageMw(), tb.dynamic_pj * 1e-12 / tb.seconds * 1e3,
          tb.leakage_pj * 1e-12 / tb.seconds * 1e3, paper->construction_mw,
          tb.totalPj() * 1e-6 / frames, paper->construction_mw / paper->fps * 1e3);
      out["at_paper_fps"] = {{"fps", paper->fps},
                             {"mw", tb.averageMw()},
                             {"paper_mw", paper->construction_mw},
                             {"uj_per_frame", tb.totalPj() * 1e-6 / frames},
                             {"paper_uj_per_frame", paper->construction_mw / paper->fps * 1e3}};
      if (qb) {
        const double nq = static_cast<double>(queries);
        // Leakage over the time the paper's cps would take (all components, idle state).
        const double seconds = nq / paper->cps;
        const EnergyTable qt = loadEnergyTable(defaultCornerFile("query"), arch);
        double leak_mw = 0;
        for (const std::string& c : qt.components())
          leak_mw += qt.findState(c, PowerState::kIdle)->leak_mw;
        const double mw = qb->dynamic_pj * 1e-12 / seconds * 1e3 + leak_mw;
        std::printf(
            "at the paper's %.0fK cps (assumed): query %.3f mW (dynamic %.3f, leakage %.3f) vs "
            "paper %.1f mW; energy per coordinate %.3f nJ vs paper %.2f nJ\n",
            paper->cps / 1e3, mw, mw - leak_mw, leak_mw, paper->query_mw,
            (qb->dynamic_pj * 1e-3 + leak_mw * 1e-3 * seconds * 1e9) / nq,
            paper->query_mw / paper->cps * 1e6);
        out["at_paper_cps"] = {
            {"cps", paper->cps},
            {"mw", mw},
            {"paper_mw", paper->query_mw},
            {"nj_per_query", (qb->dynamic_pj * 1e-3 + leak_mw * 1e-3 * seconds * 1e9) / nq},
            {"paper_nj_per_query", paper->query_mw / paper->cps * 1e6}};
      }
    }
    if (!json_out.empty())
      gleanmer::output_file::OutputFile::writeFile(json_out, out.dump(2) + "\n");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "gleanmer-power-estimate: %s\n", e.what());
    return gleanmer::platform::kExitBadInput;
  }
  return 0;
}

// The configuration is read with the platform's types, which link SystemC, whose library calls
// sc_main: main is SystemC's elaboration, without its banner.
int main(int argc, char* argv[]) {
  setenv("SC_COPYRIGHT_MESSAGE", "DISABLE", /*overwrite=*/0);
  return sc_core::sc_elab_and_sim(argc, argv);
}
