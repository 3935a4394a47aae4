#pragma once
// AxiRouter: the SoC's AXI-4 interconnect in loosely-timed TLM-2.0 (docs/architecture.md "SoC
// platform").
//
// - Masters bind to `target_socket` through connectMaster(), targets to `initiator_socket`
//   through connectTarget(); the master index (bind order) is stamped into the payload's
//   AxiExtension::master_id before the target sees it.
// - Declarative address map: named regions; overlaps are rejected when a region is added.
//   Addresses are translated to target-local offsets (region base subtracted).
// - Timing (cycles of the router's Clock, see bus_timing.h): the transaction becomes ready at the
//   first bus edge at or after sc_time_stamp() + delay; the master's outstanding window may hold
//   it back; its channel (read or write path of the shared bus, or of the target's port in the
//   crossbar topology) grants it at max(ready, busy-until); it then costs
//   arbitration + sum(address phase + beats + response) over its AXI bursts + the target's
//   latency. The annotated delay returned is the completion time minus sc_time_stamp().
// - Arbitration: requests that find their channel busy sync to their ready time and wait one
//   delta cycle; all requests for the same channel gathered in that cycle are ordered by the
//   Arbiter (round-robin or QoS) and then granted one after the other. Uncontended requests
//   never wait (pure arithmetic, no context switch). Masters calling b_transport must therefore
//   be SC_THREADs.
// - Errors: unmapped (or region-straddling) addresses answer TLM_ADDRESS_ERROR_RESPONSE (DECERR)
//   after the address phase; malformed AXI attributes answer TLM_BURST_ERROR_RESPONSE; target
//   errors (TLM_GENERIC_ERROR_RESPONSE = SLVERR) pass through.
// - transport_dbg and DMI are forwarded with address translation. DMI latencies granted by a
//   target get the router's uncontended single-beat cost (address phase + 1 beat) added, so an
//   initiator charging the DMI latencies charges exactly what a one-beat b_transport would
//   (arbitration + address phase + 1 beat + response).
//   DMI accesses bypass the router, so DMI is only handed out while it is exact: a master holds DMI
//   to a target only while no *other* master occupies or waits for that target's channels. The
//   DmiBookingLedger records the grants, revokes them when another master requests their channel
//   and books the DMI user's accesses (DmiBooking, handed out with the grant in a
//   DmiBookingExtension); a b_transport response carries the target's DMI hint, and
//   get_direct_mem_ptr grants, only while the channels are free of other masters. The DMI user also
//   reports how many accesses it made (countDmiAccesses), and the statistics count each as the
//   transaction it would have been, so every bus figure is the same with DMI on and off. The
//   protocol and its invariant: docs/dmi-booking.md.

#include <tlm_utils/multi_passthrough_initiator_socket.h>
#include <tlm_utils/multi_passthrough_target_socket.h>

#include <cstdint>
#include <deque>
#include <memory>
#include <ostream>
#include <string>
#include <systemc>
#include <tlm>
#include <vector>

#include "gleanmer/bus/axi_extension.h"
#include "gleanmer/bus/burst.h"
#include "gleanmer/bus/bus_timing.h"
#include "gleanmer/bus/dmi_booking.h"
#include "gleanmer/bus/dmi_booking_ledger.h"
#include "gleanmer/config/fields.h"
#include "gleanmer/core/clock.h"

namespace gleanmer::bus {

enum class BusTopology { kShared, kCrossbar };
BusTopology parseBusTopology(const std::string& name);  // "shared" | "crossbar"
const char* busTopologyName(BusTopology topology);

struct RouterConfig {
  std::uint32_t width_bytes = 8;           // data bus width (bytes per beat at full size)
  std::uint32_t address_phase_cycles = 1;  // AR/AW handshake per AXI burst
  std::uint32_t response_cycles = 1;       // R-last / B handshake back to the master, per burst
  std::uint32_t arbitration_cycles = 1;    // the arbiter's grant, per transaction
  ArbitrationPolicy arbitration = ArbitrationPolicy::kRoundRobin;
  BusTopology topology = BusTopology::kShared;

