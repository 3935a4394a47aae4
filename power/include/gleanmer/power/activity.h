#pragma once
// Activity: what the hardware did during one phase of a run, in the vocabulary of the energy
// tables (docs/power.md, "Activity vocabulary").
//
//   counts     per (component, action): how many times the action happened
//              (e.g. ("ss", "pixel_processed"), ("cache", "read_hit"), ("glb", "read_beat"));
//   residency  per (component, power state): cycles the component spent in that state;
//   domain     the clock domain / corner the cycles belong to ("construction" or "query");
//   elapsed    the phase length in cycles of that domain (simulated time of the phase).
//
// Names are plain strings ([a-z0-9_], starting with a letter). The Activity accepts any well-formed
// name; the energy model checks every name against the energy table of the corner and rejects
// unknown components and actions (UnknownNameError), so a typo cannot silently cost 0 pJ.
// The canonical list of names is in vocabulary.h.
//
// Counting never touches timing: an Activity is plain data (no SystemC), filled by the engines'
// own counters and read only by the energy model and the reports. Hot loops should take a
// Counter handle once (`auto c = act.counter("ss", "pixel_processed"); *c += n;`): the handle
// is a stable pointer into the map, so counting is one add.
#include <cstdint>
#include <map>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <utility>

#include "gleanmer/power/vocabulary.h"

namespace gleanmer::power {

using Count = std::uint64_t;

// Power states of a component. Clock-gated idle keeps leakage and stops the component's clock.
enum class PowerState : std::uint8_t { kActive, kIdle };
const char* powerStateName(PowerState s);          // "active", "idle"
PowerState parsePowerState(const std::string& s);  // throws std::invalid_argument

// A (component, action) or (component, state) key.
struct Key {
  std::string component;
  std::string action;
  auto operator<=>(const Key&) const = default;
};

// Thrown for malformed names or an inconsistent activity (mixed domains, residency > elapsed).
class ActivityError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// True for [a-z][a-z0-9_]*.
bool isValidName(const std::string& name);

class Activity {
 public:
  Activity() = default;
  explicit Activity(std::string domain, Count elapsed_cycles = 0);

  const std::string& domain() const { return domain_; }
  Count elapsedCycles() const { return elapsed_cycles_; }
  void setElapsedCycles(Count cycles) { elapsed_cycles_ = cycles; }

  // Adds n occurrences of an action. Throws ActivityError on a malformed name.
  void add(const std::string& component, const std::string& action, Count n = 1);
  // A stable pointer to the count (created at 0), for hot loops.
  Count* counter(const std::string& component, const std::string& action);
  Count count(const std::string& component, const std::string& action) const;  // 0 if absent
  void add(ActionName name, Count n = 1) { add(name.component, name.action, n); }
  Count* counter(ActionName name) { return counter(name.component, name.action); }
  Count count(ActionName name) const { return count(name.component, name.action); }

  // Cycles a component spent in a power state (in this activity's domain).
  void addResidency(const std::string& component, PowerState state, Count cycles);
  Count residency(const std::string& component, PowerState state) const;

  const std::map<Key, Count>& counts() const { return counts_; }
  const std::map<std::pair<std::string, PowerState>, Count>& residencies() const {
    return residency_;
  }

  // Sums counts, residencies and elapsed cycles. Both must have the same domain (or one is
  // empty); throws ActivityError otherwise.
  Activity& operator+=(const Activity& other);

 private:
  std::string domain_;
  Count elapsed_cycles_ = 0;
  std::map<Key, Count> counts_;  // std::map: stable addresses and deterministic order
  std::map<std::pair<std::string, PowerState>, Count> residency_;
};

// JSON form (for files given to gleanmer-power-table --fit and for reports):
//   {"domain": "construction", "elapsed_cycles": N,
//    "counts": {"ss": {"accept": n, ...}, ...},
//    "residency": {"ss": {"active": n, "idle": n}, ...}}
// activityFromJson throws ActivityError naming the key on malformed input.
nlohmann::ordered_json toJson(const Activity& activity);
Activity activityFromJson(const nlohmann::json& json);

}  // namespace gleanmer::power
