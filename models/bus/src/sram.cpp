#include "gleanmer/bus/sram.h"

#include <cstring>
#include <stdexcept>

namespace gleanmer::bus {

Sram::Sram(sc_core::sc_module_name name, const Clock& clock, const SramConfig& config)
    : sc_module(name), socket("socket"), clock_(clock), config_(config), bytes_(config.size_bytes) {
  if (config.size_bytes == 0) {
    throw std::invalid_argument(std::string("memory '") + this->name() + "' has size 0");
  }
  const std::uint32_t w = config.word_bytes;
  if ((w & (w - 1)) != 0 || (config.bus_width_bytes & (config.bus_width_bytes - 1)) != 0 ||
      config.bus_width_bytes == 0) {
    throw std::invalid_argument(
        std::string("memory '") + this->name() + "': word " + std::to_string(w) + " B / bus beat " +
        std::to_string(config.bus_width_bytes) + " B is not a power of two");
  }
  if (w != 0 && w < config.bus_width_bytes) config_.dmi = false;  // the stall is per access
  socket.register_b_transport(this, &Sram::b_transport);
  socket.register_transport_dbg(this, &Sram::transport_dbg);
  socket.register_get_direct_mem_ptr(this, &Sram::get_direct_mem_ptr);
}

void Sram::checkRange(std::uint64_t offset, std::size_t length, const char* what) const {
  if (offset > bytes_.size() || length > bytes_.size() - offset) {
    throw std::out_of_range(std::string(what) + " of " + std::to_string(length) +
                            " bytes at offset " + std::to_string(offset) + " is outside memory '" +
                            name() + "' (" + std::to_string(bytes_.size()) + " bytes)");
  }
}

void Sram::load(std::uint64_t offset, const void* data, std::size_t length) {
  checkRange(offset, length, "load");
  if (length != 0) std::memcpy(bytes_.data() + offset, data, length);
}

void Sram::peek(std::uint64_t offset, void* data, std::size_t length) const {
  checkRange(offset, length, "peek");
  if (length != 0) std::memcpy(data, bytes_.data() + offset, length);
}

bool Sram::access(tlm::tlm_generic_payload& gp, bool honour_byte_enables) {
  const std::uint64_t address = gp.get_address();
  const std::uint64_t length = gp.get_data_length();
  std::uint64_t width = gp.get_streaming_width();
  if (width == 0 || width > length) width = length;
  if (address > bytes_.size() || width > bytes_.size() - address) return false;
  unsigned char* data = gp.get_data_ptr();
  const unsigned char* be = honour_byte_enables ? gp.get_byte_enable_ptr() : nullptr;
  const unsigned int be_len = gp.get_byte_enable_length();
  std::uint8_t* mem = bytes_.data() + address;
  const bool write = gp.is_write();
  if (be == nullptr && width == length) {
    if (write) {
      std::memcpy(mem, data, length);
    } else {
      std::memcpy(data, mem, length);
    }
    return true;
  }
  for (std::uint64_t i = 0; i < length; ++i) {
    if (be != nullptr && be[i % be_len] == 0) continue;
    if (write) {
      mem[i % width] = data[i];
    } else {
      data[i] = mem[i % width];
    }
  }
  return true;
}

std::uint64_t Sram::wordStallCycles(std::uint64_t address, std::uint64_t length) const {
  const std::uint64_t word = config_.word_bytes;
  const std::uint64_t beat = config_.bus_width_bytes;
  if (word == 0 || word >= beat || length == 0) return 0;
  const std::uint64_t words = (address % word + length + word - 1) / word;
  const std::uint64_t beats = (address % beat + length + beat - 1) / beat;
  return words > beats ? words - beats : 0;
}

void Sram::b_transport(tlm::tlm_generic_payload& gp, sc_core::sc_time& delay) {
  bool ok = true;
  if (gp.get_command() == tlm::TLM_IGNORE_COMMAND) {
    gp.set_response_status(tlm::TLM_OK_RESPONSE);
  } else if (!access(gp, true)) {
    gp.set_response_status(tlm::TLM_ADDRESS_ERROR_RESPONSE);
    ok = false;
  } else {
    gp.set_response_status(tlm::TLM_OK_RESPONSE);
  }
  const std::uint64_t stall = gp.get_command() == tlm::TLM_IGNORE_COMMAND
                                  ? 0
                                  : wordStallCycles(gp.get_address(), gp.get_data_length());
  delay += clock_.cycles(
      (gp.is_write() ? config_.write_latency_cycles : config_.read_latency_cycles) + stall);
  gp.set_dmi_allowed(config_.dmi);
  onTransport(gp, ok);
}

unsigned int Sram::transport_dbg(tlm::tlm_generic_payload& gp) {
  if (gp.get_command() == tlm::TLM_IGNORE_COMMAND) return 0;
  // Debug accesses are clipped to the memory rather than failing.
  const std::uint64_t address = gp.get_address();
  if (address >= bytes_.size()) return 0;
  const std::uint64_t n = std::min<std::uint64_t>(gp.get_data_length(), bytes_.size() - address);
  if (gp.is_write()) {
    std::memcpy(bytes_.data() + address, gp.get_data_ptr(), n);
  } else {
    std::memcpy(gp.get_data_ptr(), bytes_.data() + address, n);
  }
  gp.set_response_status(tlm::TLM_OK_RESPONSE);
  return static_cast<unsigned int>(n);
}

bool Sram::get_direct_mem_ptr(tlm::tlm_generic_payload& /*gp*/, tlm::tlm_dmi& dmi) {
  dmi.set_start_address(0);
  dmi.set_end_address(bytes_.size() - 1);
  if (!config_.dmi) {
    dmi.allow_none();
    return false;
  }
  dmi.set_dmi_ptr(bytes_.data());
  dmi.allow_read_write();
  dmi.set_read_latency(clock_.cycles(config_.read_latency_cycles));
  dmi.set_write_latency(clock_.cycles(config_.write_latency_cycles));
  return true;
}

void Sram::onTransport(const tlm::tlm_generic_payload& /*gp*/, bool /*ok*/) {}

}  // namespace gleanmer::bus
