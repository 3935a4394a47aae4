#pragma once
// AXI-4 attributes carried on a tlm_generic_payload as an *ignorable* extension
// (docs/architecture.md "SoC platform"): a target that does not know it still sees a plain
// generic-payload read or write. The router reads it to cost bursts (beats of `size` bytes,
// INCR/WRAP/FIXED) and stamps `master_id` with the index of the master port the transaction came in
// on, so targets such as the global buffer can count per requester.

#include <cstdint>
#include <tlm>

#include "gleanmer/bus/burst_type.h"

namespace gleanmer::bus {

class AxiExtension : public tlm::tlm_extension<AxiExtension> {
 public:
  std::uint32_t id = 0;      // AxID (transaction id; same id = same ordering stream)
  std::uint16_t length = 0;  // AxLEN + 1: beats, 1..256; 0 = derive from data length (INCR)
  std::uint16_t size = 0;    // bytes per beat (AxSIZE as a byte count); 0 = bus width
  BurstType burst = BurstType::kIncr;
  std::uint8_t qos = 0;                      // AxQOS, 0..15, higher wins under the QoS policy
  std::uint8_t cache = 0;                    // AxCACHE bits (bufferable, modifiable, r/w-allocate)
  std::uint8_t prot = 0;                     // AxPROT bits
  bool exclusive = false;                    // AxLOCK
  std::uint32_t master_id = kUnknownMaster;  // set by the router (its master port index)

  tlm::tlm_extension_base* clone() const override { return new AxiExtension(*this); }
  void copy_from(const tlm::tlm_extension_base& other) override {
    *this = static_cast<const AxiExtension&>(other);
  }
};

// A response attribute (ignorable): when a payload carries it, the router stores how long the
// transaction waited for other masters and for its outstanding window (grant - ready), as time.
// The CPU uses it to keep contention out of the steady-state fetch cost it derives from a
// decode-miss fetch: a contended miss pays the wait once, not every execution
// (docs/dmi-booking.md).
class BusWaitExtension : public tlm::tlm_extension<BusWaitExtension> {
 public:
  sc_core::sc_time wait = sc_core::SC_ZERO_TIME;

  tlm::tlm_extension_base* clone() const override { return new BusWaitExtension(*this); }
  void copy_from(const tlm::tlm_extension_base& other) override {
    *this = static_cast<const BusWaitExtension&>(other);
  }
};

// The master id of a payload, or kUnknownMaster if it carries no extension.
inline std::uint32_t masterIdOf(const tlm::tlm_generic_payload& gp) {
  const AxiExtension* ext = nullptr;
  gp.get_extension(ext);
  return ext != nullptr ? ext->master_id : kUnknownMaster;
}

}  // namespace gleanmer::bus
