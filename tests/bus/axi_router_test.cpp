// AxiRouter with traffic generators: exact cycle counts for single beats, INCR bursts of 1..256
// beats, WRAP bursts, 4 KB splits, DECERR/SLVERR, contention between masters, arbitration order,
// outstanding limits, DMI/debug forwarding and statistics.
#include "gleanmer/bus/axi_router.h"

#include <gtest/gtest.h>

#include <memory>
#include <numeric>

#include "gleanmer/bus/global_buffer.h"
#include "gleanmer/bus/sram.h"
#include "gleanmer/cache/backing_memory.h"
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

// A target that answers every access with SLVERR (and can invalidate DMI on request).
struct ErrorTarget : sc_core::sc_module {
  tlm_utils::simple_target_socket<ErrorTarget> socket{"socket"};
  explicit ErrorTarget(sc_core::sc_module_name n) : sc_module(n) {
    socket.register_b_transport(this, &ErrorTarget::b_transport);
  }
  void b_transport(tlm::tlm_generic_payload& gp, sc_core::sc_time&) {
    gp.set_response_status(tlm::TLM_GENERIC_ERROR_RESPONSE);
  }
};

struct Bench {
  Clock clock{"bus", 125e6};
  AxiRouter router;
  Sram mem;
  Sram mem2;
  ErrorTarget err{"err"};
  std::vector<std::unique_ptr<TrafficGenerator>> masters;

  explicit Bench(int num_masters, RouterConfig cfg = addressAndBeatsOnly(),
                 std::vector<MasterConfig> mcfg = {})
      : router("router", clock, cfg),
        mem("mem", clock, SramConfig{0x10000, kReadLatency, kWriteLatency, true}),
        mem2("mem2", clock, SramConfig{0x10000, kReadLatency, kWriteLatency, true}) {
    for (int i = 0; i < num_masters; ++i) {
      masters.push_back(
          std::make_unique<TrafficGenerator>(("m" + std::to_string(i)).c_str(), clock));
      MasterConfig m =
          i < static_cast<int>(mcfg.size()) ? mcfg[static_cast<std::size_t>(i)] : MasterConfig{};
      if (m.name.empty()) m.name = "m" + std::to_string(i);
      router.connectMaster(masters.back()->socket, m);
    }
    router.connectTarget(mem.socket, "mem", kMemBase, 0x10000);
    router.connectTarget(mem2.socket, "mem2", 0x20000000, 0x10000);
    router.connectTarget(err.socket, "err", 0x30000000, 0x1000);
  }

  void run() {
    sc_core::sc_start();
    for (auto& m : masters)
      EXPECT_EQ(m->check(), "");
  }
};

Transfer read(std::uint64_t cycle, std::uint64_t address, std::size_t length) {
  Transfer t;
  t.issue_cycle = cycle;
  t.command = tlm::TLM_READ_COMMAND;
  t.address = address;
  t.data.assign(length, 0);
  return t;
}

Transfer write(std::uint64_t cycle, std::uint64_t address, std::vector<std::uint8_t> data) {
  Transfer t;
  t.issue_cycle = cycle;
  t.command = tlm::TLM_WRITE_COMMAND;
  t.address = address;
  t.data = std::move(data);
  return t;
}

AxiExtension axi(BurstType type, std::uint16_t size, std::uint16_t length = 0,
                 std::uint8_t qos = 0) {
  AxiExtension e;
  e.burst = type;
  e.size = size;
  e.length = length;
  e.qos = qos;
  return e;
}

}  // namespace

TEST(AxiRouter, SingleBeatReadAndWriteCycles) {
  Bench b(1);
  auto w = write(0, kMemBase + 0x100, {1, 2, 3, 4});
  w.expect_done_cycle = 1 + 1 + kWriteLatency;  // address phase + 1 beat + write latency
  auto r = read(10, kMemBase + 0x100, 4);
  r.expect_done_cycle = 10 + 1 + 1 + kReadLatency;
  r.expect_data = {1, 2, 3, 4};
  b.masters[0]->transfers = {w, r};
  b.run();
  EXPECT_EQ(b.router.masterStats(0).transactions, 2u);
  EXPECT_EQ(b.router.masterStats(0).beats, 2u);
  EXPECT_EQ(b.router.masterStats(0).bytes, 8u);
  EXPECT_EQ(b.router.masterStats(0).busy_cycles, 3u + 4u);
  EXPECT_EQ(b.router.masterStats(0).wait_cycles, 0u);
}

