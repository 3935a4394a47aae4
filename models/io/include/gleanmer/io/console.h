#pragma once
// Console at GLEANMER_CONSOLE_BASE: firmware writes characters to TX; complete lines are emitted
// with a "[fw] " prefix to a sink (stdout by default, a callback in tests). docs/registers.md.
//   0x00 TX      W   (1, 2 or 4 bytes) low byte is one output character; '\n' ends the line
//   0x04 STATUS  R   bit 0 = ready (always 1: the console never back-pressures)
#include <cstdint>
#include <functional>
#include <string>

#include "gleanmer/core/register_device.h"

namespace gleanmer::io {

inline constexpr std::uint32_t kConsoleTx = 0x00;
inline constexpr std::uint32_t kConsoleStatus = 0x04;

class Console : public bus::RegisterDevice {
 public:
  using LineSink = std::function<void(const std::string& line)>;  // line without prefix/newline

  // sink = nullptr prints "[fw] <line>" to stdout.
  Console(sc_core::sc_module_name name, const bus::Clock& clock, std::uint32_t latency_cycles,
          LineSink sink = nullptr);
  ~Console() override;

  // Emits a pending partial line (end of simulation).
  void flush();
  std::uint64_t charactersWritten() const { return characters_; }

 private:
  void put(char c);

  LineSink sink_;
  std::string line_;
  std::uint64_t characters_ = 0;
};

}  // namespace gleanmer::io
