// gleanmer-scene: list, inspect, render and export scenarios and recorded sequences.

#include <spdlog/spdlog.h>
#include <unistd.h>  // isatty

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "gleanmer/apps/bad_input.h"
#include "gleanmer/apps/source_options_cli.h"
#include "gleanmer/output_file/output_file.h"
#include "gleanmer/scenarios/builtin_scenarios.h"
#include "gleanmer/scenarios/depth_colormap.h"
#include "gleanmer/scenarios/gmmap_params_json.h"
#include "gleanmer/scenarios/input_error.h"
#include "gleanmer/scenarios/png_io.h"
#include "gleanmer/scenarios/prefetch_source.h"
#include "gleanmer/scenarios/scenario.h"
#include "gleanmer/scenarios/source_options.h"
#include "gleanmer/scenarios/tartanair.h"
#include "gleanmer/scenarios/tum.h"

namespace gs = gleanmer::scenarios;
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

constexpr int kSheetColumns = 4;
constexpr int kSheetMaxTiles = 16;
constexpr int kThumbFactor = 4;

json vec(const Eigen::Vector3f& v) {
  return json::array({gs::jsonFloat(v.x()), gs::jsonFloat(v.y()), gs::jsonFloat(v.z())});
}
json num(float f) {
  return gs::jsonFloat(f);
}

json intrinsicsJson(const gleanmer::gmmap::CameraIntrinsics& k) {
  return {{"width", k.width}, {"height", k.height}, {"fx", num(k.fx)},
          {"fy", num(k.fy)},  {"cx", num(k.cx)},    {"cy", num(k.cy)}};
}

// Far end of the preview colour scale: the farthest depth of the first frame (later frames
// beyond it saturate), so indoor and outdoor previews both use the whole scale.
float previewRange(const gs::Frame& first) {
  std::uint16_t hi = 0;
  for (std::uint16_t u : first.depth.units)
    hi = std::max(hi, u);
  return std::max(0.5f, static_cast<float>(hi) / first.depth.scale);
}

const gs::Scenario* asScenario(const gs::FrameSource& src) {
  return dynamic_cast<const gs::Scenario*>(&src.innermost());
}

void cmdList() {
  for (const auto& n : gs::builtinScenarioNames()) {
    std::printf("%-8s %s\n", n.c_str(), gs::builtinScenarioDescription(n).c_str());
  }
}

