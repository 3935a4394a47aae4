#include "gleanmer/power/architecture.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "gleanmer/gmmap/record_codec.h"

namespace gleanmer::power {

const char* clockGatingName(ClockGating g) {
  return g == ClockGating::kEngine ? "engine" : "accelerator";
}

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

int ceilLog2(double x) {
  int bits = 0;
  while (std::ldexp(1.0, bits) < x)
    ++bits;
  return bits;
}

}  // namespace

nlohmann::ordered_json Architecture::toJson() const {
  nlohmann::ordered_json j;
  j["accel.number_format"] = number_format == gmmap::NumberFormat::kFloat19 ? "float19" : "float32";
  j["accel.fgbg.method"] = fgbgMethodName(fgbg_method);
  j["accel.fgbg.rays"] = fgbg_rays;
  j["accel.ss.slope"] = ss_interleave_rows > 1 ? "exact" : "approximate";
  if (ss_interleave_rows > 1) j["accel.ss.exact_interleave_rows"] = ss_interleave_rows;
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
  j["power.arch.clock_gating"] = clockGatingName(clock_gating);
  return j;
}

// SS line segment (docs/gmmap.md section 1) without the free-basis sums:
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
  if (name == "local_gaussians") {
    // One local buffer per frame the fusion engine holds (accel.frame_pipeline_depth).
    const auto depth = structure.find("accel.frame_pipeline_depth");
    const double frames = depth != structure.end() ? depth->second : 1.0;
    return frames * fusion_local_gaussians * gaussianRecordBytes() / 1024;
  }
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

bool Architecture::isStructureKey(const std::string& name) {
  return name.find('.') != std::string::npos;
}

double Architecture::quantity(const std::string& name) const {
  if (isStructureKey(name)) {
    const auto it = structure.find(name);
    if (it == structure.end()) throw std::out_of_range("unknown structure key '" + name + "'");
    return it->second;
  }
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