TEST(AxiRouter, PathStatsCountEachMastersReadsAndWritesPerTarget) {
  Bench b(2);
  // m0: two writes and a 4-beat burst read to mem, one read to mem2; m1: one read of mem.
  auto burst = read(20, kMemBase, 32);
  burst.axi = axi(BurstType::kIncr, 8, 4);
  b.masters[0]->transfers = {write(0, kMemBase, {1, 2, 3, 4}), write(5, kMemBase + 8, {5, 6, 7, 8}),
                             burst, read(40, 0x20000000, 4)};
  b.masters[1]->transfers = {read(60, kMemBase, 4)};
  b.run();
  const PathStats m0mem = b.router.pathStats(0, 0);
  EXPECT_EQ(m0mem.writes, 2u);
  EXPECT_EQ(m0mem.write_beats, 2u);
  EXPECT_EQ(m0mem.reads, 1u);
  EXPECT_EQ(m0mem.read_beats, 4u);
  EXPECT_EQ(b.router.pathStats(0, 1).reads, 1u);
  EXPECT_EQ(b.router.pathStats(0, 2).reads, 0u);  // never reached
  EXPECT_EQ(b.router.pathStats(1, 0).reads, 1u);
  EXPECT_EQ(b.router.pathStats(1, 1).reads, 0u);
  EXPECT_EQ(b.router.targetName(1), "mem2");
  // DMI accesses are counted where they land, as plain payloads.
  b.router.countDmiAccesses(1, true, 0x20000000, 4, 3);
  EXPECT_EQ(b.router.pathStats(1, 1).writes, 3u);
  EXPECT_EQ(b.router.pathStats(1, 1).write_beats, 3u);
}

TEST(AxiRouter, IncrBurstsOf1To256Beats) {
  Bench b(1);
  std::vector<std::uint8_t> pattern(256 * 8);
  std::iota(pattern.begin(), pattern.end(), std::uint8_t{0});
  b.mem.load(0, pattern.data(), pattern.size());
  std::uint64_t cycle = 0;
  for (std::uint16_t beats = 1; beats <= 256; ++beats) {
    auto t = read(cycle, kMemBase, beats * 8u);
    t.axi = axi(BurstType::kIncr, 8, beats);
    cycle += 1 + beats + kReadLatency;
    t.expect_done_cycle = cycle;
    t.expect_data.assign(pattern.begin(), pattern.begin() + beats * 8);
    b.masters[0]->transfers.push_back(t);
  }
  b.run();
  EXPECT_EQ(b.router.masterStats(0).beats, 256u * 257u / 2u);
  EXPECT_EQ(b.router.masterStats(0).bursts, 256u);
}

TEST(AxiRouter, PlainPayloadCostsOneBeatPerBusWord) {
  Bench b(1);
  auto t = read(0, kMemBase + 0x3, 20);  // no extension: ceil(20 / 8) = 3 beats
  t.expect_done_cycle = 1 + 3 + kReadLatency;
  b.masters[0]->transfers = {t};
  b.run();
}

TEST(AxiRouter, NarrowBurstCostsOneCyclePerBeat) {
  Bench b(1);
  auto t = read(0, kMemBase, 16);
  t.axi = axi(BurstType::kIncr, 2, 8);  // 8 beats of 2 bytes on the 8-byte bus
  t.expect_done_cycle = 1 + 8 + kReadLatency;
  b.masters[0]->transfers = {t};
  b.run();
}

