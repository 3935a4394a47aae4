#pragma once
// A table-driven traffic generator (libsystemctlm-soc style): an
// initiator that plays a list of transfers, each with its issue cycle, AXI attributes, data and
// expectations (response, read data, completion cycle). Used by the bus, io and platform tests
// until the CPU exists, and as a second master afterwards.
#include <tlm_utils/simple_initiator_socket.h>

#include <cstdint>
#include <optional>
#include <string>
#include <systemc>
#include <tlm>
#include <vector>

#include "gleanmer/bus/axi_extension.h"
#include "gleanmer/core/clock.h"

namespace gleanmer::testing {

struct Transfer {
  std::uint64_t issue_cycle = 0;  // the generator waits until this cycle (or issues with a
                                  // local time offset if `decoupled`)
  tlm::tlm_command command = tlm::TLM_READ_COMMAND;
  std::uint64_t address = 0;
  std::vector<std::uint8_t> data;  // write data; for reads, its size is the length
  std::optional<bus::AxiExtension> axi;
  bool decoupled = false;  // issue at the current time with delay = the offset
  bool sync_after = true;  // wait the annotated delay before the next transfer
  bool overlap = false;    // decoupled: issue at issue_cycle even if the previous
                           // transfer has not completed (several in flight)
  // Expectations (checked by the test from the results).
  tlm::tlm_response_status expect_response = tlm::TLM_OK_RESPONSE;
  std::vector<std::uint8_t> expect_data;  // reads: expected bytes, empty = not checked
  std::optional<std::uint64_t> expect_done_cycle;
};

struct TransferResult {
  tlm::tlm_response_status response = tlm::TLM_INCOMPLETE_RESPONSE;
  std::vector<std::uint8_t> data;
  std::uint64_t done_cycle = 0;  // completion, in cycles of the generator's clock
};

class TrafficGenerator : public sc_core::sc_module {
 public:
  tlm_utils::simple_initiator_socket<TrafficGenerator> socket;
  std::vector<Transfer> transfers;
  std::vector<TransferResult> results;
  bool finished = false;
  std::vector<std::pair<std::uint64_t, std::uint64_t>> invalidations;

  SC_HAS_PROCESS(TrafficGenerator);
  TrafficGenerator(sc_core::sc_module_name name, const bus::Clock& clock)
      : sc_module(name), socket("socket"), clock_(clock) {
    socket.register_invalidate_direct_mem_ptr(this, &TrafficGenerator::invalidate);
    SC_THREAD(run);
  }

  // Checks every expectation; returns a description of the first mismatch, or "".
  // require_finished = false accepts a run stopped (sc_stop) after the last transfer was issued.
  std::string check(bool require_finished = true) const {
    if (require_finished && !finished) return std::string(name()) + ": did not finish";
    if (results.size() != transfers.size()) return std::string(name()) + ": transfers missing";
    for (std::size_t i = 0; i < transfers.size(); ++i) {
      const Transfer& t = transfers[i];
      const TransferResult& r = results[i];
      const std::string where = std::string(name()) + " transfer " + std::to_string(i);
      if (r.response != t.expect_response) {
        return where + ": response " + std::to_string(r.response) + " expected " +
               std::to_string(t.expect_response);
      }
      if (!t.expect_data.empty() && r.data != t.expect_data) return where + ": read data differs";
      if (t.expect_done_cycle && r.done_cycle != *t.expect_done_cycle) {
        return where + ": done at cycle " + std::to_string(r.done_cycle) + " expected " +
               std::to_string(*t.expect_done_cycle);
      }
    }
    return {};
  }

 private:
  void run() {
    sc_core::sc_time local = sc_core::SC_ZERO_TIME;
    for (const Transfer& t : transfers) {
      const sc_core::sc_time at = clock_.cycles(t.issue_cycle);
      sc_core::sc_time delay = sc_core::SC_ZERO_TIME;
      if (t.decoupled && t.overlap) {
        delay =
            at > sc_core::sc_time_stamp() ? at - sc_core::sc_time_stamp() : sc_core::SC_ZERO_TIME;
      } else if (t.decoupled) {
        delay = at > sc_core::sc_time_stamp() + local ? at - sc_core::sc_time_stamp() : local;
      } else if (at > sc_core::sc_time_stamp()) {
        wait(at - sc_core::sc_time_stamp());
      }
      TransferResult r;
      r.data = t.data;
      // A member, not a local: a run stopped by sc_stop() never unwinds this thread's stack.
      tlm::tlm_generic_payload& gp = gp_;
      gp.set_command(t.command);
      gp.set_address(t.address);
      gp.set_data_ptr(r.data.data());
      gp.set_data_length(static_cast<unsigned int>(r.data.size()));
      gp.set_streaming_width(static_cast<unsigned int>(r.data.size()));
      gp.set_byte_enable_ptr(nullptr);
      gp.set_dmi_allowed(false);
      gp.set_response_status(tlm::TLM_INCOMPLETE_RESPONSE);
      if (t.axi) {
        ext_ = *t.axi;
        gp.set_extension(&ext_);
      }
      socket->b_transport(gp, delay);
      if (t.axi) gp.clear_extension(&ext_);
      r.response = gp.get_response_status();
      r.done_cycle = clock_.cyclesIn(sc_core::sc_time_stamp() + delay);
      results.push_back(std::move(r));
      if (t.sync_after) {
        wait(delay);
        local = sc_core::SC_ZERO_TIME;
      } else {
        local = delay;
      }
    }
    finished = true;
  }

  void invalidate(sc_dt::uint64 start, sc_dt::uint64 end) {
    invalidations.emplace_back(start, end);
  }

  const bus::Clock& clock_;
  tlm::tlm_generic_payload gp_;
  bus::AxiExtension ext_;
};

}  // namespace gleanmer::testing
