#pragma once
// SourceLocator: a firmware address as its function (ELF symbol) and source line (the DWARF line
// table, read with elfutils' libdw), for the VP's own fault and hang diagnosis:
//   "main+0x1c at app/frame_loop.c:305", "main+0x24 at main.c:45 (inlined gleanmer_write32 at
// sw-driver/include/gleanmer/driver/mmio.h:11)", "gleanmer_wfi+0x4" (no line table),
// "0x00001234" (no symbol). Firmware built without -g has no line table: only the function is
// named.
#include <cstdint>
#include <memory>
#include <string>

#include "gleanmer/cpu/elf_loader.h"

namespace gleanmer::cpu {

struct SourceLocation {
  std::string function;      // nearest ELF function/object symbol at or below the address
  std::uint32_t offset = 0;  // address - the symbol's value
  std::string file;          // empty if the line table does not cover the address
  int line = 0;              // inside inlined code: the outermost call site's line
  std::string inlined;       // inside inlined code: "function at file:line" of the inlined one
};

class SourceLocator {
 public:
  // Reads the line table of `image.path` (none if the file has no DWARF or cannot be read).
  explicit SourceLocator(const ElfImage& image);
  ~SourceLocator();
  SourceLocator(const SourceLocator&) = delete;
  SourceLocator& operator=(const SourceLocator&) = delete;

  SourceLocation locate(std::uint32_t address) const;
  // "function+0xoff at file:line (inlined f at file:line)" (parts left out when unknown).
  std::string describe(std::uint32_t address) const;
  bool hasLineTable() const;

 private:
  struct Dwarf;
  const ElfImage& image_;
  std::unique_ptr<Dwarf> dwarf_;
};

}  // namespace gleanmer::cpu