TEST(AxiRouter, WrapBurstDeliversDataInWrapOrder) {
  Bench b(1);
  std::vector<std::uint8_t> pattern(64);
  std::iota(pattern.begin(), pattern.end(), std::uint8_t{0});
  b.mem.load(0x100, pattern.data(), pattern.size());
  // 4 beats of 8 bytes from 0x118: window 0x100..0x11F, beats 0x118, 0x100, 0x108, 0x110.
  auto r = read(0, kMemBase + 0x118, 32);
  r.axi = axi(BurstType::kWrap, 8, 4);
  r.expect_done_cycle = 1 + 4 + kReadLatency;
  for (std::uint64_t beat : {0x18u, 0x00u, 0x08u, 0x10u}) {
    for (std::uint64_t i = 0; i < 8; ++i)
      r.expect_data.push_back(pattern[beat + i]);
  }
  // Write back with a WRAP burst from 0x108 and read it linearly.
  std::vector<std::uint8_t> wdata(32);
  std::iota(wdata.begin(), wdata.end(), std::uint8_t{100});
  auto w = write(20, kMemBase + 0x108, wdata);
  w.axi = axi(BurstType::kWrap, 8, 4);
  w.expect_done_cycle = 20 + 1 + 4 + kWriteLatency;
  auto check = read(40, kMemBase + 0x100, 32);
  // Linear 0x100.. holds beat 3 (written last), then beats 0, 1, 2.
  check.expect_data.assign(wdata.begin() + 24, wdata.end());
  check.expect_data.insert(check.expect_data.end(), wdata.begin(), wdata.begin() + 24);
  b.masters[0]->transfers = {r, w, check};
  b.run();
}

TEST(AxiRouter, IllegalWrapAnswersBurstError) {
  Bench b(1);
  auto r = read(0, kMemBase + 0x104, 32);  // unaligned WRAP start
  r.axi = axi(BurstType::kWrap, 8, 4);
  r.expect_response = tlm::TLM_BURST_ERROR_RESPONSE;
  auto r2 = read(10, kMemBase, 24);  // 3-beat WRAP
  r2.axi = axi(BurstType::kWrap, 8, 3);
  r2.expect_response = tlm::TLM_BURST_ERROR_RESPONSE;
  b.masters[0]->transfers = {r, r2};
  b.run();
  EXPECT_EQ(b.router.masterStats(0).burst_errors, 2u);
}

TEST(AxiRouter, FourKilobyteBoundarySplitsTheBurst) {
  Bench b(1);
  auto r = read(0, kMemBase + 0xFE0, 64);
  r.axi = axi(BurstType::kIncr, 8);
  r.expect_done_cycle = 2 * 1 + 8 + kReadLatency;  // two address phases
  auto big = read(100, kMemBase + 0x2000, 4096);   // 512 beats: two 256-beat bursts
  big.axi = axi(BurstType::kIncr, 8);
  big.expect_done_cycle = 100 + 2 * 1 + 512 + kReadLatency;
  b.masters[0]->transfers = {r, big};
  b.run();
  EXPECT_EQ(b.router.masterStats(0).bursts, 4u);
}

TEST(AxiRouter, UnmappedAddressAnswersDecerr) {
  Bench b(1);
  auto r = read(0, 0x90000000, 4);
  r.expect_response = tlm::TLM_ADDRESS_ERROR_RESPONSE;
  r.expect_done_cycle = 1;
  auto straddle = read(5, kMemBase + 0xFFFE, 4);  // runs past the end of the region
  straddle.expect_response = tlm::TLM_ADDRESS_ERROR_RESPONSE;
  b.masters[0]->transfers = {r, straddle};
  b.run();
  EXPECT_EQ(b.router.masterStats(0).decode_errors, 2u);
}

TEST(AxiRouter, TargetSlverrPassesThrough) {
  Bench b(1);
  auto w = write(0, 0x30000010, {1, 2, 3, 4});
  w.expect_response = tlm::TLM_GENERIC_ERROR_RESPONSE;
  b.masters[0]->transfers = {w};
  b.run();
  EXPECT_EQ(b.router.masterStats(0).slave_errors, 1u);
  EXPECT_EQ(b.router.targetStats(2).slave_errors, 1u);
}

