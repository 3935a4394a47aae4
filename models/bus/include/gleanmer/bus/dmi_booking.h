#pragma once
// The initiator side of DMI booking (docs/dmi-booking.md). DMI accesses do not pass the
// interconnect; a DMI user books them afterwards so that other masters wait for them exactly as
// for the same accesses through b_transport. The last access of each direction before the
// initiator yields is enough: a channel remembers until when each master occupies it, and the
// initiator's accesses are in time order. The router implements the interface with its
// DmiBookingLedger. The user also hands over how many DMI accesses it made, so that the bus
// statistics count what the bus would have carried, whether DMI is on or off.

#include <cstdint>
#include <systemc>
#include <tlm>

#include "gleanmer/bus/burst_type.h"

namespace gleanmer::bus {

class DmiBooking {
 public:
  // `master`'s DMI access (a read or a write at global `address`) issued at `issue`.
  virtual void bookDmiAccess(std::uint32_t master, bool write, std::uint64_t address,
                             const sc_core::sc_time& issue) = 0;
  // `master` made `count` DMI accesses (reads or writes) of `length` bytes each, inside the DMI
  // window that holds global `address`, since it last reported. Each counts in the statistics as
  // the uncontended single transaction it would have been through b_transport.
  virtual void countDmiAccesses(std::uint32_t master, bool write, std::uint64_t address,
                                std::uint64_t length, std::uint64_t count) = 0;

 protected:
  ~DmiBooking() = default;
};

// Attached by an initiator to its get_direct_mem_ptr payload; a router that grants DMI fills it
// with the interface to book the accesses on and the initiator's master id.
class DmiBookingExtension : public tlm::tlm_extension<DmiBookingExtension> {
 public:
  DmiBooking* booking = nullptr;
  std::uint32_t master = kUnknownMaster;

  tlm::tlm_extension_base* clone() const override { return new DmiBookingExtension(*this); }
  void copy_from(const tlm::tlm_extension_base& other) override {
    *this = static_cast<const DmiBookingExtension&>(other);
  }
};

}  // namespace gleanmer::bus
