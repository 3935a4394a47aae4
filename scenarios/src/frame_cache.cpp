#include "gleanmer/scenarios/frame_cache.h"

#include <fcntl.h>
#include <spdlog/spdlog.h>
#include <sys/stat.h>
#include <unistd.h>
#include <zlib.h>

#include <algorithm>
#include <bit>
#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <system_error>
#include <vector>

#include "gleanmer/scenarios/sensor_model.h"

namespace gleanmer::scenarios {

namespace fs = std::filesystem;

static_assert(std::endian::native == std::endian::little,
              "frame-cache entries store little-endian pixels as they are in memory");

namespace {

constexpr char kMagic[8] = {'G', 'L', 'M', 'F', 'R', 'A', 'M', '1'};
constexpr std::size_t kHeaderBytes = 48;
constexpr std::size_t kCrcOffset = 44;
constexpr long long kMaxPixels = 1LL << 26;
constexpr const char* kEntrySuffix = ".frame";
constexpr const char* kTempPrefix = ".tmp-";
// A temporary file this old is left over from a process that died while writing it.
constexpr auto kStaleTemp = std::chrono::hours(1);

struct Header {
  std::uint64_t key_hi = 0, key_lo = 0;
  std::int32_t index = 0, width = 0, height = 0;
  float scale = 0.0f;
  std::uint32_t payload_bytes = 0;
  std::uint32_t crc = 0;
};

template <typename T>
void put(std::uint8_t* at, T v) {
  std::memcpy(at, &v, sizeof v);
}
template <typename T>
T get(const std::uint8_t* at) {
  T v;
  std::memcpy(&v, at, sizeof v);
  return v;
}

void writeHeader(const Header& h, std::uint8_t* out) {
  std::memcpy(out, kMagic, sizeof kMagic);
  put(out + 8, h.key_hi);
  put(out + 16, h.key_lo);
  put(out + 24, h.index);
  put(out + 28, h.width);
  put(out + 32, h.height);
  put(out + 36, h.scale);
  put(out + 40, h.payload_bytes);
  put(out + kCrcOffset, h.crc);
}

Header readHeader(const std::uint8_t* in) {
  Header h;
  h.key_hi = get<std::uint64_t>(in + 8);
  h.key_lo = get<std::uint64_t>(in + 16);
  h.index = get<std::int32_t>(in + 24);
  h.width = get<std::int32_t>(in + 28);
  h.height = get<std::int32_t>(in + 32);
  h.scale = get<float>(in + 36);
  h.payload_bytes = get<std::uint32_t>(in + 40);
  h.crc = get<std::uint32_t>(in + kCrcOffset);
  return h;
}

// CRC-32 of the header (without its CRC field) and the uncompressed pixels.
std::uint32_t entryCrc(const std::uint8_t* header, const std::uint16_t* units, std::size_t n) {
  uLong c = crc32(0L, Z_NULL, 0);
  c = crc32(c, header, static_cast<uInt>(kCrcOffset));
  c = crc32_z(c, reinterpret_cast<const Bytef*>(units), n * sizeof(std::uint16_t));
  return static_cast<std::uint32_t>(c);
}

bool readAll(int fd, std::uint8_t* out, std::size_t n) {
  while (n > 0) {
    const ssize_t r = ::read(fd, out, n);
    if (r < 0 && errno == EINTR) continue;
    if (r <= 0) return false;
    out += r;
    n -= static_cast<std::size_t>(r);
  }
  return true;
}

bool writeAll(int fd, const std::uint8_t* data, std::size_t n) {
  while (n > 0) {
    const ssize_t w = ::write(fd, data, n);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) return false;
    data += w;
    n -= static_cast<std::size_t>(w);
  }
  return true;
}

bool endsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

}  // namespace

std::string FrameCacheKey::hex() const {
  static constexpr char kDigits[] = "0123456789abcdef";
  std::string s(32, '0');
  for (int i = 0; i < 16; ++i) {
    s[15 - i] = kDigits[(hi >> (4 * i)) & 0xF];
    s[31 - i] = kDigits[(lo >> (4 * i)) & 0xF];
  }
  return s;
}

FrameCacheKeyBuilder& FrameCacheKeyBuilder::bytes(const void* data, std::size_t n) {
  const auto* p = static_cast<const std::uint8_t*>(data);
  for (std::size_t i = 0; i < n; ++i) {
    a_ = (a_ ^ p[i]) * 0x100000001b3ull;
    b_ = (b_ ^ static_cast<std::uint8_t>(p[i] + 0x5b)) * 0x100000001b3ull;
    b_ ^= b_ >> 29;  // decorrelates the second lane from the first
  }
  return *this;
}

FrameCacheKeyBuilder& FrameCacheKeyBuilder::text(const std::string& s) {
  u64(s.size());
  return bytes(s.data(), s.size());
}

