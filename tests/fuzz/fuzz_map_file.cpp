// Fuzz target: map file decoding (decodeMap: header, parameters, arena, the attached map's
// structural checks). The input is a map file whose last 8 bytes are replaced by the checksum of
// the others, so mutations reach the structure checks instead of stopping at the checksum.
// A file that loads must encode back to the same bytes.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <vector>

#include "gleanmer/gmmap/map_file.h"
#include "gleanmer/gmmap/storage.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace gleanmer::gmmap;
  std::vector<std::uint8_t> bytes(data, data + size);
  if (bytes.size() >= 8) {
    const std::uint64_t sum =
        mapFileChecksum(std::span<const std::uint8_t>(bytes.data(), bytes.size() - 8));
    for (int i = 0; i < 8; ++i)
      bytes[bytes.size() - 8 + i] = static_cast<std::uint8_t>(sum >> (8 * i));
  }
  HostByteStorage storage(1u << 24);
  try {
    auto map = decodeMap(std::span<const std::uint8_t>(bytes), storage, "fuzz.gmap");
    if (encodeMap(*map) != bytes) std::abort();  // a loaded map must save as the same file
  } catch (const MapFileError&) {
  }
  return 0;
}
