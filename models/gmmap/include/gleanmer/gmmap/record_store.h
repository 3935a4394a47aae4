#pragma once
// RecordStore: the map arena. Gaussian records and R-tree nodes live in a storage policy's bytes,
// addressed by 32-bit handles (= byte offsets). The allocator is part of the model, so every
// policy produces the same offsets:
//
//   offset 0: arena header, 16 bytes: u32 high-water mark (next unallocated offset),
//             u32 Gaussian free-list head, u32 node free-list head, u32 global R-tree root.
//   offset 16..: records. Allocation pops the kind's free list (LIFO, the next pointer is the
//             first 4 bytes of a free record) or takes the next slot at the high-water mark.
//             A request past the capacity throws BufferFullError.
//
// The header fields are the allocator's registers: held here and written back to the arena at
// every commit (so the arena bytes alone describe the map).
//
// Transactions: begin() ... commit() | rollback(). While a transaction is open, every write to
// bytes below the high-water mark at begin() first saves the old bytes (peek), so rollback()
// restores the arena and the registers exactly (poke). The builder runs every frame in a
// transaction and rolls back on BufferFullError: a map never ends up half-updated.

#include <cstdint>
#include <cstring>
#include <sstream>
#include <string>
#include <vector>

#include "gleanmer/gmmap/counters.h"
#include "gleanmer/gmmap/errors.h"
#include "gleanmer/gmmap/record_codec.h"
#include "gleanmer/gmmap/storage.h"

namespace gleanmer::gmmap {

inline constexpr std::uint32_t kArenaHeaderBytes = 16;

// The two kinds of arena records, for RecordStore's one pool template: the record type, its codec,
// how many bytes a slot takes and a load reads, and its counters.
struct GaussianRecords {
  using Record = Gaussian;
  static constexpr const char* kWhat = "Gaussian record";
  static constexpr Count StorageCounters::*kAllocs = &StorageCounters::gaussian_allocs;
  static constexpr Count StorageCounters::*kFrees = &StorageCounters::gaussian_frees;
  static constexpr Count StorageCounters::*kLoads = &StorageCounters::gaussian_loads;
  static constexpr Count StorageCounters::*kStores = &StorageCounters::gaussian_stores;
  static std::uint32_t slotBytes(NumberFormat f) { return gaussianSlotBytes(f); }
  // A load reads the record without the slot's padding.
  static std::uint32_t loadBytes(NumberFormat f) { return gaussianRecordBytes(f); }
  static Record decode(const std::uint8_t* b, NumberFormat f) { return decodeGaussian(b, f); }
  static void encode(const Record& r, NumberFormat f, std::uint8_t* b) { encodeGaussian(r, f, b); }
};
struct NodeRecords {
  using Record = Node;
  static constexpr const char* kWhat = "R-tree node";
  static constexpr Count StorageCounters::*kAllocs = &StorageCounters::node_allocs;
  static constexpr Count StorageCounters::*kFrees = &StorageCounters::node_frees;
  static constexpr Count StorageCounters::*kLoads = &StorageCounters::node_loads;
  static constexpr Count StorageCounters::*kStores = &StorageCounters::node_stores;
  static std::uint32_t slotBytes(NumberFormat f) { return nodeRecordBytes(f); }
  static std::uint32_t loadBytes(NumberFormat f) { return nodeRecordBytes(f); }
  static Record decode(const std::uint8_t* b, NumberFormat f) { return decodeNode(b, f); }
  static void encode(const Record& r, NumberFormat f, std::uint8_t* b) { encodeNode(r, f, b); }
};

template <ByteStorage S>
class RecordStore {
 public:
  // A new, empty arena (writes the header).
  RecordStore(S& storage, NumberFormat fmt) : s_(&storage), fmt_(fmt) {
    if (s_->capacity() < kArenaHeaderBytes) {
      throw BufferFullError("storage capacity " + std::to_string(s_->capacity()) +
                                " B is smaller than the 16-byte arena header",
                            kArenaHeaderBytes, s_->capacity());
    }
    high_water_ = kArenaHeaderBytes;
    writeHeader();
  }
  struct Attach {};
  // An arena that already holds a map (after loading a map file with poke()). Reads the header
  // through peek(); the caller validates the content.
  RecordStore(S& storage, NumberFormat fmt, Attach) : s_(&storage), fmt_(fmt) {
    std::uint32_t h[4];
    s_->peek(0, h, sizeof(h));
    high_water_ = h[0];
    gauss_.free_head = h[1];
    node_.free_head = h[2];
    root_ = h[3];
  }

