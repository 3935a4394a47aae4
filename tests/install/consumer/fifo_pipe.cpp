// A producer pushes 10 items, one per cycle, into a 2-entry StreamFifo; a consumer pops one every
// 3 cycles. The consumer sets the pace: item k is popped at cycle 1 + 3 (k - 1), so it finishes
// at cycle 31 with the sum 55 (exit code 0 when both hold).
#include <cstdint>
#include <cstdio>
#include <systemc>

#include "gleanmer/core/clock.h"
#include "gleanmer/core/stream_fifo.h"

using gleanmer::bus::Clock;
using gleanmer::bus::StreamFifo;

struct Pipe : sc_core::sc_module {
  SC_HAS_PROCESS(Pipe);
  Pipe(sc_core::sc_module_name name, const Clock& clock)
      : sc_core::sc_module(name), clock_(clock), fifo_("fifo", clock, 2) {
    SC_THREAD(produce);
    SC_THREAD(consume);
  }
  void produce() {
    for (int i = 1; i <= 10; ++i) {
      wait(clock_.cycles(1));
      fifo_.push(i);
    }
  }
  void consume() {
    for (int i = 0; i < 10; ++i) {
      sum += fifo_.pop();
      wait(clock_.cycles(3));
    }
    done_cycle = clock_.now();
  }
  const Clock& clock_;
  StreamFifo<int> fifo_;
  int sum = 0;
  std::uint64_t done_cycle = 0;
};

int sc_main(int, char**) {
  const Clock clock("core", 125e6);
  Pipe pipe("pipe", clock);
  sc_core::sc_start();
  std::printf("fifo pipe: sum %d, done at cycle %llu\n", pipe.sum,
              static_cast<unsigned long long>(pipe.done_cycle));
  return pipe.sum == 55 && pipe.done_cycle == 31 ? 0 : 1;
}
