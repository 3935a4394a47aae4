#pragma once
// Sram: a memory target with read/write latencies in cycles of its Clock, byte enables, TLM
// streaming, transport_dbg, DMI, and a backdoor for image loading.
//
// DMI contract (decision 0025): the tlm_dmi read/write latencies it grants are exactly the
// latencies its b_transport adds, so an initiator's DMI path charges the same time.
//
// Word width: an SRAM word narrower than the bus beat makes every beat take ceil(beat / word)
// array cycles; b_transport adds the array's words beyond one per beat,
//   max(0, ceil((address % word + n) / word) - ceil((address % beat + n) / beat)),
// to the latency. word_bytes = 0 (the default) is an array at least as wide as the bus. DMI is
// granted only without that stall (word_bytes 0), so the DMI latencies stay exact.

#include <tlm_utils/simple_target_socket.h>

#include <cstddef>
#include <cstdint>
#include <string>
#include <systemc>
#include <tlm>
#include <vector>

#include "gleanmer/core/clock.h"

namespace gleanmer::bus {

struct SramConfig {
  std::uint64_t size_bytes = 32 * 1024;
  std::uint32_t read_latency_cycles = 1;
  std::uint32_t write_latency_cycles = 1;
  bool dmi = true;                    // grant DMI (read and write) over the whole memory
  std::uint32_t word_bytes = 0;       // SRAM word (power of two), 0 = at least a bus beat
  std::uint32_t bus_width_bytes = 8;  // the bus beat the word is compared with
};

class Sram : public sc_core::sc_module {
 public:
  tlm_utils::simple_target_socket<Sram> socket;

  Sram(sc_core::sc_module_name name, const Clock& clock, const SramConfig& config);

  std::uint64_t size() const { return bytes_.size(); }
  const SramConfig& config() const { return config_; }
  // Backdoor (no time, no counting). Throws std::out_of_range naming the memory on overflow.
  void load(std::uint64_t offset, const void* data, std::size_t length);
  void peek(std::uint64_t offset, void* data, std::size_t length) const;
  std::uint8_t* data() { return bytes_.data(); }
  const std::uint8_t* data() const { return bytes_.data(); }

 protected:
  // Called after every b_transport with its outcome (the global buffer counts here).
  virtual void onTransport(const tlm::tlm_generic_payload& gp, bool ok);

 private:
  void b_transport(tlm::tlm_generic_payload& gp, sc_core::sc_time& delay);
  unsigned int transport_dbg(tlm::tlm_generic_payload& gp);
  bool get_direct_mem_ptr(tlm::tlm_generic_payload& gp, tlm::tlm_dmi& dmi);
  // Copies between the payload and memory; false if out of range.
  bool access(tlm::tlm_generic_payload& gp, bool honour_byte_enables);
  void checkRange(std::uint64_t offset, std::size_t length, const char* what) const;
  // Array cycles beyond one per bus beat (word narrower than the beat), 0 otherwise.
  std::uint64_t wordStallCycles(std::uint64_t address, std::uint64_t length) const;

  const Clock& clock_;
  SramConfig config_;
  std::vector<std::uint8_t> bytes_;
};

}  // namespace gleanmer::bus
