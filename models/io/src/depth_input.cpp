#include "gleanmer/io/depth_input.h"

#include "gleanmer/io_regs.h"

namespace gleanmer::io {

using bus::RegisterAccess;

DepthInput::DepthInput(sc_core::sc_module_name name, const bus::Clock& clock,
                       std::uint32_t latency_cycles, const DepthInputConfig& config)
    : RegisterDevice(name, clock, latency_cycles),
      fifo_(std::string(this->name()) + ".fifo", clock, config.fifo_rows) {
  addRegister(GLEANMER_DEPTH_STATUS, readOnly("STATUS", [this] { return status(); }));
  addRegister(GLEANMER_DEPTH_CONTROL,
              Register{"CONTROL", RegisterAccess::kWriteOnly, nullptr,
                       [this](std::uint32_t v) {
                         if ((v & ~(GLEANMER_DEPTH_CONTROL_ACK |
                                    GLEANMER_DEPTH_CONTROL_CLEAR_ERROR)) != 0) {
                           return false;
                         }
                         if ((v & GLEANMER_DEPTH_CONTROL_ACK) != 0) frame_valid_ = false;
                         if ((v & GLEANMER_DEPTH_CONTROL_CLEAR_ERROR) != 0) {
                           error_code_ = 0;
                           error_info_ = 0;
                         }
                         updateLines();
                         return true;
                       },
                       nullptr, bus::kWidth4});
  addRegister(GLEANMER_DEPTH_FRAME_INDEX,
              readOnly("FRAME_INDEX", [this] { return header_.frame_index; }));
  addRegister(GLEANMER_DEPTH_WIDTH, readOnly("WIDTH", [this] { return header_.width; }));
  addRegister(GLEANMER_DEPTH_HEIGHT, readOnly("HEIGHT", [this] { return header_.height; }));
  addRegister(GLEANMER_DEPTH_PAYLOAD_BYTES,
              readOnly("PAYLOAD_BYTES", [this] { return header_.payload_bytes; }));
  addRegister(GLEANMER_DEPTH_RECEIVED_BYTES,
              readOnly("RECEIVED_BYTES", [this] { return static_cast<std::uint32_t>(received_); }));
  addRegister(GLEANMER_DEPTH_FIFO_LEVEL,
              readOnly("FIFO_LEVEL", [this] { return static_cast<std::uint32_t>(fifo_.size()); }));
  addRegister(GLEANMER_DEPTH_FIFO_CAPACITY, readOnly("FIFO_CAPACITY", [this] {
                return static_cast<std::uint32_t>(fifo_.capacity());
              }));
  addRegister(GLEANMER_DEPTH_FRAMES,
              readOnly("FRAMES", [this] { return static_cast<std::uint32_t>(headers_); }));
  addRegister(GLEANMER_DEPTH_ERROR_FRAME, readOnly("ERROR_FRAME", [this] { return error_frame_; }));
  addRegister(GLEANMER_DEPTH_ERROR_INFO, readOnly("ERROR_INFO", [this] { return error_info_; }));
}

std::uint32_t DepthInput::status() const {
  std::uint32_t s = 0;
  if (frame_valid_) s |= GLEANMER_DEPTH_STATUS_FRAME_VALID;
  if (streaming_) s |= GLEANMER_DEPTH_STATUS_STREAMING;
  if (error_code_ != 0) s |= GLEANMER_DEPTH_STATUS_ERROR;
  if (end_of_stream_) s |= GLEANMER_DEPTH_STATUS_END_OF_STREAM;
  return s | (error_code_ & GLEANMER_IO_STATUS_ERROR_MASK) << GLEANMER_IO_STATUS_ERROR_SHIFT;
}

void DepthInput::fail(std::uint32_t code, std::uint32_t info) {
  if (error_code_ == 0) {  // the first error is kept until cleared
    error_code_ = code;
    error_frame_ = header_.frame_index;
    error_info_ = info;
  }
  updateLines();
}

void DepthInput::updateLines() {
  frame_ready_.set(frame_valid_ || end_of_stream_);
  error_.set(error_code_ != 0);
  changed_.notify(sc_core::SC_ZERO_TIME);
}

DepthInput::PushResult DepthInput::abortCurrent(const sc_core::sc_time& timeout) {
  // The frame being received is cut short: tell the decoder, then report.
  streaming_ = false;
  fail(GLEANMER_IO_ERR_SHORT_PAYLOAD, static_cast<std::uint32_t>(received_));
  DepthRow abort;
  abort.kind = DepthRow::Kind::kAbort;
  abort.frame_index = header_.frame_index;
  abort.v = next_row_;
  return fifo_.push(abort, timeout) ? PushResult::kAccepted : PushResult::kTimeout;
}

DepthInput::PushResult DepthInput::receiveHeader(const FrameHeader& header,
                                                 const sc_core::sc_time& timeout) {
  if (streaming_ && abortCurrent(timeout) == PushResult::kTimeout) return PushResult::kTimeout;
  header_ = header;
  headers_++;
  received_ = 0;
  next_row_ = 0;
  const std::uint64_t expected = std::uint64_t{header.width} * header.height * 2;
  header_ok_ = header.width >= 1 && header.width <= GLEANMER_DEPTH_MAX_WIDTH &&
               header.height >= 1 && header.height <= GLEANMER_DEPTH_MAX_HEIGHT &&
               header.payload_bytes == expected;
  streaming_ = header_ok_;
  if (!header_ok_) fail(GLEANMER_IO_ERR_BAD_HEADER, header.payload_bytes);
  updateLines();
  return header_ok_ ? PushResult::kAccepted : PushResult::kDropped;
}

void DepthInput::announce() {
  frame_valid_ = true;
  updateLines();
}

DepthInput::PushResult DepthInput::pushRow(DepthRow& row, const sc_core::sc_time& timeout) {
  const std::uint64_t bytes = row.units.size() * 2;
  if (!header_ok_) {
    rows_dropped_++;
    return PushResult::kDropped;
  }
  if (!streaming_ || received_ + bytes > header_.payload_bytes) {
    rows_dropped_++;
    fail(GLEANMER_IO_ERR_OVERSIZE_PAYLOAD, static_cast<std::uint32_t>(received_ + bytes));
    return PushResult::kDropped;
  }
  row.kind = DepthRow::Kind::kRow;
  row.frame_index = header_.frame_index;
  row.v = next_row_;
  if (!fifo_.push(row, timeout)) return PushResult::kTimeout;
  next_row_++;
  received_ += bytes;
  words_in_ += bytes / 2;
  if (received_ == header_.payload_bytes) streaming_ = false;
  changed_.notify(sc_core::SC_ZERO_TIME);
  return PushResult::kAccepted;
}

DepthInput::PushResult DepthInput::endOfStream(const sc_core::sc_time& timeout) {
  if (streaming_ && abortCurrent(timeout) == PushResult::kTimeout) return PushResult::kTimeout;
  end_of_stream_ = true;
  updateLines();
  return PushResult::kAccepted;
}

}  // namespace gleanmer::io
