#include "gleanmer/power/architecture.h"

#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

#include "gleanmer/gmmap/record_codec.h"

namespace gleanmer::power {

const char* fgbgMethodName(FgbgMethod m) {
  return m == FgbgMethod::kSegments ? "segments" : "gaussians";
}

Architecture Architecture::gleanmer() {
  return Architecture{};
}

Architecture Architecture::baseline() {
  Architecture a;
  a.fgbg_method = FgbgMethod::kSegments;
  a.ss_interleave_rows = 4;
  a.number_format = gmmap::NumberFormat::kFloat32;
  return a;
}

namespace {

using json = nlohmann::json;

// Finds a key in a flat ({"a.b": v}) or nested ({"a": {"b": v}}) object.
const json* findKey(const json& config, const std::string& key) {
  if (!config.is_object()) return nullptr;
  if (auto it = config.find(key); it != config.end()) return &*it;
  const json* node = &config;
  std::size_t start = 0;
  while (start <= key.size()) {
    const std::size_t dot = key.find('.', start);
    const std::string part =
        key.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
    if (!node->is_object()) return nullptr;
    auto it = node->find(part);
    if (it == node->end()) {
      // The rest of the key may be stored flat inside this level ({"accel": {"cache.size_kb": 1}}).
      if (dot == std::string::npos) return nullptr;
      auto flat = node->find(key.substr(start));
      return flat == node->end() ? nullptr : &*flat;
    }
    node = &*it;
    if (dot == std::string::npos) return node;
    start = dot + 1;
  }
  return nullptr;
}

double number(const json& v, const std::string& key) {
  if (v.is_number()) return v.get<double>();
  if (v.is_string()) {
    const std::string s = v.get<std::string>();
    try {
      std::size_t used = 0;
      const double d = std::stod(s, &used);
      if (used == s.size()) return d;
    } catch (const std::exception&) {
    }
  }
  throw std::invalid_argument("config key " + key + ": expected a number, got " + v.dump());
}

std::string text(const json& v, const std::string& key) {
  if (v.is_string()) return v.get<std::string>();
  throw std::invalid_argument("config key " + key + ": expected a string, got " + v.dump());
}

bool readNumber(const json& config, const std::string& key, double& out, double min, double max) {
  const json* v = findKey(config, key);
  if (!v) return false;
  const double d = number(*v, key);
  if (!(d >= min && d <= max)) {
    throw std::invalid_argument("config key " + key + ": " + v->dump() + " is outside [" +
                                std::to_string(min) + ", " + std::to_string(max) + "]");
  }
  out = d;
  return true;
}

void readInt(const json& config, const std::string& key, int& out, double min, double max) {
  double d = out;
  if (!readNumber(config, key, d, min, max)) return;
  if (d != std::floor(d)) {
    throw std::invalid_argument("config key " + key + ": expected an integer, got " +
                                std::to_string(d));
  }
  out = static_cast<int>(d);
}

// A key whose value is one of two names: `out` becomes the value of the name given; any other
// name is an error listing both.
template <class T>
void readChoice(const json& config, const std::string& key, T& out,
                const std::pair<const char*, T>& first, const std::pair<const char*, T>& second) {
  const json* v = findKey(config, key);
  if (!v) return;
  const std::string s = text(*v, key);
  if (s == first.first) {
    out = first.second;
  } else if (s == second.first) {
    out = second.second;
  } else {
    throw std::invalid_argument("config key " + key + ": '" + s + "' is not " + first.first +
                                " or " + second.first);
  }
}

int ceilLog2(double x) {
  int bits = 0;
  while (std::ldexp(1.0, bits) < x)
    ++bits;
  return bits;
}

}  // namespace

Architecture Architecture::fromConfig(const json& config) {
  Architecture a;
  readChoice(config, "accel.number_format", a.number_format,
             {"float32", gmmap::NumberFormat::kFloat32},
             {"float19", gmmap::NumberFormat::kFloat19});
  readChoice(config, "accel.fgbg.method", a.fgbg_method, {"segments", FgbgMethod::kSegments},
             {"gaussians", FgbgMethod::kGaussians});
  readChoice(config, "accel.ss.slope", a.ss_interleave_rows, {"exact", 4}, {"approximate", 1});
  readInt(config, "accel.ss.interleave_rows", a.ss_interleave_rows, 1, 64);
  readInt(config, "accel.fgbg.rays", a.fgbg_rays, 1, 64);
  readInt(config, "accel.regression.batch", a.query_batch, 1, 4096);
  readNumber(config, "accel.cache.size_kb", a.cache_kb, 0, 4096);
  readInt(config, "accel.cache.line_bytes", a.cache_line_bytes, 4, 4096);
  readInt(config, "accel.cache.ways", a.cache_ways, 1, 64);
  double bytes = 0;
  if (readNumber(config, "memories.glb.size_bytes", bytes, 1024, 1e9)) a.glb_kb = bytes / 1024;
  if (readNumber(config, "memories.sram.size_bytes", bytes, 1024, 1e9)) {
    a.cpu_sram_kb = bytes / 1024;
  }
  readInt(config, "bus.width_bytes", a.bus_width_bytes, 1, 256);
  readInt(config, "power.arch.glb_banks", a.glb_banks, 1, 1024);
  readNumber(config, "power.arch.bus_route_mm", a.bus_route_mm, 0, 100);
  readInt(config, "power.arch.image_width", a.image_width, 1, 16384);
  readInt(config, "power.arch.ss_segments_per_row", a.ss_segments_per_row, 1, 4096);
  readInt(config, "power.arch.sf_max_clusters", a.sf_max_clusters, 1, 65536);
  readInt(config, "power.arch.fusion_local_gaussians", a.fusion_local_gaussians, 1, 1 << 20);
  readInt(config, "power.arch.fusion_local_nodes", a.fusion_local_nodes, 1, 1 << 20);
  readInt(config, "power.arch.io_fifo_entries", a.io_fifo_entries, 1, 1 << 20);
  return a;
}

nlohmann::ordered_json Architecture::toJson() const {
  nlohmann::ordered_json j;
  j["accel.number_format"] = number_format == gmmap::NumberFormat::kFloat19 ? "float19" : "float32";
  j["accel.fgbg.method"] = fgbgMethodName(fgbg_method);
  j["accel.fgbg.rays"] = fgbg_rays;
  j["accel.ss.interleave_rows"] = ss_interleave_rows;
  j["accel.regression.batch"] = query_batch;
  j["accel.cache.size_kb"] = cache_kb;
  j["accel.cache.line_bytes"] = cache_line_bytes;
  j["accel.cache.ways"] = cache_ways;
  j["memories.glb.size_bytes"] = glb_kb * 1024;
  j["memories.sram.size_bytes"] = cpu_sram_kb * 1024;
  j["bus.width_bytes"] = bus_width_bytes;
  j["power.arch.glb_banks"] = glb_banks;
  j["power.arch.bus_route_mm"] = bus_route_mm;
  j["power.arch.image_width"] = image_width;
  j["power.arch.ss_segments_per_row"] = ss_segments_per_row;
  j["power.arch.sf_max_clusters"] = sf_max_clusters;
  j["power.arch.fusion_local_gaussians"] = fusion_local_gaussians;
  j["power.arch.fusion_local_nodes"] = fusion_local_nodes;
  j["power.arch.io_fifo_entries"] = io_fifo_entries;
  return j;
}

// SS line segment (gmmap-algorithm.md section 4.2) without the free-basis sums:
// N 4, W 4, S 12, J 24 (6 unique floats), p_L 12, p_R 12, LeftPixel 2, RightPixel 2,
// LineVec 12, PlaneWidth 4, depth_idx 1.
double Architecture::segmentRecordBytes() const {
  return 89;
}
// SF cluster (section 4.3): the segment fields + UpMean 12, PlaneVec 12, PlaneLen 4,
// NumLines 2, Updated flag 1.
double Architecture::clusterRecordBytes() const {
  return 89 + 31;
}
// Free-basis sums (section 4.5): ray ends (W, S, J) and basis (W, S, J), 2 x 40 B, depth_idx 1.
double Architecture::basisRecordBytes() const {
  return 81;
}
double Architecture::gaussianRecordBytes() const {
  return static_cast<double>(gmmap::gaussianSlotBytes(number_format));
}
double Architecture::nodeRecordBytes() const {
  return static_cast<double>(gmmap::nodeRecordBytes(number_format));
}

int Architecture::cacheSets() const {
  if (cache_kb <= 0) return 0;
  return static_cast<int>(std::floor(cache_kb * 1024 / (cache_line_bytes * cache_ways)));
}

int Architecture::cacheTagBits() const {
  const int sets = cacheSets();
  if (sets == 0) return 0;
  const int tag = ceilLog2(glb_kb * 1024) - ceilLog2(cache_line_bytes) - ceilLog2(sets);
  return tag < 1 ? 1 : tag;
}

const std::vector<std::string>& Architecture::bufferNames() {
  static const std::vector<std::string> names = {
      "cpu_sram",     "cpu_regfile",     "glb",
      "glb_bank",     "cache_data",      "cache_way",
      "cache_tag",    "segment_buffer",  "cluster_buffer",
      "bases_buffer", "local_gaussians", "local_nodes",
      "depth_fifo",   "query_fifo",      "result_fifo",
      "pose_mailbox", "regression_regs"};
  return names;
}

double Architecture::bufferKb(const std::string& name) const {
  const double rows = ss_interleave_rows;
  if (name == "cpu_sram") return cpu_sram_kb;
  if (name == "cpu_regfile") return 31.0 * 4 / 1024;
  if (name == "glb") return glb_kb;
  if (name == "glb_bank") return glb_kb / glb_banks;
  if (name == "cache_data") return cache_kb;
  if (name == "cache_way") return cache_kb > 0 ? cache_kb / cache_ways : 0;
  if (name == "cache_tag") return cacheSets() * cache_ways * (cacheTagBits() + 2) / 8.0 / 1024;
  if (name == "segment_buffer") return rows * ss_segments_per_row * segmentRecordBytes() / 1024;
  if (name == "cluster_buffer") return sf_max_clusters * clusterRecordBytes() / 1024;
  if (name == "bases_buffer") {
    if (fgbg_method == FgbgMethod::kGaussians) return 0;
    return (rows * ss_segments_per_row + sf_max_clusters) * basisRecordBytes() / 1024;
  }
  if (name == "local_gaussians") return fusion_local_gaussians * gaussianRecordBytes() / 1024;
  if (name == "local_nodes") return fusion_local_nodes * nodeRecordBytes() / 1024;
  if (name == "depth_fifo") return image_width * 2.0 / 1024;
  if (name == "query_fifo") return io_fifo_entries * 12.0 / 1024;
  if (name == "result_fifo") return io_fifo_entries * 8.0 / 1024;
  if (name == "pose_mailbox") return 48.0 / 1024;
  if (name == "regression_regs") return (query_batch * 8.0 + 2 * gaussianRecordBytes()) / 1024;
  throw std::out_of_range("unknown buffer '" + name + "'");
}

const std::vector<std::string>& Architecture::quantityNames() {
  static const std::vector<std::string> names = {"bus_bits",
                                                 "bus_wire_bits",
                                                 "address_wire_bits",
                                                 "bus_route_mm",
                                                 "segment_record_words",
                                                 "cluster_record_words",
                                                 "basis_record_words",
                                                 "gaussian_record_words",
                                                 "node_record_words",
                                                 "cache_tag_bits_all_ways",
                                                 "cache_tag_bits",
                                                 "batch",
                                                 "fgbg_rays"};
  return names;
}

double Architecture::quantity(const std::string& name) const {
  const double bus_bits = bus_width_bytes * 8.0;
  if (name == "bus_bits") return bus_bits;
  // Data + write strobes + valid/ready/last/response.
  if (name == "bus_wire_bits") return bus_bits + bus_bits / 8 + 4;
  // AxADDR 32 + AxLEN 8 + AxSIZE 3 + AxBURST 2 + AxID 4 + AxQOS 4 + AxCACHE 4 + valid/ready 2.
  if (name == "address_wire_bits") return 59;
  if (name == "bus_route_mm") return bus_route_mm;
  if (name == "segment_record_words") return std::ceil(segmentRecordBytes() / 8);
  if (name == "cluster_record_words") return std::ceil(clusterRecordBytes() / 8);
  if (name == "basis_record_words") return std::ceil(basisRecordBytes() / 8);
  if (name == "gaussian_record_words") return std::ceil(gaussianRecordBytes() / 8);
  if (name == "node_record_words") return std::ceil(nodeRecordBytes() / 8);
  if (name == "cache_tag_bits_all_ways") return cache_ways * (cacheTagBits() + 2.0);
  if (name == "cache_tag_bits") return cacheTagBits() + 2.0;
  if (name == "batch") return query_batch;
  if (name == "fgbg_rays") return fgbg_rays;
  throw std::out_of_range("unknown quantity '" + name + "'");
}

gmmap::NumberFormat Architecture::datapathFormat(const std::string& component) const {
  if (component == "fusion" || component == "regression") return number_format;
  return gmmap::NumberFormat::kFloat32;
}

}  // namespace gleanmer::power