TEST(AxiRouter, TwoMastersContendingSlowEachOtherByTheModelledAmount) {
  // Alone: 16 bursts of 8 beats cost 16 * (1 + 8 + 2) = 176 cycles. Together on the shared bus
  // they alternate: master 0's k-th burst is granted at 22k, master 1's at 22k + 11.
  constexpr std::uint64_t kBurst = 1 + 8 + kReadLatency;
  auto bursts = [](std::uint64_t address) {
    std::vector<Transfer> ts;
    for (int k = 0; k < 16; ++k) {
      auto t = read(0, address + 64u * static_cast<std::uint64_t>(k), 64);
      t.axi = axi(BurstType::kIncr, 8);
      ts.push_back(t);
    }
    return ts;
  };
  Bench b(2);
  b.masters[0]->transfers = bursts(kMemBase);
  b.masters[1]->transfers = bursts(kMemBase + 0x1000);
  for (int k = 0; k < 16; ++k) {
    b.masters[0]->transfers[static_cast<std::size_t>(k)].expect_done_cycle =
        2 * kBurst * k + kBurst;
    b.masters[1]->transfers[static_cast<std::size_t>(k)].expect_done_cycle =
        2 * kBurst * k + 2 * kBurst;
  }
  b.run();
  EXPECT_EQ(b.masters[0]->results.back().done_cycle, 31 * kBurst);
  EXPECT_EQ(b.masters[1]->results.back().done_cycle, 32 * kBurst);
  EXPECT_GT(32 * kBurst, 16 * kBurst);  // either alone: 176
  EXPECT_EQ(b.router.masterStats(1).wait_cycles, 16 * kBurst);
  EXPECT_EQ(b.router.masterStats(0).wait_cycles, 15 * kBurst);
  EXPECT_EQ(b.router.readChannelBusyCycles(), 32 * kBurst);
}

TEST(AxiRouter, ReadAndWriteChannelsAreIndependent) {
  Bench b(2);
  auto r = read(0, kMemBase, 64);
  r.axi = axi(BurstType::kIncr, 8);
  r.expect_done_cycle = 1 + 8 + kReadLatency;
  auto w = write(0, kMemBase + 0x800, std::vector<std::uint8_t>(64, 7));
  w.axi = axi(BurstType::kIncr, 8);
  w.expect_done_cycle = 1 + 8 + kWriteLatency;
  b.masters[0]->transfers = {r};
  b.masters[1]->transfers = {w};
  b.run();
}

TEST(AxiRouter, CrossbarSeparatesTargets) {
  RouterConfig cfg = addressAndBeatsOnly();
  cfg.topology = BusTopology::kCrossbar;
  Bench b(2, cfg);
  auto r0 = read(0, kMemBase, 64);
  r0.expect_done_cycle = 1 + 8 + kReadLatency;
  auto r1 = read(0, 0x20000000, 64);
  r1.expect_done_cycle = 1 + 8 + kReadLatency;
  auto r2 = read(20, kMemBase, 64);  // both to mem: second waits for the first
  r2.expect_done_cycle = 20 + 11;
  auto r3 = read(20, kMemBase + 64, 64);
  r3.expect_done_cycle = 20 + 22;
  b.masters[0]->transfers = {r0, r2};
  b.masters[1]->transfers = {r1, r3};
  b.run();
}

namespace {

// One long burst by m0 occupies the bus from cycle 0 to 1 + 64 + 2 = 67; m1..m3 all become
// ready at cycle 1 and are arbitrated together.
std::vector<std::uint64_t> arbitrate(ArbitrationPolicy policy, std::vector<std::uint8_t> qos) {
  RouterConfig cfg = addressAndBeatsOnly();
  cfg.arbitration = policy;
  Bench b(4, cfg);
  auto hog = read(0, kMemBase, 512);
  hog.axi = axi(BurstType::kIncr, 8);
  b.masters[0]->transfers = {hog};
  for (int m = 1; m <= 3; ++m) {
    auto t = read(1, kMemBase + 0x1000u * static_cast<unsigned>(m), 8);
    t.axi = axi(BurstType::kIncr, 8, 0, qos[static_cast<std::size_t>(m - 1)]);
    b.masters[static_cast<std::size_t>(m)]->transfers = {t};
  }
  b.run();
  std::vector<std::uint64_t> done;
  for (int m = 1; m <= 3; ++m)
    done.push_back(b.masters[static_cast<std::size_t>(m)]->results[0].done_cycle);
  return done;
}

}  // namespace

