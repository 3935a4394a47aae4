// DMI on a shared channel (decision 0049): a DMI user (an in-order initiator like the CPU: one
// access at a time, temporally decoupled, DMI where the router hands it out) and a second bus
// master on the same shared channel pair complete every access at the same cycle as the same
// initiator using b_transport only. The router revokes DMI when the other master requests the
// channel and hands it out again once the channel is free of it.
#include <gtest/gtest.h>
#include <tlm_utils/simple_initiator_socket.h>

#include <cstring>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "gleanmer/bus/axi_router.h"
#include "gleanmer/bus/sram.h"
#include "traffic_generator.h"

using namespace gleanmer::bus;
using gleanmer::testing::TrafficGenerator;
using gleanmer::testing::Transfer;

namespace {

// The hand-worked cycle counts of these tests are for a bus without arbitration and response
// cycles (cost = address phase + beats + latency); the phases themselves are tested in
// AxiRouter.ArbitrationAndResponsePhases.
RouterConfig addressAndBeatsOnly() {
  RouterConfig c;
  c.arbitration_cycles = 0;
  c.response_cycles = 0;
  return c;
}

constexpr std::uint32_t kReadLatency = 2;
constexpr std::uint32_t kWriteLatency = 1;
constexpr std::uint64_t kMemBase = 0x10000000;
constexpr std::uint64_t kMem2Base = 0x20000000;

struct Access {
  std::uint64_t cycle = 0;  // earliest issue cycle (the previous access must have completed)
  bool write = false;
  std::uint64_t address = 0;
  bool sync_before = false;  // sync to the issue time first (like the CPU after a device access)
};

// An in-order initiator: each access issues at max(its cycle, previous completion) with a local
// time offset (no sync unless asked or contended), through DMI when it holds a window.
class DmiUser : public sc_core::sc_module {
 public:
  tlm_utils::simple_initiator_socket<DmiUser> socket{"socket"};
  std::vector<Access> accesses;
  std::vector<std::uint64_t> done;   // completion cycle of each access
  std::vector<std::uint64_t> waits;  // cycles the router reported waiting (BusWaitExtension)
  bool use_dmi = true;
  bool book_dmi = true;  // book DMI accesses on the router (DmiBooking) before yielding
  unsigned dmi_accesses = 0;
  unsigned invalidations = 0;

  SC_HAS_PROCESS(DmiUser);
  DmiUser(sc_core::sc_module_name name, const Clock& clock) : sc_module(name), clock_(clock) {
    socket.register_invalidate_direct_mem_ptr(this, &DmiUser::invalidate);
    SC_THREAD(run);
  }

 private:
  void run() {
    std::uint64_t previous = 0;
    for (const Access& a : accesses) {
      const std::uint64_t issue = std::max(a.cycle, previous);
      const sc_core::sc_time at = clock_.cycles(issue);
      if (a.sync_before && at > sc_core::sc_time_stamp()) {
        book();
        wait(at - sc_core::sc_time_stamp());
      }
      std::uint8_t data[4] = {1, 2, 3, 4};
      if (use_dmi && has_dmi_ && a.address >= dmi_.get_start_address() &&
          a.address + 4 <= dmi_.get_end_address() + 1) {
        unsigned char* p = dmi_.get_dmi_ptr() + (a.address - dmi_.get_start_address());
        if (a.write) {
          std::memcpy(p, data, 4);
        } else {
          std::memcpy(data, p, 4);
        }
        const sc_core::sc_time lat = a.write ? dmi_.get_write_latency() : dmi_.get_read_latency();
        previous = clock_.cyclesIn(at + lat);
        ++dmi_accesses;
        (a.write ? last_write_ : last_read_) = std::make_pair(issue, a.address);
      } else {
        tlm::tlm_generic_payload& gp = gp_;
        gp.set_command(a.write ? tlm::TLM_WRITE_COMMAND : tlm::TLM_READ_COMMAND);
        gp.set_address(a.address);
        gp.set_data_ptr(data);
        gp.set_data_length(4);
        gp.set_streaming_width(4);
        gp.set_byte_enable_ptr(nullptr);
        gp.set_dmi_allowed(false);
        gp.set_response_status(tlm::TLM_INCOMPLETE_RESPONSE);
        sc_core::sc_time delay =
            at > sc_core::sc_time_stamp() ? at - sc_core::sc_time_stamp() : sc_core::SC_ZERO_TIME;
        book();
        BusWaitExtension waited;
        waited.wait = clock_.cycles(1000);  // overwritten by the router
        gp.set_extension(&waited);
        socket->b_transport(gp, delay);
        gp.clear_extension(&waited);
        waits.push_back(clock_.cyclesIn(waited.wait));
        EXPECT_TRUE(gp.is_response_ok());
        previous = clock_.cyclesIn(sc_core::sc_time_stamp() + delay);
        if (use_dmi && gp.is_dmi_allowed()) {
          tlm::tlm_generic_payload req;
          req.set_command(gp.get_command());
          req.set_address(a.address);
          DmiBookingExtension booking;
          req.set_extension(&booking);
          has_dmi_ = socket->get_direct_mem_ptr(req, dmi_);
          req.clear_extension(&booking);
          if (has_dmi_ && book_dmi) {
            booking_ = booking.booking;
            master_ = booking.master;
          }
        }
      }
      done.push_back(previous);
    }
  }

