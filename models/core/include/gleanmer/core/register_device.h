#pragma once
// RegisterDevice: base class for memory-mapped device register pages (interrupt controller,
// console, sim control, accelerator pages). Registers are 32-bit, declared with their access
// rights and the access widths they accept:
//   - an access of a width the register does not accept, not starting at the register's
//     offset (narrow accesses use the low byte lanes), with byte enables or
//     streaming, or to an offset with no register answers SLVERR (TLM_GENERIC_ERROR_RESPONSE);
//   - a write to a read-only register, or a read of a write-only register, answers SLVERR;
//   - a write callback may refuse a value (returns false): SLVERR.
// Every access adds `access_latency_cycles` of the device's Clock. Devices never grant DMI.
// transport_dbg reads registers through their side-effect-free `peek` (or `read` when none is
// given); a debug write of one whole register (the widths and rights above) calls its `write`,
// with the same side effects as a bus write but no latency (a debugger setting a register).

#include <tlm_utils/simple_target_socket.h>

#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <systemc>
#include <tlm>

#include "gleanmer/core/clock.h"

namespace gleanmer::bus {

enum class RegisterAccess { kReadOnly, kWriteOnly, kReadWrite };

// Width masks: bit (bytes - 1) set = accesses of that many bytes accepted.
inline constexpr std::uint32_t kWidth1 = 1u << 0;
inline constexpr std::uint32_t kWidth2 = 1u << 1;
inline constexpr std::uint32_t kWidth4 = 1u << 3;

class RegisterDevice : public sc_core::sc_module {
 public:
  tlm_utils::simple_target_socket<RegisterDevice> socket;

  RegisterDevice(sc_core::sc_module_name name, const Clock& clock,
                 std::uint32_t access_latency_cycles);

  struct Register {
    std::string name;
    RegisterAccess access = RegisterAccess::kReadWrite;
    std::function<std::uint32_t()> read;       // value read (may have side effects)
    std::function<bool(std::uint32_t)> write;  // false = value refused (SLVERR)
    std::function<std::uint32_t()> peek;       // debug read without side effects
    std::uint32_t widths = kWidth4;
  };
  // A read-only register of 4-byte accesses; no peek, so debug reads call `read` (which must
  // then have no side effects).
  static Register readOnly(std::string name, std::function<std::uint32_t()> read) {
    return Register{std::move(name), RegisterAccess::kReadOnly, std::move(read), nullptr, nullptr,
                    kWidth4};
  }
  const std::map<std::uint32_t, Register>& registers() const { return registers_; }
  std::uint64_t slaveErrors() const { return slave_errors_; }

 protected:
  void addRegister(std::uint32_t offset, Register reg);
  const Clock& clock() const { return clock_; }

 private:
  void b_transport(tlm::tlm_generic_payload& gp, sc_core::sc_time& delay);
  unsigned int transport_dbg(tlm::tlm_generic_payload& gp);
  bool get_direct_mem_ptr(tlm::tlm_generic_payload& gp, tlm::tlm_dmi& dmi);

  const Clock& clock_;
  std::uint32_t latency_cycles_;
  std::map<std::uint32_t, Register> registers_;
  std::uint64_t slave_errors_ = 0;
};

}  // namespace gleanmer::bus
