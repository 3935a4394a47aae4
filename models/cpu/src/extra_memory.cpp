#include "gleanmer/cpu/extra_memory.h"

#include <exception>

#include "gleanmer/config/config.h"

namespace gleanmer::cpu {

ExtraMemory parseExtraMemory(const std::string& text) {
  using config::ConfigError;
  const auto colon = text.find(':');
  auto number = [&](const std::string& s, const char* what) -> std::uint64_t {
    std::uint64_t scale = 1;
    std::string digits = s;
    if (!digits.empty() && (digits.back() == 'K' || digits.back() == 'k')) {
      scale = 1024;
      digits.pop_back();
    } else if (!digits.empty() && (digits.back() == 'M' || digits.back() == 'm')) {
      scale = 1024 * 1024;
      digits.pop_back();
    }
    std::size_t used = 0;
    std::uint64_t v = 0;
    try {
      v = std::stoull(digits, &used, 0);
    } catch (const std::exception&) {
      used = 0;
    }
    if (digits.empty() || used != digits.size() || v > (std::uint64_t{1} << 40)) {
      throw ConfigError("--memory " + text + ": bad " + what + " '" + s + "'");
    }
    return v * scale;
  };
  if (colon == std::string::npos) {
    throw ConfigError("--memory " + text + ": expected BASE:SIZE (e.g. 0x80000000:64K)");
  }
  ExtraMemory m{number(text.substr(0, colon), "base"), number(text.substr(colon + 1), "size")};
  if (m.size == 0 || m.size > kMaxExtraMemoryBytes) {
    throw ConfigError("--memory " + text + ": size must be between 1 byte and 1 GB (" +
                      std::to_string(kMaxExtraMemoryBytes) + " bytes)");
  }
  if (m.base + m.size > (std::uint64_t{1} << 32)) {
    throw ConfigError("--memory " + text + ": region ends beyond the 32-bit address space");
  }
  return m;
}

}  // namespace gleanmer::cpu
