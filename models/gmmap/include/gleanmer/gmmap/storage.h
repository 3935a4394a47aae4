#pragma once
// Storage policies: where the map's bytes live.
//
// A storage policy is a byte-addressed buffer with 32-bit offsets. The kernels never touch it
// directly; they go through RecordStore (record_store.h), which owns the record formats, the
// allocator and the instrumentation. A policy provides:
//
//   std::uint32_t capacity() const;                        // bytes
//   void read(std::uint32_t off, void* dst, std::uint32_t n);        // a model access
//   void write(std::uint32_t off, const void* src, std::uint32_t n); // a model access
//   void peek(std::uint32_t off, void* dst, std::uint32_t n) const;  // backdoor (untimed)
//   void poke(std::uint32_t off, const void* src, std::uint32_t n);  // backdoor (untimed)
//
// read/write are the accesses the hardware makes (the VP policy routes them through the
// Gaussian cache and AXI to GLEANMER_GLB_BASE + off and charges time). peek/poke are debug
// accesses (transport_dbg): used only to roll a failed frame back and to save/load map files,
// never in the normal construction or query path. RecordStore never accesses bytes at or beyond
// the capacity.

#include <concepts>
#include <cstdint>
#include <cstring>
#include <vector>

namespace gleanmer::gmmap {

template <class S>
concept ByteStorage = requires(S s, const S cs, std::uint32_t off, void* dst, const void* src,
                               std::uint32_t n) {
  { cs.capacity() } -> std::convertible_to<std::uint32_t>;
  s.read(off, dst, n);
  s.write(off, src, n);
  cs.peek(off, dst, n);
  s.poke(off, src, n);
};

// The chip's global buffer (docs/architecture.md "SoC platform").
inline constexpr std::uint32_t kGlobalBufferBytes = 512u * 1024u;

// Host memory. Memory is committed as the map grows (the capacity is a limit, not an
// allocation), so a large capacity costs nothing until it is used.
class HostByteStorage {
 public:
  explicit HostByteStorage(std::uint32_t capacity_bytes = kGlobalBufferBytes)
      : capacity_(capacity_bytes) {}

  std::uint32_t capacity() const { return capacity_; }
  void read(std::uint32_t off, void* dst, std::uint32_t n) {
    std::memcpy(dst, bytes_.data() + off, n);
  }
  void write(std::uint32_t off, const void* src, std::uint32_t n) {
    if (off + n > bytes_.size()) grow(off + n);
    std::memcpy(bytes_.data() + off, src, n);
  }
  void peek(std::uint32_t off, void* dst, std::uint32_t n) const {
    std::memcpy(dst, bytes_.data() + off, n);
  }
  void poke(std::uint32_t off, const void* src, std::uint32_t n) { write(off, src, n); }

  // The bytes written so far (at least up to the allocator's high-water mark).
  const std::vector<std::uint8_t>& bytes() const { return bytes_; }

 private:
  void grow(std::uint32_t need) {
    std::size_t size = bytes_.size() < 4096 ? 4096 : bytes_.size();
    while (size < need)
      size *= 2;
    if (size > capacity_) size = capacity_;
    bytes_.resize(size, 0);
  }

  std::uint32_t capacity_;
  std::vector<std::uint8_t> bytes_;
};

static_assert(ByteStorage<HostByteStorage>);

}  // namespace gleanmer::gmmap