void cmdInfo(const gs::SourceOptions& opts, bool as_json) {
  const auto src = gs::openSource(opts);
  json j;
  j["name"] = src->name();
  j["source"] = gs::describeSource(opts);
  j["intrinsics"] = intrinsicsJson(src->intrinsics());
  j["frames"] = src->frameCount();
  j["gmmap_params"] = gs::gmmapParamsToJson(src->params());
  const gs::Frame first = src->frame(0);
  j["depth_scale"] = num(first.depth.scale);
  const double t0 = first.timestamp_s;
  const double t1 = src->frame(src->frameCount() - 1).timestamp_s;
  j["duration_s"] = t1 - t0;
  if (const auto* sc = asScenario(*src)) {
    j["description"] = sc->description();
    j["seed"] = sc->seed();
    j["fps"] = sc->trajectory().fps();
    const auto& s = sc->sensor();
    j["sensor"] = {{"depth_scale", num(s.depth_scale)},
                   {"min_range_m", num(s.min_range_m)},
                   {"max_range_m", num(s.max_range_m)},
                   {"noise_sigma_m", num(s.noise_sigma_m)},
                   {"noise_sigma_per_m2", num(s.noise_sigma_per_m2)},
                   {"dropout_probability", num(s.dropout_probability)},
                   {"edge_threshold", num(s.edge_threshold)},
                   {"edge_dropout_probability", num(s.edge_dropout_probability)},
                   {"disparity_step_per_m2", num(s.disparity_step_per_m2)},
                   {"output_step_m", num(s.output_step_m)},
                   {"projector_baseline_m", num(s.projector_baseline_m)},
                   {"material_returns", s.material_returns},
                   {"weak_far_start_m", num(s.weak_far_start_m)},
                   {"weak_far_end_m", num(s.weak_far_end_m)},
                   {"grazing_start_deg", num(s.grazing_start_deg)},
                   {"grazing_end_deg", num(s.grazing_end_deg)},
                   {"weak_blob_px", s.weak_blob_px}};
    j["gmmap_preset"] = sc->paramsPreset();
    j["gmmap_overrides"] = sc->paramsOverrides();
  }
  if (const gs::Scene* scene = src->scene()) {
    const auto b = scene->bounds();
    j["scene"] = {{"bounds_min", vec(b.min())},
                  {"bounds_max", vec(b.max())},
                  {"primitives", scene->primitiveCount()},
                  {"ground_planes", scene->planeCount()},
                  {"bvh_nodes", scene->bvhNodeCount()}};
  }
  if (as_json) {
    std::cout << j.dump(2) << "\n";
    return;
  }
  const auto& k = src->intrinsics();
  std::printf("%s (%s)\n", src->name().c_str(), gs::describeSource(opts).c_str());
  if (j.contains("description")) {
    std::printf("  %s\n", j["description"].get<std::string>().c_str());
  }
  std::printf("  camera      %dx%d, fx %.2f fy %.2f cx %.2f cy %.2f, depth scale %g units/m\n",
              k.width, k.height, static_cast<double>(k.fx), static_cast<double>(k.fy),
              static_cast<double>(k.cx), static_cast<double>(k.cy),
              static_cast<double>(first.depth.scale));
  std::printf("  frames      %d over %.2f s\n", src->frameCount(), t1 - t0);
  if (j.contains("sensor")) {
    const auto& s = j["sensor"];
    std::printf(
        "  sensor      range %.2f-%.2f m, noise %.4f m + %.4f/m * z^2, dropout %.3f, "
        "edge dropout %.2f at %.2f z jumps\n",
        s["min_range_m"].get<double>(), s["max_range_m"].get<double>(),
        s["noise_sigma_m"].get<double>(), s["noise_sigma_per_m2"].get<double>(),
        s["dropout_probability"].get<double>(), s["edge_dropout_probability"].get<double>(),
        s["edge_threshold"].get<double>());
    if (s["disparity_step_per_m2"].get<double>() > 0.0 || s["projector_baseline_m"] != 0.0 ||
        s["weak_far_end_m"].get<double>() > 0.0 || s["grazing_end_deg"].get<double>() > 0.0 ||
        s["material_returns"].get<bool>()) {
      std::printf(
          "  structured  disparity step %.2e z^2 m, output step %.4f m, projector baseline "
          "%.3f m; weak returns: far %.1f-%.1f m, grazing %.0f-%.0f deg, materials %s\n",
          s["disparity_step_per_m2"].get<double>(), s["output_step_m"].get<double>(),
          s["projector_baseline_m"].get<double>(), s["weak_far_start_m"].get<double>(),
          s["weak_far_end_m"].get<double>(), s["grazing_start_deg"].get<double>(),
          s["grazing_end_deg"].get<double>(), s["material_returns"].get<bool>() ? "on" : "off");
    }
  }
  if (j.contains("scene")) {
    const auto& s = j["scene"];
    std::printf("  scene       bounds %s .. %s, %zu primitives, %zu ground planes\n",
                s["bounds_min"].dump().c_str(), s["bounds_max"].dump().c_str(),
                s["primitives"].get<std::size_t>(), s["ground_planes"].get<std::size_t>());
  }
  if (j.contains("gmmap_preset")) {
    std::printf("  gmmap       preset %s, overrides %s\n",
                j["gmmap_preset"].get<std::string>().c_str(), j["gmmap_overrides"].dump().c_str());
  }
  std::printf("  parameters  %s\n", j["gmmap_params"].dump().c_str());
}

struct FrameStats {
  double valid_fraction = 0.0;
  double min_m = 0.0, max_m = 0.0, mean_m = 0.0;
};

FrameStats statsOf(const gleanmer::gmmap::RawDepthImage& img) {
  FrameStats s;
  std::size_t valid = 0;
  std::uint16_t lo = 65535, hi = 0;
  double sum = 0.0;
  for (std::uint16_t u : img.units) {
    if (u == 0) continue;
    ++valid;
    lo = std::min(lo, u);
    hi = std::max(hi, u);
    sum += u;
  }
  s.valid_fraction = img.units.empty() ? 0.0 : static_cast<double>(valid) / img.units.size();
  if (valid > 0) {
    s.min_m = lo / static_cast<double>(img.scale);
    s.max_m = hi / static_cast<double>(img.scale);
    s.mean_m = sum / static_cast<double>(valid) / static_cast<double>(img.scale);
  }
  return s;
}

