// Fuzz target: the ELF loader (readElf, then placeElf into a 1 MiB RAM at 0x80000000 whose writer
// checks every write lies inside it).
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <vector>

#include "fuzz_support.h"
#include "gleanmer/cpu/elf_loader.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace gleanmer::cpu;
  const auto path = gleanmer::fuzz::scratchDir() / "fuzz.elf";
  gleanmer::fuzz::writeFile(path, {data, size});
  constexpr std::uint64_t kBase = 0x80000000u, kSize = 1u << 20;
  static std::vector<std::uint8_t> ram(kSize);
  const LoadTarget target{
      "ram", kBase, kSize, [](std::uint64_t addr, const std::uint8_t* src, std::size_t len) {
        if (addr < kBase || addr - kBase > kSize || len > kSize - (addr - kBase))
          std::abort();  // placeElf wrote outside the target it checked
        if (len != 0) std::memcpy(ram.data() + (addr - kBase), src, len);
      }};
  try {
    const ElfImage image = readElf(path.string());
    (void)image.symbol("tohost");
    placeElf(image, {target});
  } catch (const ElfError&) {
  }
  return 0;
}
