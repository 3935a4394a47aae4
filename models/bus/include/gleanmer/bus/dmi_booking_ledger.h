#pragma once
// DmiBookingLedger: the router's record of the DMI grants it handed out, and the two rules that
// keep DMI exact while another master shares a channel (docs/dmi-booking.md):
//
// - Revocation: when a master requests a channel (b_transport), the grants of every *other*
//   master to targets behind that channel are revoked at once: they are dropped from the ledger
//   and the revoke callback invalidates them on that master's backward path. A master is never
//   revoked for its own traffic.
// - Booking: DMI accesses do not pass the interconnect, so a DMI user books its last DMI read and
//   write before it yields (bus::DmiBooking). The access occupies its channel until its ready
//   cycle + the granted DMI latency, as the same uncontended transaction through b_transport
//   would: other masters wait for it; the channel's busy cycles do not count it. An access
//   through a grant that was revoked meanwhile books nothing (the user then used b_transport).
//
// Kernel-free: all times are cycles of the router's clock. The router maps addresses to targets
// and targets to channel indices (one per shared bus, one per target port on a crossbar).

#include <cstddef>
#include <cstdint>
#include <functional>
#include <utility>
#include <vector>

#include "gleanmer/bus/bus_timing.h"

namespace gleanmer::bus {

// A DMI grant handed to a master: [lo, hi] in global addresses, behind `target`.
struct DmiGrant {
  std::uint32_t master = 0;
  std::size_t target = 0;
  std::size_t channel = 0;  // index of the read/write channel pair the target sits behind
  std::uint64_t lo = 0;
  std::uint64_t hi = 0;
  std::uint64_t read_cycles = 0;  // granted DMI latencies (router cost included)
  std::uint64_t write_cycles = 0;
};

class DmiBookingLedger {
 public:
  // Invalidates [lo, hi] on `master`'s backward path (invalidate_direct_mem_ptr).
  using Revoke = std::function<void(std::uint32_t master, std::uint64_t lo, std::uint64_t hi)>;

  explicit DmiBookingLedger(Revoke revoke) : revoke_(std::move(revoke)) {}

  // Records a grant; it replaces the same master's earlier grant of the same range.
  void recordGrant(const DmiGrant& grant);
  // `master` requests channel `channel`: revokes the other masters' grants behind it.
  void channelRequested(std::uint32_t master, std::size_t channel);
  // `target` invalidated its global range [lo, hi]: the grants overlapping it are gone. (The
  // router forwards the target's invalidation to the masters; no revoke callback here.)
  void targetInvalidated(std::size_t target, std::uint64_t lo, std::uint64_t hi);
  // Books `master`'s DMI access (a read or a write at `address`, behind `target`, ready at
  // `ready`) on `channel` and as `arbiter`'s last grant. False, and nothing booked, if no grant
  // of `master` covers it.
  bool book(Channel& channel, Arbiter& arbiter, std::uint32_t master, bool write,
            std::size_t target, std::uint64_t address, std::uint64_t ready) const;

  const std::vector<DmiGrant>& grants() const { return grants_; }

 private:
  Revoke revoke_;
  std::vector<DmiGrant> grants_;
};

}  // namespace gleanmer::bus
