#pragma once
// The interconnect's timing arithmetic, kernel-free (engineering.md: the bus arithmetic is tested
// without sc_start). All quantities are cycles of the router's Clock, counted from time zero.
//
// Cost of one transaction (a GP, possibly split into several AXI bursts):
//   arbitration_cycles + sum over its bursts of (address_phase_cycles + beats + response_cycles)
//   + target latency
// A channel is busy for that whole cost (the model's interconnect is not pipelined: the next
// burst on the same channel starts when the previous one has completed). See
// docs/decisions/0033-bus-timing-and-arbitration.md.

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "gleanmer/bus/burst.h"

namespace gleanmer::bus {

// Cycles a transaction made of `bursts` occupies the bus, plus the target's latency.
std::uint64_t burstCostCycles(const std::vector<Burst>& bursts, std::uint32_t address_phase_cycles,
                              std::uint64_t target_latency_cycles,
                              std::uint32_t response_cycles = 0,
                              std::uint32_t arbitration_cycles = 0);

enum class ArbitrationPolicy { kRoundRobin, kQos };

ArbitrationPolicy parseArbitrationPolicy(const std::string& name);  // "round_robin" | "qos"
const char* arbitrationPolicyName(ArbitrationPolicy policy);

struct ArbitrationRequest {
  std::uint32_t master = 0;
  std::uint8_t qos = 0;
};

// Decides the order in which simultaneously ready requests get a channel.
//   kRoundRobin: the master after the one granted last goes first, then the next, cyclically.
//   kQos:        higher AxQOS first; equal QoS falls back to round-robin.
// Requests of one master keep their relative order. The arbiter remembers the last master it
// granted (also through granted(), for requests that met no competitor).
class Arbiter {
 public:
  Arbiter(ArbitrationPolicy policy, std::uint32_t num_masters);

  ArbitrationPolicy policy() const { return policy_; }
  // Indices into `requests`, in grant order; updates the round-robin pointer.
  std::vector<std::size_t> grantOrder(const std::vector<ArbitrationRequest>& requests);
  void granted(std::uint32_t master) { last_ = master; }
  std::uint32_t lastGranted() const { return last_; }

 private:
  ArbitrationPolicy policy_;
  std::uint32_t num_masters_;
  std::uint32_t last_;
};

// One channel's busy-until bookkeeping (a channel is the read or the write path of the shared
// bus, or of one target port in the crossbar topology). It remembers until when each master's
// transactions occupy it: a master's request waits only for the *other* masters' transactions.
// How far a master overlaps its own accesses is its own timing model's business (the CPU's
// prefetch, an engine's pipelining), bounded by its OutstandingWindow; decision 0033.
class Channel {
 public:
  // Until when masters other than `master` occupy the channel.
  std::uint64_t busyUntilFor(std::uint32_t master) const;
  // Until when any master occupies it.
  std::uint64_t busyUntil() const { return busy_until_; }
  bool contended(std::uint32_t master, std::uint64_t ready) const {
    return ready < busyUntilFor(master);
  }
  std::uint64_t earliestGrant(std::uint32_t master, std::uint64_t ready) const {
    const std::uint64_t b = busyUntilFor(master);
    return ready > b ? ready : b;
  }
  // `master` occupies the channel for `cycles` from `grant`.
  void occupy(std::uint32_t master, std::uint64_t grant, std::uint64_t cycles);
  // `master` occupied the channel until `until` without the router seeing the transactions
  // (DMI accesses booked afterwards, decision 0049): other masters wait for it, the channel's
  // busy cycles do not count it.
  void occupyUntil(std::uint32_t master, std::uint64_t until);
  // Busy cycles of transactions the channel carried without seeing them (DMI accesses counted
  // afterwards); their occupancy is booked with occupyUntil.
  void countBusyCycles(std::uint64_t cycles) { busy_cycles_ += cycles; }
  std::uint64_t busyCycles() const { return busy_cycles_; }

 private:
  std::vector<std::uint64_t> until_;  // per master
  std::uint64_t busy_until_ = 0;
  std::uint64_t busy_cycles_ = 0;
};

// A master's limit on transactions in flight. An LT master that issues several transactions for
// the same time (e.g. an engine's prefetches) has them admitted only as earlier ones complete.
class OutstandingWindow {
 public:
  explicit OutstandingWindow(std::uint32_t limit = 0) : limit_(limit) {}  // 0 = unlimited
  std::uint32_t limit() const { return limit_; }
  // Earliest cycle >= ready at which one more transaction may be issued.
  std::uint64_t admit(std::uint64_t ready);
  // Records a transaction admitted by admit() that completes at `completion`.
  void issue(std::uint64_t completion);
  std::size_t inFlightAt(std::uint64_t cycle) const;

 private:
  std::uint32_t limit_;
  std::vector<std::uint64_t> completions_;  // sorted ascending
};

// A declarative address map: named regions, overlaps rejected when a region is added.
struct Region {
  std::string name;
  std::uint64_t base = 0;
  std::uint64_t size = 0;
  std::size_t target = 0;    // index of the router's initiator port
  std::uint64_t offset = 0;  // target-local address of `base`
  std::uint64_t end() const { return base + size; }
};

class AddressMap {
 public:
  // Throws std::invalid_argument naming both regions on overlap, or on size 0 / wrap-around.
  void add(Region region);
  // Region containing [address, address + length), or nullptr (DECERR). An access that starts
  // inside a region and runs past its end also decodes to nullptr.
  const Region* decode(std::uint64_t address, std::uint64_t length = 1) const;
  const std::vector<Region>& regions() const { return regions_; }  // sorted by base

 private:
  std::vector<Region> regions_;
};

}  // namespace gleanmer::bus
