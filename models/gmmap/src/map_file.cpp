#include "gleanmer/gmmap/map_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <iterator>

#include "gleanmer/gmmap/record_codec.h"
#include "gleanmer/output_file/output_file.h"

namespace gleanmer::gmmap {

namespace {

constexpr char kMagic[8] = {'G', 'L', 'N', 'R', 'M', 'A', 'P', '\0'};

}  // namespace

std::uint64_t mapFileChecksum(std::span<const std::uint8_t> b) {
  std::uint64_t h = 0xcbf29ce484222325ull;
  for (std::uint8_t x : b) {
    h ^= x;
    h *= 0x100000001b3ull;
  }
  return h;
}

namespace {

class Writer {
 public:
  void u32(std::uint32_t v) { raw(&v, 4); }
  void i32(std::int32_t v) { raw(&v, 4); }
  void f32(float v) { raw(&v, 4); }
  void u64(std::uint64_t v) { raw(&v, 8); }
  void raw(const void* p, std::size_t n) {
    if (n == 0) return;
    const std::size_t at = out.size();
    out.resize(at + n);
    std::memcpy(out.data() + at, p, n);
  }
  std::vector<std::uint8_t> out;
};

class Reader {
 public:
  Reader(std::span<const std::uint8_t> b, const std::string& src) : b_(b), src_(src) {}
  void need(std::size_t n, const char* what) const {
    if (pos_ + n > b_.size()) {
      throw MapFileError(src_ + ": truncated (" + std::to_string(b_.size()) + " bytes; " + what +
                         " needs bytes up to " + std::to_string(pos_ + n) + ")");
    }
  }
  std::uint32_t u32(const char* what) { return value<std::uint32_t>(what); }
  std::int32_t i32(const char* what) { return value<std::int32_t>(what); }
  float f32(const char* what) { return value<float>(what); }
  std::uint64_t u64(const char* what) { return value<std::uint64_t>(what); }
  template <class T>
  T value(const char* what) {
    T v;
    get(&v, sizeof v, what);
    return v;
  }
  void get(void* dst, std::size_t n, const char* what) {
    need(n, what);
    if (n == 0) return;  // an empty arena: dst is null, and memcpy(nullptr, .., 0) is undefined
    std::memcpy(dst, b_.data() + pos_, n);
    pos_ += n;
  }
  std::size_t pos() const { return pos_; }