FrameCacheKeyBuilder& FrameCacheKeyBuilder::u64(std::uint64_t v) { return bytes(&v, sizeof v); }

FrameCacheKeyBuilder& FrameCacheKeyBuilder::f32(float v) {
  const auto bits = std::bit_cast<std::uint32_t>(v);
  return bytes(&bits, sizeof bits);
}

FrameCacheKey FrameCacheKeyBuilder::key() const {
  return FrameCacheKey{splitMix64(a_), splitMix64(b_ ^ 0x6a09e667f3bcc909ull)};
}

FrameCache::FrameCache(fs::path dir, std::uint64_t max_bytes)
    : dir_(std::move(dir)), max_bytes_(max_bytes) {}

fs::path FrameCache::defaultDir() {
  const auto env = [](const char* name) -> std::string {
    const char* v = std::getenv(name);
    return v != nullptr ? std::string(v) : std::string();
  };
  if (const std::string d = env("GLEANMER_FRAME_CACHE"); !d.empty()) return d;
  if (const std::string x = env("XDG_CACHE_HOME"); !x.empty() && fs::path(x).is_absolute()) {
    return fs::path(x) / "gleanmer-vp" / "frames";
  }
  if (const std::string h = env("HOME"); !h.empty()) {
    return fs::path(h) / ".cache" / "gleanmer-vp" / "frames";
  }
  std::error_code ec;
  return fs::temp_directory_path(ec) / "gleanmer-vp-frames";
}

std::uint64_t FrameCache::defaultMaxBytes() {
  const char* v = std::getenv("GLEANMER_FRAME_CACHE_MAX_MB");
  if (v == nullptr || *v == '\0') return kDefaultMaxBytes;
  char* end = nullptr;
  const unsigned long long mb = std::strtoull(v, &end, 10);
  if (end == v || *end != '\0' || mb == 0 || mb > (1ull << 40)) {
    spdlog::warn("GLEANMER_FRAME_CACHE_MAX_MB='{}' is not a positive number of MiB; using {} MiB",
                 v, kDefaultMaxBytes >> 20);
    return kDefaultMaxBytes;
  }
  return static_cast<std::uint64_t>(mb) << 20;
}

fs::path FrameCache::entryPath(const FrameCacheKey& key, int index) const {
  char idx[16];
  std::snprintf(idx, sizeof idx, "%08d", index);
  return dir_ / (key.hex() + "-" + idx + kEntrySuffix);
}

std::optional<gmmap::RawDepthImage> FrameCache::load(const FrameCacheKey& key, int index) const {
  const fs::path path = entryPath(key, index);
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return std::nullopt;
  std::string problem;
  gmmap::RawDepthImage img;
  struct stat st {};
  std::vector<std::uint8_t> file;
  if (::fstat(fd, &st) != 0) {
    problem = "cannot be read";
  } else if (static_cast<std::size_t>(st.st_size) < kHeaderBytes) {
    problem = "truncated";
  } else {
    file.resize(static_cast<std::size_t>(st.st_size));
    if (!readAll(fd, file.data(), file.size())) problem = "cannot be read";
  }
  if (problem.empty()) {
    const Header h = readHeader(file.data());
    const long long pixels = static_cast<long long>(h.width) * h.height;
    if (std::memcmp(file.data(), kMagic, sizeof kMagic) != 0) {
      problem = "not a frame-cache entry";
    } else if (h.key_hi != key.hi || h.key_lo != key.lo || h.index != index) {
      problem = "holds another frame";
    } else if (h.width <= 0 || h.height <= 0 || pixels > kMaxPixels) {
      problem = "bad image size";
    } else if (file.size() != kHeaderBytes + h.payload_bytes) {
      problem = "truncated";
    } else {
      img.width = h.width;
      img.height = h.height;
      img.scale = h.scale;
      img.units.resize(static_cast<std::size_t>(pixels));
      uLongf out_len = static_cast<uLongf>(img.units.size() * sizeof(std::uint16_t));
      const int z = uncompress(reinterpret_cast<Bytef*>(img.units.data()), &out_len,
                               file.data() + kHeaderBytes, h.payload_bytes);
      if (z != Z_OK || out_len != img.units.size() * sizeof(std::uint16_t)) {
        problem = "bad compressed data";
      } else if (entryCrc(file.data(), img.units.data(), img.units.size()) != h.crc) {
        problem = "checksum mismatch";
      } else {
        ::futimens(fd, nullptr);  // recently used: evicted last
      }
    }
  }
  ::close(fd);
  if (problem.empty()) return img;
  spdlog::warn("frame cache: {} is corrupt ({}); rendering the frame again", path.string(),
               problem);
  std::error_code ec;
  fs::remove(path, ec);
  return std::nullopt;
}

void FrameCache::warnOnce(const std::string& message) const {
  if (!write_failed_.exchange(true)) {
    spdlog::warn("frame cache: {}; frames are rendered without caching them", message);
  }
}

