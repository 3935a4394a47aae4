#pragma once
// DepthInput: the depth input stream page at GLEANMER_IO_BASE + GLEANMER_IO_DEPTH_OFFSET
// (registers in sw-driver/include/gleanmer/io_regs.h, docs/registers.md).
//
// The host link (HostLink) delivers a frame header, then the frame's rows; rows go into the
// depth FIFO (`fifo()`, read by the accelerator's depth decoder), the firmware sees the header,
// the status, the FIFO level and the counters. Checks, each a sticky error (code, frame, info)
// that raises the error line (interrupt controller source IO_ERROR):
//   BAD_HEADER        width or height 0 or above the maximum, or payload != width * height * 2
//                     (the frame's rows are dropped);
//   SHORT_PAYLOAD     a new header or the end of the stream before the payload was complete (an
//                     abort marker is queued so the decoder ends the frame);
//   OVERSIZE_PAYLOAD  a row beyond the announced payload (dropped).
// The frame-ready line (source FRAME_READY) is high while a frame is announced (FRAME_VALID,
// until the firmware acknowledges it) or the host has signalled the end of the stream.
#include <cstdint>
#include <systemc>

#include "gleanmer/core/interrupt_line.h"
#include "gleanmer/core/register_device.h"
#include "gleanmer/io/streams.h"

namespace gleanmer::io {

struct DepthInputConfig {
  std::size_t fifo_rows = 4;  // depth FIFO capacity in rows
};

class DepthInput : public bus::RegisterDevice {
 public:
  DepthInput(sc_core::sc_module_name name, const bus::Clock& clock, std::uint32_t latency_cycles,
             const DepthInputConfig& config);

  DepthFifo& fifo() { return fifo_; }
  bus::InterruptLine& frameReadyLine() { return frame_ready_; }
  bus::InterruptLine& errorLine() { return error_; }
  // Notified whenever the firmware or the host changes the state (acknowledge, new header...).
  const sc_core::sc_event& changedEvent() const { return changed_; }

  // --- Host side (called by the host link's SC_THREAD; may wait on a full FIFO) ---
  enum class PushResult { kAccepted, kDropped, kTimeout };
  // Latches a header (the previous frame, if incomplete, ends with SHORT_PAYLOAD).
  PushResult receiveHeader(const FrameHeader& header, const sc_core::sc_time& timeout);
  // Announces the latched frame to the firmware (FRAME_VALID, frame-ready line).
  void announce();
  // One row of the current frame: queued (waiting up to `timeout` for FIFO space), dropped
  // (bad header, oversize payload), or kTimeout (nothing queued).
  PushResult pushRow(DepthRow& row, const sc_core::sc_time& timeout);
  // The host has no more frames (an incomplete frame ends with SHORT_PAYLOAD).
  PushResult endOfStream(const sc_core::sc_time& timeout);

  // --- State ---
  std::uint32_t status() const;
  bool frameValid() const { return frame_valid_; }
  bool streaming() const { return streaming_; }
  std::uint32_t errorCode() const { return error_code_; }
  std::uint32_t errorFrame() const { return error_frame_; }
  std::uint32_t errorInfo() const { return error_info_; }
  const FrameHeader& header() const { return header_; }

  // --- Counters (activity: io.depth_word_in = wordsIn()) ---
  std::uint64_t headers() const { return headers_; }
  std::uint64_t rowsDropped() const { return rows_dropped_; }
  std::uint64_t wordsIn() const { return words_in_; }

 private:
  void fail(std::uint32_t code, std::uint32_t info);
  PushResult abortCurrent(const sc_core::sc_time& timeout);
  void updateLines();

  DepthFifo fifo_;
  bus::InterruptLine frame_ready_{"frame_ready"};
  bus::InterruptLine error_{"io_error"};
  sc_core::sc_event changed_;
  FrameHeader header_;
  bool header_ok_ = false;
  bool frame_valid_ = false;
  bool streaming_ = false;
  bool end_of_stream_ = false;
  std::uint64_t received_ = 0;
  std::uint32_t next_row_ = 0;
  std::uint32_t error_code_ = 0;
  std::uint32_t error_frame_ = 0;
  std::uint32_t error_info_ = 0;
  std::uint64_t headers_ = 0;
  std::uint64_t rows_dropped_ = 0;
  std::uint64_t words_in_ = 0;
};

}  // namespace gleanmer::io
