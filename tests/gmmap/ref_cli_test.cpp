// gleanmer-ref end to end: runs the tool on a few frames of the built-in room, checks the JSON
// report, the PNG and the map file, and the errors and exit codes of bad input.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "gleanmer/scenarios/png_io.h"

#ifndef GLEANMER_REF_PATH
#error "GLEANMER_REF_PATH must name the gleanmer-ref binary"
#endif

namespace {

namespace fs = std::filesystem;

constexpr int kExitBadInput = 120;  // every tool's bad-input code (gleanmer/apps/bad_input.h)

struct CliRun {
  int exit_code = -1;
  std::string out;  // stdout + stderr
};

CliRun runTool(const std::string& args) {
  const std::string cmd = std::string(GLEANMER_REF_PATH) + " " + args + " 2>&1";
  CliRun r;
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return r;
  std::array<char, 4096> buf{};
  while (fgets(buf.data(), buf.size(), p))
    r.out += buf.data();
  const int status = pclose(p);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

fs::path tempDir(const std::string& name) {
  const fs::path d =
      fs::temp_directory_path() / ("gleanmer_ref_test_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

const std::string kSmall =
    "--scenario room --frames 3 --queries 2000 --auc-frames 2 --auc-stride 16";

TEST(GleanmerRef, LogLinesNeverMixIntoTheJson) {
  // stdout alone (stderr dropped): debug logging prints a line per frame, on stderr.
  const std::string cmd = std::string(GLEANMER_REF_PATH) +
                          " --scenario room --frames 2 --no-accuracy --queries 0 --json"
                          " --log-level debug 2>/dev/null";
  FILE* p = popen(cmd.c_str(), "r");
  ASSERT_NE(p, nullptr);
  std::string out;
  std::array<char, 4096> buf{};
  while (fgets(buf.data(), buf.size(), p))
    out += buf.data();
  ASSERT_EQ(pclose(p), 0) << out;
  EXPECT_EQ(out.find("gleanmer-ref: debug"), std::string::npos) << out;
  EXPECT_EQ(nlohmann::json::parse(out)["frames"], 2);
}

TEST(GleanmerRef, ReportsMapSizeAccuracySpeedAndWritesOutputs) {
  const fs::path d = tempDir("report");
  const CliRun r =
      runTool(kSmall + " --json --out " + d.string() + " --save-map " + (d / "m.glmap").string());
  ASSERT_EQ(r.exit_code, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["frames"], 3);
  EXPECT_GT(j["map"]["occupied_gaussians"].get<int>(), 0);
  EXPECT_GT(j["map"]["free_gaussians"].get<int>(), 0);
  const auto& metric = j["map"]["metric"];
  EXPECT_EQ(metric["gaussian_bytes"].get<int>(), 88 * (j["map"]["occupied_gaussians"].get<int>() +
                                                       j["map"]["free_gaussians"].get<int>()));
  EXPECT_EQ(metric["rtree_bytes"].get<int>(), 40 * j["map"]["rtree_entries"].get<int>());
  EXPECT_EQ(j["map"]["records"]["float32"]["gaussian_record_bytes"], 44);
  EXPECT_EQ(j["map"]["records"]["float19"]["gaussian_record_bytes"], 37);
  EXPECT_GT(j["accuracy"]["ray_labels"]["auc"].get<double>(), 0.8);
  EXPECT_FALSE(j["accuracy"]["exact_labels"].is_null());
  EXPECT_GT(j["speed"]["construction_fps"].get<double>(), 0.0);
  EXPECT_GT(j["speed"]["query"]["cps_batch"].get<double>(), 0.0);
  // The navigation-like workload by default (decision 0024): PRM*'s k for 512 candidates, and
  // the work per coordinate the report breaks down.
  const auto& q = j["speed"]["query"];
  EXPECT_EQ(q["workload"]["mode"], "explored");
  EXPECT_EQ(q["workload"]["nearest_k"], 23);
  EXPECT_EQ(q["workload"]["fraction"], "volume");
  EXPECT_GT(q["evaluations_per_coordinate"].get<double>(), 0.0);
  EXPECT_GT(q["gaussians_fetched_per_batch"].get<double>(),
            q["gaussians_fetched_per_coordinate_batch"].get<double>());
  const double by_free = q["evaluations_per_coordinate_by_class"]["free"].get<double>();
  EXPECT_GT(by_free, 0.0);
  const auto& bo = j["map"]["box_overlap"];
  EXPECT_GT(bo["bounds_m3"].get<double>(), 0.0);
  EXPECT_NEAR(bo["free_per_point"].get<double>(),
              bo["free_box_m3"].get<double>() / bo["bounds_m3"].get<double>(), 1e-9);
  EXPECT_TRUE(j["speed"]["stage_ms_per_frame"].contains("generation"));
  EXPECT_GT(j["counters"]["decode"]["pixels"].get<long>(), 0);
  EXPECT_TRUE(fs::exists(d / "report.json"));
  // The cross-section uses the Fig. 9 scale: red occupied, yellow unexplored, blue free.
  int w = 0, h = 0;
  const auto rgb = gleanmer::scenarios::readPngRgb8((d / "cross_section.png").string(), w, h);
  const auto& cs = j["outputs"]["cross_section"];
  EXPECT_EQ(w, cs["width"].get<int>());
  EXPECT_EQ(h, cs["height"].get<int>());
  long red = 0, yellow = 0, blue = 0;
  for (std::size_t i = 0; i + 2 < rgb.size(); i += 3) {
    const int cr = rgb[i], cg = rgb[i + 1], cb = rgb[i + 2];
    red += cr > 200 && cg < 60 && cb == 0;
    yellow += cr == 255 && cg == 255 && cb == 0;
    blue += cr < 60 && cg < 60 && cb > 200;
  }
  EXPECT_GT(red, 0);
  EXPECT_GT(yellow, 0);
  EXPECT_GT(blue, 0);
  EXPECT_EQ(cs["pixels_occupied"].get<long>() + cs["pixels_free"].get<long>() +
                cs["pixels_unexplored"].get<long>(),
            static_cast<long>(w) * h);
  EXPECT_GT(fs::file_size(d / "m.glmap"), 100u);

  // The saved map loads back with the same content.
  const CliRun l =
      runTool("--load-map " + (d / "m.glmap").string() + " --no-accuracy --queries 1000 --json");
  ASSERT_EQ(l.exit_code, 0) << l.out;
  const auto k = nlohmann::json::parse(l.out);
  EXPECT_EQ(k["map"]["occupied_gaussians"], j["map"]["occupied_gaussians"]);
  EXPECT_EQ(k["map"]["free_gaussians"], j["map"]["free_gaussians"]);
  EXPECT_EQ(k["map"]["rtree_entries"], j["map"]["rtree_entries"]);
  EXPECT_EQ(k["map"]["arena"]["live_bytes"], j["map"]["arena"]["live_bytes"]);
  fs::remove_all(d);
}

TEST(GleanmerRef, ChipOptionsAreSwitchable) {
  const CliRun r =
      runTool(kSmall +
              " --json --no-accuracy --free-bases occupied-gaussians --free-bases-rays 6"
              " --slope approximate --number-format float19 --query-batch 8");
  ASSERT_EQ(r.exit_code, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["params"]["free_bases"], "occupied-gaussians");
  EXPECT_EQ(j["params"]["free_bases_rays"], 6);
  EXPECT_EQ(j["params"]["slope"], "approximate");
  EXPECT_EQ(j["params"]["number_format"], "float19");
  EXPECT_EQ(j["speed"]["query"]["batch"], 8);
  EXPECT_EQ(j["counters"]["ss"]["basis_updates"], 0);  // no per-pixel bases with occupied-gaussians
  EXPECT_GT(j["counters"]["free_space"]["rays_sampled"].get<long>(), 0);
}

TEST(GleanmerRef, BadInputGivesAOneLineErrorAndNonZeroExit) {
  const fs::path d = tempDir("bad");
  // A truncated map file.
  const CliRun s = runTool("--scenario room --frames 3 --no-accuracy --queries 0 --save-map " +
                           (d / "m.glmap").string());
  ASSERT_EQ(s.exit_code, 0) << s.out;
  const auto size = fs::file_size(d / "m.glmap");
  fs::resize_file(d / "m.glmap", size / 2);
  CliRun r = runTool("--load-map " + (d / "m.glmap").string() + " --no-accuracy");
  EXPECT_EQ(r.exit_code, kExitBadInput);
  EXPECT_NE(r.out.find("truncated"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("m.glmap"), std::string::npos) << r.out;
  // Wrong magic.
  std::ofstream(d / "junk.glmap") << "not a map file at all, just text";
  r = runTool("--load-map " + (d / "junk.glmap").string() + " --no-accuracy");
  EXPECT_EQ(r.exit_code, kExitBadInput);
  EXPECT_NE(r.out.find("wrong magic"), std::string::npos) << r.out;
  // Missing file, unknown scenario, bad option value.
  r = runTool("--load-map " + (d / "missing.glmap").string() + " --no-accuracy");
  EXPECT_EQ(r.exit_code, kExitBadInput);
  EXPECT_NE(r.out.find("cannot open"), std::string::npos) << r.out;
  r = runTool("--scenario no_such_scenario --frames 1");
  EXPECT_EQ(r.exit_code, kExitBadInput) << r.out;
  // A CLI11 parse error (a value its check refuses) is the same bad-input code.
  r = runTool("--scenario room --frames 1 --number-format float16");
  EXPECT_EQ(r.exit_code, kExitBadInput) << r.out;
  // A query count above the documented limit is refused before anything is allocated.
  r = runTool("--scenario room --frames 1 --queries 4000000000");
  EXPECT_EQ(r.exit_code, kExitBadInput) << r.out;
  EXPECT_NE(r.out.find("--queries"), std::string::npos) << r.out;
  // A map that does not fit the capacity: buffer full, exit 3.
  r = runTool("--scenario room --frames 3 --no-accuracy --queries 0 --capacity-kb 1");
  EXPECT_EQ(r.exit_code, 3) << r.out;
  EXPECT_NE(r.out.find("buffer full"), std::string::npos) << r.out;
  fs::remove_all(d);
}

// Output paths are refused before the map is built; a failed write names the file, leaves none.
TEST(GleanmerRef, BadOutputPathsAreRefusedBeforeTheMapIsBuilt) {
  const fs::path d = tempDir("out_paths");
  const std::string missing = (d / "missing" / "m.glmap").string();
  CliRun r = runTool(kSmall + " --out " + (d / "out").string() + " --save-map " + missing);
  EXPECT_EQ(r.exit_code, kExitBadInput) << r.out;
  EXPECT_NE(r.out.find("--save-map " + missing + ": the folder " + (d / "missing").string() +
                       " does not exist"),
            std::string::npos)
      << r.out;
  EXPECT_EQ(r.out.find("frames"), std::string::npos) << "the map was built first:\n" << r.out;
  EXPECT_FALSE(fs::exists(d / "out"));
  r = runTool(kSmall + " --out ''");
  EXPECT_EQ(r.exit_code, kExitBadInput) << r.out;
  EXPECT_NE(r.out.find("--out: the path is empty"), std::string::npos) << r.out;
  r = runTool("--scenario room --frames 2 --no-accuracy --queries 0 --save-map /dev/full");
  EXPECT_EQ(r.exit_code, kExitBadInput) << r.out;
  EXPECT_NE(r.out.find("/dev/full: cannot write: No space left on device"), std::string::npos)
      << r.out;
  EXPECT_TRUE(fs::is_empty(d));
  fs::remove_all(d);
}

TEST(GleanmerRef, BadScenarioJsonGivesAOneLineErrorNamingTheFile) {
  const fs::path d = tempDir("bad_json");
  // 100000 levels of gmmap.overrides used to overflow the stack while the value was copied.
  std::string deep = "{\"gmmap\": {\"overrides\": ";
  for (int i = 0; i < 100000; ++i)
    deep += "{\"a\":";
  deep += "1" + std::string(100000, '}') + "}}";
  std::ofstream(d / "deep.json") << deep;
  CliRun r = runTool("--scenario " + (d / "deep.json").string() + " --frames 1");
  EXPECT_EQ(r.exit_code, kExitBadInput) << r.out;
  EXPECT_NE(r.out.find("deep.json: invalid JSON: nested deeper than 64"), std::string::npos)
      << r.out;
  std::ofstream(d / "dup.json") << R"({"sensor": {"fx": 50, "fx": 500}})";
  r = runTool("--scenario " + (d / "dup.json").string() + " --frames 1");
  EXPECT_EQ(r.exit_code, kExitBadInput) << r.out;
  EXPECT_NE(r.out.find("dup.json: invalid JSON: duplicate key 'fx' in sensor"), std::string::npos)
      << r.out;
  std::ofstream(d / "big.json") << R"({"frames": 1e400})";
  r = runTool("--scenario " + (d / "big.json").string() + " --frames 1");
  EXPECT_EQ(r.exit_code, kExitBadInput) << r.out;
  EXPECT_NE(r.out.find("big.json: invalid JSON: byte "), std::string::npos) << r.out;
  fs::remove_all(d);
}

TEST(GleanmerRef, LoadMapRefusesFilesThatAreNotRegularFiles) {
  const fs::path d = tempDir("special");
  // A character device that never ends: refused before a byte is read.
  CliRun r = runTool("--load-map /dev/zero --no-accuracy");
  EXPECT_EQ(r.exit_code, kExitBadInput) << r.out;
  EXPECT_NE(r.out.find("/dev/zero: not a regular file (a character device)"), std::string::npos)
      << r.out;
  // A FIFO without a writer: opening it must not wait for one.
  const fs::path fifo = d / "map.fifo";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  r = runTool("--load-map " + fifo.string() + " --no-accuracy");
  EXPECT_EQ(r.exit_code, kExitBadInput) << r.out;
  EXPECT_NE(r.out.find(fifo.string() + ": not a regular file (a FIFO)"), std::string::npos)
      << r.out;
  // A directory: an input error naming it, not an internal error.
  r = runTool("--load-map " + d.string() + " --no-accuracy");
  EXPECT_EQ(r.exit_code, kExitBadInput) << r.out;
  EXPECT_NE(r.out.find(d.string() + ": not a regular file (a directory)"), std::string::npos)
      << r.out;
  EXPECT_EQ(r.out.find("internal error"), std::string::npos) << r.out;
  // A (sparse) regular file larger than any map file: refused by its size, nothing allocated.
  const fs::path big = d / "big.glmap";
  std::ofstream(big).put('G');
  fs::resize_file(big, 3ull << 30);
  r = runTool("--load-map " + big.string() + " --no-accuracy");
  EXPECT_EQ(r.exit_code, kExitBadInput) << r.out;
  EXPECT_NE(r.out.find("more than a map file can be"), std::string::npos) << r.out;
  fs::remove_all(d);
}

TEST(GleanmerRef, LoadMapAcceptsTheGoldenMaps) {
  // Every map a normal run saves passes the structure checks (both number formats).
  const fs::path d = tempDir("golden");
  for (const std::string opts : {"", " --number-format float19 --slope approximate"}) {
    const CliRun s = runTool("--scenario room --frames 10 --no-accuracy --queries 0" + opts +
                             " --save-map " + (d / "m.glmap").string());
    ASSERT_EQ(s.exit_code, 0) << s.out;
    const CliRun l = runTool("--load-map " + (d / "m.glmap").string() + " --no-accuracy");
    EXPECT_EQ(l.exit_code, 0) << opts << ": " << l.out;
  }
  fs::remove_all(d);
}

TEST(GleanmerRef, OctomapBaselineIsReportedBesideGmmap) {
  const CliRun g = runTool(kSmall + " --json");
  ASSERT_EQ(g.exit_code, 0) << g.out;
  const CliRun r = runTool(kSmall + " --json --baseline octomap --resolution 0.05,0.10");
  ASSERT_EQ(r.exit_code, 0) << r.out;
  const auto jg = nlohmann::json::parse(g.out);
  const auto j = nlohmann::json::parse(r.out);
  // GMMap's map and accuracy do not change with a baseline beside it.
  EXPECT_EQ(j["map"], jg["map"]);
  EXPECT_EQ(j["accuracy"], jg["accuracy"]);
  EXPECT_FALSE(jg.contains("octomap_baseline"));
  const auto& ob = j["octomap_baseline"];
  EXPECT_NEAR(ob["sensor_model"]["prob_hit"].get<double>(), 0.7, 1e-6);  // float log-odds
  EXPECT_NEAR(ob["sensor_model"]["prob_miss"].get<double>(), 0.4, 1e-6);
  EXPECT_EQ(ob["unknown_occupancy"], 0.5);
  ASSERT_EQ(ob["maps"].size(), 2u);
  for (const auto& m : ob["maps"]) {
    EXPECT_EQ(m["frames"], 3);
    EXPECT_GT(m["points_inserted"].get<double>(), 0.0);
    EXPECT_GT(m["map"]["memory_usage_bytes"].get<double>(), 0.0);
    EXPECT_GT(m["map"]["bt_bytes"].get<double>(), 0.0);
    EXPECT_GT(m["map"]["ot_bytes"].get<double>(), m["map"]["bt_bytes"].get<double>());
    EXPECT_GT(m["map"]["nodes"].get<double>(), m["map"]["leaf_nodes"].get<double>());
    EXPECT_GT(m["speed"]["construction_fps"].get<double>(), 0.0);
    EXPECT_EQ(m["speed"]["query"]["coordinates"], 2000);
    EXPECT_GT(m["speed"]["query"]["cps_single"].get<double>(), 0.0);
    // Scored on GMMap's labels: the same counts, an AUC better than chance.
    for (const char* kind : {"ray_labels", "exact_labels"}) {
      EXPECT_EQ(m["accuracy"][kind]["labels"], j["accuracy"][kind]["labels"]) << kind;
      const double auc = m["accuracy"][kind]["auc"].get<double>();
      EXPECT_GT(auc, 0.5) << kind;
      EXPECT_LE(auc, 1.0) << kind;
    }
    EXPECT_DOUBLE_EQ(m["over_gmmap"]["memory_usage_over_metric"].get<double>(),
                     m["map"]["memory_usage_bytes"].get<double>() /
                         j["map"]["metric"]["total_bytes"].get<double>());
  }
  const auto& fine = ob["maps"][0];
  const auto& coarse = ob["maps"][1];
  EXPECT_DOUBLE_EQ(fine["resolution_m"].get<double>(), 0.05);
  EXPECT_DOUBLE_EQ(coarse["resolution_m"].get<double>(), 0.1);
  EXPECT_GT(fine["map"]["memory_usage_bytes"].get<double>(),
            coarse["map"]["memory_usage_bytes"].get<double>());
  EXPECT_GT(fine["map"]["bt_bytes"].get<double>(), coarse["map"]["bt_bytes"].get<double>());
  // The table has one OctoMap column per resolution.
  const CliRun t = runTool(kSmall + " --baseline octomap --resolution 0.05,0.10");
  ASSERT_EQ(t.exit_code, 0) << t.out;
  EXPECT_NE(t.out.find("OctoMap 0.05 m"), std::string::npos) << t.out;
  EXPECT_NE(t.out.find("OctoMap 0.1 m"), std::string::npos) << t.out;
  EXPECT_NE(t.out.find("ROC-AUC ray labels"), std::string::npos) << t.out;
}

TEST(GleanmerRef, OctomapBaselineRefusesBadResolutionsAndOutgrownBudgets) {
  for (const std::string bad :
       {"0", "-0.05", "abc", "0.05x", "nan", "0.0005", "20", "0.005", "0.05,", ",0.1", "''"}) {
    const CliRun r = runTool("--scenario room --frames 1 --baseline octomap --resolution " + bad);
    EXPECT_EQ(r.exit_code, kExitBadInput) << bad << ": " << r.out;
    EXPECT_NE(r.out.find("error: --resolution"), std::string::npos) << bad << ": " << r.out;
    EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << bad << ": " << r.out;
  }
  // Only with the baseline, and never on a loaded map (the octree needs the frames).
  CliRun r = runTool("--scenario room --frames 1 --resolution 0.05");
  EXPECT_EQ(r.exit_code, kExitBadInput) << r.out;
  r = runTool("--baseline octomap --load-map m.glmap");
  EXPECT_EQ(r.exit_code, kExitBadInput) << r.out;
  r = runTool("--scenario room --frames 1 --baseline gmmap");
  EXPECT_EQ(r.exit_code, kExitBadInput) << r.out;
  // An octree beyond its node budget stops the run with exit 3 (the map does not fit).
  r = runTool("--scenario room --frames 2 --no-accuracy --queries 0 --baseline octomap "
              "--octomap-max-nodes 1000");
  EXPECT_EQ(r.exit_code, 3) << r.out;
  EXPECT_NE(r.out.find("frame 0: the OctoMap baseline at 0.05"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("beyond its budget of 1000"), std::string::npos) << r.out;
}

}  // namespace