 private:
  std::span<const std::uint8_t> b_;
  std::string src_;
  std::size_t pos_ = 0;
};

// Every field, in file order. F is called as f(name, field&).
template <class P, class F>
void visitParams(P& p, F&& f) {
  f("max_depth", p.max_depth);
  f("adaptive_thresh_scale", p.adaptive_thresh_scale);
  f("noise_floor", p.noise_floor);
  f("noise_thresh", p.noise_thresh);
  f("line_t", p.line_t);
  f("occ_x_t", p.occ_x_t);
  f("ncheck_t", p.ncheck_t);
  f("max_incomplete_clusters", p.max_incomplete_clusters);
  f("sparse_t", p.sparse_t);
  f("angle_t", p.angle_t);
  f("num_line_t", p.num_line_t);
  f("num_pixels_t", p.num_pixels_t);
  f("hell_thresh_squard_free", p.hell_thresh_squard_free);
  f("hell_thresh_squard_obs_scale", p.hell_thresh_squard_obs_scale);
  f("hell_thresh_squard_oversized_gau", p.hell_thresh_squard_oversized_gau);
  f("hell_thresh_squard_min", p.hell_thresh_squard_min);
  f("hell_thresh_squard_occ_cap", p.hell_thresh_squard_occ_cap);
  f("min_gau_len", p.min_gau_len);
  f("frame_max_scale", p.frame_max_scale);
  f("fusion_max_scale", p.fusion_max_scale);
  f("gau_bd_scale", p.gau_bd_scale);
  f("unexplored_evidence", p.unexplored_evidence);
  f("unexplored_variance", p.unexplored_variance);
  f("free_space_dist_scale", p.free_space_dist_scale);
  f("free_bases_rays", p.free_bases_rays);
  f("slope_lag_pixels", p.slope_lag_pixels);
  f("query_batch", p.query_batch);
}

static_assert(kMapFileParamBlockBytes == 6 * 4 + 27 * 4 + 3 * 4);  // intrinsics, fields, enums
constexpr std::uint32_t kParamBlockBytes = kMapFileParamBlockBytes;

}  // namespace

std::vector<std::uint8_t> encodeMapFile(const CameraIntrinsics& k, const GmmapParams& p,
                                        std::span<const std::uint8_t> arena) {
  Writer w;
  w.raw(kMagic, 8);
  w.u32(kMapFileVersion);
  w.u32(p.number_format == NumberFormat::kFloat32 ? 0u : 1u);
  w.u32(gaussianSlotBytes(p.number_format));
  w.u32(nodeRecordBytes(p.number_format));
  w.u32(kParamBlockBytes);
  const std::size_t block_start = w.out.size();
  w.i32(k.width);
  w.i32(k.height);
  w.f32(k.fx);
  w.f32(k.fy);
  w.f32(k.cx);
  w.f32(k.cy);
  GmmapParams copy = p;
  visitParams(copy, [&](const char*, auto& v) {
    if constexpr (std::is_same_v<std::decay_t<decltype(v)>, float>) {
      w.f32(v);
    } else {
      w.i32(v);
    }
  });
  w.u32(static_cast<std::uint32_t>(p.free_bases));
  w.u32(static_cast<std::uint32_t>(p.slope));
  w.u32(static_cast<std::uint32_t>(p.number_format));
  if (w.out.size() - block_start != kParamBlockBytes)
    throw std::logic_error("map file: parameter block size");
  w.u32(static_cast<std::uint32_t>(arena.size()));
  w.raw(arena.data(), arena.size());
  w.u64(mapFileChecksum(w.out));
  return std::move(w.out);
}

MapFileContents decodeMapFile(std::span<const std::uint8_t> bytes, const std::string& source) {
  Reader r(bytes, source);
  char magic[8];
  r.get(magic, 8, "the magic");
  if (std::memcmp(magic, kMagic, 8) != 0) {
    throw MapFileError(source + ": not a Gleanmer map file (wrong magic)");
  }
  const std::uint32_t version = r.u32("the version");
  if (version != kMapFileVersion) {
    throw MapFileError(source + ": map file version " + std::to_string(version) +
                       " is not supported (this build reads version " +
                       std::to_string(kMapFileVersion) + ")");
  }
  const std::uint32_t fmt_code = r.u32("the number format");
  if (fmt_code > 1)
    throw MapFileError(source + ": unknown number format " + std::to_string(fmt_code));
  const NumberFormat fmt = fmt_code == 0 ? NumberFormat::kFloat32 : NumberFormat::kFloat19;
  const std::uint32_t gslot = r.u32("the Gaussian slot size");
  const std::uint32_t nslot = r.u32("the node slot size");
  if (gslot != gaussianSlotBytes(fmt) || nslot != nodeRecordBytes(fmt)) {
    throw MapFileError(source + ": record sizes " + std::to_string(gslot) + "/" +
                       std::to_string(nslot) + " do not match the " + toString(fmt) + " layout");
  }
  const std::uint32_t block = r.u32("the parameter block size");
  if (block != kParamBlockBytes) {
    throw MapFileError(source + ": parameter block of " + std::to_string(block) +
                       " bytes, expected " + std::to_string(kParamBlockBytes));
  }
  r.need(block, "the parameter block");
  MapFileContents c;
  c.intrinsics.width = r.i32("width");
  c.intrinsics.height = r.i32("height");
  c.intrinsics.fx = r.f32("fx");
  c.intrinsics.fy = r.f32("fy");
  c.intrinsics.cx = r.f32("cx");
  c.intrinsics.cy = r.f32("cy");
  visitParams(c.params, [&](const char* name, auto& v) {
    if constexpr (std::is_same_v<std::decay_t<decltype(v)>, float>) {
      v = r.f32(name);
    } else {
      v = r.i32(name);
    }
  });
  const std::uint32_t fb = r.u32("free_bases"), sl = r.u32("slope"), nf = r.u32("number_format");
  if (fb > 1 || sl > 1 || nf != fmt_code) {
    throw MapFileError(source + ": bad option codes (free_bases " + std::to_string(fb) +
                       ", slope " + std::to_string(sl) + ", number_format " + std::to_string(nf) +
                       ")");
  }
  c.params.free_bases = static_cast<FreeBasesMethod>(fb);
  c.params.slope = static_cast<SlopeMode>(sl);
  c.params.number_format = fmt;
  try {
    validateIntrinsics(c.intrinsics);
    validateParams(c.params);
  } catch (const InputError& e) {
    throw MapFileError(source + ": " + e.what());
  }
  const std::uint32_t arena_bytes = r.u32("the arena size");
  if (arena_bytes > kMaxArenaBytes) {
    throw MapFileError(source + ": arena of " + std::to_string(arena_bytes) +
                       " bytes, more than the maximum " + std::to_string(kMaxArenaBytes));
  }
  r.need(static_cast<std::size_t>(arena_bytes) + 8, "the arena and checksum");
  c.arena.resize(arena_bytes);
  r.get(c.arena.data(), arena_bytes, "the arena");
  const std::size_t covered = r.pos();
  const std::uint64_t sum = r.u64("the checksum");
  if (r.pos() != bytes.size()) {
    throw MapFileError(source + ": " + std::to_string(bytes.size() - r.pos()) +
                       " unexpected bytes after the checksum");
  }
  if (sum != mapFileChecksum(bytes.subspan(0, covered))) {
    throw MapFileError(source + ": checksum mismatch (the file is corrupt)");
  }
  if (arena_bytes < kArenaHeaderBytes) {
    throw MapFileError(source + ": arena of " + std::to_string(arena_bytes) +
                       " bytes has no header");
  }
  std::uint32_t hw;
  std::memcpy(&hw, c.arena.data(), 4);
  if (hw != arena_bytes) {
    throw MapFileError(source + ": arena header says " + std::to_string(hw) +
                       " bytes, file holds " + std::to_string(arena_bytes));
  }
  return c;
}

std::vector<std::uint8_t> readFileBytes(const std::string& path) {
  // O_NONBLOCK: opening a FIFO must not wait for a writer; fstat on the open descriptor then
  // refuses anything but a regular file before a byte is read.
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) throw MapFileError(path + ": cannot open map file (" + std::strerror(errno) + ")");
  struct Fd {
    int fd;
    ~Fd() { ::close(fd); }
  } guard{fd};
  struct stat st {};
  if (::fstat(fd, &st) != 0) throw MapFileError(path + ": cannot stat map file");
  if (!S_ISREG(st.st_mode)) {
    const char* kind = S_ISDIR(st.st_mode)    ? "a directory"
                       : S_ISFIFO(st.st_mode) ? "a FIFO"
                       : S_ISCHR(st.st_mode)  ? "a character device"
                       : S_ISBLK(st.st_mode)  ? "a block device"
                       : S_ISSOCK(st.st_mode) ? "a socket"
                                              : "not a regular file";
    throw MapFileError(path + ": not a regular file (" + kind + ")");
  }
  const auto size = static_cast<std::uint64_t>(st.st_size);
  if (size > kMaxMapFileBytes) {
    throw MapFileError(path + ": " + std::to_string(size) +
                       " bytes, more than a map file can be (" + std::to_string(kMaxMapFileBytes) +
                       ")");
  }
  std::vector<std::uint8_t> b(static_cast<std::size_t>(size));
  std::size_t got = 0;
  while (got < b.size()) {
    const ssize_t n = ::read(fd, b.data() + got, b.size() - got);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) throw MapFileError(path + ": read error (" + std::strerror(errno) + ")");
    if (n == 0) break;  // shrank while reading: decode reports it truncated
    got += static_cast<std::size_t>(n);
  }
  b.resize(got);
  return b;
}

void writeFileBytes(const std::string& path, std::span<const std::uint8_t> bytes) {
  output_file::OutputFile::writeFile(path, bytes);
}

}  // namespace gleanmer::gmmap
