#include "gleanmer/cpu/elf_loader.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>

namespace gleanmer::cpu {

namespace {

constexpr std::uint16_t kEtExec = 2;
constexpr std::uint16_t kEmRiscv = 243;
constexpr std::uint32_t kPtLoad = 1;
constexpr std::uint32_t kPfX = 1;
constexpr std::uint32_t kShtSymtab = 2;
constexpr std::uint32_t kEfRiscvFloatAbi = 0x6;
constexpr std::uint32_t kEfRiscvRve = 0x8;
constexpr std::size_t kEhdrSize = 52;
constexpr std::size_t kPhdrSize = 32;
constexpr std::size_t kShdrSize = 40;
constexpr std::size_t kSymSize = 16;

std::string hex(std::uint64_t v) {
  char buf[24];
  std::snprintf(buf, sizeof(buf), "0x%llx", static_cast<unsigned long long>(v));
  return buf;
}

class Reader {
 public:
  Reader(const std::string& path, const std::vector<std::uint8_t>& bytes)
      : path_(path), bytes_(bytes) {}
  [[noreturn]] void fail(const std::string& what) const { throw ElfError(path_ + ": " + what); }
  void need(std::uint64_t offset, std::uint64_t len, const std::string& what) const {
    if (offset > bytes_.size() || len > bytes_.size() - offset) {
      fail("truncated: " + what + " [" + hex(offset) + ", " + hex(offset + len) +
           ") extends beyond the end of the file (" + std::to_string(bytes_.size()) + " bytes)");
    }
  }
  std::uint8_t u8(std::uint64_t off) const { return bytes_[off]; }
  std::uint16_t u16(std::uint64_t off) const {
    return static_cast<std::uint16_t>(bytes_[off] | (bytes_[off + 1] << 8));
  }
  std::uint32_t u32(std::uint64_t off) const {
    return static_cast<std::uint32_t>(bytes_[off]) |
           (static_cast<std::uint32_t>(bytes_[off + 1]) << 8) |
           (static_cast<std::uint32_t>(bytes_[off + 2]) << 16) |
           (static_cast<std::uint32_t>(bytes_[off + 3]) << 24);
  }
  const std::uint8_t* at(std::uint64_t off) const { return bytes_.data() + off; }
  std::size_t size() const { return bytes_.size(); }

