#pragma once
// An on-disk cache of rendered depth frames, shared by every tool, sweep point and Slurm array
// task on the machine (docs/scenarios.md, "The frame cache").
//
// An entry is one frame: a header (magic, key, frame index, size, depth scale, payload length,
// CRC-32 of header and pixels) and the pixels compressed with zlib. Entries are written to a
// temporary file in the cache folder and renamed into place, so a reader never sees a partial
// file; an entry that is truncated or fails its checksum is reported (one warning), removed and
// counts as a miss. The folder is kept below a size cap by removing the least recently used
// entries (a hit refreshes the entry's modification time). Processes filling the same frame
// coordinate through a byte-range lock (lockForFill), so concurrent sweep points render each
// frame once; where the file system has no such locks they both render it (same bytes).

#include <atomic>
#include <cstdint>
#include <filesystem>
#include <mutex>
#include <optional>
#include <string>

#include "gleanmer/gmmap/types.h"

namespace gleanmer::scenarios {

// What determines a frame's pixels, as a 128-bit hash (FrameCacheKeyBuilder).
struct FrameCacheKey {
  std::uint64_t hi = 0;
  std::uint64_t lo = 0;
  std::string hex() const;  // 32 hex digits, the entries' file-name prefix
  bool operator==(const FrameCacheKey&) const = default;
};

// Hashes bytes, strings and numbers into a FrameCacheKey (two independent 64-bit FNV-1a lanes,
// finished with SplitMix64).
class FrameCacheKeyBuilder {
 public:
  FrameCacheKeyBuilder& bytes(const void* data, std::size_t n);
  FrameCacheKeyBuilder& text(const std::string& s);  // length-prefixed
  FrameCacheKeyBuilder& u64(std::uint64_t v);
  FrameCacheKeyBuilder& f32(float v);  // its bit pattern
  FrameCacheKey key() const;

 private:
  std::uint64_t a_ = 0xcbf29ce484222325ull;
  std::uint64_t b_ = 0x84222325cbf29ce4ull;
};

class FrameCache {
 public:
  // Default cap: 4 GiB (GLEANMER_FRAME_CACHE_MAX_MB overrides it).
  static constexpr std::uint64_t kDefaultMaxBytes = 4ull << 30;

  // A cache in `dir` (created when the first entry is stored) of at most `max_bytes` of entries.
  FrameCache(std::filesystem::path dir, std::uint64_t max_bytes);

  // $GLEANMER_FRAME_CACHE, else $XDG_CACHE_HOME/gleanmer-vp/frames, else
  // $HOME/.cache/gleanmer-vp/frames.
  static std::filesystem::path defaultDir();
  // GLEANMER_FRAME_CACHE_MAX_MB (MiB) if set to a positive number, else kDefaultMaxBytes.
  static std::uint64_t defaultMaxBytes();

  const std::filesystem::path& dir() const { return dir_; }
  std::uint64_t maxBytes() const { return max_bytes_; }
  std::filesystem::path entryPath(const FrameCacheKey& key, int index) const;

  // The cached image of frame `index`, or nothing (no entry; or a corrupt one: warned about and
  // removed). Safe to call from several threads.
  std::optional<gmmap::RawDepthImage> load(const FrameCacheKey& key, int index) const;
  // Stores the image (best effort: a cache that cannot be written gives one warning and is
  // then skipped), then keeps the folder within the cap. Safe to call from several threads.
  void store(const FrameCacheKey& key, int index, const gmmap::RawDepthImage& img) const;

  // Held while a frame is rendered and stored: another process (or thread) asking for the
  // same frame waits, then finds the entry. Unlocks on destruction.
  class FillLock {
   public:
    FillLock() = default;
    explicit FillLock(int fd) : fd_(fd) {}
    FillLock(FillLock&& o) noexcept : fd_(o.fd_) { o.fd_ = -1; }
    FillLock& operator=(FillLock&&) = delete;
    FillLock(const FillLock&) = delete;
    ~FillLock();

   private:
    int fd_ = -1;
  };
  FillLock lockForFill(const FrameCacheKey& key, int index) const;

  // Removes the least recently used entries (and leftover temporary files) until the folder's
  // entries take at most max_bytes. Returns the bytes of entries that remain.
  std::uint64_t enforceCap() const;

 private:
  void warnOnce(const std::string& message) const;

  std::filesystem::path dir_;
  std::uint64_t max_bytes_;
  mutable std::mutex mutex_;                  // enforceCap and the write-failure warning
  mutable std::atomic<std::uint64_t> written_since_scan_{0};
  mutable std::atomic<bool> scanned_{false};  // enforceCap ran once in this process
  mutable std::atomic<bool> write_failed_{false};
  mutable std::atomic<std::uint64_t> temp_counter_{0};
};

}  // namespace gleanmer::scenarios
