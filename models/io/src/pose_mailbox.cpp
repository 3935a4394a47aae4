#include "gleanmer/io/pose_mailbox.h"

#include "gleanmer/io_regs.h"

namespace gleanmer::io {

using bus::RegisterAccess;

PoseMailbox::PoseMailbox(sc_core::sc_module_name name, const bus::Clock& clock,
                         std::uint32_t latency_cycles)
    : RegisterDevice(name, clock, latency_cycles) {
  addRegister(GLEANMER_POSE_STATUS, readOnly("STATUS", [this] { return status(); }));
  addRegister(
      GLEANMER_POSE_CONTROL,
      Register{"CONTROL", RegisterAccess::kWriteOnly, nullptr,
               [this](std::uint32_t v) {
                 if ((v & ~(GLEANMER_POSE_CONTROL_ACK | GLEANMER_POSE_CONTROL_CLEAR_ERROR)) != 0) {
                   return false;
                 }
                 if ((v & GLEANMER_POSE_CONTROL_ACK) != 0) full_ = false;
                 if ((v & GLEANMER_POSE_CONTROL_CLEAR_ERROR) != 0) error_code_ = 0;
                 error_.set(error_code_ != 0);
                 changed_.notify(sc_core::SC_ZERO_TIME);
                 return true;
               },
               nullptr, bus::kWidth4});
  addRegister(GLEANMER_POSE_FRAME_INDEX, readOnly("FRAME_INDEX", [this] { return frame_index_; }));
  addRegister(GLEANMER_POSE_COUNT,
              readOnly("COUNT", [this] { return static_cast<std::uint32_t>(poses_); }));
  for (std::uint32_t i = 0; i < GLEANMER_POSE_WORDS; ++i) {
    addRegister(GLEANMER_POSE_DATA + 4 * i,
                readOnly("DATA" + std::to_string(i), [this, i] { return pose_[i]; }));
  }
}

std::uint32_t PoseMailbox::status() const {
  std::uint32_t s = full_ ? GLEANMER_POSE_STATUS_FULL : 0u;
  if (error_code_ != 0) s |= GLEANMER_POSE_STATUS_ERROR;
  return s | (error_code_ & GLEANMER_IO_STATUS_ERROR_MASK) << GLEANMER_IO_STATUS_ERROR_SHIFT;
}

bool PoseMailbox::write(std::uint32_t frame_index, const PoseWords& pose) {
  if (full_ || (any_ && frame_index == frame_index_)) {
    if (error_code_ == 0) error_code_ = GLEANMER_IO_ERR_POSE_OVERRUN;
    error_.set(true);
    changed_.notify(sc_core::SC_ZERO_TIME);
    return false;
  }
  pose_ = pose;
  frame_index_ = frame_index;
  full_ = true;
  any_ = true;
  poses_++;
  changed_.notify(sc_core::SC_ZERO_TIME);
  return true;
}

}  // namespace gleanmer::io
