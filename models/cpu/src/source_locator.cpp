#include "gleanmer/cpu/source_locator.h"

#include <dwarf.h>
#include <elfutils/libdw.h>
#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>

namespace gleanmer::cpu {

namespace {

// A source path relative to the working folder where it is inside it, else as compiled.
std::string displayPath(const std::string& file) {
  std::error_code ec;
  const std::filesystem::path cwd = std::filesystem::current_path(ec);
  if (ec) return file;
  const std::filesystem::path rel = std::filesystem::path(file).lexically_proximate(cwd);
  if (rel.empty() || rel.native().rfind("..", 0) == 0) return file;
  return rel.string();
}

}  // namespace

// The open DWARF session (libdw keeps the file descriptor).
struct SourceLocator::Dwarf {
  int fd = -1;
  ::Dwarf* dbg = nullptr;
  ~Dwarf() {
    if (dbg != nullptr) dwarf_end(dbg);
    if (fd >= 0) ::close(fd);
  }
};

SourceLocator::SourceLocator(const ElfImage& image) : image_(image) {
  auto d = std::make_unique<Dwarf>();
  d->fd = ::open(image.path.c_str(), O_RDONLY | O_CLOEXEC);
  if (d->fd < 0) return;
  d->dbg = dwarf_begin(d->fd, DWARF_C_READ);
  if (d->dbg != nullptr) dwarf_ = std::move(d);
}

SourceLocator::~SourceLocator() = default;

bool SourceLocator::hasLineTable() const {
  return dwarf_ != nullptr;
}

SourceLocation SourceLocator::locate(std::uint32_t address) const {
  SourceLocation loc;
  // Outside the image (e.g. a jump into unmapped memory) no symbol names the address: the
  // nearest one below would be a linker-script value such as __stack_top.
  const bool in_image = std::any_of(
      image_.segments.begin(), image_.segments.end(),
      [address](const Segment& s) { return address >= s.paddr && address - s.paddr < s.mem_size; });
  if (!in_image) return loc;
  const std::string* best = nullptr;
  std::uint32_t best_value = 0;
  bool best_contains = false;
  for (const auto& [name, sym] : image_.symbols) {
    if (sym.value > address || name.empty() || name[0] == '.' || name[0] == '$') continue;
    const bool contains = sym.size > 0 && address - sym.value < sym.size;
    // A symbol that contains the address beats one that is merely below it.
    if (best == nullptr || (contains && !best_contains) ||
        (contains == best_contains && sym.value > best_value)) {
      best = &name;
      best_value = sym.value;
      best_contains = contains;
    }
  }
  if (best != nullptr) {
    loc.function = *best;
    loc.offset = address - best_value;
  }
  if (dwarf_ == nullptr) return loc;
  // The compile unit whose ranges hold the address (GCC 12 writes no .debug_aranges, which
  // dwarf_addrdie would need).
  Dwarf_Die cu;
  bool found = false;
  Dwarf_Off off = 0;
  Dwarf_Off next = 0;
  std::size_t header = 0;
  while (!found && dwarf_next_unit(dwarf_->dbg, off, &next, &header, nullptr, nullptr, nullptr,
                                   nullptr, nullptr, nullptr) == 0) {
    found =
        dwarf_offdie(dwarf_->dbg, off + header, &cu) != nullptr && dwarf_haspc(&cu, address) == 1;
    off = next;
  }
  if (!found) return loc;
  Dwarf_Line* line = dwarf_getsrc_die(&cu, address);
  if (line == nullptr) return loc;
  int lineno = 0;
  const char* file = dwarf_linesrc(line, nullptr, nullptr);
  if (file == nullptr || dwarf_lineno(line, &lineno) != 0) return loc;
  loc.file = file;
  loc.line = lineno;
  // Inside inlined code (a driver's register access, wfi): the line of the outermost call site,
  // in the function the symbol names, and the inlined function's own line as a note.
  Dwarf_Die* scopes = nullptr;
  const int n = dwarf_getscopes(&cu, address, &scopes);
  Dwarf_Files* files = nullptr;
  std::size_t nfiles = 0;
  const bool have_files = dwarf_getsrcfiles(&cu, &files, &nfiles) == 0;
  for (int i = n - 1; i >= 0 && have_files; --i) {
    if (dwarf_tag(&scopes[i]) != DW_TAG_inlined_subroutine) continue;
    Dwarf_Attribute a;
    Dwarf_Word call_file = 0;
    Dwarf_Word call_line = 0;
    if (dwarf_formudata(dwarf_attr(&scopes[i], DW_AT_call_file, &a), &call_file) != 0 ||
        dwarf_formudata(dwarf_attr(&scopes[i], DW_AT_call_line, &a), &call_line) != 0 ||
        call_file >= nfiles)
      break;
    const char* site = dwarf_filesrc(files, call_file, nullptr, nullptr);
    if (site == nullptr) break;
    const char* name = dwarf_formstring(dwarf_attr_integrate(&scopes[i], DW_AT_name, &a));
    loc.inlined = std::string(name != nullptr ? name : "?") + " at " + displayPath(loc.file) + ":" +
                  std::to_string(loc.line);
    loc.file = site;
    loc.line = static_cast<int>(call_line);
    break;
  }
  std::free(scopes);
  return loc;
}

std::string SourceLocator::describe(std::uint32_t address) const {
  const SourceLocation loc = locate(address);
  std::string s;
  if (loc.function.empty()) {
    char buf[16];
    std::snprintf(buf, sizeof(buf), "0x%08x", address);
    s = buf;
  } else {
    s = loc.function;
    if (loc.offset != 0) {
      char off[16];
      std::snprintf(off, sizeof(off), "+0x%x", loc.offset);
      s += off;
    }
  }
  if (!loc.file.empty()) s += " at " + displayPath(loc.file) + ":" + std::to_string(loc.line);
  if (!loc.inlined.empty()) s += " (inlined " + loc.inlined + ")";
  return s;
}

}  // namespace gleanmer::cpu
