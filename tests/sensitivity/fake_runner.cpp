// sensitivity_fake_runner: stands in for `gleanmer-vp run` in the sensitivity tests. It writes a
// report.json whose headline figures are simple functions of its --set values (test fixtures,
// not model numbers), so every change of a sensitivity point is known exactly:
//   fps = 25 t.a, cps = 1000 (1 + (t.b - 1) / 10), construction_mw = 10 + t.c,
//   query_mw = 5 t.b, accelerator_mm2 = 1 + 0.1 t.a   (defaults t.a 4, t.b 1, t.c 10)
// With t.f above 10 it exits 3 without a report (a failed point).
//   sensitivity_fake_runner --out DIR [--scenario S] [--frames N] [--set key=value]...
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <string>

int main(int argc, char** argv) {
  std::string out;
  std::map<std::string, std::string> sets;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if ((a == "--out" || a == "--scenario" || a == "--frames") && i + 1 < argc) {
      if (a == "--out") out = argv[i + 1];
      ++i;
    } else if (a == "--set" && i + 1 < argc) {
      const std::string s = argv[++i];
      const auto eq = s.find('=');
      if (eq == std::string::npos) {
        std::fprintf(stderr, "fake_runner: bad --set %s\n", s.c_str());
        return 2;
      }
      sets[s.substr(0, eq)] = s.substr(eq + 1);
    } else {
      std::fprintf(stderr, "fake_runner: unknown argument %s\n", a.c_str());
      return 2;
    }
  }
  if (out.empty()) {
    std::fprintf(stderr, "fake_runner: --out is required\n");
    return 2;
  }
  const auto num = [&](const char* key, double def) {
    const auto it = sets.find(key);
    return it == sets.end() ? def : std::stod(it->second);
  };
  if (num("t.f", 10) > 10) return 3;
  const double a = num("t.a", 4), b = num("t.b", 1), c = num("t.c", 10);
  nlohmann::json r;
  r["report_format"] = "gleanmer-run-report/1";
  r["throughput"] = {{"fps", 25 * a}, {"cps", 1000 * (1 + (b - 1) / 10)}};
  r["power"] = {{"construction", {{"average_mw", 10 + c}}}, {"query", {{"average_mw", 5 * b}}}};
  r["area"] = {{"accelerator_mm2", 1 + 0.1 * a}};
  std::filesystem::create_directories(out);
  std::ofstream(std::filesystem::path(out) / "report.json") << r.dump(2) << '\n';
  return 0;
}
