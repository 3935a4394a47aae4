#include "gleanmer/io/query_streams.h"

#include "gleanmer/io_regs.h"

namespace gleanmer::io {

using bus::RegisterAccess;

QueryInput::QueryInput(sc_core::sc_module_name name, const bus::Clock& clock,
                       std::uint32_t latency_cycles, std::size_t fifo_batches)
    : RegisterDevice(name, clock, latency_cycles),
      fifo_(std::string(this->name()) + ".fifo", clock, fifo_batches) {
  fifo_.setLevelObserver([this](std::size_t level) { ready_.set(level > 0); });
  addRegister(GLEANMER_QIN_STATUS, readOnly("STATUS", [this] { return status(); }));
  addRegister(GLEANMER_QIN_CONTROL, Register{"CONTROL", RegisterAccess::kWriteOnly, nullptr,
                                             [this](std::uint32_t v) {
                                               constexpr std::uint32_t kKnown =
                                                   GLEANMER_QIN_CONTROL_CLEAR_ERROR |
                                                   GLEANMER_QIN_CONTROL_REQUEST;
                                               if ((v & ~kKnown) != 0) return false;
                                               if (v & GLEANMER_QIN_CONTROL_CLEAR_ERROR) {
                                                 error_code_ = 0;
                                                 error_.set(false);
                                               }
                                               if (v & GLEANMER_QIN_CONTROL_REQUEST) {
                                                 requests_++;
                                                 request_event_.notify(sc_core::SC_ZERO_TIME);
                                               }
                                               return true;
                                             },
                                             nullptr, bus::kWidth4});
  addRegister(GLEANMER_QIN_FIFO_LEVEL,
              readOnly("FIFO_LEVEL", [this] { return static_cast<std::uint32_t>(fifo_.size()); }));
  addRegister(GLEANMER_QIN_FIFO_CAPACITY, readOnly("FIFO_CAPACITY", [this] {
                return static_cast<std::uint32_t>(fifo_.capacity());
              }));
  addRegister(GLEANMER_QIN_BATCHES,
              readOnly("BATCHES", [this] { return static_cast<std::uint32_t>(batches_); }));
  addRegister(GLEANMER_QIN_COORDS,
              readOnly("COORDS", [this] { return static_cast<std::uint32_t>(coordinates_); }));
  addRegister(GLEANMER_QIN_HEAD_SIZE, readOnly("HEAD_SIZE", [this] {
                return fifo_.empty() ? 0u
                                     : static_cast<std::uint32_t>(fifo_.front().coordinates.size());
              }));
}

std::uint32_t QueryInput::status() const {
  std::uint32_t s = fifo_.empty() ? 0u : GLEANMER_QIN_STATUS_READY;
  if (error_code_ != 0) s |= GLEANMER_QIN_STATUS_ERROR;
  return s | (error_code_ & GLEANMER_IO_STATUS_ERROR_MASK) << GLEANMER_IO_STATUS_ERROR_SHIFT;
}

QueryInput::PushResult QueryInput::pushBatch(QueryBatch& batch, const sc_core::sc_time& timeout) {
  const std::size_t n = batch.coordinates.size();
  if (n == 0 || n > GLEANMER_QUERY_MAX_BATCH) {
    if (error_code_ == 0) error_code_ = GLEANMER_IO_ERR_BAD_BATCH;
    error_.set(true);
    return PushResult::kDropped;
  }
  if (!fifo_.push(batch, timeout)) return PushResult::kTimeout;
  batches_++;
  coordinates_ += n;
  return PushResult::kAccepted;
}

QueryOutput::QueryOutput(sc_core::sc_module_name name, const bus::Clock& clock,
                         std::uint32_t latency_cycles, std::size_t fifo_batches)
    : RegisterDevice(name, clock, latency_cycles),
      fifo_(std::string(this->name()) + ".fifo", clock, fifo_batches) {
  addRegister(GLEANMER_QOUT_STATUS,
              readOnly("STATUS", [this] { return fifo_.full() ? GLEANMER_QOUT_STATUS_FULL : 0u; }));
  addRegister(GLEANMER_QOUT_FIFO_LEVEL,
              readOnly("FIFO_LEVEL", [this] { return static_cast<std::uint32_t>(fifo_.size()); }));
  addRegister(GLEANMER_QOUT_FIFO_CAPACITY, readOnly("FIFO_CAPACITY", [this] {
                return static_cast<std::uint32_t>(fifo_.capacity());
              }));
  addRegister(GLEANMER_QOUT_BATCHES,
              readOnly("BATCHES", [this] { return static_cast<std::uint32_t>(batches_); }));
  addRegister(GLEANMER_QOUT_RESULTS,
              readOnly("RESULTS", [this] { return static_cast<std::uint32_t>(results_); }));
}

void QueryOutput::delivered(const ResultBatch& batch) {
  batches_++;
  results_ += batch.occupancy.size();
}

}  // namespace gleanmer::io