void cmdRender(const gs::SourceOptions& opts, const std::string& out, int every, bool save_depth) {
  // The next frames render on a second thread while this one writes images and statistics.
  const auto src = gs::prefetch(gs::openSource(opts));
  const auto start = std::chrono::steady_clock::now();
  gs::Frame probe = src->frame(0);
  const float depth_scale = probe.depth.scale;
  const int n = src->frameCount();
  if (every <= 0) every = std::max(1, (n + kSheetMaxTiles - 1) / kSheetMaxTiles);
  const int tiles = std::min(kSheetMaxTiles, (n + every - 1) / every);
  const float range = previewRange(probe);
  fs::create_directories(out);
  if (save_depth) fs::create_directories(fs::path(out) / "depth");

  const int tw = std::max(1, probe.depth.width / kThumbFactor);
  const int th = std::max(1, probe.depth.height / kThumbFactor);
  const int cols = std::min(kSheetColumns, tiles);
  const int rows = (tiles + cols - 1) / cols;
  std::vector<std::uint8_t> sheet(static_cast<std::size_t>(cols * tw) * (rows * th) * 3, 0);

  json frames = json::array();
  double valid_sum = 0.0, mean_sum = 0.0;
  double lo = 0.0, hi = 0.0;
  bool any = false;
  for (int i = 0; i < n; ++i) {
    const gs::Frame f = i == 0 ? std::move(probe) : src->frame(i);
    const FrameStats s = statsOf(f.depth);
    Eigen::Quaternionf q(f.pose.rotation);
    q.normalize();
    if (q.w() < 0.0f) q.coeffs() = -q.coeffs();
    frames.push_back(
        {{"index", f.index},
         {"timestamp_s", f.timestamp_s},
         {"position", vec(f.pose.translation)},
         {"quaternion_xyzw", json::array({num(q.x()), num(q.y()), num(q.z()), num(q.w())})},
         {"valid_fraction", s.valid_fraction},
         {"min_m", s.min_m},
         {"max_m", s.max_m},
         {"mean_m", s.mean_m}});
    valid_sum += s.valid_fraction;
    mean_sum += s.mean_m;
    if (s.valid_fraction > 0.0) {
      lo = any ? std::min(lo, s.min_m) : s.min_m;
      hi = any ? std::max(hi, s.max_m) : s.max_m;
      any = true;
    }
    if (i == 0) {
      gs::writePngRgb8((fs::path(out) / "depth_preview.png").string(), f.depth.width,
                       f.depth.height, gs::colourMapDepth(f.depth, range));
    }
    if (i % every == 0 && i / every < tiles) {
      int w, h;
      const auto thumb = gs::colourMapDepthThumbnail(f.depth, range, kThumbFactor, w, h);
      const int tile = i / every;
      const int ox = (tile % cols) * tw;
      const int oy = (tile / cols) * th;
      for (int y = 0; y < std::min(h, th); ++y) {
        std::copy_n(&thumb[static_cast<std::size_t>(y) * w * 3], std::min(w, tw) * 3,
                    &sheet[(static_cast<std::size_t>(oy + y) * cols * tw + ox) * 3]);
      }
    }
    if (save_depth) {
      char name[64];
      std::snprintf(name, sizeof name, "%06d.png", i);
      gs::writePng16((fs::path(out) / "depth" / name).string(), f.depth.width, f.depth.height,
                     f.depth.units);
    }
  }
  gs::writePngRgb8((fs::path(out) / "contact_sheet.png").string(), cols * tw, rows * th, sheet);

  json summary;
  summary["source"] = gs::describeSource(opts);
  summary["name"] = src->name();
  summary["intrinsics"] = intrinsicsJson(src->intrinsics());
  summary["depth_scale"] = num(depth_scale);
  summary["frames"] = n;
  summary["contact_sheet"] = {
      {"every", every}, {"tiles", tiles}, {"columns", cols}, {"thumbnail_factor", kThumbFactor}};
  summary["preview_range_m"] = num(range);
  summary["gmmap_params"] = gs::gmmapParamsToJson(src->params());
  if (const gs::Scene* scene = src->scene()) {
    const auto b = scene->bounds();
    summary["scene"] = {{"bounds_min", vec(b.min())},
                        {"bounds_max", vec(b.max())},
                        {"primitives", scene->primitiveCount()}};
  }
  summary["totals"] = {{"mean_valid_fraction", n ? valid_sum / n : 0.0},
                       {"mean_depth_m", n ? mean_sum / n : 0.0},
                       {"min_depth_m", lo},
                       {"max_depth_m", hi}};
  summary["per_frame"] = std::move(frames);
  gleanmer::output_file::OutputFile::writeFile((fs::path(out) / "summary.json").string(),
                                               summary.dump(1) + "\n");

  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const auto& k = src->intrinsics();
  std::printf("gleanmer-scene: rendered %d frames of '%s' (%dx%d) in %.2f s (%.1f ms/frame)\n", n,
              src->name().c_str(), k.width, k.height, wall_s, 1e3 * wall_s / n);
  std::printf("  valid pixels %.1f%% on average, depth %.2f-%.2f m (mean %.2f m)\n",
              100.0 * valid_sum / n, lo, hi, mean_sum / n);
  std::printf(
      "  outputs in %s/: depth_preview.png (frame 0), contact_sheet.png (every %d%s "
      "frame), summary.json%s\n",
      out.c_str(), every, every == 1 ? "st" : "th", save_depth ? ", depth/*.png" : "");
}

// Frames between progress lines when stderr is not a terminal (logs stay short).
constexpr int kProgressEvery = 100;