TEST(AxiRouter, RoundRobinArbitrationOrder) {
  // m0 was granted last, so m1, m2, m3 follow in that order, 4 cycles each.
  EXPECT_EQ(arbitrate(ArbitrationPolicy::kRoundRobin, {0, 0, 0}),
            (std::vector<std::uint64_t>{67 + 4, 67 + 8, 67 + 12}));
}

TEST(AxiRouter, QosArbitrationOrder) {
  // m3 (QoS 9) first, then m2 (QoS 4), then m1 (QoS 0).
  EXPECT_EQ(arbitrate(ArbitrationPolicy::kQos, {0, 4, 9}),
            (std::vector<std::uint64_t>{67 + 12, 67 + 8, 67 + 4}));
}

TEST(AxiRouter, OutstandingLimitHoldsBackDecoupledTransactions) {
  RouterConfig cfg = addressAndBeatsOnly();
  cfg.topology = BusTopology::kCrossbar;
  Bench b(1, cfg, {MasterConfig{"m0", 1, 0}});
  // Two reads issued for the same cycle to different targets (no channel contention): with one
  // transaction in flight allowed, the second starts when the first completes.
  auto a = read(0, kMemBase, 8);
  a.sync_after = false;
  a.decoupled = true;
  a.expect_done_cycle = 4;
  auto c = read(0, 0x20000000, 8);
  c.decoupled = true;
  c.overlap = true;
  c.expect_done_cycle = 8;
  b.masters[0]->transfers = {a, c};
  b.run();
  EXPECT_EQ(b.router.masterStats(0).wait_cycles, 4u);
}

TEST(AxiRouter, TemporalDecouplingGivesTheSameCyclesAsSyncing) {
  Bench b(1);
  std::vector<Transfer> ts;
  for (int k = 0; k < 5; ++k) {
    auto t = read(0, kMemBase + 8u * static_cast<unsigned>(k), 8);
    t.decoupled = true;
    t.sync_after = k == 4;
    t.expect_done_cycle = 4u * static_cast<unsigned>(k + 1);
    ts.push_back(t);
  }
  b.masters[0]->transfers = ts;
  b.run();
}

namespace {

struct DmiProbe : sc_core::sc_module {
  tlm_utils::simple_initiator_socket<DmiProbe> socket{"socket"};
  explicit DmiProbe(sc_core::sc_module_name n) : sc_module(n) {}
};

}  // namespace

TEST(AxiRouter, DmiAndDebugAreTranslated) {
  Clock clock("bus", 125e6);
  RouterConfig cfg;  // with arbitration and response cycles: DMI must charge them too
  cfg.arbitration_cycles = 2;
  cfg.response_cycles = 1;
  AxiRouter router("router", clock, cfg);
  Sram mem("mem", clock, SramConfig{0x8000, 3, 2, true});
  DmiProbe probe("probe");
  router.connectMaster(probe.socket, MasterConfig{"probe", 0, 0});
  router.connectTarget(mem.socket, "mem", 0x80000000, 0x8000);
  sc_core::sc_start(sc_core::SC_ZERO_TIME);

  tlm::tlm_generic_payload gp;
  tlm::tlm_dmi dmi;
  gp.set_address(0x80000010);
  gp.set_command(tlm::TLM_READ_COMMAND);
  ASSERT_TRUE(probe.socket->get_direct_mem_ptr(gp, dmi));
  EXPECT_EQ(dmi.get_start_address(), 0x80000000u);
  EXPECT_EQ(dmi.get_end_address(), 0x80007FFFu);
  EXPECT_EQ(dmi.get_dmi_ptr(), mem.data());
  // Target latency + the router's single-beat cost (2 arbitration + 1 address phase + 1 beat +
  // 1 response).
  EXPECT_EQ(dmi.get_read_latency(), clock.cycles(3 + 5));
  EXPECT_EQ(dmi.get_write_latency(), clock.cycles(2 + 5));

  std::uint32_t value = 0xCAFEF00D;
  gp.set_command(tlm::TLM_WRITE_COMMAND);
  gp.set_address(0x80000020);
  gp.set_data_ptr(reinterpret_cast<unsigned char*>(&value));
  gp.set_data_length(4);
  EXPECT_EQ(probe.socket->transport_dbg(gp), 4u);
  std::uint32_t back = 0;
  mem.peek(0x20, &back, 4);
  EXPECT_EQ(back, 0xCAFEF00Du);
  gp.set_address(0x70000000);
  EXPECT_EQ(probe.socket->transport_dbg(gp), 0u);
  gp.set_address(0x70000000);
  EXPECT_FALSE(probe.socket->get_direct_mem_ptr(gp, dmi));
}

