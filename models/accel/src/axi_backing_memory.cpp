#include "gleanmer/accel/axi_backing_memory.h"

#include <string>

namespace gleanmer::accel {

AxiBackingMemory::AxiBackingMemory(sc_core::sc_module_name name, const bus::Clock& clock,
                                   std::uint64_t base_address, std::uint32_t capacity,
                                   std::uint32_t bus_width_bytes)
    : sc_module(name),
      socket("socket"),
      clock_(clock),
      base_address_(base_address),
      capacity_(capacity),
      bus_width_bytes_(bus_width_bytes) {
  ext_.burst = bus::BurstType::kIncr;
  gp_.set_extension(&ext_);
}

cache::Cycles AxiBackingMemory::transfer(tlm::tlm_command cmd, std::uint32_t off,
                                         std::uint8_t* data, std::uint32_t n,
                                         const cache::BurstInfo& info) {
  const sc_core::sc_time& period = clock_.period();
  const sc_core::sc_time issue = base_ + period * static_cast<double>(info.issue);
  const sc_core::sc_time now = sc_core::sc_time_stamp();
  sc_core::sc_time delay = issue > now ? issue - now : sc_core::SC_ZERO_TIME;
  gp_.set_command(cmd);
  gp_.set_address(base_address_ + off);
  gp_.set_data_ptr(data);
  gp_.set_data_length(n);
  gp_.set_streaming_width(n);
  gp_.set_byte_enable_ptr(nullptr);
  gp_.set_byte_enable_length(0);
  gp_.set_dmi_allowed(false);
  gp_.set_response_status(tlm::TLM_INCOMPLETE_RESPONSE);
  ext_.length = 0;  // derived from the data length (INCR)
  ext_.size = 0;    // bus width
  ext_.id = info.requester;
  socket->b_transport(gp_, delay);
  if (gp_.is_response_error()) {
    throw AxiBusError(std::string(name()) + ": " + gp_.get_response_string() + " at offset " +
                          std::to_string(off) + " (" + cache::burstKindName(info.kind) + ", " +
                          std::to_string(n) + " bytes)",
                      off);
  }
  const sc_core::sc_time done = sc_core::sc_time_stamp() + delay;
  const sc_core::sc_time spent = done > issue ? done - issue : sc_core::SC_ZERO_TIME;
  const cache::Cycles cycles = (spent.value() + period.value() - 1) / period.value();
  stats_.cycles += cycles;
  return cycles;
}

cache::Cycles AxiBackingMemory::readBurst(std::uint32_t off, void* dst, std::uint32_t n,
                                          const cache::BurstInfo& info) {
  stats_.read_bursts++;
  stats_.read_bytes += n;
  return transfer(tlm::TLM_READ_COMMAND, off, static_cast<std::uint8_t*>(dst), n, info);
}

cache::Cycles AxiBackingMemory::writeBurst(std::uint32_t off, const void* src, std::uint32_t n,
                                           const cache::BurstInfo& info) {
  stats_.write_bursts++;
  stats_.write_bytes += n;
  // TLM's data pointer is not const; a write never modifies it.
  return transfer(tlm::TLM_WRITE_COMMAND, off,
                  const_cast<std::uint8_t*>(static_cast<const std::uint8_t*>(src)), n, info);
}

void AxiBackingMemory::debug(tlm::tlm_command cmd, std::uint32_t off, std::uint8_t* data,
                             std::uint32_t n) const {
  tlm::tlm_generic_payload gp;
  gp.set_command(cmd);
  gp.set_address(base_address_ + off);
  gp.set_data_ptr(data);
  gp.set_data_length(n);
  gp.set_streaming_width(n);
  // transport_dbg is not const in TLM; the socket is a member we only read through.
  auto& s = const_cast<tlm_utils::simple_initiator_socket<AxiBackingMemory>&>(socket);
  const unsigned done = s->transport_dbg(gp);
  if (done != n) {
    throw AxiBusError(std::string(name()) + ": debug access of " + std::to_string(n) +
                          " bytes at offset " + std::to_string(off) + " moved " +
                          std::to_string(done),
                      off);
  }
}

void AxiBackingMemory::peek(std::uint32_t off, void* dst, std::uint32_t n) const {
  debug(tlm::TLM_READ_COMMAND, off, static_cast<std::uint8_t*>(dst), n);
}

void AxiBackingMemory::poke(std::uint32_t off, const void* src, std::uint32_t n) {
  debug(tlm::TLM_WRITE_COMMAND, off,
        const_cast<std::uint8_t*>(static_cast<const std::uint8_t*>(src)), n);
}

}  // namespace gleanmer::accel