  static const config::Fields<RouterConfig>& fields();  // width_bytes, ..., topology
};

struct MasterConfig {
  std::string name;
  std::uint32_t outstanding_limit = 0;  // transactions in flight, 0 = unlimited
  std::uint8_t qos = 0;                 // used when the payload carries no AxiExtension
};

struct BusStats {
  std::uint64_t transactions = 0;
  std::uint64_t bursts = 0;  // AXI bursts after splitting
  std::uint64_t beats = 0;
  std::uint64_t bytes = 0;
  std::uint64_t busy_cycles = 0;    // cycles the transactions occupied a channel
  std::uint64_t wait_cycles = 0;    // cycles spent waiting for a channel or an outstanding slot
  std::uint64_t decode_errors = 0;  // DECERR
  std::uint64_t slave_errors = 0;   // SLVERR and other target errors
  std::uint64_t burst_errors = 0;   // malformed AXI attributes
};

// What one master moved to or from one target (DMI accesses included): the energy model charges
// each access where it lands.
struct PathStats {
  std::uint64_t reads = 0;  // read transactions
  std::uint64_t writes = 0;
  std::uint64_t read_beats = 0;
  std::uint64_t write_beats = 0;
};

class AxiRouter : public sc_core::sc_module, public DmiBooking {
 public:
  tlm_utils::multi_passthrough_target_socket<AxiRouter> target_socket;        // masters bind here
  tlm_utils::multi_passthrough_initiator_socket<AxiRouter> initiator_socket;  // to targets

  AxiRouter(sc_core::sc_module_name name, const Clock& clock, const RouterConfig& config);
  ~AxiRouter() override;

  // Binds a master's initiator socket; returns its master id (= port index).
  template <typename InitiatorSocket>
  std::uint32_t connectMaster(InitiatorSocket& socket, MasterConfig master) {
    socket.bind(target_socket);
    return addMaster(std::move(master));
  }
  // Binds a target's socket and maps [base, base + size) to it; returns the target index.
  template <typename TargetSocket>
  std::size_t connectTarget(TargetSocket& socket, const std::string& name, std::uint64_t base,
                            std::uint64_t size) {
    initiator_socket.bind(socket);
    return addTarget(name, base, size);
  }
  // A further window onto an already connected target: [base, base + size) maps to the
  // target-local addresses [offset, offset + size).
  void addRegion(const std::string& name, std::uint64_t base, std::uint64_t size,
                 std::size_t target, std::uint64_t offset = 0);

  const AddressMap& addressMap() const { return map_; }
  const Clock& clock() const { return clock_; }
  const RouterConfig& config() const { return config_; }
  std::size_t numMasters() const { return masters_.size(); }
  std::size_t numTargets() const { return targets_.size(); }
  const BusStats& masterStats(std::size_t m) const { return masters_.at(m).stats; }
  const BusStats& targetStats(std::size_t t) const { return targets_.at(t).stats; }
  const std::string& targetName(std::size_t t) const { return targets_.at(t).name; }
  // Master m's traffic to target t (zero when it never reached t).
  PathStats pathStats(std::size_t m, std::size_t t) const;
  // Busy cycles of each channel (read/write per shared bus or per target port).
  std::uint64_t readChannelBusyCycles(std::size_t target = 0) const;
  std::uint64_t writeChannelBusyCycles(std::size_t target = 0) const;
  // Uncontended cost the router adds to a one-beat transaction (arbitration + address phase +
  // 1 beat + response).
  std::uint64_t singleBeatCycles() const {
    return std::uint64_t{config_.arbitration_cycles} + config_.address_phase_cycles + 1u +
           config_.response_cycles;
  }

  // One line per transaction is written to `trace` when set (--trace-bus); nullptr switches off.
  // Columns (writeTraceHeader writes them as comment lines; docs/architecture.md "Bus trace"):
  // issue, grant and done cycle of the bus clock, master, target ("-" when no target decodes the
  // address), R/W, address, bytes, AXI bursts, beats, wait (grant - issue), busy (cycles on
  // the channel), and the AXI response (OKAY, SLVERR, DECERR).
  void setTrace(std::ostream* trace) { trace_ = trace; }
  void writeTraceHeader(std::ostream& os) const;
  // Prints the per-master and per-target statistics as a table.
  void printStats(std::ostream& os) const;

  // DmiBooking: a master's DMI access at `address` issued at `issue` occupies its channel until
  // ready + the granted DMI latency, as the same access through b_transport would (uncontended,
  // which it is while the master holds DMI). The statistics count it through countDmiAccesses.
  void bookDmiAccess(std::uint32_t master, bool write, std::uint64_t address,
                     const sc_core::sc_time& issue) override;
  // DmiBooking: counts the accesses in the master's, the target's and the channel's statistics
  // as uncontended single transactions (one burst, ceil(length / width) beats, cost =
  // arbitration + address phase + beats + response + the target's DMI latency); they are not
  // traced.
  void countDmiAccesses(std::uint32_t master, bool write, std::uint64_t address,
                        std::uint64_t length, std::uint64_t count) override;

