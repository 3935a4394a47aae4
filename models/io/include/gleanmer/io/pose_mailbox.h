#pragma once
// PoseMailbox: the camera-pose mailbox page at GLEANMER_IO_BASE + GLEANMER_IO_POSE_OFFSET
// (io_regs.h, docs/registers.md). The host writes one pose per frame (12 float32 words and the
// frame index); the firmware reads the words and acknowledges (ACK), which empties the mailbox.
// A pose written while the mailbox is still full, or a second pose for the same frame, is an
// OVERRUN error (the first pose is kept): sticky until CLEAR_ERROR, on the error line.
#include <cstdint>
#include <systemc>

#include "gleanmer/core/interrupt_line.h"
#include "gleanmer/core/register_device.h"
#include "gleanmer/io/streams.h"

namespace gleanmer::io {

class PoseMailbox : public bus::RegisterDevice {
 public:
  PoseMailbox(sc_core::sc_module_name name, const bus::Clock& clock, std::uint32_t latency_cycles);

  bus::InterruptLine& errorLine() { return error_; }
  const sc_core::sc_event& changedEvent() const { return changed_; }

  // Host side. Returns false on an overrun (the pose is not stored).
  bool write(std::uint32_t frame_index, const PoseWords& pose);

  bool full() const { return full_; }
  std::uint32_t status() const;
  std::uint32_t errorCode() const { return error_code_; }
  const PoseWords& pose() const { return pose_; }
  std::uint64_t posesIn() const { return poses_; }  // activity: io.pose_in

 private:
  bus::InterruptLine error_{"pose_error"};
  sc_core::sc_event changed_;
  PoseWords pose_{};
  bool full_ = false;
  bool any_ = false;
  std::uint32_t frame_index_ = 0;
  std::uint32_t error_code_ = 0;
  std::uint64_t poses_ = 0;
};

}  // namespace gleanmer::io
