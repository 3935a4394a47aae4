// ELF loader tests on images built in memory: a valid RISC-V executable loads, and each kind of
// bad input gives a one-line ElfError naming the file.
#include "gleanmer/cpu/elf_loader.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <vector>

namespace gleanmer::cpu {
namespace {

struct SegmentSpec {
  std::uint32_t paddr;
  std::vector<std::uint8_t> data;
  std::uint32_t mem_size;
  std::uint32_t flags = 5;  // R+X
};

// Builds an ELF32 little-endian RISC-V executable with the given segments and symbols.
class ElfBuilder {
 public:
  std::uint32_t entry = 0;
  std::uint8_t elf_class = 1;
  std::uint8_t data_enc = 1;
  std::uint16_t machine = 243;
  std::uint16_t type = 2;
  std::uint32_t flags = 0x1;  // RVC, soft float
  std::vector<SegmentSpec> segments;
  std::map<std::string, std::uint32_t> symbols;

  std::vector<std::uint8_t> build() const {
    std::vector<std::uint8_t> out(52, 0);
    const std::uint32_t phoff = 52;
    const std::uint32_t ph_size = 32 * static_cast<std::uint32_t>(segments.size());
    std::uint32_t data_off = phoff + ph_size;
    std::vector<std::uint32_t> offsets;
    for (const auto& s : segments) {
      offsets.push_back(data_off);
      data_off += static_cast<std::uint32_t>(s.data.size());
    }
    // .symtab, .strtab, .shstrtab after the segment data.
    std::string strtab(1, '\0');
    std::vector<std::uint8_t> symtab(16, 0);
    for (const auto& [name, value] : symbols) {
      std::uint8_t sym[16] = {};
      put32(sym, 0, static_cast<std::uint32_t>(strtab.size()));
      put32(sym, 4, value);
      sym[12] = 0x11;  // GLOBAL OBJECT
      sym[14] = 1;     // shndx: some section
      strtab += name + '\0';
      symtab.insert(symtab.end(), sym, sym + 16);
    }
    const std::string shstr = std::string("\0.symtab\0.strtab\0", 17);
    const std::uint32_t symtab_off = data_off;
    const std::uint32_t strtab_off = symtab_off + static_cast<std::uint32_t>(symtab.size());
    const std::uint32_t shstr_off = strtab_off + static_cast<std::uint32_t>(strtab.size());
    const std::uint32_t shoff = (shstr_off + static_cast<std::uint32_t>(shstr.size()) + 3) & ~3u;

    std::memcpy(out.data(),
                "\x7f"
                "ELF",
                4);
    out[4] = elf_class;
    out[5] = data_enc;
    out[6] = 1;
    put16(out.data(), 16, type);
    put16(out.data(), 18, machine);
    put32(out.data(), 20, 1);
    put32(out.data(), 24, entry);
    put32(out.data(), 28, phoff);
    put32(out.data(), 32, shoff);
    put32(out.data(), 36, flags);
    put16(out.data(), 40, 52);
    put16(out.data(), 42, 32);
    put16(out.data(), 44, static_cast<std::uint16_t>(segments.size()));
    put16(out.data(), 46, 40);
    put16(out.data(), 48, 4);
    put16(out.data(), 50, 3);
    for (std::size_t i = 0; i < segments.size(); ++i) {
      std::uint8_t ph[32] = {};
      put32(ph, 0, 1);
      put32(ph, 4, offsets[i]);
      put32(ph, 8, segments[i].paddr);
      put32(ph, 12, segments[i].paddr);
      put32(ph, 16, static_cast<std::uint32_t>(segments[i].data.size()));
      put32(ph, 20, segments[i].mem_size);
      put32(ph, 24, segments[i].flags);
      out.insert(out.end(), ph, ph + 32);
    }
    for (const auto& s : segments)
      out.insert(out.end(), s.data.begin(), s.data.end());
    out.insert(out.end(), symtab.begin(), symtab.end());
    out.insert(out.end(), strtab.begin(), strtab.end());
    out.insert(out.end(), shstr.begin(), shstr.end());
    out.resize(shoff, 0);
    auto section = [&](std::uint32_t name, std::uint32_t type_, std::uint32_t off,
                       std::uint32_t size, std::uint32_t link) {
      std::uint8_t sh[40] = {};
      put32(sh, 0, name);
      put32(sh, 4, type_);
      put32(sh, 16, off);
      put32(sh, 20, size);
      put32(sh, 24, link);
      out.insert(out.end(), sh, sh + 40);
    };
    section(0, 0, 0, 0, 0);
    section(1, 2, symtab_off, static_cast<std::uint32_t>(symtab.size()), 2);
    section(9, 3, strtab_off, static_cast<std::uint32_t>(strtab.size()), 0);
    section(0, 3, shstr_off, static_cast<std::uint32_t>(shstr.size()), 0);
    return out;
  }

