#include "gleanmer/cache/gaussian_cache.h"

#include <algorithm>
#include <string>

namespace gleanmer::cache {

namespace {

double ratio(std::uint64_t a, std::uint64_t b) {
  return b == 0 ? 0.0 : static_cast<double>(a) / static_cast<double>(b);
}

}  // namespace

double CacheCounters::hitRate() const {
  return ratio(hits(), accesses());
}
double CacheCounters::readHitRate() const {
  return ratio(read_hits, read_hits + read_misses);
}
double CacheCounters::writeHitRate() const {
  return ratio(write_hits, write_hits + write_misses);
}

CacheCounters& CacheCounters::operator+=(const CacheCounters& o) {
  reads += o.reads, writes += o.writes, read_bytes += o.read_bytes, write_bytes += o.write_bytes;
  read_hits += o.read_hits, read_misses += o.read_misses;
  write_hits += o.write_hits, write_misses += o.write_misses;
  fills += o.fills, evictions += o.evictions, write_backs += o.write_backs;
  write_throughs += o.write_throughs, uncached_reads += o.uncached_reads;
  uncached_writes += o.uncached_writes;
  bytes_from_memory += o.bytes_from_memory, bytes_to_memory += o.bytes_to_memory;
  memory_cycles += o.memory_cycles, cycles += o.cycles;
  return *this;
}

GaussianCache::GaussianCache(const CacheConfig& config, BackingMemory& memory)
    : config_(config), geo_(cacheGeometry(config)), mem_(&memory) {
  mem_capacity_ = memory.capacity();
  line_mask_ = geo_.line_bytes - 1;
  line_array_cycles_ = arrayCycles(geo_, 0, geo_.line_bytes);
  if (geo_.lines == 0) return;
  if (mem_capacity_ % geo_.line_bytes != 0) {
    throw CacheConfigError("backing memory capacity " + std::to_string(mem_capacity_) +
                           " B is not a multiple of the " + std::to_string(geo_.line_bytes) +
                           "-byte cache line");
  }
  const std::size_t lines = geo_.lines;
  data_.assign(lines << geo_.line_shift, 0);
  tag_.assign(lines, kNoLine);
  dirty_.assign(lines, 0);
  slot_set_.resize(lines);
  slot_way_.resize(lines);
  for (std::uint32_t s = 0; s < geo_.lines; ++s) {
    slot_set_[s] = s / geo_.ways;
    slot_way_[s] = s % geo_.ways;
  }
  filled_.assign(geo_.sets, 0);
  if (config_.replacement == Replacement::kLru) {
    stamp_.assign(lines, 0);
  } else {
    while (plru_leaves_ < geo_.ways)
      plru_leaves_ *= 2;
    plru_nodes_ = plru_leaves_ - 1;
    plru_words_ = plru_nodes_ <= 64;
    if (plru_words_) {
      plru_word_.assign(geo_.sets, 0);
      plru_path_mask_.assign(geo_.ways, 0);
      plru_path_bits_.assign(geo_.ways, 0);
      for (std::uint32_t w = 0; w < geo_.ways; ++w) {
        for (std::uint32_t i = plru_nodes_ + w; i > 0; i = (i - 1) / 2) {
          const std::uint32_t parent = (i - 1) / 2;
          plru_path_mask_[w] |= std::uint64_t{1} << parent;
          if (i & 1u) plru_path_bits_[w] |= std::uint64_t{1} << parent;
        }
      }
    } else {
      plru_.assign(static_cast<std::size_t>(geo_.sets) * plru_nodes_, 0);
    }
  }
}

CacheCounters& GaussianCache::growCounters(RequesterId who) {
  if (who >= kMaxRequesters) {
    throw std::out_of_range("cache requester id " + std::to_string(who) + " is not below " +
                            std::to_string(kMaxRequesters));
  }
  counters_.resize(static_cast<std::size_t>(who) + 1);
  return counters_[who];
}

void GaussianCache::rangeError(std::uint32_t off, std::uint32_t n, const char* what) const {
  throw std::out_of_range(std::string("cache ") + what + " of " + std::to_string(n) +
                          " B at offset " + std::to_string(off) +
                          " is beyond the backing memory's " + std::to_string(mem_capacity_) +
                          " B");
}

Cycles GaussianCache::memRead(std::uint32_t off, void* dst, std::uint32_t n, RequesterId who,
                              Cycles issue, BurstKind kind, CacheCounters& c) {
  const Cycles t = mem_->readBurst(off, dst, n, BurstInfo{who, issue, kind});
  if (kind == BurstKind::kFill) {
    c.fills += 1;
  } else {
    c.uncached_reads += 1;
  }
  c.bytes_from_memory += n;
  c.memory_cycles += t;
  return t;
}

Cycles GaussianCache::memWrite(std::uint32_t off, const void* src, std::uint32_t n, RequesterId who,
                               Cycles issue, BurstKind kind, CacheCounters& c) {
  const Cycles t = mem_->writeBurst(off, src, n, BurstInfo{who, issue, kind});
  if (kind == BurstKind::kWriteBack) {
    c.write_backs += 1;
  } else if (kind == BurstKind::kWriteThrough) {
    c.write_throughs += 1;
  } else {
    c.uncached_writes += 1;
  }
  c.bytes_to_memory += n;
  c.memory_cycles += t;
  return t;
}

namespace {

// The single-beat uncached path: one transaction per bus word of [off, off + n), each issued when
// the previous one has returned; `beat(pos, take, issue)` performs one and returns its cycles.
template <class Beat>
Cycles singleBeats(std::uint32_t off, std::uint32_t n, std::uint32_t bus_width, Cycles now,
                   Beat&& beat) {
  Cycles t = 0;
  std::uint32_t pos = off;
  const std::uint32_t end = off + n;
  while (pos < end) {
    const std::uint32_t take = std::min(end - pos, bus_width - pos % bus_width);
    t += beat(pos, take, now + t);
    pos += take;
  }
  return t;
}

}  // namespace

Cycles GaussianCache::uncachedRead(std::uint32_t off, std::uint8_t* dst, std::uint32_t n,
                                   RequesterId who, Cycles now, CacheCounters& c) {
  if (config_.uncached_access == UncachedAccess::kBurst) {
    return memRead(off, dst, n, who, now, BurstKind::kUncachedRead, c);
  }
  return singleBeats(off, n, mem_->busWidthBytes(), now,
                     [&](std::uint32_t pos, std::uint32_t take, Cycles issue) {
                       return memRead(pos, dst + (pos - off), take, who, issue,
                                      BurstKind::kUncachedRead, c);
                     });
}

Cycles GaussianCache::uncachedWrite(std::uint32_t off, const std::uint8_t* src, std::uint32_t n,
                                    RequesterId who, Cycles now, CacheCounters& c) {
  if (config_.uncached_access == UncachedAccess::kBurst) {
    return memWrite(off, src, n, who, now, BurstKind::kUncachedWrite, c);
  }
  return singleBeats(off, n, mem_->busWidthBytes(), now,
                     [&](std::uint32_t pos, std::uint32_t take, Cycles issue) {
                       return memWrite(pos, src + (pos - off), take, who, issue,
                                       BurstKind::kUncachedWrite, c);
                     });
}

void GaussianCache::touchAlways(std::int32_t slot) {
  last_slot_ = slot;
  const auto s = static_cast<std::size_t>(slot);
  if (config_.replacement == Replacement::kLru) {
    stamp_[s] = ++tick_;
    return;
  }
  // Heap-ordered tree: node i has children 2i+1 (left) and 2i+2 (right); leaf of way w is node
  // plru_nodes_ + w. On the way up, each node is set to point away from the accessed way.
  if (plru_words_) {
    const std::uint32_t w = slot_way_[s];
    std::uint64_t& word = plru_word_[slot_set_[s]];
    word = (word & ~plru_path_mask_[w]) | plru_path_bits_[w];
    return;
  }
  std::uint8_t* bits = plru_.data() + static_cast<std::size_t>(slot_set_[s]) * plru_nodes_;
  std::uint32_t i = plru_nodes_ + slot_way_[s];
  while (i > 0) {
    const std::uint32_t parent = (i - 1) / 2;
    bits[parent] = (i & 1u) ? 1 : 0;  // came from the left child (odd) -> point right
    i = parent;
  }
}

std::uint32_t GaussianCache::victimWay(std::uint32_t set) const {
  const std::size_t base = static_cast<std::size_t>(set) * geo_.ways;
  if (config_.replacement == Replacement::kLru) {
    std::uint32_t best = 0;
    for (std::uint32_t w = 1; w < geo_.ways; ++w) {
      if (stamp_[base + w] < stamp_[base + best]) best = w;
    }
    return best;
  }
  // Follow the bits from the root; a pointer into a subtree without ways (ways not a power of
  // two) is overridden to the other side.
  std::uint32_t node = 0, lo = 0, span = plru_leaves_;
  while (span > 1) {
    const std::uint32_t half = span / 2;
    const bool right = plruBit(set, node) && lo + half < geo_.ways;
    if (right) {
      lo += half;
      node = 2 * node + 2;
    } else {
      node = 2 * node + 1;
    }
    span = half;
  }
  return lo;
}

std::int32_t GaussianCache::allocate(std::uint32_t line, RequesterId who, CacheCounters& c,
                                     Cycles now, Cycles& t) {
  const std::uint32_t set = line % geo_.sets;
  std::uint32_t way;
  if (filled_[set] < geo_.ways) {
    way = filled_[set];  // a free way: ways fill in order, lowest first
  } else {
    way = victimWay(set);
  }
  const auto slot = static_cast<std::int32_t>(static_cast<std::size_t>(set) * geo_.ways + way);
  const auto s = static_cast<std::size_t>(slot);
  std::uint8_t* line_data = data_.data() + (s << geo_.line_shift);
  const std::uint32_t old = tag_[s];
  if (old != kNoLine) {
    const bool was_dirty = dirty_[s] != 0;
    if (was_dirty) {
      // The victim is read out of the data array, then written back. May throw (bus error): the
      // victim is then still resident and dirty.
      t += line_array_cycles_;
      t += memWrite(old << geo_.line_shift, line_data, geo_.line_bytes, who, now + t,
                    BurstKind::kWriteBack, c);
    }
    c.evictions += 1;
    tag_[s] = kNoLine;
    dirty_[s] = 0;
    line_slot_[old] = -1;
    if (last_slot_ == slot) last_slot_ = -1;
    if (listener_) listener_->onEvict(old << geo_.line_shift, was_dirty, who);
  }
  // May throw: the slot then stays invalid and the line is not resident.
  t += memRead(line << geo_.line_shift, line_data, geo_.line_bytes, who, now + t, BurstKind::kFill,
               c);
  t += line_array_cycles_;  // the fill written into the data array
  tag_[s] = line;
  if (line >= line_slot_.size()) {
    // Doubling, capped at the memory's line count (the table never outgrows the memory).
    const std::size_t memory_lines = mem_capacity_ >> geo_.line_shift;
    std::size_t size = std::max<std::size_t>(line_slot_.size() * 2, 1024);
    while (size <= line)
      size *= 2;
    line_slot_.resize(std::min(size, memory_lines), -1);
  }
  line_slot_[line] = slot;
  if (way == filled_[set]) filled_[set] += 1;
  touchAlways(slot);
  if (listener_) listener_->onFill(line << geo_.line_shift, who);
  return slot;
}

void GaussianCache::peek(std::uint32_t off, void* dst, std::uint32_t n) const {
  if (n == 0) return;
  checkRange(off, n, "peek");
  auto* out = static_cast<std::uint8_t*>(dst);
  if (geo_.lines == 0) {
    mem_->peek(off, out, n);
    return;
  }
  std::uint32_t pos = off;
  while (n > 0) {
    const std::uint32_t in_line = pos & line_mask_;
    const std::uint32_t take = std::min(n, geo_.line_bytes - in_line);
    const std::int32_t slot = lookup(pos >> geo_.line_shift);
    if (slot >= 0) {
      std::memcpy(out, data_.data() + (static_cast<std::size_t>(slot) << geo_.line_shift) + in_line,
                  take);
    } else {
      mem_->peek(pos, out, take);
    }
    out += take;
    pos += take;
    n -= take;
  }
}

void GaussianCache::poke(std::uint32_t off, const void* src, std::uint32_t n) {
  if (n == 0) return;
  checkRange(off, n, "poke");
  const auto* in = static_cast<const std::uint8_t*>(src);
  mem_->poke(off, in, n);
  if (geo_.lines == 0) return;
  std::uint32_t pos = off;
  while (n > 0) {
    const std::uint32_t in_line = pos & line_mask_;
    const std::uint32_t take = std::min(n, geo_.line_bytes - in_line);
    const std::int32_t slot = lookup(pos >> geo_.line_shift);
    if (slot >= 0) {
      std::memcpy(data_.data() + (static_cast<std::size_t>(slot) << geo_.line_shift) + in_line, in,
                  take);
    }
    in += take;
    pos += take;
    n -= take;
  }
}

Cycles GaussianCache::flush(RequesterId who, Cycles now) {
  CacheCounters& c = countersFor(who);
  Cycles t = 0;
  for (std::size_t s = 0; s < dirty_.size(); ++s) {
    if (!dirty_[s]) continue;
    const std::uint32_t off = tag_[s] << geo_.line_shift;
    t += line_array_cycles_;  // read out of the data array
    t += memWrite(off, data_.data() + (s << geo_.line_shift), geo_.line_bytes, who, now + t,
                  BurstKind::kWriteBack, c);
    dirty_[s] = 0;
    if (listener_) listener_->onFlush(off, who);
  }
  c.cycles += t;
  return t;
}

void GaussianCache::invalidate() {
  for (std::size_t s = 0; s < tag_.size(); ++s) {
    if (tag_[s] != kNoLine) line_slot_[tag_[s]] = -1;
    tag_[s] = kNoLine;
    dirty_[s] = 0;
  }
  std::fill(filled_.begin(), filled_.end(), 0u);
  std::fill(stamp_.begin(), stamp_.end(), 0u);
  std::fill(plru_.begin(), plru_.end(), std::uint8_t{0});
  std::fill(plru_word_.begin(), plru_word_.end(), std::uint64_t{0});
  tick_ = 0;
  last_slot_ = -1;
}

bool GaussianCache::isDirty(std::uint32_t off) const {
  const std::int32_t slot = lookup(off >> geo_.line_shift);
  return slot >= 0 && dirty_[static_cast<std::size_t>(slot)] != 0;
}

std::vector<std::uint32_t> GaussianCache::residentLines() const {
  std::vector<std::uint32_t> out;
  for (const std::uint32_t line : tag_) {
    if (line != kNoLine) out.push_back(line << geo_.line_shift);
  }
  std::sort(out.begin(), out.end());
  return out;
}

std::uint32_t GaussianCache::residentLineCount() const {
  return static_cast<std::uint32_t>(
      std::count_if(tag_.begin(), tag_.end(), [](std::uint32_t l) { return l != kNoLine; }));
}

std::uint32_t GaussianCache::dirtyLineCount() const {
  return static_cast<std::uint32_t>(std::count(dirty_.begin(), dirty_.end(), std::uint8_t{1}));
}

const CacheCounters& GaussianCache::counters(RequesterId who) const {
  static const CacheCounters kZero{};
  return who < counters_.size() ? counters_[who] : kZero;
}

CacheCounters GaussianCache::total() const {
  CacheCounters sum;
  for (const CacheCounters& c : counters_)
    sum += c;
  return sum;
}

void GaussianCache::resetCounters() {
  for (CacheCounters& c : counters_)
    c = CacheCounters{};
}

}  // namespace gleanmer::cache