 private:
  struct Master {
    MasterConfig config;
    BusStats stats;
    OutstandingWindow window;
    AxiExtension own_extension;         // attached when a payload arrives without one
    std::uint64_t last_completion = 0;  // cycle its last transaction completed
    std::vector<PathStats> paths;       // per target index, grown on first use
  };
  struct Target {
    std::string name;
    BusStats stats;
    // The target's own DMI latencies (router cost not included), from its last DMI grant.
    std::uint64_t dmi_read_cycles = 0;
    std::uint64_t dmi_write_cycles = 0;
  };
  struct Waiter {
    std::uint32_t master = 0;
    std::uint8_t qos = 0;
  };
  struct ChannelState {
    Channel channel;
    std::vector<Waiter*> gathering;  // contenders collected in the current delta
    std::deque<Waiter*> serve;       // arbitrated order, served one after the other
    sc_core::sc_event turn;
    std::unique_ptr<Arbiter> arbiter;  // per channel: its own round-robin pointer
  };

  std::uint32_t addMaster(MasterConfig master);
  std::size_t addTarget(const std::string& name, std::uint64_t base, std::uint64_t size);

  void b_transport(int port, tlm::tlm_generic_payload& gp, sc_core::sc_time& delay);
  unsigned int transport_dbg(int port, tlm::tlm_generic_payload& gp);
  bool get_direct_mem_ptr(int port, tlm::tlm_generic_payload& gp, tlm::tlm_dmi& dmi);
  void invalidate_direct_mem_ptr(int port, sc_dt::uint64 start, sc_dt::uint64 end);

  // One b_transport as it passes the steps decode, arbitrate, forward and book.
  struct Transaction {
    std::uint32_t master_id = 0;
    std::uint64_t address = 0;  // global
    std::uint64_t length = 0;
    std::uint64_t ready0 = 0;  // first bus edge at or after the master's local time
    const Region* region = nullptr;
    AxiExtension* ext = nullptr;  // the payload's own, if any
    Burst burst;
    std::size_t num_bursts = 1;  // AXI bursts after 4 KB / 256-beat splitting
    std::uint64_t beats = 0;
    std::uint64_t bus_cycles = 0;  // arbitration + address phases + beats + responses
    std::uint64_t ready = 0;       // after the outstanding window
    std::uint64_t grant = 0;       // the channel's grant
    bool contended = false;        // waited for its turn (served from the channel's queue)
    Waiter waiter;
    std::uint64_t latency = 0;  // the target's, in bus cycles
  };
  // Region and bursts; false if it was answered with an error (DECERR, burst error).
  bool decode(Master& master, tlm::tlm_generic_payload& gp, sc_core::sc_time& delay,
              Transaction& t);
  Burst burstOf(const tlm::tlm_generic_payload& gp, const AxiExtension* ext) const;
  void answerError(tlm::tlm_generic_payload& gp, sc_core::sc_time& delay, const Transaction& t,
                   tlm::tlm_response_status status);
  // Outstanding window, revocation of other masters' DMI behind the channel, grant.
  void arbitrate(Master& master, tlm::tlm_generic_payload& gp, sc_core::sc_time& delay,
                 Transaction& t);
  // To the target at its data phase (local address, master id stamped, WRAP data linear).
  void forward(Master& master, tlm::tlm_generic_payload& gp, Transaction& t);
  static void rotateWrapData(tlm::tlm_generic_payload& gp, std::uint64_t by);
  // Channel occupancy, outstanding window, DMI hint, returned delay, statistics, trace.
  void book(Master& master, tlm::tlm_generic_payload& gp, sc_core::sc_time& delay,
            const Transaction& t);

  ChannelState& channelFor(bool write, std::size_t target);
  std::size_t channelIndex(std::size_t target) const {
    return config_.topology == BusTopology::kCrossbar ? target : 0;
  }
  // Whether the read and write channels of `target` are free of masters other than `master`
  // from `cycle` on (nobody else occupies them later, nobody waits for them).
  bool channelsFreeFor(std::uint32_t master, std::size_t target, std::uint64_t cycle) const;
  std::uint64_t readyCycle(const sc_core::sc_time& t) const;
  void waitForTurn(ChannelState& ch, Waiter& me, std::uint64_t ready);
  void countPath(Master& master, std::size_t target, bool write, std::uint64_t count,
                 std::uint64_t beats);
  void trace(std::uint32_t master, const tlm::tlm_generic_payload& gp, const Target* target,
             std::uint64_t address, std::size_t bursts, std::uint64_t beats, std::uint64_t issue,
             std::uint64_t grant, std::uint64_t done, std::uint64_t busy) const;

  const Clock& clock_;
  RouterConfig config_;
  BurstHelper bursts_;
  AddressMap map_;
  std::vector<Master> masters_;
  std::vector<Target> targets_;
  std::vector<std::unique_ptr<ChannelState>> read_channels_;
  std::vector<std::unique_ptr<ChannelState>> write_channels_;
  DmiBookingLedger dmi_ledger_;
  std::ostream* trace_ = nullptr;
};

}  // namespace gleanmer::bus
