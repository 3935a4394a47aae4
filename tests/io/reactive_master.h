#pragma once
// A reactive bus master for tests (a stand-in for firmware): a SC_THREAD runs a test-supplied
// script that reads and writes 32-bit registers through the router, waits for cycles or for
// conditions, and records what it saw. Used by the IO, accelerator and platform tests.
#include <tlm_utils/simple_initiator_socket.h>

#include <cstdint>
#include <functional>
#include <string>
#include <systemc>
#include <tlm>

#include "gleanmer/core/clock.h"

namespace gleanmer::testing {

class ReactiveMaster : public sc_core::sc_module {
 public:
  tlm_utils::simple_initiator_socket<ReactiveMaster> socket;
  std::function<void(ReactiveMaster&)> script;
  bool finished = false;

  SC_HAS_PROCESS(ReactiveMaster);
  ReactiveMaster(sc_core::sc_module_name name, const bus::Clock& clock)
      : sc_module(name), socket("socket"), clock_(clock) {
    SC_THREAD(run);
  }

  // 32-bit accesses; the response is kept in lastResponse().
  std::uint32_t read32(std::uint64_t address) {
    std::uint32_t v = 0;
    access(tlm::TLM_READ_COMMAND, address, v);
    return v;
  }
  tlm::tlm_response_status write32(std::uint64_t address, std::uint32_t value) {
    return access(tlm::TLM_WRITE_COMMAND, address, value);
  }
  tlm::tlm_response_status lastResponse() const { return last_; }
  void waitCycles(std::uint64_t n) { wait(clock_.cycles(n)); }
  // Polls `condition` every `every` cycles, at most `limit` times; false if it never held.
  bool waitFor(const std::function<bool()>& condition, std::uint64_t every = 10,
               std::uint64_t limit = 1000000) {
    for (std::uint64_t i = 0; i < limit; ++i) {
      if (condition()) return true;
      waitCycles(every);
    }
    return condition();
  }
  std::uint64_t now() const { return clock_.now(); }

 private:
  tlm::tlm_response_status access(tlm::tlm_command cmd, std::uint64_t address,
                                  std::uint32_t& value) {
    tlm::tlm_generic_payload gp;
    gp.set_command(cmd);
    gp.set_address(address);
    gp.set_data_ptr(reinterpret_cast<unsigned char*>(&value));
    gp.set_data_length(4);
    gp.set_streaming_width(4);
    gp.set_byte_enable_ptr(nullptr);
    gp.set_response_status(tlm::TLM_INCOMPLETE_RESPONSE);
    sc_core::sc_time delay = sc_core::SC_ZERO_TIME;
    socket->b_transport(gp, delay);
    wait(delay);
    last_ = gp.get_response_status();
    return last_;
  }
  void run() {
    if (script) script(*this);
    finished = true;
  }

  const bus::Clock& clock_;
  tlm::tlm_response_status last_ = tlm::TLM_OK_RESPONSE;
};

}  // namespace gleanmer::testing