TEST(AxiRouter, CountedDmiAccessesAreTheTransactionsTheyWouldHaveBeen) {
  Clock clock("bus", 125e6);
  RouterConfig cfg = addressAndBeatsOnly();
  cfg.width_bytes = 2;  // a 4-byte access is 2 beats
  AxiRouter router("router", clock, cfg);
  Sram mem("mem", clock, SramConfig{0x8000, 3, 2, true});
  DmiProbe probe("probe");
  router.connectMaster(probe.socket, MasterConfig{"probe", 0, 0});
  router.connectTarget(mem.socket, "mem", 0x80000000, 0x8000);
  sc_core::sc_start(sc_core::SC_ZERO_TIME);
  tlm::tlm_generic_payload gp;
  tlm::tlm_dmi dmi;
  gp.set_address(0x80000010);
  gp.set_command(tlm::TLM_READ_COMMAND);
  ASSERT_TRUE(probe.socket->get_direct_mem_ptr(gp, dmi));

  // 5 word reads: 1 address phase + 2 beats + read latency 3 = 6 cycles each; 2 byte writes:
  // 1 + 1 + 2 = 4 cycles each. Outside every region: not counted.
  router.countDmiAccesses(0, false, 0x80000000, 4, 5);
  router.countDmiAccesses(0, true, 0x80000000, 1, 2);
  router.countDmiAccesses(0, false, 0x70000000, 4, 9);
  const BusStats& m = router.masterStats(0);
  const BusStats& t = router.targetStats(0);
  for (const BusStats* s : {&m, &t}) {
    EXPECT_EQ(s->transactions, 7u);
    EXPECT_EQ(s->bursts, 7u);
    EXPECT_EQ(s->beats, 5u * 2u + 2u);
    EXPECT_EQ(s->bytes, 5u * 4u + 2u);
    EXPECT_EQ(s->busy_cycles, 5u * 6u + 2u * 4u);
    EXPECT_EQ(s->wait_cycles, 0u);
  }
  EXPECT_EQ(router.readChannelBusyCycles(), 5u * 6u);
  EXPECT_EQ(router.writeChannelBusyCycles(), 2u * 4u);
}

TEST(AxiRouter, DmiLatencyEqualsOneBeatTransportCost) {
  // The CPU contract: charging the DMI latency equals the b_transport annotated delay.
  Clock clock("bus", 125e6);
  RouterConfig cfg;  // with arbitration and response cycles: DMI must charge them too
  cfg.arbitration_cycles = 2;
  cfg.response_cycles = 1;
  AxiRouter router("router", clock, cfg);
  Sram mem("mem", clock, SramConfig{0x8000, 3, 2, true});
  DmiProbe probe("probe");
  router.connectMaster(probe.socket, MasterConfig{"probe", 0, 0});
  router.connectTarget(mem.socket, "mem", 0x0, 0x8000);
  struct Runner : sc_core::sc_module {
    SC_HAS_PROCESS(Runner);
    DmiProbe& p;
    sc_core::sc_time read_delay, write_delay, dmi_read, dmi_write;
    Runner(sc_core::sc_module_name n, DmiProbe& probe) : sc_module(n), p(probe) { SC_THREAD(run); }
    void run() {
      std::uint32_t v = 0;
      tlm::tlm_generic_payload gp;
      gp.set_data_ptr(reinterpret_cast<unsigned char*>(&v));
      gp.set_data_length(4);
      gp.set_streaming_width(4);
      for (auto cmd : {tlm::TLM_READ_COMMAND, tlm::TLM_WRITE_COMMAND}) {
        gp.set_command(cmd);
        gp.set_address(0x104);
        gp.set_response_status(tlm::TLM_INCOMPLETE_RESPONSE);
        sc_core::sc_time d = sc_core::SC_ZERO_TIME;
        p.socket->b_transport(gp, d);
        (cmd == tlm::TLM_READ_COMMAND ? read_delay : write_delay) = d;
        wait(d);
      }
      tlm::tlm_dmi dmi;
      gp.set_address(0x104);
      p.socket->get_direct_mem_ptr(gp, dmi);
      dmi_read = dmi.get_read_latency();
      dmi_write = dmi.get_write_latency();
    }
  } runner("runner", probe);
  sc_core::sc_start();
  EXPECT_EQ(runner.read_delay, runner.dmi_read);
  EXPECT_EQ(runner.write_delay, runner.dmi_write);
  EXPECT_EQ(runner.read_delay, clock.cycles(2 + 1 + 1 + 1 + 3));  // arb + addr + beat + resp + lat
}

