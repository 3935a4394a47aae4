// StreamFifo on the SystemC kernel: back-pressure (a fast producer waits for a slow consumer),
// starvation (a consumer waits for data), timeouts, and the stall and occupancy statistics in
// exact cycles.
#include "gleanmer/core/stream_fifo.h"

#include <gtest/gtest.h>

#include <systemc>
#include <vector>

#include "gleanmer/core/clock.h"

using namespace gleanmer;

namespace {

struct Pair : sc_core::sc_module {
  bus::Clock clock{"c", 100e6};  // 10 ns cycles
  bus::StreamFifo<int> fifo{"fifo", clock, 2};
  std::uint64_t produce_every = 0;  // cycles between pushes
  std::uint64_t consume_every = 0;  // cycles per pop
  int count = 5;
  std::vector<std::pair<int, std::uint64_t>> got;  // value, cycle popped
  std::uint64_t producer_done = 0;

  SC_HAS_PROCESS(Pair);
  explicit Pair(sc_core::sc_module_name n) : sc_module(n) {
    SC_THREAD(produce);
    SC_THREAD(consume);
  }
  void produce() {
    for (int i = 0; i < count; ++i) {
      if (produce_every != 0) wait(clock.cycles(produce_every));
      fifo.push(i);
    }
    producer_done = clock.now();
  }
  void consume() {
    for (int i = 0; i < count; ++i) {
      const int v = fifo.pop();
      got.emplace_back(v, clock.now());
      if (consume_every != 0) wait(clock.cycles(consume_every));
    }
  }
};

}  // namespace

TEST(StreamFifo, BackPressureHoldsAFastProducer) {
  Pair p("p");
  p.consume_every = 10;  // the consumer takes one entry every 10 cycles
  sc_core::sc_start();
  ASSERT_EQ(p.got.size(), 5u);
  for (int i = 0; i < 5; ++i) {
    EXPECT_EQ(p.got[i].first, i);
    EXPECT_EQ(p.got[i].second, 10u * static_cast<unsigned>(i));
  }
  // Capacity 2: pushes 0,1,2 go in at cycle 0 (one is popped at 0), push 3 waits for the pop at
  // 10, push 4 for the pop at 20.
  EXPECT_EQ(p.producer_done, 20u);
  EXPECT_EQ(p.fifo.producerStallCycles(), 20u);
  EXPECT_EQ(p.fifo.occupancy().maxLevel(), 2u);
  EXPECT_EQ(p.fifo.consumerStallCycles(), 0u);
}

TEST(StreamFifo, StarvationCountsConsumerWaits) {
  Pair p("p");
  p.produce_every = 7;
  sc_core::sc_start();
  ASSERT_EQ(p.got.size(), 5u);
  for (int i = 0; i < 5; ++i)
    EXPECT_EQ(p.got[i].second, 7u * static_cast<unsigned>(i + 1));
  EXPECT_EQ(p.fifo.consumerStallCycles(), 35u);
  EXPECT_EQ(p.fifo.producerStallCycles(), 0u);
  EXPECT_EQ(p.fifo.occupancy().levelCycles(p.clock.now()), 0u);  // popped at once
}

namespace {
struct TimeoutBench : sc_core::sc_module {
  bus::Clock clock{"c", 100e6};
  bus::StreamFifo<int> fifo{"fifo", clock, 1};
  bool pop_ok = true, push_ok = true, second_push_ok = true;
  std::uint64_t pop_gave_up = 0, push_gave_up = 0;
  SC_HAS_PROCESS(TimeoutBench);
  explicit TimeoutBench(sc_core::sc_module_name n) : sc_module(n) { SC_THREAD(run); }
  void run() {
    int v = 0;
    pop_ok = fifo.pop(v, clock.cycles(50));
    pop_gave_up = clock.now();
    int a = 1, b = 2;
    push_ok = fifo.push(a, clock.cycles(5));
    second_push_ok = fifo.push(b, clock.cycles(30));
    push_gave_up = clock.now();
  }
};
}  // namespace

TEST(StreamFifo, TimeoutsGiveUpAfterTheirCycles) {
  TimeoutBench t("t");
  sc_core::sc_start();
  EXPECT_FALSE(t.pop_ok);
  EXPECT_EQ(t.pop_gave_up, 50u);
  EXPECT_TRUE(t.push_ok);
  EXPECT_FALSE(t.second_push_ok);
  EXPECT_EQ(t.push_gave_up, 80u);
  EXPECT_EQ(t.fifo.size(), 1u);
  EXPECT_EQ(t.fifo.producerStallCycles(), 30u);
  EXPECT_EQ(t.fifo.consumerStallCycles(), 50u);
}