  // Books the last DMI read and write on the router before this thread yields (as the CPU).
  void book() {
    if (booking_ == nullptr) return;
    for (auto* last : {&last_read_, &last_write_}) {
      if (last->first == kNone) continue;
      booking_->bookDmiAccess(master_, last == &last_write_, last->second,
                              clock_.cycles(last->first));
      last->first = kNone;
    }
  }

  void invalidate(sc_dt::uint64 start, sc_dt::uint64 end) {
    ++invalidations;
    if (has_dmi_ && start <= dmi_.get_end_address() && dmi_.get_start_address() <= end) {
      has_dmi_ = false;
    }
  }

  const Clock& clock_;
  tlm::tlm_generic_payload gp_;
  tlm::tlm_dmi dmi_;
  bool has_dmi_ = false;
  static constexpr std::uint64_t kNone = ~std::uint64_t{0};
  DmiBooking* booking_ = nullptr;
  std::uint32_t master_ = 0;
  std::pair<std::uint64_t, std::uint64_t> last_read_{kNone, 0};  // issue cycle, address
  std::pair<std::uint64_t, std::uint64_t> last_write_{kNone, 0};
};

// One router (shared topology), two memories, the DMI user (master 0) and a bus master (1).
struct SharedBus {
  AxiRouter router;
  Sram mem;
  Sram mem2;
  DmiUser user;
  TrafficGenerator engine;

  SharedBus(const std::string& tag, const Clock& clock, bool use_dmi)
      : router(("router_" + tag).c_str(), clock, addressAndBeatsOnly()),
        mem(("mem_" + tag).c_str(), clock, SramConfig{0x10000, kReadLatency, kWriteLatency, true}),
        mem2(("mem2_" + tag).c_str(), clock,
             SramConfig{0x10000, kReadLatency, kWriteLatency, true}),
        user(("user_" + tag).c_str(), clock),
        engine(("engine_" + tag).c_str(), clock) {
    user.use_dmi = use_dmi;
    router.connectMaster(user.socket, MasterConfig{"user", 0, 0});
    router.connectMaster(engine.socket, MasterConfig{"engine", 0, 0});
    router.connectTarget(mem.socket, "mem", kMemBase, 0x10000);
    router.connectTarget(mem2.socket, "mem2", kMem2Base, 0x10000);
  }
};

Transfer burstWrite(std::uint64_t cycle, std::uint64_t address, std::size_t bytes) {
  Transfer t;
  t.issue_cycle = cycle;
  t.command = tlm::TLM_WRITE_COMMAND;
  t.address = address;
  t.data.assign(bytes, 0x5A);
  return t;
}

}  // namespace

TEST(DmiContention, DmiUserAndBusMasterOnASharedChannelCompleteAsWithTransportOnly) {
  Clock clock("bus", 125e6);
  SharedBus with_dmi("dmi", clock, true);
  SharedBus transport("tlm", clock, false);
  for (SharedBus* b : {&with_dmi, &transport}) {
    b->user.accesses = {
        {0, false, kMemBase + 0, false},   // b_transport; DMI handed out afterwards
        {4, true, kMemBase + 4, false},    // DMI (channel free)
        {11, true, kMemBase + 8, true},    // revoked: the engine's burst holds the write channel
        {0, false, kMemBase + 0, false},   // DMI again (handed out with the previous response)
        {40, true, kMemBase + 12, false},  // DMI
        {41, false, kMemBase + 4, false},  // DMI
    };
    // 128 bytes to the other memory at cycle 10: 16 beats + address phase + write latency.
    b->engine.transfers = {burstWrite(10, kMem2Base, 128)};
    b->engine.transfers[0].expect_done_cycle = 10 + 16 + 1 + kWriteLatency;
  }
  sc_core::sc_start();
  EXPECT_EQ(with_dmi.engine.check(), "");
  EXPECT_EQ(transport.engine.check(), "");
  ASSERT_EQ(transport.user.done.size(), 6u);
  // The write at cycle 11 waits for the engine's burst (28) and then costs 1 + 1 + 1 cycles;
  // uncontended it would complete at 14.
  EXPECT_EQ(transport.user.done[2], 28u + 3u);
  // The router reports that wait (BusWaitExtension), and none for uncontended accesses.
  ASSERT_EQ(transport.user.waits.size(), 6u);
  EXPECT_EQ(transport.user.waits, (std::vector<std::uint64_t>{0, 0, 28 - 11, 0, 0, 0}));
  EXPECT_EQ(with_dmi.user.done, transport.user.done);
  // DMI was used before and after the engine's burst, and revoked once for it.
  EXPECT_EQ(with_dmi.user.dmi_accesses, 4u);
  EXPECT_EQ(with_dmi.user.invalidations, 1u);
  EXPECT_EQ(transport.user.dmi_accesses, 0u);
}