namespace {

struct Invalidator : sc_core::sc_module {
  tlm_utils::simple_target_socket<Invalidator> socket{"socket"};
  explicit Invalidator(sc_core::sc_module_name n) : sc_module(n) {
    socket.register_b_transport(this, &Invalidator::b_transport);
  }
  void b_transport(tlm::tlm_generic_payload& gp, sc_core::sc_time&) {
    socket->invalidate_direct_mem_ptr(0x10, 0x1F);
    gp.set_response_status(tlm::TLM_OK_RESPONSE);
  }
};

}  // namespace

TEST(AxiRouter, DmiInvalidationIsForwardedWithGlobalAddresses) {
  Clock clock("bus", 125e6);
  AxiRouter router("router", clock, addressAndBeatsOnly());
  TrafficGenerator gen("gen", clock);
  Invalidator inv("inv");
  router.connectMaster(gen.socket, MasterConfig{"gen", 0, 0});
  router.connectTarget(inv.socket, "inv", 0x40000000, 0x1000);
  gen.transfers = {read(0, 0x40000000, 4)};
  sc_core::sc_start();
  ASSERT_EQ(gen.invalidations.size(), 1u);
  EXPECT_EQ(gen.invalidations[0].first, 0x40000010u);
  EXPECT_EQ(gen.invalidations[0].second, 0x4000001Fu);
}

TEST(AxiRouter, OverlappingTargetsRejectedAtConstruction) {
  Clock clock("bus", 125e6);
  AxiRouter router("router", clock, addressAndBeatsOnly());
  Sram a("a", clock, SramConfig{0x1000, 1, 1, true});
  Sram c("c", clock, SramConfig{0x1000, 1, 1, true});
  router.connectTarget(a.socket, "a", 0x1000, 0x1000);
  EXPECT_THROW(router.connectTarget(c.socket, "c", 0x1800, 0x1000), std::invalid_argument);
}

TEST(AxiRouter, MasterIdIsStampedForTargets) {
  // Checked through the statistics of two masters and the per-target counters.
  Bench b(2);
  b.masters[0]->transfers = {write(0, kMemBase, {1, 2, 3, 4})};
  b.masters[1]->transfers = {write(0, 0x20000000, {5, 6, 7, 8, 9, 10, 11, 12})};
  b.run();
  EXPECT_EQ(b.router.targetStats(0).bytes, 4u);
  EXPECT_EQ(b.router.targetStats(1).bytes, 8u);
  EXPECT_EQ(b.router.masterStats(1).bytes, 8u);
}

// Arbitration once per transaction (before the address phase), a response handshake per AXI
// burst: cost = arbitration + sum over bursts of (address + beats + response) + latency.
TEST(AxiRouter, ArbitrationAndResponsePhases) {
  RouterConfig cfg;
  cfg.arbitration_cycles = 2;
  cfg.response_cycles = 1;
  ASSERT_EQ(cfg.address_phase_cycles, 1u);
  Bench b(1, cfg);
  auto w = write(0, kMemBase + 0x100, {1, 2, 3, 4});
  w.expect_done_cycle = 2 + 1 + 1 + 1 + kWriteLatency;
  auto r = read(10, kMemBase + 0x100, 4);
  r.expect_done_cycle = 10 + 2 + 1 + 1 + 1 + kReadLatency;
  r.expect_data = {1, 2, 3, 4};
  auto split = read(30, kMemBase + 0xFE0, 64);  // two bursts of 4 beats across 4 KB
  split.axi = axi(BurstType::kIncr, 8);
  split.expect_done_cycle = 30 + 2 + 2 * (1 + 1) + 8 + kReadLatency;
  b.masters[0]->transfers = {w, r, split};
  b.run();
  EXPECT_EQ(b.router.masterStats(0).busy_cycles, 6u + 7u + 16u);
  EXPECT_EQ(b.router.singleBeatCycles(), 2u + 1u + 1u + 1u);
}