void cmdExport(const gs::SourceOptions& opts, const std::string& format, const std::string& out) {
  // The next frames render on other threads while this one writes files (same bytes either way).
  const auto src = gs::prefetch(gs::openSource(opts));
  const auto t0 = std::chrono::steady_clock::now();
  const bool terminal = isatty(fileno(stderr)) != 0;
  const gs::ExportProgress progress = [&](int done, int total) {
    if (terminal) {
      std::fprintf(stderr, "\rgleanmer-scene: export frame %d/%d", done, total);
      if (done == total) std::fputc('\n', stderr);
    } else if (done % kProgressEvery == 0 && done < total) {
      std::fprintf(stderr, "gleanmer-scene: export frame %d/%d\n", done, total);
    }
    std::fflush(stderr);
  };
  if (format == "tum") {
    gs::writeTum(*src, out, -1, progress);
  } else {
    gs::writeTartanAir(*src, out, -1, progress);
  }
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("gleanmer-scene: exported %d frames of '%s' in %s layout to %s/ (%.1f s)\n",
              src->frameCount(), src->name().c_str(), format.c_str(), out.c_str(), s);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "gleanmer-scene: scenarios (scene + trajectory + sensor) and recorded depth "
      "sequences for Gleanmer VP. See docs/scenarios.md."};
  app.require_subcommand(1);
  app.fallthrough();  // --log-level also after the subcommand
  std::string log_level = "warn";
  app.add_option("--log-level", log_level, "Log level: trace|debug|info|warn|error|off")
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error", "off"}))
      ->capture_default_str();

  app.add_subcommand("list", "List the built-in scenarios with a one-line description");

  gs::SourceOptions info_opts;
  bool info_json = false;
  auto* info = app.add_subcommand("info",
                                  "Show intrinsics, frames, scene bounds and GMMap "
                                  "parameters of a scenario or sequence");
  gleanmer::apps::addSourceOptions(*info, info_opts);
  info->add_flag("--json", info_json, "Print JSON instead of text");

  gs::SourceOptions render_opts;
  std::string render_out;
  int every = 0;
  bool save_depth = false;
  auto* render = app.add_subcommand(
      "render",
      "Render (or read) the frames; write depth_preview.png (frame 0, colour-mapped), "
      "contact_sheet.png and summary.json (per-frame statistics) into --out");
  gleanmer::apps::addSourceOptions(*render, render_opts);
  render->add_option("--out", render_out, "Output folder (created)")->required();
  render
      ->add_option("--every", every,
                   "Contact sheet: every K-th frame (default: spread 16 tiles over the frames)")
      ->check(CLI::PositiveNumber);
  render->add_flag("--save-depth", save_depth,
                   "Also write every frame as a 16-bit PNG into --out/depth/");

  gs::SourceOptions export_opts;
  std::string export_out;
  std::string format;
  auto* exp = app.add_subcommand("export",
                                 "Write the frames in the TUM RGB-D layout (depth/, rgb/ as the "
                                 "depth colour map, depth.txt, rgb.txt, associations.txt, "
                                 "groundtruth.txt) or the TartanAir layout, plus gleanmer.json "
                                 "(for other mapping tools, or to read back with "
                                 "--tum/--tartanair); progress on stderr");
  gleanmer::apps::addSourceOptions(*exp, export_opts);
  exp->add_option("--format", format, "Layout: tum|tartanair")
      ->required()
      ->check(CLI::IsMember({"tum", "tartanair"}));
  exp->add_option("--out", export_out, "Output folder (created)")->required();

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --version and the like
    // One line, like every other error of the tool.
    std::fprintf(stderr, "gleanmer-scene: error: %s (see --help)\n", e.what());
    return gleanmer::apps::kExitBadInput;
  }
  spdlog::set_level(spdlog::level::from_str(log_level));
  spdlog::set_pattern("gleanmer-scene: %l: %v");

  try {
    // Output folders are checked before anything is rendered.
    for (const auto& [sub, out] : {std::pair{render, &render_out}, std::pair{exp, &export_out}}) {
      if (!sub->parsed()) continue;
      if (const std::string p = gleanmer::output_file::outputFolderProblem(*out); !p.empty())
        throw gs::InputError("--out '" + *out + "': " + p);
    }
    if (app.got_subcommand("list")) cmdList();
    if (info->parsed()) cmdInfo(info_opts, info_json);
    if (render->parsed()) cmdRender(render_opts, render_out, every, save_depth);
    if (exp->parsed()) cmdExport(export_opts, format, export_out);
  } catch (const std::exception& e) {
    std::string msg = e.what();
    std::replace(msg.begin(), msg.end(), '\n', ' ');
    std::fprintf(stderr, "gleanmer-scene: error: %s\n", msg.c_str());
    return gleanmer::apps::kExitBadInput;
  }
  return 0;
}
