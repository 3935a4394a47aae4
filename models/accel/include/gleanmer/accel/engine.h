#pragma once
// Engine: the base of every accelerator engine (docs/architecture.md "Accelerator engines"): a
// SystemC module with
//   - its clock domain (construction or query Clock; every cost is cycles of it),
//   - its 4 KB register page in the accelerator window, with the common registers of
//     accel_regs.h (ID, STATUS, busy/stall cycles, frames, FIFO levels) declared here and its
//     own registers from GLEANMER_ENGINE_SPECIFIC on (addRegister),
//   - busy/idle accounting (EngineResidency: idle, busy, stall_in, stall_out cycles),
//   - error and end-of-frame reporting to the accelerator top (EngineHost).
// Engines talk to each other through bounded bus::StreamFifo<T>s carrying one row, segment or
// batch per entry (occupancy statistics in the FIFO), never one event per pixel.
//
// Writing a new engine (SS, SF, FGBG, fusion, Gaussian management, regression): derive from
// Engine, take the input and output FIFOs in the constructor, run an SC_THREAD that pops input
// (enter(kStallIn) before a pop that may wait), computes with the golden model's kernel,
// charges its cycles with work(n), pushes output (enter(kStallOut) before a push that may wait),
// and reports errors with reportError(); the last stage of the frame pipeline calls
// reportFrameDone(). Expose plain counters for the energy model (see DepthDecoderEngine).
#include <cstdint>
#include <functional>
#include <systemc>

#include "gleanmer/accel/engine_residency.h"
#include "gleanmer/accel/register_block.h"
#include "gleanmer/core/clock.h"
#include "gleanmer/core/stream_fifo.h"

namespace gleanmer::accel {

// What engines report to the accelerator top (implemented by Accelerator).
class EngineHost {
 public:
  virtual ~EngineHost() = default;
  // The frame in flight ends with an error (code: GLEANMER_ACCEL_ERR_*).
  virtual void engineError(unsigned page, std::uint32_t code, std::uint32_t info) = 0;
  // The last stage has finished frame `frame_index`.
  virtual void engineFrameDone(unsigned page, std::uint32_t frame_index) = 0;
  // The last stage has dropped a cancelled frame (FrameProgress::cancelled) without fusing it.
  virtual void engineFrameDropped(unsigned /*page*/) {}
};

class Engine : public sc_core::sc_module {
 public:
  static constexpr unsigned kNoPage = ~0u;  // an engine without registers (test sinks)

  // `regs` may be nullptr (no register page); then `page` is only a label.
  Engine(sc_core::sc_module_name name, const bus::Clock& clock, AccelRegisterBlock* regs,
         unsigned page);

  unsigned page() const { return page_; }
  const bus::Clock& clock() const { return clock_; }
  void setHost(EngineHost* host) { host_ = host; }
  // Levels of the engine's input and output FIFOs, for the IN_LEVEL/OUT_LEVEL registers.
  void setFifoProbes(std::function<std::size_t()> in, std::function<std::size_t()> out);

  EngineState state() const { return residency_.state(); }
  bool busy() const { return state() == EngineState::kBusy; }
  std::uint64_t cycles(EngineState s) const { return residency_.cycles(s, clock_.now()); }
  std::uint64_t framesDone() const { return frames_done_; }

 protected:
  void addRegister(std::uint32_t offset, bus::RegisterDevice::Register reg);
  // Read-only registers of the engine's page (AccelRegisterBlock::addReadOnly / addCounter):
  // a 32-bit value, or the low 32 bits of a 64-bit counter.
  void addReadOnly(std::uint32_t offset, const char* name, std::function<std::uint32_t()> read);
  void addCounter(std::uint32_t offset, const char* name, std::function<std::uint64_t()> read);
  void enter(EngineState s) { residency_.enter(s, clock_.now()); }
  // Moves to the engine clock's next edge (work starts on an edge of its own domain).
  void syncToEdge();
  // Works `n` cycles of the engine's clock (busy), starting now (on an edge).
  void work(std::uint64_t n);
  void reportError(std::uint32_t code, std::uint32_t info);
  // An error found by this engine on behalf of another engine's page (e.g. the map's).
  void reportError(std::uint32_t code, std::uint32_t info, unsigned page);
  // Works until base + n cycles of the engine's clock (busy); nothing if that time has passed
  // (a b_transport that met contention may already have advanced the thread).
  void workUntil(const sc_core::sc_time& base, std::uint64_t n);
  void reportFrameDone(std::uint32_t frame_index);
  void reportFrameDropped();
  void countFrame() { frames_done_++; }
  // Passes the end-of-frame marker `in` on: pushes an `Out` of kind kEndOfFrame with the
  // marker's frame index and setup (stalling on a full FIFO), then counts the frame.
  template <class Out, class In>
  void forwardEndOfFrame(const In& in, bus::StreamFifo<Out>& out) {
    Out eof;
    eof.kind = Out::Kind::kEndOfFrame;
    eof.frame_index = in.frame_index;
    eof.setup = in.setup;
    enter(EngineState::kStallOut);
    out.push(std::move(eof));
    countFrame();
  }

 private:
  const bus::Clock& clock_;
  AccelRegisterBlock* regs_;
  unsigned page_;
  EngineHost* host_ = nullptr;
  EngineResidency residency_;
  std::uint64_t frames_done_ = 0;
  std::function<std::size_t()> in_level_;
  std::function<std::size_t()> out_level_;
};

}  // namespace gleanmer::accel
