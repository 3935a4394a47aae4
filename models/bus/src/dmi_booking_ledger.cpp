#include "gleanmer/bus/dmi_booking_ledger.h"

#include <algorithm>

namespace gleanmer::bus {

void DmiBookingLedger::recordGrant(const DmiGrant& grant) {
  std::erase_if(grants_, [&](const DmiGrant& g) {
    return g.master == grant.master && g.target == grant.target && g.lo == grant.lo &&
           g.hi == grant.hi;
  });
  grants_.push_back(grant);
}

void DmiBookingLedger::channelRequested(std::uint32_t master, std::size_t channel) {
  if (grants_.empty()) return;
  std::vector<DmiGrant> revoked;
  std::erase_if(grants_, [&](const DmiGrant& g) {
    if (g.master == master || g.channel != channel) return false;
    revoked.push_back(g);
    return true;
  });
  // Called after the ledger is consistent: a master may ask for DMI again from its callback.
  for (const DmiGrant& g : revoked)
    revoke_(g.master, g.lo, g.hi);
}

void DmiBookingLedger::targetInvalidated(std::size_t target, std::uint64_t lo, std::uint64_t hi) {
  std::erase_if(grants_,
                [&](const DmiGrant& g) { return g.target == target && g.lo <= hi && lo <= g.hi; });
}

bool DmiBookingLedger::book(Channel& channel, Arbiter& arbiter, std::uint32_t master, bool write,
                            std::size_t target, std::uint64_t address, std::uint64_t ready) const {
  const auto grant = std::find_if(grants_.begin(), grants_.end(), [&](const DmiGrant& g) {
    return g.master == master && g.target == target && address >= g.lo && address <= g.hi;
  });
  if (grant == grants_.end()) return false;  // revoked meanwhile: nothing was done through it
  channel.occupyUntil(master, ready + (write ? grant->write_cycles : grant->read_cycles));
  arbiter.granted(master);
  return true;
}

}  // namespace gleanmer::bus
