#pragma once
// Sram: a memory target with read/write latencies in cycles of its Clock, byte enables, TLM
// streaming, transport_dbg, DMI, and a backdoor for image loading.
//
// DMI contract (decision 0025): the tlm_dmi read/write latencies it grants are exactly the
// latencies its b_transport adds, so an initiator's DMI path charges the same time.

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
  bool dmi = true;  // grant DMI (read and write) over the whole memory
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

  const Clock& clock_;
  SramConfig config_;
  std::vector<std::uint8_t> bytes_;
};

}  // namespace gleanmer::bus