  NumberFormat format() const { return fmt_; }
  std::uint32_t gaussianSlot() const { return gauss_.slot_bytes; }
  std::uint32_t nodeSlot() const { return node_.slot_bytes; }
  std::uint32_t capacity() const { return s_->capacity(); }
  std::uint32_t highWaterBytes() const { return high_water_; }
  std::uint64_t liveGaussians() const { return gauss_.live; }
  std::uint64_t liveNodes() const { return node_.live; }
  // Bytes of live records + header (free-list records excluded).
  std::uint64_t liveBytes() const {
    return kArenaHeaderBytes + gauss_.live * gauss_.slot_bytes + node_.live * node_.slot_bytes;
  }
  void setLiveCounts(std::uint64_t gaussians, std::uint64_t nodes) {
    gauss_.live = gaussians;
    node_.live = nodes;
  }
  S& storage() { return *s_; }
  const S& storage() const { return *s_; }
  StorageCounters& counters() { return counters_; }
  const StorageCounters& counters() const { return counters_; }

  Handle globalRoot() const { return root_; }
  void setGlobalRoot(Handle h) { root_ = h; }
  Handle gaussianFreeHead() const { return gauss_.free_head; }
  Handle nodeFreeHead() const { return node_.free_head; }

  // --- Gaussians ---
  Handle allocGaussian() { return allocIn(gauss_); }
  void freeGaussian(Handle h) { freeIn(gauss_, h); }
  Gaussian loadGaussian(Handle h) { return loadFrom(gauss_, h); }
  void storeGaussian(Handle h, const Gaussian& g) { storeIn(gauss_, h, g); }

  // Inspection (reports, validation, map files): backdoor reads, neither counted nor timed.
  Gaussian peekGaussian(Handle h) const { return peekFrom(gauss_, h); }
  Node peekNode(Handle h) const { return peekFrom(node_, h); }

  // --- R-tree nodes ---
  Handle allocNode() { return allocIn(node_); }
  void freeNode(Handle h) { freeIn(node_, h); }
  Node loadNode(Handle h) { return loadFrom(node_, h); }
  void storeNode(Handle h, const Node& n) { storeIn(node_, h, n); }

  // --- Transactions ---
  void begin() {
    in_tx_ = true;
    tx_high_water_ = high_water_;
    tx_regs_ = {high_water_, gauss_.free_head, node_.free_head, root_, gauss_.live, node_.live};
    journal_.clear();
    journal_bytes_.clear();
  }
  // Writes the registers to the header and closes the transaction.
  void commit() {
    writeHeader();
    in_tx_ = false;
    journal_.clear();
    journal_bytes_.clear();
  }
  void rollback() {
    for (std::size_t i = journal_.size(); i-- > 0;) {
      const JournalEntry& e = journal_[i];
      s_->poke(e.offset, journal_bytes_.data() + e.data, e.length);
    }
    high_water_ = tx_regs_.high_water;
    gauss_.free_head = tx_regs_.free_gauss;
    node_.free_head = tx_regs_.free_node;
    root_ = tx_regs_.root;
    gauss_.live = tx_regs_.live_gauss;
    node_.live = tx_regs_.live_node;
    in_tx_ = false;
    journal_.clear();
    journal_bytes_.clear();
  }

  // Writes the allocator registers to the arena header (also done by commit()).
  void writeHeader() {
    const std::uint32_t h[4] = {high_water_, gauss_.free_head, node_.free_head, root_};
    write(0, h, sizeof(h));
    counters_.header_writes += 1;
  }

 private:
  struct JournalEntry {
    std::uint32_t offset;
    std::uint32_t length;
    std::size_t data;
  };
  struct Registers {
    std::uint32_t high_water, free_gauss, free_node, root;
    std::uint64_t live_gauss, live_node;
  };