 private:
  const std::string& path_;
  const std::vector<std::uint8_t>& bytes_;
};

std::string machineName(std::uint16_t m) {
  switch (m) {
    case 3:
      return "x86 (3)";
    case 8:
      return "MIPS (8)";
    case 40:
      return "ARM (40)";
    case 62:
      return "x86-64 (62)";
    case 183:
      return "AArch64 (183)";
    default:
      return std::to_string(m);
  }
}

// Overlapping segments would silently overwrite each other in file order. `index` is the
// program header index of each segment (for messages).
void refuseOverlaps(const Reader& r, const std::vector<Segment>& segments,
                    const std::vector<unsigned>& index) {
  for (std::size_t a = 0; a < segments.size(); ++a) {
    for (std::size_t b = a + 1; b < segments.size(); ++b) {
      const Segment& sa = segments[a];
      const Segment& sb = segments[b];
      const std::uint64_t a_end = std::uint64_t{sa.paddr} + sa.mem_size;
      const std::uint64_t b_end = std::uint64_t{sb.paddr} + sb.mem_size;
      if (sa.paddr < b_end && sb.paddr < a_end) {
        r.fail("segment " + std::to_string(index[a]) + " [" + hex(sa.paddr) + ", " + hex(a_end) +
               ") overlaps segment " + std::to_string(index[b]) + " [" + hex(sb.paddr) + ", " +
               hex(b_end) + ")");
      }
    }
  }
}

}  // namespace

std::optional<std::uint32_t> ElfImage::symbol(const std::string& name) const {
  const auto it = symbols.find(name);
  if (it == symbols.end()) return std::nullopt;
  return it->second.value;
}

ElfImage readElf(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ElfError(path + ": cannot open: " + std::strerror(errno));
  const std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(in)),
                                        std::istreambuf_iterator<char>());
  const Reader r(path, bytes);

  if (bytes.size() < 4 || std::memcmp(bytes.data(),
                                      "\x7f"
                                      "ELF",
                                      4) != 0) {
    r.fail("not an ELF file (no \\x7fELF magic)");
  }
  if (bytes.size() < kEhdrSize) {
    r.fail("truncated: " + std::to_string(bytes.size()) + " bytes, shorter than an ELF32 header");
  }
  if (r.u8(4) == 2) r.fail("ELF class is 64-bit; this RV32 core needs an ELFCLASS32 file");
  if (r.u8(4) != 1) r.fail("invalid ELF class " + std::to_string(r.u8(4)));
  if (r.u8(5) == 2) r.fail("ELF data is big-endian; RISC-V executables are little-endian");
  if (r.u8(5) != 1) r.fail("invalid ELF data encoding " + std::to_string(r.u8(5)));
  if (r.u8(6) != 1) r.fail("unsupported ELF version " + std::to_string(r.u8(6)));
  const std::uint16_t type = r.u16(16);
  const std::uint16_t machine = r.u16(18);
  if (machine != kEmRiscv) r.fail("machine " + machineName(machine) + " is not RISC-V (243)");
  if (type != kEtExec) {
    r.fail("ELF type " + std::to_string(type) + " is not an executable (ET_EXEC = 2)");
  }
  const std::uint32_t flags = r.u32(36);
  if (flags & kEfRiscvFloatAbi) {
    r.fail("built for a hardware floating-point ABI (e_flags " + hex(flags) +
           "); this core has no F/D: use -mabi=ilp32");
  }
  if (flags & kEfRiscvRve) r.fail("built for RV32E; this core is RV32I-based");

  ElfImage image;
  image.path = path;
  image.entry = r.u32(24);
  const std::uint32_t phoff = r.u32(28);
  const std::uint32_t shoff = r.u32(32);
  const std::uint16_t phentsize = r.u16(42);
  const std::uint16_t phnum = r.u16(44);
  const std::uint16_t shentsize = r.u16(46);
  const std::uint16_t shnum = r.u16(48);

  if (phnum == 0) r.fail("no program headers: nothing to load");
  if (phentsize != kPhdrSize) r.fail("program header size " + std::to_string(phentsize) + " != 32");
  r.need(phoff, std::uint64_t{phnum} * kPhdrSize, "program header table");
  // Every PT_LOAD is loaded whatever its flags, as Spike and QEMU do: riscv-test-env's
  // p/link.ld declares its one segment without PF_X.
  std::vector<unsigned> index;  // program header index of each kept segment (for messages)
  for (unsigned i = 0; i < phnum; ++i) {
    const std::uint64_t ph = phoff + std::uint64_t{i} * kPhdrSize;
    if (r.u32(ph) != kPtLoad) continue;
    Segment seg;
    const std::uint32_t offset = r.u32(ph + 4);
    seg.vaddr = r.u32(ph + 8);
    seg.paddr = r.u32(ph + 12);
    const std::uint32_t filesz = r.u32(ph + 16);
    seg.mem_size = r.u32(ph + 20);
    seg.flags = r.u32(ph + 24);
    const std::string name = "segment " + std::to_string(i);
    if (seg.mem_size < filesz) {
      r.fail(name + ": memory size " + hex(seg.mem_size) + " is smaller than its file size " +
             hex(filesz));
    }
    if (std::uint64_t{seg.paddr} + seg.mem_size > (std::uint64_t{1} << 32)) {
      r.fail(name + " [" + hex(seg.paddr) + ", " + hex(std::uint64_t{seg.paddr} + seg.mem_size) +
             ") wraps past the 32-bit address space");
    }
    if (seg.mem_size == 0) continue;
    r.need(offset, filesz, name + " data");
    seg.data.assign(r.at(offset), r.at(offset) + filesz);
    image.segments.push_back(std::move(seg));
    index.push_back(i);
  }
  if (image.segments.empty()) r.fail("no loadable (PT_LOAD) segment with data");
  refuseOverlaps(r, image.segments, index);
  // The hart fetches 2-byte parcels (RV32IMC): an odd entry cannot be executed.
  if (image.entry & 1u) {
    r.fail("entry point " + hex(image.entry) + " is not 2-byte aligned");
  }
  const Segment* entry_segment = nullptr;
  for (const Segment& seg : image.segments) {
    if (image.entry >= seg.vaddr && image.entry - seg.vaddr < seg.mem_size) {
      if (entry_segment == nullptr || (seg.flags & kPfX)) entry_segment = &seg;
    }
  }
  if (entry_segment == nullptr) {
    r.fail("entry point " + hex(image.entry) + " is not inside any loadable segment");
  }
  if ((entry_segment->flags & kPfX) == 0) {
    image.warnings.push_back(path + ": entry point " + hex(image.entry) +
                             " is in a segment without the execute flag (PF_X); loading it "
                             "anyway, as Spike and QEMU do");
    spdlog::warn("{}", image.warnings.back());
  }

  // Symbols (optional: a stripped file has none, but a truncated section table is an error).
  if (shnum != 0 && shoff != 0) {
    if (shentsize != kShdrSize)
      r.fail("section header size " + std::to_string(shentsize) + " != 40");
    r.need(shoff, std::uint64_t{shnum} * kShdrSize, "section header table");
    for (unsigned i = 0; i < shnum; ++i) {
      const std::uint64_t sh = shoff + std::uint64_t{i} * kShdrSize;
      if (r.u32(sh + 4) != kShtSymtab) continue;
      const std::uint32_t sym_off = r.u32(sh + 16);
      const std::uint32_t sym_size = r.u32(sh + 20);
      const std::uint32_t link = r.u32(sh + 24);
      r.need(sym_off, sym_size, "symbol table");
      if (link >= shnum)
        r.fail("symbol table links to missing string table " + std::to_string(link));
      const std::uint64_t str_sh = shoff + std::uint64_t{link} * kShdrSize;
      const std::uint32_t str_off = r.u32(str_sh + 16);
      const std::uint32_t str_size = r.u32(str_sh + 20);
      r.need(str_off, str_size, "string table");
      std::map<std::string, bool> is_global;
      for (std::uint64_t s = 0; s + kSymSize <= sym_size; s += kSymSize) {
        const std::uint64_t e = sym_off + s;
        const std::uint32_t name_idx = r.u32(e);
        if (name_idx == 0 || name_idx >= str_size) continue;
        const char* name = reinterpret_cast<const char*>(r.at(str_off + name_idx));
        const std::size_t max_len = str_size - name_idx;
        const std::size_t len = strnlen(name, max_len);
        if (len == max_len || len == 0) continue;
        const std::string sname(name, len);
        const std::uint8_t info = r.u8(e + 12);
        const std::uint16_t shndx = r.u16(e + 14);
        const unsigned stype = info & 0xF;
        if (shndx == 0 || stype == 3 || stype == 4) continue;  // undefined, SECTION, FILE
        const bool global = (info >> 4) != 0;
        const auto it = is_global.find(sname);
        if (it != is_global.end() && (it->second || !global)) continue;
        is_global[sname] = global;
        constexpr std::uint16_t kShnAbs = 0xfff1;
        const bool code = shndx != kShnAbs && (stype == 2 || stype == 0);  // FUNC, NOTYPE
        image.symbols[sname] = ElfSymbol{r.u32(e + 4), r.u32(e + 8), code};
      }
    }
  }
  return image;
}

