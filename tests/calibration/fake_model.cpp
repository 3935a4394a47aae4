// calibration_fake_model: stands in for `gleanmer-vp run` in the calibration tests. Its report.json
// holds the headline figures as simple analytic functions of the --set values, so a fit has a
// known answer. These functions are test fixtures, not model numbers:
//   fps = 100 * fake.lanes * fake.free * s,   construction_mw = 1 + fake.latency,
//   cps = 1e5 * fake.lanes / fake.latency * (batch >= 16 ? 5 : 1) * (cache_kb > 0 ? 4 : 1),
//   energy_per_query_nj = batch >= 16 ? 0.2 : 1,  energy_per_frame_uj = segments ? 20 : 10,
// with s = 1 for room, 0.5 city, 0.7 forest, 0.9 anything else (a TUM path), fake.free 1 unless
// set.
//   calibration_fake_model [--scenario S | --tum PATH] --out DIR [--frames N] [--config F]...
//                          [--set key=value]...
// --config files (flat {"key": value} objects) apply before the --set values, as in the VP;
// --set fake.fail=1 exits 3 without a report.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <string>

int main(int argc, char** argv) {
  std::string out, scene;
  std::map<std::string, std::string> sets, configured;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if ((a == "--out" || a == "--scenario" || a == "--tum" || a == "--frames" || a == "--config" ||
         a == "--set") &&
        i + 1 < argc) {
      const std::string v = argv[++i];
      if (a == "--out") out = v;
      if (a == "--scenario") scene = v;
      if (a == "--tum") scene = "tum:" + v;
      if (a == "--config") {
        std::ifstream in(v);
        const nlohmann::json layer = nlohmann::json::parse(in);
        for (auto it = layer.begin(); it != layer.end(); ++it) {
          if (it.key().empty() || it.key()[0] == '$') continue;
          configured[it.key()] = it->is_string() ? it->get<std::string>() : it->dump();
        }
      }
      if (a == "--set") {
        const auto eq = v.find('=');
        if (eq == std::string::npos) return 2;
        sets[v.substr(0, eq)] = v.substr(eq + 1);
      }
    } else {
      std::fprintf(stderr, "fake_model: unknown argument %s\n", a.c_str());
      return 2;
    }
  }
  if (out.empty()) return 2;
  for (const auto& [k, v] : configured)
    sets.emplace(k, v);  // a --set wins over a configuration file
  if (sets.count("fake.fail") && sets["fake.fail"] != "0") return 3;
  auto num = [&](const char* key, double def) {
    auto it = sets.find(key);
    return it == sets.end() ? def : std::stod(it->second);
  };
  const double lanes = num("fake.lanes", 2);
  const double latency = num("fake.latency", 1);
  const double free = num("fake.free", 1);
  const double batch = num("accel.regression.batch", 16);
  const double cache = num("accel.cache.size_kb", 44);
  const bool segments = sets.count("accel.fgbg.method") && sets["accel.fgbg.method"] == "segments";
  const double s = scene == "room" ? 1 : scene == "city" ? 0.5 : scene == "forest" ? 0.7 : 0.9;
  nlohmann::json r;
  r["scenario"] = scene;
  r["throughput"]["fps"] = 100 * lanes * free * s;
  r["throughput"]["cps"] = 1e5 * lanes / latency * (batch >= 16 ? 5 : 1) * (cache > 0 ? 4 : 1);
  r["throughput"]["energy_per_query_nj"] = batch >= 16 ? 0.2 : 1.0;
  r["throughput"]["energy_per_frame_uj"] = segments ? 20.0 : 10.0;
  r["power"]["construction"]["average_mw"] = 1 + latency;
  // As the VP's report: the construction energy factor is fitted on room.
  r["power"]["construction"]["calibration"]["status"] =
      scene == "room" ? "calibrated" : "predicted";
  r["power"]["query"]["average_mw"] = 5.7;
  r["map"]["buffer_bytes"] = 66 * 1024;
  r["accuracy"]["auc_ray"] = 0.96;
  r["area"]["accelerator_mm2"] = 1 + 0.1 * lanes;
  r["area"]["total_mm2"] = 2.6;
  std::filesystem::create_directories(out);
  std::ofstream(std::filesystem::path(out) / "report.json") << r.dump(2) << '\n';
  return 0;
}
