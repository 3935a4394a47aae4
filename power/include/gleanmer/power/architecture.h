#pragma once
// Architecture: the hardware knobs that change energy per action and area (docs/power.md,
// "Architecture knobs"). The energy tables and the area table are parametric in these knobs:
// e.g. the Gaussian-cache access energy follows the cache size, the fusion and regression
// datapaths follow the number format, the SS segment buffer follows the interleave.
//
// Defaults are the Gleanmer chip (paper Figs. 3-8); baseline() is the starting point of the
// paper's Fig. 7c (segments-based free bases, 4-row SS interleave, float32 Gaussians).
// The power library reads no configuration: the platform derives an Architecture from its typed
// configuration (platform::architectureOf), whose keys are named in brackets below.
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "gleanmer/gmmap/params.h"

namespace gleanmer::power {

// How free Gaussian bases are generated (config key accel.fgbg.method).
enum class FgbgMethod {
  kSegments,  // "segments": baseline GMMap, per-pixel ray sums accumulated per line segment
  kGaussians  // "gaussians": Gleanmer, K representative rays sampled from each occupied Gaussian
};
const char* fgbgMethodName(FgbgMethod m);

// Where the accelerator's clock is gated (config key power.arch.clock_gating): the clock energy
// of an accelerator engine is charged in the cycles its clock runs.
enum class ClockGating {
  kEngine,      // "engine": each engine's clock runs only while that engine is busy
  kAccelerator  // "accelerator": the accelerator's clock runs through a whole construction or
                // query phase, so every engine's registers are clocked while any engine works
};
const char* clockGatingName(ClockGating g);

// The microarchitecture assumptions of the energy and area model (documented in docs/power.md;
// config keys power.arch.*, registered by the platform).
struct ArchitectureAssumptions {
  int glb_banks = 16;            // 512 KB as 16 x 32 KB banks   [power.arch.glb_banks]
  double bus_route_mm = 1.0;     // average AXI route length     [power.arch.bus_route_mm]
  int image_width = 640;         // depth FIFO holds one row     [power.arch.image_width]
  int ss_segments_per_row = 32;  // segment buffer rows x this   [power.arch.ss_segments_per_row]
  int sf_max_clusters = 64;      // SF incomplete clusters       [power.arch.sf_max_clusters]
  int fusion_local_gaussians = 256;  // local Gaussian buffer [power.arch.fusion_local_gaussians]
  int fusion_local_nodes = 64;       // local R-tree node buffer     [power.arch.fusion_local_nodes]
  int io_fifo_entries = 16;          // query/result FIFO depth      [power.arch.io_fifo_entries]
  ClockGating clock_gating = ClockGating::kAccelerator;  //        [power.arch.clock_gating]
};

struct Architecture : ArchitectureAssumptions {
  // --- the chip's knobs (the configuration key each follows in brackets) ---
  gmmap::NumberFormat number_format = gmmap::NumberFormat::kFloat19;  // [accel.number_format]
  FgbgMethod fgbg_method = FgbgMethod::kGaussians;                    // [accel.fgbg.method]
  int fgbg_rays = 7;           // representative rays per Gaussian     [accel.fgbg.rays]
  int ss_interleave_rows = 1;  // 1 = approximate slope, else exact with this many rows
                               //   [accel.ss.slope, accel.ss.exact_interleave_rows]
  int query_batch = 16;        // coordinates per batch               [accel.regression.batch]
  double cache_kb = 44;        // Gaussian cache, 0 = no cache        [accel.cache.size_kb]
  int cache_line_bytes = 64;   //                                     [accel.cache.line_bytes]
  int cache_ways = 4;          // resolved: all lines when fully assoc. [accel.cache.ways]
  double glb_kb = 512;         // global buffer                       [memories.glb.size_bytes]
  double cpu_sram_kb = 32;     // CPU instruction/data SRAM           [memories.sram.size_bytes]
  int bus_width_bytes = 8;     // AXI data width                      [bus.width_bytes]

  // The structural description of the engines and memories (unit counts, initiation intervals,
  // datapath widths): every numeric or boolean configuration value under accel.*, bus.* and
  // memories.*, by its key (true = 1). The same values set the engines' cycles, so a recipe or
  // an area row that names a key here (a quantity "accel.rtree.box_test_lanes") makes the area
  // and energy follow the knob that buys the speed. Empty for a default-constructed
  // Architecture: the platform fills it (platform::architectureOf).
  std::map<std::string, double> structure;

  static Architecture gleanmer();  // the chip (= default-constructed)
  static Architecture baseline();  // Fig. 7c baseline: segments, 4 rows, float32

  // The knobs as a flat JSON object of configuration keys, for reports and the area table's
  // conditions: accel.ss.slope (and accel.ss.exact_interleave_rows when exact), no other
  // derived names.
  nlohmann::ordered_json toJson() const;

  // --- derived sizes (bytes), shared by the energy tables and the area model ---
  double segmentRecordBytes() const;   // SS line segment without free bases
  double clusterRecordBytes() const;   // SF incomplete cluster without free bases
  double basisRecordBytes() const;     // ray-end + basis sums (W, S, J twice)
  double gaussianRecordBytes() const;  // map/local Gaussian record in the number format
  double nodeRecordBytes() const;      // R-tree node record in the number format
  int cacheSets() const;               // 0 when there is no cache
  int cacheTagBits() const;            // per line, plus 2 state bits in the tag array

  // Named buffers (KB) that energy recipes and the area table refer to ("segment_buffer", ...).
  // Throws std::out_of_range for an unknown name.
  double bufferKb(const std::string& name) const;
  static const std::vector<std::string>& bufferNames();

  // Named quantities used as counts or widths in the energy recipes ("bus_bits",
  // "segment_record_words", ...), or a configuration key of `structure` (a name with a dot).
  // Throws std::out_of_range for an unknown name.
  double quantity(const std::string& name) const;
  static const std::vector<std::string>& quantityNames();
  // A name with a dot is a configuration key, resolved from `structure` at evaluation.
  static bool isStructureKey(const std::string& name);

  // Number format of a component's "fp" datapath: fusion and regression follow number_format,
  // everything else is float32 (the paper: 19-bit Fusion and Regression engines, covariance and
  // the generation datapath in 32 bit).
  gmmap::NumberFormat datapathFormat(const std::string& component) const;
};

}  // namespace gleanmer::power
