#include "gleanmer/io/console.h"

#include <iostream>

namespace gleanmer::io {

using bus::RegisterAccess;

Console::Console(sc_core::sc_module_name name, const bus::Clock& clock,
                 std::uint32_t latency_cycles, LineSink sink)
    : RegisterDevice(name, clock, latency_cycles), sink_(std::move(sink)) {
  if (!sink_) {
    sink_ = [](const std::string& line) { std::cout << "[fw] " << line << std::endl; };
  }
  addRegister(kConsoleTx, Register{"TX", RegisterAccess::kWriteOnly, nullptr,
                                   [this](std::uint32_t v) {
                                     put(static_cast<char>(v & 0xFF));
                                     return true;
                                   },
                                   nullptr, bus::kWidth1 | bus::kWidth2 | bus::kWidth4});
  addRegister(kConsoleStatus, readOnly("STATUS", [] { return std::uint32_t{1}; }));
}

Console::~Console() {
  flush();
}

void Console::put(char c) {
  characters_++;
  if (c == '\n') {
    sink_(line_);
    line_.clear();
  } else if (c != '\r') {
    line_.push_back(c);
  }
}

void Console::flush() {
  if (!line_.empty()) {
    sink_(line_);
    line_.clear();
  }
}

}  // namespace gleanmer::io