void FrameCache::store(const FrameCacheKey& key, int index, const gmmap::RawDepthImage& img) const {
  if (write_failed_.load()) return;
  std::error_code ec;
  fs::create_directories(dir_, ec);
  if (ec) {
    warnOnce("cannot create " + dir_.string() + " (" + ec.message() + ")");
    return;
  }
  Header h;
  h.key_hi = key.hi;
  h.key_lo = key.lo;
  h.index = index;
  h.width = img.width;
  h.height = img.height;
  h.scale = img.scale;
  const std::size_t raw = img.units.size() * sizeof(std::uint16_t);
  std::vector<std::uint8_t> file(kHeaderBytes + compressBound(static_cast<uLong>(raw)));
  uLongf packed = static_cast<uLongf>(file.size() - kHeaderBytes);
  // Level 1: frames are written on the rendering thread, and the fastest level already takes
  // the noisy 16-bit depth to about a third of its size.
  if (compress2(file.data() + kHeaderBytes, &packed,
                reinterpret_cast<const Bytef*>(img.units.data()), static_cast<uLong>(raw),
                1) != Z_OK) {
    return;
  }
  h.payload_bytes = static_cast<std::uint32_t>(packed);
  writeHeader(h, file.data());
  h.crc = entryCrc(file.data(), img.units.data(), img.units.size());
  writeHeader(h, file.data());
  file.resize(kHeaderBytes + packed);

  const fs::path final_path = entryPath(key, index);
  const fs::path temp = dir_ / (kTempPrefix + final_path.filename().string() + "-" +
                                std::to_string(::getpid()) + "-" +
                                std::to_string(temp_counter_.fetch_add(1)));
  const int fd = ::open(temp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  if (fd < 0) {
    warnOnce("cannot write in " + dir_.string() + " (" + std::strerror(errno) + ")");
    return;
  }
  const bool ok = writeAll(fd, file.data(), file.size());
  const bool closed = ::close(fd) == 0;
  if (!ok || !closed || ::rename(temp.c_str(), final_path.c_str()) != 0) {
    const std::string why = std::strerror(errno);
    fs::remove(temp, ec);
    warnOnce("cannot write " + final_path.string() + " (" + why + ")");
    return;
  }
  // The cap is checked at the first store of the process, then after every 1/16 of it written.
  const std::uint64_t since = written_since_scan_.fetch_add(file.size()) + file.size();
  if (!scanned_.load() || since >= max_bytes_ / 16) enforceCap();
}

FrameCache::FillLock::~FillLock() {
  if (fd_ >= 0) ::close(fd_);  // closing the open file description releases its lock
}

FrameCache::FillLock FrameCache::lockForFill(const FrameCacheKey& key, int index) const {
  std::error_code ec;
  fs::create_directories(dir_, ec);
  const fs::path path = dir_ / (key.hex() + ".lock");
  const int fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0) return FillLock();
  // An open-file-description lock on byte `index`: it excludes other processes and other
  // threads alike (each call opens its own description).
  struct flock fl {};
  fl.l_type = F_WRLCK;
  fl.l_whence = SEEK_SET;
  fl.l_start = index;
  fl.l_len = 1;
  int r;
  do {
    r = ::fcntl(fd, F_OFD_SETLKW, &fl);
  } while (r != 0 && errno == EINTR);
  if (r != 0) {  // no locks on this file system: fill without coordination
    ::close(fd);
    return FillLock();
  }
  return FillLock(fd);
}

std::uint64_t FrameCache::enforceCap() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  struct Entry {
    fs::path path;
    std::uint64_t bytes;
    fs::file_time_type used;
  };
  std::vector<Entry> entries;
  std::uint64_t total = 0;
  std::error_code ec;
  const auto now = fs::file_time_type::clock::now();
  for (fs::directory_iterator it(dir_, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    std::error_code e2;
    if (!it->is_regular_file(e2)) continue;
    const auto mtime = it->last_write_time(e2);
    if (e2) continue;
    if (name.rfind(kTempPrefix, 0) == 0) {
      if (now - mtime > kStaleTemp) fs::remove(it->path(), e2);
      continue;
    }
    if (!endsWith(name, kEntrySuffix)) continue;
    const std::uint64_t bytes = it->file_size(e2);
    if (e2) continue;
    entries.push_back({it->path(), bytes, mtime});
    total += bytes;
  }
  if (total > max_bytes_) {
    std::sort(entries.begin(), entries.end(), [](const Entry& a, const Entry& b) {
      return a.used != b.used ? a.used < b.used : a.path < b.path;
    });
    for (const Entry& e : entries) {
      if (total <= max_bytes_) break;
      std::error_code e2;
      fs::remove(e.path, e2);
      total -= e.bytes;
    }
  }
  written_since_scan_.store(0);
  scanned_.store(true);
  return total;
}

}  // namespace gleanmer::scenarios
