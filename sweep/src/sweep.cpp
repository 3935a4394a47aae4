#include "gleanmer/sweep/sweep.h"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstring>
#include <deque>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <thread>

#include "gleanmer/config/json_reader.h"
#include "gleanmer/output_file/output_file.h"
#include "gleanmer/power/datapath.h"
#include "gleanmer/power/table_error.h"

extern char** environ;

namespace gleanmer::sweep {

namespace {

bool validKey(const std::string& k) {
  if (k.empty()) return false;
  for (char c : k) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                    c == '_' || c == '.' || c == '-';
    if (!ok) return false;
  }
  return true;
}

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t");
  return s.substr(b, e - b + 1);
}

}  // namespace

SweepAxis parseSetOption(const std::string& option, bool linked) {
  const std::string flag = linked ? "--zip" : "--set";
  const auto eq = option.find('=');
  if (eq == std::string::npos) {
    throw SweepError("bad " + flag + " '" + option + "': expected key=value1[,value2...]");
  }
  SweepAxis axis;
  axis.key = trim(option.substr(0, eq));
  if (!validKey(axis.key)) {
    throw SweepError("bad " + flag + " '" + option + "': the key must be [A-Za-z0-9_.-]+");
  }
  const std::string rest = option.substr(eq + 1);
  std::size_t start = 0;
  while (true) {
    const auto comma = rest.find(',', start);
    const std::string v =
        trim(rest.substr(start, comma == std::string::npos ? std::string::npos : comma - start));
    if (v.empty()) throw SweepError("bad " + flag + " '" + option + "': empty value");
    // A linked axis may repeat a value (another key of its dimension tells the points apart).
    if (!linked && std::find(axis.values.begin(), axis.values.end(), v) != axis.values.end()) {
      throw SweepError("bad " + flag + " '" + option + "': value '" + v + "' given twice");
    }
    axis.values.push_back(v);
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  axis.linked = linked;
  return axis;
}

void SweepPlan::addAxis(SweepAxis axis) {
  if (axis.values.empty()) throw SweepError("sweep key " + axis.key + " has no values");
  for (const SweepAxis& a : axes_) {
    if (a.key == axis.key) throw SweepError("sweep key " + axis.key + " is set twice");
  }
  if (axis.linked) {
    if (axes_.empty()) throw SweepError("sweep key " + axis.key + " is linked to no axis");
    // The dimension's first axis sets the length.
    std::size_t first = axes_.size() - 1;
    while (axes_[first].linked) --first;
    if (axes_[first].values.size() != axis.values.size()) {
      throw SweepError("linked sweep keys " + axes_[first].key + " (" +
                       std::to_string(axes_[first].values.size()) + " values) and " + axis.key +
                       " (" + std::to_string(axis.values.size()) +
                       " values) need the same number of values");
    }
  }
  axes_.push_back(std::move(axis));
}

bool SweepPlan::setAxis(SweepAxis axis) {
  for (SweepAxis& a : axes_) {
    if (a.key != axis.key) continue;
    const bool linked_dimension =
        a.linked || (&a + 1 < axes_.data() + axes_.size() && (&a + 1)->linked);
    if (linked_dimension && a.values.size() != axis.values.size()) {
      throw SweepError("sweep key " + axis.key + " is linked to other keys: give it " +
                       std::to_string(a.values.size()) + " values, not " +
                       std::to_string(axis.values.size()));
    }
    if (axis.values.empty()) throw SweepError("sweep key " + axis.key + " has no values");
    a.values = std::move(axis.values);
    return true;
  }
  addAxis(std::move(axis));
  return false;
}

void SweepPlan::addLinkedAxes(std::vector<SweepAxis> axes) {
  for (std::size_t k = 0; k < axes.size(); ++k) {
    axes[k].linked = k > 0;
    addAxis(std::move(axes[k]));
  }
}

std::size_t SweepPlan::size() const {
  std::size_t n = 1;
  for (const SweepAxis& a : axes_)
    if (!a.linked) n *= a.values.size();
  return n;
}

std::string SweepPlan::pointName(const std::vector<Setting>& settings) {
  if (settings.empty()) return "default";
  std::string name;
  for (const Setting& s : settings) {
    if (!name.empty()) name += "__";
    name += s.key + "-";
    for (char c : s.value) {
      const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                      c == '_' || c == '.' || c == '-';
      name += ok ? c : '_';
    }
  }
  return name;
}

std::vector<SweepPoint> SweepPlan::points() const {
  std::vector<SweepPoint> out;
  const std::size_t n = size();
  std::set<std::string> names;
  for (std::size_t i = 0; i < n; ++i) {
    SweepPoint p;
    p.index = i;
    // Mixed-radix digits of i, the last dimension fastest; a linked axis takes its dimension's.
    std::size_t rest = i;
    std::vector<std::size_t> digit(axes_.size());
    for (std::size_t k = axes_.size(); k-- > 0;) {
      if (axes_[k].linked) continue;
      digit[k] = rest % axes_[k].values.size();
      rest /= axes_[k].values.size();
    }
    for (std::size_t k = 1; k < axes_.size(); ++k)
      if (axes_[k].linked) digit[k] = digit[k - 1];
    for (std::size_t k = 0; k < axes_.size(); ++k)
      p.settings.push_back({axes_[k].key, axes_[k].values[digit[k]]});
    p.name = pointName(p.settings);
    if (!names.insert(p.name).second) {
      throw SweepError("two sweep points get the same folder name '" + p.name + "'");
    }
    out.push_back(std::move(p));
  }
  return out;
}

std::vector<Setting> parseSelector(const std::string& text) {
  std::vector<Setting> out;
  std::size_t start = 0;
  while (start <= text.size()) {
    const auto comma = text.find(',', start);
    const std::string item =
        trim(text.substr(start, comma == std::string::npos ? std::string::npos : comma - start));
    const auto eq = item.find('=');
    if (eq == std::string::npos || eq == 0 || eq + 1 == item.size()) {
      throw SweepError("bad baseline '" + text + "': expected key=value[,key=value...]");
    }
    out.push_back({trim(item.substr(0, eq)), trim(item.substr(eq + 1))});
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return out;
}

std::size_t findPoint(const std::vector<SweepPoint>& points, const std::vector<Setting>& sel) {
  std::vector<std::size_t> hits;
  for (const SweepPoint& p : points) {
    bool all = true;
    for (const Setting& s : sel)
      all = all && std::find(p.settings.begin(), p.settings.end(), s) != p.settings.end();
    if (all) hits.push_back(p.index);
  }
  std::string text;
  for (const Setting& s : sel)
    text += (text.empty() ? "" : ",") + s.key + "=" + s.value;
  if (hits.empty()) throw SweepError("no sweep point matches the baseline " + text);
  if (hits.size() > 1) throw SweepError("several sweep points match the baseline " + text);
  return hits.front();
}

SweepFile SweepFile::load(const std::filesystem::path& path) {
  using namespace power::table_json;
  const std::string file = path.string();
  const nlohmann::json j = parseFile(path);
  if (text(j, "format", file, "") != "gleanmer-sweep/1") {
    throw power::TableError(file, "format", "expected \"gleanmer-sweep/1\"");
  }
  SweepFile s;
  s.path = file;
  s.name = text(j, "name", file, "");
  s.description = text(j, "description", file, "");
  s.scenario = optionalText(j, "scenario", file, "");
  // An array of {key, values} as axes (the --set syntax checks: key characters, empty and
  // repeated values).
  auto axesOf = [&](const nlohmann::json& list, const std::string& field, bool linked) {
    if (!list.is_array()) throw power::TableError(file, field, "expected an array of {key, values}");
    std::vector<SweepAxis> axes;
    for (std::size_t i = 0; i < list.size(); ++i) {
      const std::string key = field + "[" + std::to_string(i) + "]";
      const std::string axis_key = text(list[i], "key", file, key);
      const nlohmann::json& values = member(list[i], "values", file, key);
      if (!values.is_array() || values.empty()) {
        throw power::TableError(file, key + ".values", "expected a non-empty array");
      }
      std::string option = axis_key + "=";
      for (std::size_t k = 0; k < values.size(); ++k) {
        const auto& v = values[k];
        if (!v.is_string() && !v.is_number() && !v.is_boolean()) {
          throw power::TableError(file, key + ".values", "expected strings or numbers");
        }
        option += (k ? "," : "") + (v.is_string() ? v.get<std::string>() : v.dump());
      }
      try {
        axes.push_back(parseSetOption(option, linked));
      } catch (const SweepError& e) {
        throw power::TableError(file, key, e.what());
      }
    }
    return axes;
  };
  try {
    for (SweepAxis& a : axesOf(member(j, "set", file, ""), "set", false))
      s.plan.addAxis(std::move(a));
    // "zip": keys that move together (value k of each with value k of the others).
    if (j.contains("zip")) s.plan.addLinkedAxes(axesOf(j.at("zip"), "zip", true));
  } catch (const SweepError& e) {
    throw power::TableError(file, "set", e.what());
  }
  if (j.contains("baseline")) {
    const auto& b = j.at("baseline");
    if (!b.is_object())
      throw power::TableError(file, "baseline", "expected an object {key: value}");
    for (const auto& [k, v] : b.items())
      s.baseline.push_back({k, v.is_string() ? v.get<std::string>() : v.dump()});
  }
  if (j.contains("metrics")) {
    const auto& m = j.at("metrics");
    if (!m.is_array()) throw power::TableError(file, "metrics", "expected an array of metric keys");
    for (const auto& v : m) {
      if (!v.is_string()) throw power::TableError(file, "metrics", "expected strings");
      s.metrics.push_back(v.get<std::string>());
    }
  }
  if (j.contains("requires_keys")) s.requires_keys = j.at("requires_keys");
  if (j.contains("paper")) s.paper = j.at("paper");
  return s;
}

std::vector<std::string> pointCommand(const RunnerOptions& o, const SweepPoint& p) {
  if (o.command.empty()) throw SweepError("empty runner command");
  const std::filesystem::path dir = o.out_dir / p.name;
  auto substitute = [&](std::string arg) {
    const std::pair<const char*, std::string> subs[] = {
        {"{out}", dir.string()}, {"{scenario}", o.scenario}, {"{name}", p.name}};
    for (const auto& [from, to] : subs) {
      for (auto pos = arg.find(from); pos != std::string::npos;
           pos = arg.find(from, pos + to.size())) {
        arg.replace(pos, std::strlen(from), to);
      }
    }
    return arg;
  };
  std::vector<std::string> sets;
  for (const Setting& s : p.settings) {
    sets.push_back("--set");
    sets.push_back(s.key + "=" + s.value);
  }
  std::vector<std::string> argv;
  bool placed = false;
  for (const std::string& a : o.command) {
    if (a == "{sets}") {
      argv.insert(argv.end(), sets.begin(), sets.end());
      placed = true;
    } else {
      argv.push_back(substitute(a));
    }
  }
  if (!placed) argv.insert(argv.end(), sets.begin(), sets.end());
  return argv;
}

namespace {

pid_t spawn(const std::vector<std::string>& argv, const std::filesystem::path& log,
            std::string& error) {
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, log.c_str(),
                                   O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
  posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  std::vector<char*> args;
  for (const std::string& a : argv)
    args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  pid_t pid = 0;
  const bool path_search = argv[0].find('/') == std::string::npos;
  const int rc = path_search ? posix_spawnp(&pid, args[0], &actions, nullptr, args.data(), environ)
                             : posix_spawn(&pid, args[0], &actions, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) {
    error = "cannot start " + argv[0] + ": " + std::strerror(rc);
    return -1;
  }
  return pid;
}

void collect(PointResult& r) {
  if (!r.error.empty()) return;
  const auto report = r.dir / "report.json";
  std::error_code ec;
  if (!std::filesystem::exists(report, ec)) {
    r.error = "no report.json (exit code " + std::to_string(r.exit_code) + ", see " +
              (r.dir / "run.log").string() + ")";
    return;
  }
  try {
    r.report = config::readJsonFile(report, "run report");
  } catch (const config::JsonInputError& e) {
    r.error = e.what();
    return;
  }
  if (r.exit_code != 0) {
    r.error =
        "exit code " + std::to_string(r.exit_code) + " (see " + (r.dir / "run.log").string() + ")";
  }
}

void writeFile(const std::filesystem::path& file, const std::string& text) {
  try {
    output_file::OutputFile::writeFile(file.string(), text);
  } catch (const output_file::OutputFileError& e) {
    throw SweepError(e.what());
  }
}

// Whole or absent: --resume never reads a half-written exit code.
void writeExitCode(const std::filesystem::path& dir, int code) {
  writeFile(dir / kExitCodeFile, std::to_string(code) + "\n");
}

std::optional<int> readExitCode(const std::filesystem::path& dir) {
  std::ifstream in(dir / kExitCodeFile);
  if (!in) return std::nullopt;
  int code = 0;
  if (!(in >> code)) return std::nullopt;
  return code;
}

std::optional<nlohmann::json> readJsonFile(const std::filesystem::path& file) {
  std::error_code ec;
  if (!std::filesystem::exists(file, ec)) return std::nullopt;
  try {
    return config::readJsonFile(file, "file");
  } catch (const config::JsonInputError&) {
    return std::nullopt;
  }
}

}  // namespace

nlohmann::ordered_json pointJson(const RunnerOptions& o, const SweepPoint& p) {
  const std::vector<std::string> argv = pointCommand(o, p);
  nlohmann::ordered_json settings = nlohmann::ordered_json::object();
  for (const Setting& s : p.settings)
    settings[s.key] = s.value;
  nlohmann::ordered_json configs = nlohmann::ordered_json::array();
  for (std::size_t i = 0; i + 1 < argv.size(); ++i) {
    if (argv[i] == "--config") configs.push_back(argv[i + 1]);
  }
  nlohmann::ordered_json j;
  j["point_format"] = "gleanmer-sweep-point/1";
  j["index"] = p.index;
  j["name"] = p.name;
  j["scenario"] = o.scenario;
  j["config_files"] = configs;  // applied in this order, then the settings as --set
  j["settings"] = settings;
  j["dir"] = (o.out_dir / p.name).string();
  j["argv"] = argv;
  return j;
}

void preparePoint(const RunnerOptions& o, const SweepPoint& p) {
  const auto dir = o.out_dir / p.name;
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw SweepError("cannot create " + dir.string() + ": " + ec.message());
  std::filesystem::remove(dir / "report.json", ec);  // never collect a stale report
  std::filesystem::remove(dir / kExitCodeFile, ec);
  writeFile(dir / kPointFile, pointJson(o, p).dump(2) + "\n");
}

bool pointComplete(const RunnerOptions& o, const SweepPoint& p) {
  const auto dir = o.out_dir / p.name;
  const auto point = readJsonFile(dir / kPointFile);
  if (!point || !point->is_object() || !point->contains("argv")) return false;
  if ((*point)["argv"] != nlohmann::json(pointCommand(o, p))) return false;
  const auto code = readExitCode(dir);
  if (!code || *code != 0) return false;
  const auto report = readJsonFile(dir / "report.json");
  return report && report->is_object();
}

PointResult collectPoint(const RunnerOptions& o, const SweepPoint& p) {
  PointResult r;
  r.point = p;
  r.dir = o.out_dir / p.name;
  r.argv = pointCommand(o, p);
  const auto code = readExitCode(r.dir);
  if (!code) {
    r.not_run = true;
    r.error = "did not finish (no " + (r.dir / kExitCodeFile).string() + ")";
    return r;
  }
  r.exit_code = *code;
  collect(r);
  return r;
}

std::string lastLines(const std::filesystem::path& file, std::size_t lines) {
  std::ifstream in(file);
  if (!in || lines == 0) return "";
  std::deque<std::string> ring;
  for (std::string line; std::getline(in, line);) {
    ring.push_back(line);
    if (ring.size() > lines) ring.pop_front();
  }
  std::string out;
  for (const std::string& l : ring)
    out += l + "\n";
  return out;
}

std::vector<PointResult> runSweep(const std::vector<SweepPoint>& points, const RunnerOptions& o,
                                  const std::function<void(const PointResult&)>& on_done) {
  unsigned jobs = o.jobs ? o.jobs : std::max(1u, std::thread::hardware_concurrency());
  std::vector<PointResult> results(points.size());
  std::map<pid_t, std::size_t> running;
  std::size_t next = 0;
  auto finish = [&](std::size_t i) {
    collect(results[i]);
    if (on_done) on_done(results[i]);
  };
  while (next < points.size() || !running.empty()) {
    while (next < points.size() && running.size() < jobs) {
      PointResult& r = results[next];
      r.point = points[next];
      r.dir = o.out_dir / points[next].name;
      r.argv = pointCommand(o, points[next]);
      try {
        preparePoint(o, points[next]);
      } catch (const SweepError& e) {
        r.error = e.what();
      }
      const pid_t pid = r.error.empty() ? spawn(r.argv, r.dir / "run.log", r.error) : -1;
      if (pid < 0) {
        finish(next);
      } else {
        running[pid] = next;
      }
      ++next;
    }
    if (running.empty()) continue;
    int status = 0;
    const pid_t pid = ::waitpid(-1, &status, 0);
    if (pid < 0) {
      if (errno == EINTR) continue;
      for (auto& [p, i] : running) {  // should not happen: no children left to wait for
        results[i].error = "lost track of the process";
        finish(i);
      }
      running.clear();
      continue;
    }
    auto it = running.find(pid);
    if (it == running.end()) continue;  // not one of ours
    const std::size_t i = it->second;
    running.erase(it);
    results[i].exit_code = WIFEXITED(status)     ? WEXITSTATUS(status)
                           : WIFSIGNALED(status) ? 128 + WTERMSIG(status)
                                                 : -1;
    try {
      writeExitCode(results[i].dir, results[i].exit_code);
    } catch (const SweepError& e) {
      results[i].error = e.what();  // the point failed; the others keep running
    }
    finish(i);
  }
  return results;
}

}  // namespace gleanmer::sweep
