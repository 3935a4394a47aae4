#include "gleanmer/core/register_device.h"

#include <cstring>
#include <stdexcept>

namespace gleanmer::bus {

RegisterDevice::RegisterDevice(sc_core::sc_module_name name, const Clock& clock,
                               std::uint32_t access_latency_cycles)
    : sc_module(name), socket("socket"), clock_(clock), latency_cycles_(access_latency_cycles) {
  socket.register_b_transport(this, &RegisterDevice::b_transport);
  socket.register_transport_dbg(this, &RegisterDevice::transport_dbg);
  socket.register_get_direct_mem_ptr(this, &RegisterDevice::get_direct_mem_ptr);
}

void RegisterDevice::addRegister(std::uint32_t offset, Register reg) {
  if (offset % 4 != 0) {
    throw std::invalid_argument(std::string(name()) + ": register '" + reg.name +
                                "' at a misaligned offset");
  }
  if (!registers_.emplace(offset, std::move(reg)).second) {
    throw std::invalid_argument(std::string(name()) + ": two registers at offset " +
                                std::to_string(offset));
  }
}

void RegisterDevice::b_transport(tlm::tlm_generic_payload& gp, sc_core::sc_time& delay) {
  delay += clock_.cycles(latency_cycles_);
  gp.set_dmi_allowed(false);
  const std::uint64_t address = gp.get_address();
  const unsigned int length = gp.get_data_length();
  auto fail = [&] {
    gp.set_response_status(tlm::TLM_GENERIC_ERROR_RESPONSE);
    slave_errors_++;
  };
  if (gp.get_command() == tlm::TLM_IGNORE_COMMAND) {
    gp.set_response_status(tlm::TLM_OK_RESPONSE);
    return;
  }
  const std::uint64_t word = address & ~std::uint64_t{3};
  auto it = registers_.find(static_cast<std::uint32_t>(word));
  const bool width_ok = length == 1 || length == 2 || length == 4;
  if (it == registers_.end() || !width_ok || (it->second.widths & (1u << (length - 1))) == 0 ||
      address != word || gp.get_byte_enable_ptr() != nullptr || gp.get_streaming_width() < length) {
    fail();
    return;
  }
  Register& reg = it->second;
  if (gp.is_write()) {
    if (reg.access == RegisterAccess::kReadOnly || !reg.write) {
      fail();
      return;
    }
    std::uint32_t value = 0;
    std::memcpy(&value, gp.get_data_ptr(), length);  // little-endian host, like the SoC
    if (!reg.write(value)) {
      fail();
      return;
    }
  } else {
    if (reg.access == RegisterAccess::kWriteOnly || !reg.read) {
      fail();
      return;
    }
    const std::uint32_t value = reg.read();
    std::memcpy(gp.get_data_ptr(), &value, length);
  }
  gp.set_response_status(tlm::TLM_OK_RESPONSE);
}

unsigned int RegisterDevice::transport_dbg(tlm::tlm_generic_payload& gp) {
  const unsigned int length = gp.get_data_length();
  if (gp.is_write()) {
    // A debugger's write: one register written as by the bus (its write callback and side
    // effects), without latency and not counted as a slave error when refused.
    const std::uint64_t address = gp.get_address();
    auto it = registers_.find(static_cast<std::uint32_t>(address & ~std::uint64_t{3}));
    if (it == registers_.end() || (address & 3) != 0 ||
        (length != 1 && length != 2 && length != 4) ||
        (it->second.widths & (1u << (length - 1))) == 0 ||
        it->second.access == RegisterAccess::kReadOnly || !it->second.write) {
      return 0;
    }
    std::uint32_t value = 0;
    std::memcpy(&value, gp.get_data_ptr(), length);
    if (!it->second.write(value)) return 0;
    gp.set_response_status(tlm::TLM_OK_RESPONSE);
    return length;
  }
  if (!gp.is_read()) return 0;
  unsigned char* out = gp.get_data_ptr();
  for (unsigned int i = 0; i < length; ++i) {
    const std::uint64_t a = gp.get_address() + i;
    auto it = registers_.find(static_cast<std::uint32_t>(a & ~std::uint64_t{3}));
    std::uint32_t v = 0;
    if (it != registers_.end() && it->second.access != RegisterAccess::kWriteOnly) {
      v = it->second.peek ? it->second.peek() : (it->second.read ? it->second.read() : 0);
    }
    out[i] = static_cast<unsigned char>(v >> ((a & 3) * 8));
  }
  gp.set_response_status(tlm::TLM_OK_RESPONSE);
  return length;
}

bool RegisterDevice::get_direct_mem_ptr(tlm::tlm_generic_payload& gp, tlm::tlm_dmi& dmi) {
  dmi.set_start_address(gp.get_address() & ~std::uint64_t{0xFFF});
  dmi.set_end_address((gp.get_address() & ~std::uint64_t{0xFFF}) + 0xFFF);
  dmi.allow_none();
  return false;
}

}  // namespace gleanmer::bus