 private:
  static void put16(std::uint8_t* p, std::size_t off, std::uint16_t v) {
    p[off] = static_cast<std::uint8_t>(v);
    p[off + 1] = static_cast<std::uint8_t>(v >> 8);
  }
  static void put32(std::uint8_t* p, std::size_t off, std::uint32_t v) {
    for (int k = 0; k < 4; ++k)
      p[off + static_cast<std::size_t>(k)] = static_cast<std::uint8_t>(v >> (8 * k));
  }
};

class ElfLoaderTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("gleanmer_elf_test_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir_);
    good_.entry = 0x100;
    good_.segments.push_back({0x0, std::vector<std::uint8_t>(0x200, 0x13), 0x200, 5});
    good_.segments.push_back({0x1000, {1, 2, 3, 4}, 0x10, 6});  // .data + .bss
    good_.symbols = {{"tohost", 0x1008}, {"begin_signature", 0x1000}};
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  std::string write(const std::string& name, const std::vector<std::uint8_t>& bytes) {
    const auto path = (dir_ / name).string();
    std::ofstream(path, std::ios::binary)
        .write(reinterpret_cast<const char*>(bytes.data()),
               static_cast<std::streamsize>(bytes.size()));
    return path;
  }
  std::vector<LoadTarget> sram() {
    return {LoadTarget{"sram", 0, memory_.size(),
                       [this](std::uint64_t a, const std::uint8_t* d, std::size_t n) {
                         std::memcpy(memory_.data() + a, d, n);
                       }}};
  }
  // The error message of loading `path` (empty if it loaded).
  std::string errorOf(const std::string& path) {
    try {
      loadElf(path, sram());
    } catch (const ElfError& e) {
      const std::string msg = e.what();
      EXPECT_EQ(msg.find('\n'), std::string::npos) << "not one line: " << msg;
      EXPECT_EQ(msg.rfind(path, 0), 0u) << "does not name the file: " << msg;
      return msg;
    }
    return {};
  }

  std::filesystem::path dir_;
  ElfBuilder good_;
  std::vector<std::uint8_t> memory_ = std::vector<std::uint8_t>(0x8000, 0xEE);
};

TEST_F(ElfLoaderTest, LoadsSegmentsZeroFillsBssAndFindsSymbols) {
  const auto path = write("good.elf", good_.build());
  const ElfImage image = loadElf(path, sram());
  EXPECT_EQ(image.entry, 0x100u);
  ASSERT_EQ(image.segments.size(), 2u);
  EXPECT_EQ(memory_[0x1FF], 0x13);
  EXPECT_EQ(memory_[0x200], 0xEE);  // untouched beyond the segment
  EXPECT_EQ(memory_[0x1003], 4);
  EXPECT_EQ(memory_[0x1004], 0);  // zero fill up to mem_size
  EXPECT_EQ(memory_[0x100F], 0);
  EXPECT_EQ(memory_[0x1010], 0xEE);
  EXPECT_EQ(image.symbol("tohost"), 0x1008u);
  EXPECT_EQ(image.symbol("begin_signature"), 0x1000u);
  EXPECT_FALSE(image.symbol("nope").has_value());
}

TEST_F(ElfLoaderTest, RejectsNonElf) {
  const auto msg = errorOf(write("text.elf", {'h', 'e', 'l', 'l', 'o'}));
  EXPECT_NE(msg.find("not an ELF"), std::string::npos) << msg;
}

TEST_F(ElfLoaderTest, RejectsWrongClass) {
  good_.elf_class = 2;
  const auto msg = errorOf(write("c64.elf", good_.build()));
  EXPECT_NE(msg.find("64-bit"), std::string::npos) << msg;
}

TEST_F(ElfLoaderTest, RejectsBigEndian) {
  good_.data_enc = 2;
  const auto msg = errorOf(write("be.elf", good_.build()));
  EXPECT_NE(msg.find("big-endian"), std::string::npos) << msg;
}

TEST_F(ElfLoaderTest, RejectsOtherMachines) {
  good_.machine = 40;
  const auto msg = errorOf(write("arm.elf", good_.build()));
  EXPECT_NE(msg.find("ARM (40) is not RISC-V"), std::string::npos) << msg;
}

TEST_F(ElfLoaderTest, RejectsHostExecutable) {
  // The host's own test binary: an x86-64 ELF64.
  const auto msg = errorOf(std::filesystem::read_symlink("/proc/self/exe").string());
  EXPECT_NE(msg.find("64-bit"), std::string::npos) << msg;
}

TEST_F(ElfLoaderTest, RejectsHardFloatAbiAndNonExecutables) {
  good_.flags = 0x5;  // double-float ABI
  EXPECT_NE(errorOf(write("hf.elf", good_.build())).find("floating-point ABI"), std::string::npos);
  good_.flags = 0x1;
  good_.type = 1;  // ET_REL
  EXPECT_NE(errorOf(write("rel.elf", good_.build())).find("not an executable"), std::string::npos);
}

TEST_F(ElfLoaderTest, RejectsTruncatedFiles) {
  const auto bytes = good_.build();
  for (const std::size_t cut :
       {std::size_t{20}, std::size_t{60}, std::size_t{200}, bytes.size() - 10}) {
    SCOPED_TRACE(cut);
    const auto msg =
        errorOf(write("cut" + std::to_string(cut) + ".elf",
                      {bytes.begin(), bytes.begin() + static_cast<std::ptrdiff_t>(cut)}));
    EXPECT_NE(msg.find("truncated"), std::string::npos) << msg;
  }
}

TEST_F(ElfLoaderTest, RejectsSegmentsOutsideTheMemories) {
  // A segment in the IO (MMIO) window: outside every memory given to the loader.
  good_.segments.push_back({0x30000000, {1, 2, 3, 4}, 4, 6});
  const auto msg = errorOf(write("mmio.elf", good_.build()));
  EXPECT_NE(msg.find("[0x30000000, 0x30000004) is outside the memories"), std::string::npos) << msg;
  EXPECT_NE(msg.find("sram [0x0, 0x8000)"), std::string::npos) << msg;
  EXPECT_EQ(memory_[0], 0xEE);  // nothing was written: checked before loading
}

TEST_F(ElfLoaderTest, RejectsSegmentStraddlingTheEndOfMemory) {
  good_.segments.push_back({0x7FF0, std::vector<std::uint8_t>(0x20, 1), 0x20, 6});
  EXPECT_NE(errorOf(write("straddle.elf", good_.build())).find("outside the memories"),
            std::string::npos);
}

TEST_F(ElfLoaderTest, RejectsEntryOutsideCode) {
  good_.entry = 0x5000;
  EXPECT_NE(errorOf(write("entry.elf", good_.build()))
                .find("entry point 0x5000 is not inside any loadable segment"),
            std::string::npos);
}

// riscv-test-env's p/link.ld gives its one PT_LOAD only PF_R: Spike and QEMU load it anyway.
TEST_F(ElfLoaderTest, LoadsSegmentWithoutExecuteFlagAndWarns) {
  good_.segments[0].flags = 4;  // R only
  const auto path = write("r_only.elf", good_.build());
  const ElfImage image = loadElf(path, sram());
  EXPECT_EQ(memory_[0x1FF], 0x13);
  ASSERT_EQ(image.warnings.size(), 1u);
  EXPECT_EQ(image.warnings[0].rfind(path + ": entry point 0x100", 0), 0u) << image.warnings[0];
  EXPECT_NE(image.warnings[0].find("PF_X"), std::string::npos) << image.warnings[0];
  EXPECT_EQ(image.warnings[0].find('\n'), std::string::npos);
}

TEST_F(ElfLoaderTest, EntryInExecutableSegmentDoesNotWarn) {
  const ElfImage image = loadElf(write("good.elf", good_.build()), sram());
  EXPECT_TRUE(image.warnings.empty());
}

TEST_F(ElfLoaderTest, RejectsOddEntry) {
  good_.entry = 0x101;
  EXPECT_NE(
      errorOf(write("odd.elf", good_.build())).find("entry point 0x101 is not 2-byte aligned"),
      std::string::npos);
  good_.entry = 0x102;  // 2-byte aligned: fine for RV32IMC
  EXPECT_EQ(errorOf(write("even.elf", good_.build())), "");
}

TEST_F(ElfLoaderTest, RejectsOverlappingSegmentsNamingBoth) {
  good_.segments.push_back({0x1008, {9, 9}, 0x10, 6});
  const auto msg = errorOf(write("overlap.elf", good_.build()));
  EXPECT_NE(msg.find("segment 1 [0x1000, 0x1010) overlaps segment 2 [0x1008, 0x1018)"),
            std::string::npos)
      << msg;
  EXPECT_EQ(memory_[0x1000], 0xEE);  // nothing was written
}

TEST_F(ElfLoaderTest, AdjacentSegmentsDoNotOverlap) {
  good_.segments.push_back({0x1010, {9, 9}, 0x10, 6});
  EXPECT_EQ(errorOf(write("adjacent.elf", good_.build())), "");
}

TEST_F(ElfLoaderTest, RejectsTohostOutsideTheMemories) {
  good_.symbols["tohost"] = 0x30000000;
  const auto msg = errorOf(write("tohost.elf", good_.build()));
  EXPECT_NE(msg.find("tohost 0x30000000 is outside the memories"), std::string::npos) << msg;
  EXPECT_EQ(memory_[0], 0xEE);  // nothing was written
}

TEST_F(ElfLoaderTest, MissingFile) {
  EXPECT_NE(errorOf((dir_ / "missing.elf").string()).find("cannot open"), std::string::npos);
}

}  // namespace
}  // namespace gleanmer::cpu
