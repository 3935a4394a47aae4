#include "gleanmer/power/run_report.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <stdexcept>

#include "gleanmer/power/json_fields.h"
#include "gleanmer/power/vocabulary.h"

namespace gleanmer::power {

using ojson = nlohmann::ordered_json;
using json = nlohmann::json;

PhaseReport makePhaseReport(const EnergyBreakdown& e, const std::string& status,
                            const std::string& source) {
  PhaseReport p;
  p.corner = e.corner;
  p.vdd_v = e.vdd_v;
  p.freq_hz = e.freq_hz;
  p.cycles = e.elapsed_cycles;
  p.seconds = e.seconds;
  p.energy_uj = e.totalPj() * 1e-6;
  const double to_mw = e.seconds > 0 ? 1e-12 / e.seconds * 1e3 : 0;
  p.total_mw = e.totalPj() * to_mw;
  p.dynamic_mw = e.dynamic_pj * to_mw;
  p.clock_mw = e.clock_pj * to_mw;
  p.leakage_mw = e.leakage_pj * to_mw;
  p.peripheral_idle_mw = e.peripheral_idle_mw;
  p.calibration_status = status;
  p.calibration_factor = e.calibration_factor;
  p.calibration_source = source;
  const double total = e.totalPj();
  std::vector<std::string> order(vocab::kAllComponents.begin(), vocab::kAllComponents.end());
  for (const auto& [name, c] : e.components)
    if (std::find(order.begin(), order.end(), name) == order.end()) order.push_back(name);
  for (const std::string& name : order) {
    auto it = e.components.find(name);
    if (it == e.components.end()) continue;
    const ComponentEnergy& c = it->second;
    EngineLine l;
    l.component = name;
    l.energy_uj = c.totalPj() * 1e-6;
    l.mw = c.totalPj() * to_mw;
    l.percent = total > 0 ? 100 * c.totalPj() / total : 0;
    l.dynamic_uj = c.dynamic_pj * 1e-6;
    l.clock_uj = c.clock_pj * 1e-6;
    l.leakage_uj = c.leakage_pj * 1e-6;
    p.engines.push_back(l);
  }
  for (const ActionEnergyLine& a : e.actions) {
    if (a.count == 0) continue;
    p.actions.push_back({a.component, a.action, a.count, a.pj_each, a.energy_pj * 1e-6,
                         total > 0 ? 100 * a.energy_pj / total : 0});
  }
  return p;
}

namespace {
std::optional<double> ratio(Count num, Count den) {
  if (den == 0) return std::nullopt;
  return static_cast<double>(num) / static_cast<double>(den);
}
}  // namespace

std::optional<double> CacheReport::readHitRate() const {
  return ratio(read_hits, read_hits + read_misses);
}
std::optional<double> CacheReport::writeHitRate() const {
  return ratio(write_hits, write_hits + write_misses);
}
std::optional<double> CacheReport::hitRate() const {
  return ratio(read_hits + write_hits, read_hits + read_misses + write_hits + write_misses);
}

CacheReport cacheReportFromActivity(const Activity& a) {
  CacheReport c;
  c.phase = a.domain();
  c.read_hits = a.count(vocab::kCacheReadHit);
  c.read_misses = a.count(vocab::kCacheReadMiss);
  c.write_hits = a.count(vocab::kCacheWriteHit);
  c.write_misses = a.count(vocab::kCacheWriteMiss);
  return c;
}

std::optional<double> BusReport::utilisation() const {
  return ratio(busy_cycles, cycles);
}

AreaReport makeAreaReport(const AreaBreakdown& area) {
  AreaReport r;
  r.total_mm2 = area.total_mm2;
  r.accelerator_mm2 = area.accelerator_mm2;
  r.sram_kb = area.sram_kb;
  r.logic_mm2 = area.logic_mm2;
  r.logic_gates = area.gate_equivalents;
  for (const ComponentArea& c : area.components)
    r.components.push_back({c.component, c.accelerator, c.logic_mm2, c.sram_kb, c.sram_mm2});
  return r;
}

std::optional<double> RunReport::fps() const {
  if (throughput.fps) return throughput.fps;
  if (construction && construction->seconds > 0 && throughput.frames > 0) {
    return static_cast<double>(throughput.frames) / construction->seconds;
  }
  return std::nullopt;
}

std::optional<double> RunReport::cps() const {
  if (throughput.cps) return throughput.cps;
  if (query && query->seconds > 0 && throughput.queries > 0) {
    return static_cast<double>(throughput.queries) / query->seconds;
  }
  return std::nullopt;
}

std::optional<double> RunReport::energyPerFrameUj() const {
  if (!construction || throughput.frames == 0) return std::nullopt;
  return construction->energy_uj / static_cast<double>(throughput.frames);
}

std::optional<double> RunReport::energyPerQueryNj() const {
  if (!query || throughput.queries == 0) return std::nullopt;
  return query->energy_uj * 1e3 / static_cast<double>(throughput.queries);
}

std::optional<PaperFigures> paperFigures(const std::string& scenario) {
  // Gleanmer paper, Fig. 8 (16 nm chip; map size and accuracy of the chip's column).
  if (scenario == "room") return PaperFigures{"Room", 331, 3.7, 1320e3, 5.7, 66, 0.96};
  if (scenario == "city") return PaperFigures{"Soulcity", 88, 4.5, 540e3, 5.7, 356, 0.99};
  if (scenario == "forest") return PaperFigures{"Gascola", 122, 5.3, 876e3, 5.7, 203, 0.96};
  return std::nullopt;
}

void addPaperRows(RunReport& r) {
  const auto p = paperFigures(r.scenario);
  if (!p) return;
  const std::string timing = "predicted";  // timing is never calibrated
  if (auto v = r.fps()) r.paper.push_back({"construction throughput", "fps", *v, p->fps, timing});
  if (r.construction) {
    r.paper.push_back({"construction power", "mW", r.construction->total_mw, p->construction_mw,
                       r.construction->calibration_status});
  }
  if (auto v = r.cps()) r.paper.push_back({"query throughput", "cps", *v, p->cps, timing});
  if (r.query) {
    r.paper.push_back(
        {"query power", "mW", r.query->total_mw, p->query_mw, r.query->calibration_status});
  }
  if (r.map) {
    r.paper.push_back({"map size", "KB", static_cast<double>(r.map->buffer_bytes) / 1024.0,
                       p->map_kb, "predicted"});
  }
  if (r.accuracy.auc_ray) {
    r.paper.push_back({"accuracy (ROC-AUC)", "", *r.accuracy.auc_ray, p->accuracy, "predicted"});
  }
}

std::string paperCaveat(const RunReport& r) {
  if (r.paper.empty() || r.throughput.sequence_frames == 0 ||
      r.throughput.frames >= r.throughput.sequence_frames) {
    return "";
  }
  const double share =
      100.0 * static_cast<double>(r.throughput.frames) / static_cast<double>(r.throughput.sequence_frames);
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.1f", share);
  return "This run covered " + std::to_string(r.throughput.frames) + " of the sequence's " +
         std::to_string(r.throughput.sequence_frames) + " frames (" + buf +
         " %); the paper's figures are for the whole sequence. The map size grows, and the "
         "throughput and power averages move, over the frames not run: run the whole sequence "
         "(no --frames) to compare them.";
}

void addTableVersions(RunReport& r, const EnergyTable& t) {
  for (const auto& [file, hash] : t.files)
    r.versions["power." + std::filesystem::path(file).filename().string()] = hash;
}

// ---------------------------------------------------------------- JSON

GLEANMER_ORDERED_JSON_FIELDS(EngineLine, component, energy_uj, mw, percent, dynamic_uj, clock_uj,
                             leakage_uj)
GLEANMER_ORDERED_JSON_FIELDS(ActionLine, component, action, count, pj_each, energy_uj, percent)
GLEANMER_ORDERED_JSON_FIELDS(UtilisationLine, component, phase, busy, stall_in, stall_out, idle,
                             utilisation)
GLEANMER_ORDERED_JSON_FIELDS(AreaLine, component, accelerator, logic_mm2, sram_kb, sram_mm2)

namespace {

template <class T>
ojson opt(const std::optional<T>& v) {
  if (!v) return nullptr;
  if constexpr (std::is_floating_point_v<T>) {
    if (!std::isfinite(*v)) return nullptr;
  }
  return ojson(*v);
}

ojson phaseJson(const PhaseReport& p) {
  ojson j;
  j["corner"] = p.corner;
  j["vdd_v"] = p.vdd_v;
  j["freq_hz"] = p.freq_hz;
  j["cycles"] = p.cycles;
  j["seconds"] = p.seconds;
  j["energy_uj"] = p.energy_uj;
  j["average_mw"] = p.total_mw;
  j["dynamic_mw"] = p.dynamic_mw;
  j["clock_mw"] = p.clock_mw;
  j["leakage_mw"] = p.leakage_mw;
  j["peripheral_idle_mw"] = p.peripheral_idle_mw;
  j["calibration"] = {{"status", p.calibration_status},
                      {"factor", p.calibration_factor},
                      {"source", p.calibration_source}};
  j["engines"] = p.engines;
  j["actions"] = p.actions;
  return j;
}

// --- reading: each helper names the key on failure

[[noreturn]] void bad(const std::string& key, const std::string& what) {
  throw std::invalid_argument("report key " + key + ": " + what);
}

const json& at(const json& j, const std::string& name, const std::string& key) {
  if (!j.is_object() || !j.contains(name)) bad(key + "." + name, "missing");
  return j.at(name);
}

double num(const json& j, const std::string& name, const std::string& key) {
  const json& v = at(j, name, key);
  if (!v.is_number()) bad(key + "." + name, "expected a number, got " + v.dump());
  return v.get<double>();
}

Count cnt(const json& j, const std::string& name, const std::string& key) {
  const json& v = at(j, name, key);
  if (!v.is_number_integer() && !v.is_number_unsigned()) {
    bad(key + "." + name, "expected an integer, got " + v.dump());
  }
  if (v.is_number_integer() && v.get<std::int64_t>() < 0) bad(key + "." + name, "negative");
  return v.get<Count>();
}

std::string str(const json& j, const std::string& name, const std::string& key) {
  const json& v = at(j, name, key);
  if (!v.is_string()) bad(key + "." + name, "expected a string, got " + v.dump());
  return v.get<std::string>();
}

std::optional<double> optNum(const json& j, const std::string& name, const std::string& key) {
  if (!j.is_object() || !j.contains(name) || j.at(name).is_null()) return std::nullopt;
  return num(j, name, key);
}

PhaseReport phaseFromJson(const json& j, const std::string& key) {
  PhaseReport p;
  p.corner = str(j, "corner", key);
  p.vdd_v = num(j, "vdd_v", key);
  p.freq_hz = num(j, "freq_hz", key);
  p.cycles = cnt(j, "cycles", key);
  p.seconds = num(j, "seconds", key);
  p.energy_uj = num(j, "energy_uj", key);
  p.total_mw = num(j, "average_mw", key);
  p.dynamic_mw = num(j, "dynamic_mw", key);
  p.clock_mw = num(j, "clock_mw", key);
  p.leakage_mw = num(j, "leakage_mw", key);
  p.peripheral_idle_mw = num(j, "peripheral_idle_mw", key);
  const json& cal = at(j, "calibration", key);
  p.calibration_status = str(cal, "status", key + ".calibration");
  p.calibration_factor = num(cal, "factor", key + ".calibration");
  p.calibration_source = str(cal, "source", key + ".calibration");
  const json& engines = at(j, "engines", key);
  if (!engines.is_array()) bad(key + ".engines", "expected an array");
  for (std::size_t i = 0; i < engines.size(); ++i) {
    const std::string k = key + ".engines[" + std::to_string(i) + "]";
    const json& e = engines[i];
    p.engines.push_back({str(e, "component", k), num(e, "energy_uj", k), num(e, "mw", k),
                         num(e, "percent", k), num(e, "dynamic_uj", k), num(e, "clock_uj", k),
                         num(e, "leakage_uj", k)});
  }
  const json& actions = at(j, "actions", key);
  if (!actions.is_array()) bad(key + ".actions", "expected an array");
  for (std::size_t i = 0; i < actions.size(); ++i) {
    const std::string k = key + ".actions[" + std::to_string(i) + "]";
    const json& a = actions[i];
    p.actions.push_back({str(a, "component", k), str(a, "action", k), cnt(a, "count", k),
                         num(a, "pj_each", k), num(a, "energy_uj", k), num(a, "percent", k)});
  }
  return p;
}

}  // namespace

const char* projectVersion() {
  return GLEANMER_PROJECT_VERSION;
}

ojson toJson(const RunReport& r) {
  ojson j;
  j["report_format"] = "gleanmer-run-report/1";
  j["tool"] = {{"name", r.tool}, {"version", r.tool_version}};
  j["scenario"] = r.scenario;
  j["label"] = r.label;
  j["throughput"] = {{"frames", r.throughput.frames},
                     {"queries", r.throughput.queries},
                     {"fps", opt(r.fps())},
                     {"cps", opt(r.cps())},
                     {"fps_explicit", opt(r.throughput.fps)},
                     {"cps_explicit", opt(r.throughput.cps)},
                     {"sequence_frames", r.throughput.sequence_frames},
                     {"energy_per_frame_uj", opt(r.energyPerFrameUj())},
                     {"energy_per_query_nj", opt(r.energyPerQueryNj())}};
  ojson power = ojson::object();
  power["construction"] = r.construction ? phaseJson(*r.construction) : ojson(nullptr);
  power["query"] = r.query ? phaseJson(*r.query) : ojson(nullptr);
  j["power"] = power;
  ojson caches = ojson::object();
  for (const CacheReport& c : r.caches) {
    caches[c.phase] = {{"read_hits", c.read_hits},
                       {"read_misses", c.read_misses},
                       {"write_hits", c.write_hits},
                       {"write_misses", c.write_misses},
                       {"read_hit_rate", opt(c.readHitRate())},
                       {"write_hit_rate", opt(c.writeHitRate())},
                       {"hit_rate", opt(c.hitRate())}};
  }
  j["caches"] = caches;
  ojson buses = ojson::object();
  for (const BusReport& b : r.buses) {
    buses[b.phase] = {{"busy_cycles", b.busy_cycles},
                      {"cycles", b.cycles},
                      {"beats", b.beats},
                      {"bursts", b.bursts},
                      {"utilisation", opt(b.utilisation())}};
  }
  j["bus"] = buses;
  if (!r.utilisation.empty()) j["utilisation"] = r.utilisation;
  if (r.map) {
    j["map"] = {{"buffer_bytes", r.map->buffer_bytes},
                {"metric_bytes", r.map->metricBytes()},
                {"gaussians_occupied", r.map->gaussians_occupied},
                {"gaussians_free", r.map->gaussians_free},
                {"rtree_entries", r.map->rtree_entries}};
  } else {
    j["map"] = nullptr;
  }
  j["accuracy"] = {{"auc_ray", opt(r.accuracy.auc_ray)},
                   {"auc_exact", opt(r.accuracy.auc_exact)},
                   {"ray_labels", r.accuracy.ray_labels},
                   {"exact_labels", r.accuracy.exact_labels}};
  if (r.area) {
    j["area"] = {{"total_mm2", r.area->total_mm2},
                 {"accelerator_mm2", r.area->accelerator_mm2},
                 {"sram_kb", r.area->sram_kb},
                 {"logic_mm2", r.area->logic_mm2},
                 {"logic_gates", r.area->logic_gates},
                 {"components", r.area->components}};
  } else {
    j["area"] = nullptr;
  }
  j["host"] = {{"wall_seconds", opt(r.host.wall_seconds)},
               {"simulated_cycles_per_second", opt(r.host.simulated_cycles_per_second)}};
  j["frames"] = {{"clock_hz", r.frame_clock_hz}, {"cycles", r.frame_cycles}};
  ojson paper = ojson::array();
  for (const PaperRow& p : r.paper) {
    paper.push_back({{"metric", p.metric},
                     {"unit", p.unit},
                     {"model", p.model},
                     {"paper", p.paper},
                     {"error_percent", p.errorPercent()},
                     {"status", p.status}});
  }
  j["paper"] = paper;
  j["notes"] = r.notes;
  j["outputs"] = {{"cross_section_png", r.cross_section_png}};
  ojson versions = ojson::object();
  for (const auto& [k, v] : r.versions)
    versions[k] = v;
  j["versions"] = versions;
  j["config"] = r.config;
  return j;
}

RunReport runReportFromJson(const json& j) {
  if (!j.is_object()) bad("(root)", "expected an object");
  if (str(j, "report_format", "") != "gleanmer-run-report/1") {
    bad("report_format", "expected \"gleanmer-run-report/1\"");
  }
  RunReport r;
  const json& tool = at(j, "tool", "");
  r.tool = str(tool, "name", "tool");
  r.tool_version = str(tool, "version", "tool");
  r.scenario = str(j, "scenario", "");
  r.label = str(j, "label", "");
  const json& t = at(j, "throughput", "");
  r.throughput.frames = cnt(t, "frames", "throughput");
  r.throughput.queries = cnt(t, "queries", "throughput");
  r.throughput.fps = optNum(t, "fps_explicit", "throughput");
  r.throughput.cps = optNum(t, "cps_explicit", "throughput");
  // Older reports have no sequence length.
  if (t.is_object() && t.contains("sequence_frames")) {
    r.throughput.sequence_frames = cnt(t, "sequence_frames", "throughput");
  }
  const json& power = at(j, "power", "");
  if (!at(power, "construction", "power").is_null()) {
    r.construction = phaseFromJson(power.at("construction"), "power.construction");
  }
  if (!at(power, "query", "power").is_null()) {
    r.query = phaseFromJson(power.at("query"), "power.query");
  }
  for (const auto& [phase, c] : at(j, "caches", "").items()) {
    const std::string k = "caches." + phase;
    r.caches.push_back({phase, cnt(c, "read_hits", k), cnt(c, "read_misses", k),
                        cnt(c, "write_hits", k), cnt(c, "write_misses", k)});
  }
  for (const auto& [phase, b] : at(j, "bus", "").items()) {
    const std::string k = "bus." + phase;
    r.buses.push_back({phase, cnt(b, "busy_cycles", k), cnt(b, "cycles", k), cnt(b, "beats", k),
                       cnt(b, "bursts", k)});
  }
  if (j.contains("utilisation")) {
    const json& u = j.at("utilisation");
    if (!u.is_array()) bad("utilisation", "expected an array");
    for (std::size_t i = 0; i < u.size(); ++i) {
      const std::string k = "utilisation[" + std::to_string(i) + "]";
      r.utilisation.push_back({str(u[i], "component", k), str(u[i], "phase", k),
                               cnt(u[i], "busy", k), cnt(u[i], "stall_in", k),
                               cnt(u[i], "stall_out", k), cnt(u[i], "idle", k),
                               num(u[i], "utilisation", k)});
    }
  }
  const json& map = at(j, "map", "");
  if (!map.is_null()) {
    r.map = MapReport{cnt(map, "buffer_bytes", "map"), cnt(map, "gaussians_occupied", "map"),
                      cnt(map, "gaussians_free", "map"), cnt(map, "rtree_entries", "map")};
  }
  const json& acc = at(j, "accuracy", "");
  r.accuracy.auc_ray = optNum(acc, "auc_ray", "accuracy");
  r.accuracy.auc_exact = optNum(acc, "auc_exact", "accuracy");
  r.accuracy.ray_labels = cnt(acc, "ray_labels", "accuracy");
  r.accuracy.exact_labels = cnt(acc, "exact_labels", "accuracy");
  const json& area = at(j, "area", "");
  if (!area.is_null()) {
    AreaReport a;
    a.total_mm2 = num(area, "total_mm2", "area");
    a.accelerator_mm2 = num(area, "accelerator_mm2", "area");
    a.sram_kb = num(area, "sram_kb", "area");
    // Reports written before the gate count have neither field.
    if (area.contains("logic_mm2")) a.logic_mm2 = num(area, "logic_mm2", "area");
    if (area.contains("logic_gates")) a.logic_gates = num(area, "logic_gates", "area");
    const json& comps = at(area, "components", "area");
    for (std::size_t i = 0; i < comps.size(); ++i) {
      const std::string k = "area.components[" + std::to_string(i) + "]";
      const json& c = comps[i];
      const json& accel = at(c, "accelerator", k);
      if (!accel.is_boolean()) bad(k + ".accelerator", "expected a boolean");
      a.components.push_back({str(c, "component", k), accel.get<bool>(), num(c, "logic_mm2", k),
                              num(c, "sram_kb", k), num(c, "sram_mm2", k)});
    }
    r.area = a;
  }
  const json& host = at(j, "host", "");
  r.host.wall_seconds = optNum(host, "wall_seconds", "host");
  r.host.simulated_cycles_per_second = optNum(host, "simulated_cycles_per_second", "host");
  const json& frames = at(j, "frames", "");
  r.frame_clock_hz = num(frames, "clock_hz", "frames");
  const json& cycles = at(frames, "cycles", "frames");
  if (!cycles.is_array()) bad("frames.cycles", "expected an array");
  for (std::size_t i = 0; i < cycles.size(); ++i) {
    if (!cycles[i].is_number_unsigned() && !cycles[i].is_number_integer()) {
      bad("frames.cycles[" + std::to_string(i) + "]", "expected an integer");
    }
    r.frame_cycles.push_back(cycles[i].get<Count>());
  }
  const json& paper = at(j, "paper", "");
  for (std::size_t i = 0; i < paper.size(); ++i) {
    const std::string k = "paper[" + std::to_string(i) + "]";
    r.paper.push_back({str(paper[i], "metric", k), str(paper[i], "unit", k),
                       num(paper[i], "model", k), num(paper[i], "paper", k),
                       str(paper[i], "status", k)});
  }
  for (const json& n : at(j, "notes", ""))
    r.notes.push_back(n.get<std::string>());
  r.cross_section_png = str(at(j, "outputs", ""), "cross_section_png", "outputs");
  for (const auto& [k, v] : at(j, "versions", "").items()) {
    if (!v.is_string()) bad("versions." + k, "expected a string");
    r.versions[k] = v.get<std::string>();
  }
  r.config = ojson(at(j, "config", ""));
  return r;
}

}  // namespace gleanmer::power
