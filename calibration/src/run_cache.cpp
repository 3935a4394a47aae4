#include "gleanmer/calibration/run_cache.h"

#include <map>
#include <ostream>

namespace gleanmer::calibration {

RunCache::RunCache(RunnerSetup setup, const std::filesystem::path& dir)
    : setup_(std::move(setup)), dir_(std::filesystem::absolute(dir).lexically_normal()) {}

sweep::RunnerOptions RunCache::options(const std::string& scene) const {
  sweep::RunnerOptions o;
  o.out_dir = dir_;
  o.scenario = scene;
  o.jobs = setup_.jobs;
  const bool tum = !setup_.tum_scene.empty() && scene == setup_.tum_scene;
  for (std::size_t i = 0; i < setup_.command.size(); ++i) {
    if (tum && setup_.command[i] == "--scenario" && i + 1 < setup_.command.size() &&
        setup_.command[i + 1] == "{scenario}") {
      o.command.push_back("--tum");
      o.command.push_back(setup_.tum_path);
      ++i;
    } else {
      o.command.push_back(setup_.command[i]);
    }
  }
  for (const std::string& c : setup_.configs) {
    o.command.push_back("--config");
    o.command.push_back(c);
  }
  if (setup_.frames >= 0) {
    o.command.push_back("--frames");
    o.command.push_back(std::to_string(setup_.frames));
  }
  return o;
}

std::vector<RunOutcome> RunCache::run(const std::vector<RunRequest>& requests, std::ostream& log) {
  std::vector<RunOutcome> out(requests.size());
  // One sweep per scene (a sweep has one scenario); the points of a scene run in parallel.
  std::map<std::string, std::vector<std::size_t>> by_scene;
  for (std::size_t i = 0; i < requests.size(); ++i)
    by_scene[requests[i].run.scene].push_back(i);
  for (const auto& [scene, indices] : by_scene) {
    const sweep::RunnerOptions o = options(scene);
    std::vector<sweep::SweepPoint> todo;
    std::vector<std::size_t> todo_index;
    std::map<std::string, std::size_t> first_of_name;  // a request repeated in one call runs once
    std::vector<std::pair<std::size_t, std::size_t>> duplicates;
    for (std::size_t i : indices) {
      const RunRequest& r = requests[i];
      sweep::SweepPoint p;
      p.index = todo.size();
      p.name = (r.point.empty() ? "" : r.point + "/") + r.run.name();
      p.settings = r.params;
      p.settings.insert(p.settings.end(), r.run.settings.begin(), r.run.settings.end());
      out[i].dir = o.out_dir / p.name;
      if (auto it = first_of_name.find(p.name); it != first_of_name.end()) {
        duplicates.emplace_back(i, it->second);
        continue;
      }
      first_of_name[p.name] = i;
      if (sweep::pointComplete(o, p)) {
        const sweep::PointResult res = sweep::collectPoint(o, p);
        out[i].report = res.report;
        out[i].error = res.error;
        out[i].cached = true;
        ++cached_;
        continue;
      }
      todo.push_back(p);
      todo_index.push_back(i);
    }
    if (!todo.empty()) {
      const auto results = sweep::runSweep(todo, o, [&](const sweep::PointResult& r) {
        log << (r.ok() ? "  done   " : "  FAILED ") << r.point.name
            << (r.ok() ? "" : ": " + r.error) << '\n';
      });
      for (std::size_t k = 0; k < results.size(); ++k) {
        RunOutcome& oc = out[todo_index[k]];
        oc.report = results[k].report;
        oc.error = results[k].error;
        if (!oc.error.empty()) oc.report.reset();
        ++executed_;
        if (!oc.error.empty()) ++failed_;
      }
    }
    for (const auto& [dup, first] : duplicates)
      out[dup] = out[first];
  }
  return out;
}

}  // namespace gleanmer::calibration
