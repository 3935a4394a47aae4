#pragma once
// DatapathLibrary: the per-action recipes of power/tables/actions.json (docs/power.md,
// "Derivation"). Each action of the vocabulary is described by what its datapath does:
//   ops    counts of primitive operations (fp32_add, fp19_mul, int16_add, ...), of generic
//          "fp_*" operations that take the component's datapath format (architecture.h), and
//          of macros (exp, cholesky3, gaussian_eval, ...) that expand into primitives;
//   sram   accesses to named buffers (architecture.h bufferKb) with a width and a count;
//   wire   bits moved over a route length (the AXI interconnect);
//   pj     a literal energy with its own provenance (synthesis numbers, calibrated values).
// Counts, widths and lengths are numbers or names of architecture quantities
// ("segment_record_words", "bus_bits", ...), so one recipe serves every configuration.
//
// Primitive energies are published 45 nm / 0.9 V figures (Horowitz, ISSCC 2014) or derived
// from them ("pj_of": a multiple of another primitive); each carries its provenance.
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "gleanmer/power/architecture.h"

namespace gleanmer::power {

struct Primitive {
  std::string name;
  double pj = 0;  // reference node and voltage
  std::string provenance;
};

// A number or the name of an architecture quantity.
struct Quantity {
  double value = 0;
  std::string name;  // empty: use value
  double resolve(const Architecture& arch) const;
  std::string text() const;
};

struct SramAccess {
  std::string buffer;  // Architecture::bufferKb name
  Quantity bits;       // access width
  Quantity count;      // accesses per action
};

struct WireTransfer {
  Quantity bits;  // bits toggling path
  Quantity mm;    // route length
};

struct ActionRecipe {
  std::string component;
  std::string action;
  std::string per;   // what one action is ("per valid pixel", ...)
  std::string note;  // the derivation in words
  nlohmann::json ops = nlohmann::json::object();
  std::vector<SramAccess> sram;
  std::optional<WireTransfer> wire;
  std::optional<double> pj;  // literal energy at the corner (no scaling)
  std::string provenance;    // for literal rows
};

// Primitive counts after expanding macros and generic fp ops for one format.
using OpCounts = std::map<std::string, double>;

class DatapathLibrary {
 public:
  // Throws TableError naming the file and key on malformed input.
  static DatapathLibrary load(const std::filesystem::path& file);

  const std::string& source() const { return source_; }
  double referenceNodeNm() const { return reference_node_nm_; }
  double referenceVdd() const { return reference_vdd_; }
  const std::map<std::string, Primitive>& primitives() const { return primitives_; }
  const std::vector<ActionRecipe>& actions() const { return actions_; }
  const ActionRecipe* findAction(const std::string& component, const std::string& action) const;

  // SRAM energy per access at the reference node: pj_64b_8kb * (bits/64) * (kb/8)^exponent.
  double sramPj(double kb, double bits) const;
  // Wire energy at the reference voltage: bits * activity * C[fF/um] * 1000 um/mm * mm * V^2.
  double wirePj(double bits, double mm) const;

  // Expands an ops object (primitives, generic fp_* ops, macros) into primitive counts.
  OpCounts expand(const nlohmann::json& ops, gmmap::NumberFormat format,
                  const std::string& where) const;
  OpCounts expandAction(const ActionRecipe& r, const Architecture& arch) const;

 private:
  void expandInto(const nlohmann::json& ops, gmmap::NumberFormat format, double scale,
                  OpCounts& out, const std::string& where, int depth) const;

  std::string source_;
  double reference_node_nm_ = 45;
  double reference_vdd_ = 0.9;
  std::map<std::string, Primitive> primitives_;
  std::map<std::string, nlohmann::json> macros_;
  std::vector<ActionRecipe> actions_;
  double sram_pj_64b_8kb_ = 0;
  double sram_exponent_ = 0.5;
  std::string sram_provenance_;
  double wire_ff_per_um_ = 0;
  double wire_activity_ = 0;
  std::string wire_provenance_;
};

// A generic "fp_*" operation in the given format ("fp_mul" -> "fp19_mul"); others unchanged.
std::string genericToFormat(const std::string& op, gmmap::NumberFormat format);

// Shared JSON helpers for the table loaders: each throws TableError(file, key, ...).
namespace table_json {
nlohmann::json parseFile(const std::filesystem::path& file);
const nlohmann::json& member(const nlohmann::json& obj, const std::string& name,
                             const std::string& file, const std::string& key);
double number(const nlohmann::json& obj, const std::string& name, const std::string& file,
              const std::string& key);
std::string text(const nlohmann::json& obj, const std::string& name, const std::string& file,
                 const std::string& key);
std::string optionalText(const nlohmann::json& obj, const std::string& name,
                         const std::string& file, const std::string& key);
Quantity quantity(const nlohmann::json& v, const std::string& file, const std::string& key);
std::string fnv1aHex(const std::string& bytes);
std::string fileHash(const std::filesystem::path& file);
}  // namespace table_json

}  // namespace gleanmer::power