// The global buffer's SRAM word narrower than the bus beat: every beat takes ceil(beat / word)
// array cycles. The router + GlobalBuffer and the kernel-free HostBackingMemory model
// (models/cache/backing_memory.h) give the same cycles for every width, word and alignment.
TEST(AxiRouter, GlobalBufferWordStallMatchesTheHostMemoryModel) {
  struct Case {
    std::uint32_t width, word, arbitration, response;
    std::uint64_t offset, length;
  };
  const std::vector<Case> cases = {
      {8, 8, 1, 1, 0, 64},   {8, 4, 1, 1, 0, 64},     {8, 4, 1, 1, 4, 88}, {16, 4, 0, 2, 12, 200},
      {4, 8, 1, 0, 2, 30},   {8, 4, 2, 1, 0xFE0, 64}, {8, 2, 1, 1, 6, 3},  {16, 8, 1, 1, 8, 8},
      {8, 8, 1, 1, 0, 4096}, {32, 8, 1, 1, 16, 100},
  };
  std::uint64_t cycle = 0;
  RouterConfig cfg;
  Clock clock("bus", 125e6);
  // One simulation, one router per case (a fresh bus for each: no contention).
  std::vector<std::unique_ptr<AxiRouter>> routers;
  std::vector<std::unique_ptr<GlobalBuffer>> glbs;
  std::vector<std::unique_ptr<TrafficGenerator>> gens;
  std::vector<std::uint64_t> expected;
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const Case& c = cases[i];
    cfg.width_bytes = c.width;
    cfg.arbitration_cycles = c.arbitration;
    cfg.response_cycles = c.response;
    routers.push_back(std::make_unique<AxiRouter>(("r" + std::to_string(i)).c_str(), clock, cfg));
    GlobalBufferConfig g;
    g.size_bytes = 0x4000;
    g.read_latency_cycles = 2;
    g.word_bytes = c.word;
    g.bus_width_bytes = c.width;
    glbs.push_back(std::make_unique<GlobalBuffer>(("g" + std::to_string(i)).c_str(), clock, g));
    gens.push_back(std::make_unique<TrafficGenerator>(("t" + std::to_string(i)).c_str(), clock));
    routers.back()->connectMaster(gens.back()->socket, MasterConfig{"t", 0, 0});
    routers.back()->connectTarget(glbs.back()->socket, "glb", 0, 0x4000);
    gleanmer::cache::HostMemoryTiming t;
    t.bus_width_bytes = c.width;
    t.arbitration_cycles = c.arbitration;
    t.response_cycles = c.response;
    t.read_latency_cycles = 2;
    t.memory_word_bytes = c.word;
    const gleanmer::cache::HostBackingMemory host(0x4000, t);
    auto r = read(cycle, c.offset, c.length);
    r.axi = axi(BurstType::kIncr, static_cast<std::uint16_t>(c.width));
    expected.push_back(host.burstCycles(static_cast<std::uint32_t>(c.offset),
                                        static_cast<std::uint32_t>(c.length), false));
    r.expect_done_cycle = cycle + expected.back();
    gens.back()->transfers = {r};
  }
  sc_core::sc_start();
  for (std::size_t i = 0; i < cases.size(); ++i) {
    SCOPED_TRACE("case " + std::to_string(i));
    EXPECT_EQ(gens[i]->check(), "");
  }
  // The stall itself: 64 bytes on an 8-byte bus from 4-byte words take 8 more cycles.
  EXPECT_EQ(expected[1], expected[0] + 8u);
}