void placeElf(const ElfImage& image, const std::vector<LoadTarget>& targets) {
  std::vector<const LoadTarget*> where;
  for (std::size_t i = 0; i < image.segments.size(); ++i) {
    const Segment& seg = image.segments[i];
    const std::uint64_t lo = seg.paddr;
    const std::uint64_t hi = lo + seg.mem_size;
    const LoadTarget* found = nullptr;
    for (const auto& t : targets) {
      if (lo >= t.base && hi <= t.base + t.size) {
        found = &t;
        break;
      }
    }
    if (found == nullptr) {
      std::string mems;
      for (const auto& t : targets) {
        mems += (mems.empty() ? "" : ", ") + t.name + " [" + hex(t.base) + ", " +
                hex(t.base + t.size) + ")";
      }
      throw ElfError(image.path + ": loadable segment [" + hex(lo) + ", " + hex(hi) +
                     ") is outside the memories it may be loaded into (" +
                     (mems.empty() ? std::string("none") : mems) + ")");
    }
    where.push_back(found);
  }
  // A tohost outside every memory would never be seen: the program could not report its end.
  if (const auto tohost = image.symbol("tohost")) {
    const bool mapped = std::any_of(targets.begin(), targets.end(), [&](const LoadTarget& t) {
      return *tohost >= t.base && std::uint64_t{*tohost} + 4 <= t.base + t.size;
    });
    if (!mapped) {
      throw ElfError(image.path + ": symbol tohost " + hex(*tohost) +
                     " is outside the memories it may be loaded into");
    }
  }
  for (std::size_t i = 0; i < image.segments.size(); ++i) {
    const Segment& seg = image.segments[i];
    if (!seg.data.empty()) where[i]->write(seg.paddr, seg.data.data(), seg.data.size());
    const std::size_t zeros = seg.mem_size - seg.data.size();
    if (zeros != 0) {
      const std::vector<std::uint8_t> z(zeros, 0);
      where[i]->write(std::uint64_t{seg.paddr} + seg.data.size(), z.data(), z.size());
    }
  }
}

ElfImage loadElf(const std::string& path, const std::vector<LoadTarget>& targets) {
  ElfImage image = readElf(path);
  placeElf(image, targets);
  return image;
}

}  // namespace gleanmer::cpu
