#pragma once
// ELF32 RISC-V executable loader (kernel-free). readElf() parses and validates a file; placeElf()
// writes its PT_LOAD segments into the memories it may use, through caller-supplied writers
// (a backdoor, transport_dbg, FlatMemory, ...). Every problem throws ElfError with one line that
// names the file: wrong class, endianness, machine or type, truncation, a float/RVE ABI this
// core cannot run, overlapping segments, an odd entry point or one outside every segment, and
// segments or a `tohost` outside the given memories (e.g. overlapping MMIO). Every PT_LOAD is
// loaded whatever its flags (as Spike and QEMU do); an entry outside a PF_X segment only warns.

#include <cstddef>
#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace gleanmer::cpu {

class ElfError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct Segment {
  std::uint32_t paddr = 0;  // load (physical) address: where the bytes are placed
  std::uint32_t vaddr = 0;
  std::uint32_t mem_size = 0;      // bytes in memory; the part beyond data.size() is zero-filled
  std::uint32_t flags = 0;         // PF_X = 1, PF_W = 2, PF_R = 4
  std::vector<std::uint8_t> data;  // file bytes (p_filesz)
};

struct ElfSymbol {
  std::uint32_t value = 0;
  std::uint32_t size = 0;
  // A function or an untyped label (assembly entry points such as _start) in a section: may
  // name code. Objects, absolute values (linker-script symbols) are not.
  bool code = false;
};

struct ElfImage {
  std::string path;
  std::uint32_t entry = 0;
  std::vector<Segment> segments;             // PT_LOAD segments with mem_size > 0, file order
  std::map<std::string, ElfSymbol> symbols;  // from .symtab (global preferred over local)
  // Loadable but questionable (one line each, naming the file; also logged with spdlog::warn).
  std::vector<std::string> warnings;

  std::optional<std::uint32_t> symbol(const std::string& name) const;
};

// A memory an image may be loaded into: [base, base + size) in the CPU's address space.
struct LoadTarget {
  std::string name;
  std::uint64_t base = 0;
  std::uint64_t size = 0;
  // Writes `len` bytes at absolute address `addr` (inside this target).
  std::function<void(std::uint64_t addr, const std::uint8_t* data, std::size_t len)> write;
};

ElfImage readElf(const std::string& path);
// Checks that every segment (and `tohost`, if any) lies inside one target, then writes the
// segments (data and zero fill).
void placeElf(const ElfImage& image, const std::vector<LoadTarget>& targets);
// readElf + placeElf.
ElfImage loadElf(const std::string& path, const std::vector<LoadTarget>& targets);

}  // namespace gleanmer::cpu
