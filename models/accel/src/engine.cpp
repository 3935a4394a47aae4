#include "gleanmer/accel/engine.h"

#include "gleanmer/accel_regs.h"

namespace gleanmer::accel {

Engine::Engine(sc_core::sc_module_name name, const bus::Clock& clock, AccelRegisterBlock* regs,
               unsigned page)
    : sc_module(name), clock_(clock), regs_(regs), page_(page) {
  if (regs_ == nullptr) return;
  addReadOnly(GLEANMER_ENGINE_ID, "ID", [this] { return GLEANMER_ENGINE_ID_TAG | page_; });
  addReadOnly(GLEANMER_ENGINE_STATUS, "STATUS", [this] {
    switch (state()) {
      case EngineState::kBusy:
        return GLEANMER_ENGINE_STATUS_BUSY;
      case EngineState::kStallIn:
        return GLEANMER_ENGINE_STATUS_STALL_IN;
      case EngineState::kStallOut:
        return GLEANMER_ENGINE_STATUS_STALL_OUT;
      case EngineState::kIdle:
        break;
    }
    return 0u;
  });
  addCounter(GLEANMER_ENGINE_BUSY_CYCLES, "BUSY_CYCLES",
             [this] { return cycles(EngineState::kBusy); });
  addCounter(GLEANMER_ENGINE_STALL_IN_CYCLES, "STALL_IN_CYCLES",
             [this] { return cycles(EngineState::kStallIn); });
  addCounter(GLEANMER_ENGINE_STALL_OUT_CYCLES, "STALL_OUT_CYCLES",
             [this] { return cycles(EngineState::kStallOut); });
  addCounter(GLEANMER_ENGINE_FRAMES, "FRAMES", [this] { return frames_done_; });
  addReadOnly(GLEANMER_ENGINE_IN_LEVEL, "IN_LEVEL",
              [this] { return in_level_ ? static_cast<std::uint32_t>(in_level_()) : 0u; });
  addReadOnly(GLEANMER_ENGINE_OUT_LEVEL, "OUT_LEVEL",
              [this] { return out_level_ ? static_cast<std::uint32_t>(out_level_()) : 0u; });
}

void Engine::setFifoProbes(std::function<std::size_t()> in, std::function<std::size_t()> out) {
  in_level_ = std::move(in);
  out_level_ = std::move(out);
}

void Engine::addRegister(std::uint32_t offset, bus::RegisterDevice::Register reg) {
  if (regs_ != nullptr) regs_->addPageRegister(page_, offset, std::move(reg));
}

void Engine::addReadOnly(std::uint32_t offset, const char* name,
                         std::function<std::uint32_t()> read) {
  if (regs_ != nullptr) regs_->addReadOnly(page_, offset, name, std::move(read));
}

void Engine::addCounter(std::uint32_t offset, const char* name,
                        std::function<std::uint64_t()> read) {
  if (regs_ != nullptr) regs_->addCounter(page_, offset, name, std::move(read));
}

void Engine::syncToEdge() {
  const sc_core::sc_time d = clock_.untilEdge(sc_core::sc_time_stamp());
  if (d != sc_core::SC_ZERO_TIME) wait(d);
}

void Engine::work(std::uint64_t n) {
  enter(EngineState::kBusy);
  if (n != 0) wait(clock_.cycles(n));
}

void Engine::reportError(std::uint32_t code, std::uint32_t info) {
  if (host_ != nullptr) host_->engineError(page_, code, info);
}

void Engine::reportError(std::uint32_t code, std::uint32_t info, unsigned page) {
  if (host_ != nullptr) host_->engineError(page, code, info);
}

void Engine::workUntil(const sc_core::sc_time& base, std::uint64_t n) {
  enter(EngineState::kBusy);
  const sc_core::sc_time end = base + clock_.cycles(n);
  if (end > sc_core::sc_time_stamp()) wait(end - sc_core::sc_time_stamp());
}

void Engine::reportFrameDone(std::uint32_t frame_index) {
  if (host_ != nullptr) host_->engineFrameDone(page_, frame_index);
}

void Engine::reportFrameDropped() {
  if (host_ != nullptr) host_->engineFrameDropped(page_);
}

}  // namespace gleanmer::accel
