#pragma once
// InterruptLine: a level-sensitive interrupt output of a device (accelerator done/error, IO frame
// ready, IO error). The device sets the level; every change is forwarded to the connected sink
// (in the SoC: InterruptController::setLevel for one source, which latches pending on a rising
// edge). Plain C++, no SystemC signal: several processes (the CPU acknowledging a status bit, the
// host link raising it) may drive the same line, and tracing samples level().
#include <cstdint>
#include <functional>
#include <string>
#include <utility>

namespace gleanmer::bus {

class InterruptLine {
 public:
  using Sink = std::function<void(bool level)>;

  explicit InterruptLine(std::string name = {}) : name_(std::move(name)) {}

  // Connects the receiver (before the simulation starts); it gets the current level at once.
  void connect(Sink sink) {
    sink_ = std::move(sink);
    if (sink_) sink_(level_);
  }
  void set(bool level) {
    if (level == level_) return;
    level_ = level;
    if (level) rising_++;
    if (sink_) sink_(level);
  }
  bool level() const { return level_; }
  std::uint64_t risingEdges() const { return rising_; }
  const std::string& name() const { return name_; }

 private:
  std::string name_;
  Sink sink_;
  bool level_ = false;
  std::uint64_t rising_ = 0;
};

}  // namespace gleanmer::bus
