#include "gleanmer/bus/bus_timing.h"

#include <algorithm>
#include <numeric>
#include <sstream>
#include <stdexcept>

namespace gleanmer::bus {

std::uint64_t burstCostCycles(const std::vector<Burst>& bursts, std::uint32_t address_phase_cycles,
                              std::uint64_t target_latency_cycles, std::uint32_t response_cycles,
                              std::uint32_t arbitration_cycles) {
  std::uint64_t cycles = target_latency_cycles + arbitration_cycles;
  for (const Burst& b : bursts)
    cycles += std::uint64_t{address_phase_cycles} + b.beats + response_cycles;
  return cycles;
}

ArbitrationPolicy parseArbitrationPolicy(const std::string& name) {
  if (name == "round_robin") return ArbitrationPolicy::kRoundRobin;
  if (name == "qos") return ArbitrationPolicy::kQos;
  throw std::invalid_argument("unknown arbitration policy '" + name +
                              "' (expected round_robin or qos)");
}

const char* arbitrationPolicyName(ArbitrationPolicy policy) {
  return policy == ArbitrationPolicy::kQos ? "qos" : "round_robin";
}

Arbiter::Arbiter(ArbitrationPolicy policy, std::uint32_t num_masters)
    : policy_(policy),
      num_masters_(std::max<std::uint32_t>(num_masters, 1)),
      last_(num_masters_ - 1) {}

std::vector<std::size_t> Arbiter::grantOrder(const std::vector<ArbitrationRequest>& requests) {
  std::vector<std::size_t> order(requests.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  const std::uint32_t start = last_;
  auto rr_rank = [&](std::uint32_t master) {
    // Distance after the last granted master: last+1 ranks 0, last ranks num_masters - 1.
    return (master + num_masters_ - start - 1) % num_masters_;
  };
  // Round-robin over masters: each master gets one grant per round, its requests in order.
  std::vector<std::uint32_t> round(requests.size(), 0);
  {
    std::vector<std::uint32_t> seen(num_masters_, 0);
    for (std::size_t i = 0; i < requests.size(); ++i) {
      round[i] = seen[requests[i].master % num_masters_]++;
    }
  }
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    const ArbitrationRequest& ra = requests[a];
    const ArbitrationRequest& rb = requests[b];
    if (policy_ == ArbitrationPolicy::kQos && ra.qos != rb.qos) return ra.qos > rb.qos;
    if (round[a] != round[b]) return round[a] < round[b];
    return rr_rank(ra.master % num_masters_) < rr_rank(rb.master % num_masters_);
  });
  if (!order.empty()) last_ = requests[order.back()].master % num_masters_;
  return order;
}

std::uint64_t Channel::busyUntilFor(std::uint32_t master) const {
  std::uint64_t b = 0;
  for (std::size_t m = 0; m < until_.size(); ++m) {
    if (m != master && until_[m] > b) b = until_[m];
  }
  return b;
}

void Channel::occupy(std::uint32_t master, std::uint64_t grant, std::uint64_t cycles) {
  if (until_.size() <= master) until_.resize(static_cast<std::size_t>(master) + 1, 0);
  const std::uint64_t end = grant + cycles;
  if (end > until_[master]) until_[master] = end;
  if (end > busy_until_) busy_until_ = end;
  busy_cycles_ += cycles;
}

void Channel::occupyUntil(std::uint32_t master, std::uint64_t until) {
  if (until_.size() <= master) until_.resize(static_cast<std::size_t>(master) + 1, 0);
  if (until > until_[master]) until_[master] = until;
  if (until > busy_until_) busy_until_ = until;
}

std::uint64_t OutstandingWindow::admit(std::uint64_t ready) {
  if (limit_ == 0) return ready;
  // Retire everything that has completed by `ready`.
  auto done = std::upper_bound(completions_.begin(), completions_.end(), ready);
  completions_.erase(completions_.begin(), done);
  if (completions_.size() < limit_) return ready;
  // Wait until enough in-flight transactions complete to leave one free slot.
  const std::size_t must_retire = completions_.size() - limit_ + 1;
  const std::uint64_t at = completions_[must_retire - 1];
  completions_.erase(completions_.begin(), completions_.begin() + static_cast<long>(must_retire));
  return at;
}

void OutstandingWindow::issue(std::uint64_t completion) {
  if (limit_ == 0) return;
  completions_.insert(std::upper_bound(completions_.begin(), completions_.end(), completion),
                      completion);
}

std::size_t OutstandingWindow::inFlightAt(std::uint64_t cycle) const {
  return static_cast<std::size_t>(
      completions_.end() - std::upper_bound(completions_.begin(), completions_.end(), cycle));
}

void AddressMap::add(Region region) {
  if (region.size == 0) {
    throw std::invalid_argument("address map: region '" + region.name + "' has size 0");
  }
  if (region.base + region.size < region.base) {
    throw std::invalid_argument("address map: region '" + region.name + "' wraps around");
  }
  for (const Region& r : regions_) {
    if (region.base < r.end() && r.base < region.end()) {
      std::ostringstream os;
      os << std::hex << "address map: region '" << region.name << "' [0x" << region.base << ", 0x"
         << region.end() << ") overlaps '" << r.name << "' [0x" << r.base << ", 0x" << r.end()
         << ")";
      throw std::invalid_argument(os.str());
    }
  }
  auto pos = std::upper_bound(regions_.begin(), regions_.end(), region,
                              [](const Region& a, const Region& b) { return a.base < b.base; });
  regions_.insert(pos, std::move(region));
}

const Region* AddressMap::decode(std::uint64_t address, std::uint64_t length) const {
  auto it = std::upper_bound(regions_.begin(), regions_.end(), address,
                             [](std::uint64_t a, const Region& r) { return a < r.base; });
  if (it == regions_.begin()) return nullptr;
  --it;
  const std::uint64_t last = address + (length == 0 ? 0 : length - 1);
  if (address >= it->end() || last >= it->end() || last < address) return nullptr;
  return &*it;
}

}  // namespace gleanmer::bus