TEST(DmiContention, DmiStaysTheFastPathWhileNoOtherMasterIsActive) {
  Clock clock("bus", 125e6);
  SharedBus bus("alone", clock, true);
  for (std::uint64_t i = 0; i < 64; ++i)
    bus.user.accesses.push_back({i, (i % 3) == 0, kMemBase + 4 * (i % 16), false});
  sc_core::sc_start();
  // One b_transport (which hands out DMI), every later access through DMI: the router never
  // sees them and nothing is revoked.
  EXPECT_EQ(bus.user.dmi_accesses, 63u);
  EXPECT_EQ(bus.user.invalidations, 0u);
  EXPECT_EQ(bus.router.masterStats(0).transactions, 1u);
}

TEST(DmiContention, NoDmiWhileAnotherMasterHoldsTheChannel) {
  Clock clock("bus", 125e6);
  SharedBus bus("refused", clock, true);
  // The engine books the write channel for [0, 18): 16 beats + address phase + write latency.
  // The user's reads on the free read channel complete at once, yet DMI would bypass the write
  // channel's occupancy: no DMI hint until the channel is free of the engine.
  bus.engine.transfers = {burstWrite(0, kMem2Base, 128)};
  bus.user.accesses = {{2, false, kMemBase, true},
                       {3, false, kMemBase + 4, false},
                       {11, true, kMemBase + 8, false},
                       {40, false, kMemBase, true},
                       {41, true, kMemBase + 4, false}};
  sc_core::sc_start();
  EXPECT_EQ(bus.engine.check(), "");
  ASSERT_EQ(bus.user.done.size(), 5u);
  EXPECT_EQ(bus.user.done[0], 2u + 1u + 1u + kReadLatency);
  EXPECT_EQ(bus.user.done[1], 6u + 1u + 1u + kReadLatency);
  // The write waits for the engine's burst; its response hands DMI out.
  EXPECT_EQ(bus.user.done[2], 18u + 1u + 1u + kWriteLatency);
  EXPECT_EQ(bus.user.done[3], 40u + 1u + 1u + kReadLatency);
  EXPECT_EQ(bus.user.done[4], 44u + 1u + 1u + kWriteLatency);
  EXPECT_EQ(bus.user.dmi_accesses, 2u);
  EXPECT_EQ(bus.router.masterStats(0).transactions, 3u);
}

TEST(DmiContention, BookedDmiAccessesDelayAnotherMasterAsTransportDoes) {
  Clock clock("bus", 125e6);
  SharedBus with_dmi("dmi", clock, true);
  SharedBus transport("tlm", clock, false);
  SharedBus unbooked("unbooked", clock, true);
  unbooked.user.book_dmi = false;
  for (SharedBus* b : {&with_dmi, &transport, &unbooked}) {
    // The user runs ahead (no sync) through writes at cycles 4..20, then syncs at 30; the
    // engine's burst, ready at cycle 8, reaches the router only then, and must wait for the
    // user's last write (issued at 20, done at 23) as it does with b_transport.
    b->user.accesses = {{0, false, kMemBase, false},      {4, true, kMemBase + 4, false},
                        {8, true, kMemBase + 8, false},   {12, true, kMemBase + 12, false},
                        {16, true, kMemBase + 16, false}, {20, true, kMemBase + 20, false},
                        {30, false, kMemBase, true}};
    b->engine.transfers = {burstWrite(8, kMem2Base, 64)};
    b->engine.transfers[0].expect_done_cycle = 23 + 8 + 1 + kWriteLatency;
  }
  // Without booking, the DMI writes would not delay the engine.
  unbooked.engine.transfers[0].expect_done_cycle = 8 + 8 + 1 + kWriteLatency;
  sc_core::sc_start();
  EXPECT_EQ(with_dmi.engine.check(), "");
  EXPECT_EQ(transport.engine.check(), "");
  EXPECT_EQ(unbooked.engine.check(), "");
  EXPECT_EQ(with_dmi.user.done, transport.user.done);
  // The five writes through DMI; the engine's request revoked it before the read at 30.
  EXPECT_EQ(with_dmi.user.dmi_accesses, 5u);
  EXPECT_EQ(with_dmi.user.invalidations, 1u);
}
