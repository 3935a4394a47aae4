#pragma once
// The query stream pages (io_regs.h, docs/registers.md):
//   QueryInput  at GLEANMER_IO_BASE + GLEANMER_IO_QUERY_IN_OFFSET: the host streams batches of
//               query coordinates into its FIFO (read by the regression engine, next issue);
//               the ready line (source QUERY_READY) is high while a batch waits. A batch that is
//               empty or larger than GLEANMER_QUERY_MAX_BATCH is a BAD_BATCH error (dropped).
//   QueryOutput at GLEANMER_IO_BASE + GLEANMER_IO_QUERY_OUT_OFFSET: the regression engine pushes
//               result batches into its FIFO; the host link drains it at the link bandwidth, so a
//               slow link back-pressures the engine.
#include <cstdint>
#include <systemc>

#include "gleanmer/core/interrupt_line.h"
#include "gleanmer/core/register_device.h"
#include "gleanmer/io/streams.h"

namespace gleanmer::io {

class QueryInput : public bus::RegisterDevice {
 public:
  QueryInput(sc_core::sc_module_name name, const bus::Clock& clock, std::uint32_t latency_cycles,
             std::size_t fifo_batches);

  QueryFifo& fifo() { return fifo_; }
  bus::InterruptLine& readyLine() { return ready_; }
  bus::InterruptLine& errorLine() { return error_; }

  enum class PushResult { kAccepted, kDropped, kTimeout };
  // Host side: queues a batch, waiting up to `timeout` for FIFO space.
  PushResult pushBatch(QueryBatch& batch, const sc_core::sc_time& timeout);

  std::uint32_t status() const;
  std::uint32_t errorCode() const { return error_code_; }
  std::uint64_t coordinatesIn() const { return coordinates_; }  // activity: io.query_coordinate_in
  // CONTROL.REQUEST writes so far (firmware asks the host for the query stream), and the event
  // notified at each.
  std::uint64_t requests() const { return requests_; }
  const sc_core::sc_event& requestEvent() const { return request_event_; }

 private:
  std::uint64_t requests_ = 0;
  sc_core::sc_event request_event_;
  QueryFifo fifo_;
  bus::InterruptLine ready_{"query_ready"};
  bus::InterruptLine error_{"query_error"};
  std::uint32_t error_code_ = 0;
  std::uint64_t batches_ = 0;
  std::uint64_t coordinates_ = 0;
};

class QueryOutput : public bus::RegisterDevice {
 public:
  QueryOutput(sc_core::sc_module_name name, const bus::Clock& clock, std::uint32_t latency_cycles,
              std::size_t fifo_batches);

  ResultFifo& fifo() { return fifo_; }
  // Host side: counts a batch the link took out of the FIFO.
  void delivered(const ResultBatch& batch);

  std::uint64_t resultsOut() const { return results_; }  // activity: io.result_out

 private:
  ResultFifo fifo_;
  std::uint64_t batches_ = 0;
  std::uint64_t results_ = 0;
};

}  // namespace gleanmer::io
