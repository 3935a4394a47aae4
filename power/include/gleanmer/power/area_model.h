#pragma once
// AreaModel: per-component area (mm2) at 16 nm from the architecture knobs
// (power/tables/area.json, docs/power.md "Area model").
//
//   logic  = (sum over the component's datapaths of the primitive units its recipe uses, one
//             unit per operation: a fully pipelined datapath, copies x; plus the component's
//             declared shared units, count x one primitive unit) x unit area at 45 nm
//             (Horowitz ISSCC 2014) x the 45 -> 16 nm area factor x (1 + logic overhead),
//             or a literal logic_mm2 with its provenance (CPU, interconnect, IO);
//
// Copies and unit counts are numbers or quantities (Architecture::quantity), including the
// configuration keys of the structural description ("accel.rtree.box_test_lanes"): the count
// that sets an engine's cycles sets its area.
//   sram   = sum of the component's buffers (Architecture::bufferKb) x mm2 per KB.
//
// The knobs move exactly their component: cache size -> cache; number format -> fusion and
// regression; SS interleave -> ss; free-bases method -> fgbg; batch -> regression.
// fig7cSteps(chip) evaluates the paper's cumulative steps (baseline -> FGBG from Gaussians -> slope
// approximation -> 19-bit) from the knobs; nothing of Fig. 7c is written in.
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "gleanmer/power/architecture.h"
#include "gleanmer/power/datapath.h"

namespace gleanmer::power {

struct AreaPart {
  std::string name;  // datapath action or buffer name
  std::string kind;  // "datapath", "buffer", "literal"
  double mm2 = 0;
  double kb = 0;  // buffers only
};

struct ComponentArea {
  std::string component;
  double logic_mm2 = 0;  // including the logic overhead
  double sram_mm2 = 0;
  double sram_kb = 0;
  bool accelerator = false;  // part of the GMMap accelerator (Fig. 7c scope)
  std::vector<AreaPart> parts;
  double totalMm2() const { return logic_mm2 + sram_mm2; }
};

struct AreaBreakdown {
  std::vector<ComponentArea> components;  // in area.json order
  double total_mm2 = 0;
  double accelerator_mm2 = 0;
  double logic_mm2 = 0;
  double sram_mm2 = 0;
  double sram_kb = 0;
  // The logic as a gate count: logic mm2 over the area table's "nand2" cell (0 without one).
  double gate_equivalents = 0;
  const ComponentArea* find(const std::string& component) const;
};

struct AreaStep {
  std::string label;
  Architecture arch;
  AreaBreakdown area;
  double reduction = 0;  // accelerator area vs the first step, as a fraction (0.38 = -38%)
};

class AreaModel {
 public:
  // Loads area.json and the actions file it names (relative to it). Throws TableError.
  static AreaModel load(const std::filesystem::path& area_file);

  AreaBreakdown evaluate(const Architecture& arch) const;
  // The steps from `chip` with the approximations undone (segments, 4-row interleave, float32)
  // to `chip`'s approximations applied one by one.
  std::vector<AreaStep> fig7cSteps(const Architecture& chip) const;

  const DatapathLibrary& library() const { return library_; }
  const std::string& source() const { return source_; }
  std::vector<std::string> components() const;
  // One cell of a unit of units_um2 ("dff") at the target node, without the logic overhead.
  // Throws TableError for an unknown unit.
  double cellMm2(const std::string& unit) const;
  // Provenance texts for the report: "logic_scaling", "sram", "logic_overhead", "unit:<name>",
  // "component:<name>".
  const std::map<std::string, std::string>& provenance() const { return provenance_; }

 private:
  struct DatapathRef {
    std::string action;
    Quantity copies{1, {}};
    // config key -> value: an Architecture::toJson key, or a structure key (a number or flag
    // of Architecture::structure: "true"/"false" or the number).
    std::map<std::string, std::string> when;
  };
  // A shared arithmetic unit: `count` copies of one primitive ("fp_mul" takes the component's
  // datapath format), time-shared by the component's operations.
  struct UnitRef {
    std::string unit;
    Quantity count{1, {}};
    std::map<std::string, std::string> when;  // as DatapathRef::when
  };
  struct ComponentDef {
    std::string name;
    std::vector<DatapathRef> datapaths;
    std::vector<UnitRef> units;
    std::vector<std::string> buffers;
    double logic_mm2 = -1;  // literal, < 0 = from datapaths
  };

  DatapathLibrary library_;
  std::string source_;
  double logic_factor_ = 1;
  double logic_overhead_ = 0;
  double sram_mm2_per_kb_ = 0;
  std::map<std::string, double> unit_um2_;
  std::vector<ComponentDef> components_;
  std::vector<std::string> accelerator_;
  std::map<std::string, std::string> provenance_;
};

}  // namespace gleanmer::power
