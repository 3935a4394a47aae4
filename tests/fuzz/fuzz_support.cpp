#include "fuzz_support.h"

#include <unistd.h>

#include <fstream>
#include <stdexcept>

namespace gleanmer::fuzz {

std::filesystem::path scratchDir() {
  // Removed again when the process exits (libFuzzer's fork mode starts many processes).
  struct Scratch {
    std::filesystem::path dir =
        std::filesystem::temp_directory_path() / ("gleanmer-fuzz-" + std::to_string(::getpid()));
    Scratch() { std::filesystem::create_directories(dir); }
    ~Scratch() {
      std::error_code ec;
      std::filesystem::remove_all(dir, ec);
    }
  };
  static const Scratch scratch;
  return scratch.dir;
}

std::filesystem::path freshScratchDir() {
  const std::filesystem::path& dir = scratchDir();
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

void writeFile(const std::filesystem::path& path, std::span<const std::uint8_t> bytes) {
  if (!std::filesystem::is_directory(path.parent_path()))
    std::filesystem::create_directories(path.parent_path());
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(bytes.data()),
            static_cast<std::streamsize>(bytes.size()));
  if (!out) throw std::runtime_error("cannot write " + path.string());
}

std::vector<std::span<const std::uint8_t>> splitParts(const std::uint8_t* data, std::size_t size,
                                                      std::size_t max_parts) {
  std::vector<std::span<const std::uint8_t>> parts;
  const std::string_view all(reinterpret_cast<const char*>(data), size);
  std::size_t start = 0;
  while (parts.size() + 1 < max_parts) {
    const std::size_t cut = all.find("\n%%\n", start);
    if (cut == std::string_view::npos) break;
    parts.emplace_back(data + start, cut - start);
    start = cut + 4;
  }
  parts.emplace_back(data + start, size - start);
  return parts;
}

}  // namespace gleanmer::fuzz
