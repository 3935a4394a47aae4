#pragma once
// GlobalBuffer: the 512 KB on-chip buffer that holds the map (docs/architecture.md "SoC platform").
// An Sram that counts reads, writes and bytes per requester (the AxiExtension master id stamped by
// the router) and tracks its high-water mark; these counters feed the energy model.
//
// It never grants DMI: every access must be seen to be counted (docs/decisions/0035).

#include <cstdint>
#include <map>

#include "gleanmer/bus/sram.h"

namespace gleanmer::bus {

// The 512 KB are 16 macros of 32 KB (power.arch.glb_banks) selected by the address's high bits:
// one access reads one macro, so the banks set the energy per access and the area, not the
// bandwidth; the word of one macro (word_bytes) is what a beat is read from.
struct GlobalBufferConfig {
  std::uint64_t size_bytes = 512 * 1024;
  std::uint32_t read_latency_cycles = 1;
  std::uint32_t write_latency_cycles = 1;
  std::uint32_t word_bytes = 8;       // SRAM word; a wider bus beat takes ceil(beat / word) cycles
  std::uint32_t bus_width_bytes = 8;  // the bus beat (the platform sets bus.width_bytes)
};

struct RequesterCounters {
  std::uint64_t reads = 0;
  std::uint64_t writes = 0;
  std::uint64_t read_bytes = 0;
  std::uint64_t write_bytes = 0;
  std::uint64_t errors = 0;
};

class GlobalBuffer : public Sram {
 public:
  GlobalBuffer(sc_core::sc_module_name name, const Clock& clock, const GlobalBufferConfig& config);

  // Counters per requester (master id; kUnknownMaster for payloads without AxiExtension).
  const std::map<std::uint32_t, RequesterCounters>& perRequester() const { return counters_; }
  RequesterCounters total() const;
  // One past the highest byte offset ever written through b_transport (0 = never written).
  std::uint64_t highWaterMark() const { return high_water_; }

 protected:
  void onTransport(const tlm::tlm_generic_payload& gp, bool ok) override;

 private:
  std::map<std::uint32_t, RequesterCounters> counters_;  // ordered: deterministic reports
  std::uint64_t high_water_ = 0;
};

}  // namespace gleanmer::bus