  // One kind's records: its free list (LIFO), live count and sizes in the store's number format.
  template <class Kind>
  struct Pool {
    explicit Pool(NumberFormat f)
        : slot_bytes(Kind::slotBytes(f)), load_bytes(Kind::loadBytes(f)) {}
    std::uint32_t slot_bytes;
    std::uint32_t load_bytes;
    Handle free_head = kNullHandle;
    std::uint64_t live = 0;
  };

  template <class Kind>
  Handle allocIn(Pool<Kind>& p) {
    const Handle h = alloc(p.free_head, p.slot_bytes, Kind::kWhat);
    counters_.*Kind::kAllocs += 1;
    ++p.live;
    return h;
  }
  template <class Kind>
  void freeIn(Pool<Kind>& p, Handle h) {
    counters_.*Kind::kFrees += 1;
    --p.live;
    release(p.free_head, h);
  }
  template <class Kind>
  typename Kind::Record loadFrom(const Pool<Kind>& p, Handle h) {
    std::uint8_t buf[kMaxRecordBytes];
    s_->read(h, buf, p.load_bytes);
    counters_.*Kind::kLoads += 1;
    counters_.bytes_read += p.load_bytes;
    return Kind::decode(buf, fmt_);
  }
  template <class Kind>
  void storeIn(const Pool<Kind>& p, Handle h, const typename Kind::Record& r) {
    std::uint8_t buf[kMaxRecordBytes];
    Kind::encode(r, fmt_, buf);
    write(h, buf, p.slot_bytes);
    counters_.*Kind::kStores += 1;
  }
  template <class Kind>
  typename Kind::Record peekFrom(const Pool<Kind>& p, Handle h) const {
    std::uint8_t buf[kMaxRecordBytes];
    s_->peek(h, buf, p.load_bytes);
    return Kind::decode(buf, fmt_);
  }

  void write(std::uint32_t off, const void* src, std::uint32_t n) {
    if (in_tx_ && off < tx_high_water_) {
      const std::uint32_t len = (off + n <= tx_high_water_) ? n : tx_high_water_ - off;
      const std::size_t pos = journal_bytes_.size();
      journal_bytes_.resize(pos + len);
      s_->peek(off, journal_bytes_.data() + pos, len);
      journal_.push_back({off, len, pos});
    }
    s_->write(off, src, n);
    counters_.bytes_written += n;
  }

  Handle alloc(Handle& head, std::uint32_t slot, const char* what) {
    if (head != kNullHandle) {
      const Handle h = head;
      std::uint32_t next;
      s_->read(h, &next, 4);
      counters_.freelist_reads += 1;
      counters_.bytes_read += 4;
      head = next;
      return h;
    }
    const std::uint64_t end = static_cast<std::uint64_t>(high_water_) + slot;
    if (end > s_->capacity()) {
      std::ostringstream os;
      os << "map buffer full: a " << slot << "-byte " << what << " at offset " << high_water_
         << " needs " << end << " bytes, capacity " << s_->capacity() << " (" << gauss_.live
         << " Gaussian records, " << node_.live << " R-tree nodes live)";
      throw BufferFullError(os.str(),
                            static_cast<std::uint32_t>(end > 0xffffffffu ? 0xffffffffu : end),
                            s_->capacity());
    }
    const Handle h = high_water_;
    high_water_ = static_cast<std::uint32_t>(end);
    return h;
  }

  void release(Handle& head, Handle h) {
    const std::uint32_t next = head;
    write(h, &next, 4);
    counters_.freelist_writes += 1;
    head = h;
  }

  S* s_;
  NumberFormat fmt_;
  Pool<GaussianRecords> gauss_{fmt_};
  Pool<NodeRecords> node_{fmt_};
  std::uint32_t high_water_ = kArenaHeaderBytes;
  Handle root_ = kNullHandle;
  StorageCounters counters_;

  bool in_tx_ = false;
  std::uint32_t tx_high_water_ = 0;
  Registers tx_regs_{};
  std::vector<JournalEntry> journal_;
  std::vector<std::uint8_t> journal_bytes_;
};

}  // namespace gleanmer::gmmap
