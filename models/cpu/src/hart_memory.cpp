// Hart: the slow paths of loads and stores (bus accesses, DMI lookups, tohost, PMP checks,
// split misaligned accesses) and the DMI windows. The inline DMI fast path is in the
// interpreter (hart_execute.cpp).
#include <algorithm>
#include <bit>
#include <cstring>

#include "hart_private.h"

namespace gleanmer::cpu {

static_assert(std::endian::native == std::endian::little,
              "the DMI fast path copies RISC-V little-endian data with memcpy");

const DmiRegion* Hart::findDmi(std::uint32_t addr, unsigned size, bool write) const {
  for (auto it = dmi_.rbegin(); it != dmi_.rend(); ++it) {
    const DmiRegion& r = *it;
    if (addr >= r.base && std::uint64_t{addr} + size <= std::uint64_t{r.base} + r.size &&
        (write ? r.writable : r.readable)) {
      return &r;
    }
  }
  return nullptr;
}

void Hart::refreshFastWindow(FastWindow& w, const DmiRegion& r, bool write) {
  const std::uint64_t base = (std::uint64_t{r.base} + 3u) & ~std::uint64_t{3};
  const std::uint64_t end = std::uint64_t{r.base} + r.size;
  if (end <= base + 4) {
    w = FastWindow{};
    return;
  }
  std::uint64_t size = (end - base) & ~std::uint64_t{3};
  if (size > 0xFFFFFFFCu) size = 0xFFFFFFFCu;
  w.base = static_cast<std::uint32_t>(base);
  w.size = static_cast<std::uint32_t>(size);
  w.host = r.host + (base - r.base);
  w.stall = write ? r.write_latency_cycles : r.read_latency_cycles;
  w.accesses = dmiAccessCounts(r, write);
}

std::uint64_t* Hart::dmiAccessCounts(const DmiRegion& r, bool write) {
  for (DmiTraffic& t : dmi_traffic_) {
    if (t.base == r.base && t.write == write) return t.accesses.data();
  }
  DmiTraffic& t = dmi_traffic_.emplace_back();
  t.base = r.base;
  t.write = write;
  return t.accesses.data();
}

// The length of the bus transaction a split piece of `n` bytes at `addr` is (loadPiece and
// storePiece): its size if naturally aligned, else a word with byte lanes.
static unsigned pieceTransactionBytes(std::uint32_t addr, unsigned n) {
  return (n != 3 && (addr & (n - 1u)) == 0) ? n : 4u;
}

Hart::MemStatus Hart::loadSlow(std::uint32_t addr, unsigned size, std::uint32_t& value,
                               std::uint32_t& stall) {
  if ((addr & (size - 1u)) != 0) {
    if (misaligned_ == MisalignedMode::kTrap) return MemStatus::kMisaligned;
    const MemStatus st = loadSplit(addr, size, value, stall);
    if (st == MemStatus::kOk && !watchpoints_.empty()) checkWatchpoints(addr, size, false);
    return st;
  }
  if (pmp_active_ && !pmpAllows(addr, size, AccessType::kLoad)) {
    value = 0;
    stall = 0;
    return MemStatus::kFault;
  }
  const std::uint64_t issue = cycle_;
  if (const DmiRegion* r = findDmi(addr, size, false)) {
    if (!pmp_active_ && watchpoints_.empty()) refreshFastWindow(rd_, *r, false);
    value = 0;
    std::memcpy(&value, r->host + (addr - r->base), size);
    stall = r->read_latency_cycles;
    last_dmi_read_.note(issue, addr);
    ++dmiAccessCounts(*r, false)[size];
  } else {
    value = 0;
    const BusResult b = bus_.read(addr, size, value, AccessType::kLoad, issue);
    stall = b.latency_cycles;
    if (!b.ok) {
      stall_cycles_ += stall;
      return MemStatus::kFault;
    }
  }
  stall_cycles_ += stall;
  if (!watchpoints_.empty()) checkWatchpoints(addr, size, false);
  return MemStatus::kOk;
}

Hart::MemStatus Hart::storeSlow(std::uint32_t addr, unsigned size, std::uint32_t value,
                                std::uint32_t& stall) {
  if ((addr & (size - 1u)) != 0) {
    if (misaligned_ == MisalignedMode::kTrap) return MemStatus::kMisaligned;
    const MemStatus st = storeSplit(addr, size, value, stall);
    if (st == MemStatus::kOk && !watchpoints_.empty()) checkWatchpoints(addr, size, true);
    return st;
  }
  if (pmp_active_ && !pmpAllows(addr, size, AccessType::kStore)) {
    stall = 0;
    return MemStatus::kFault;
  }
  const std::uint64_t issue = cycle_;
  if (const DmiRegion* r = findDmi(addr, size, true)) {
    if (!pmp_active_ && watchpoints_.empty()) refreshFastWindow(wr_, *r, true);
    std::memcpy(r->host + (addr - r->base), &value, size);
    stall = r->write_latency_cycles;
    last_dmi_write_.note(issue, addr);
    ++dmiAccessCounts(*r, true)[size];
  } else {
    const BusResult b = bus_.write(addr, size, value, issue);
    stall = b.latency_cycles;
    if (!b.ok) {
      stall_cycles_ += stall;
      return MemStatus::kFault;
    }
  }
  stall_cycles_ += stall;
  if (page_table_[addr >> kPageShift] != nullptr) invalidateSlots(addr, size);
  if (!watchpoints_.empty()) checkWatchpoints(addr, size, true);
  if ((addr & ~3u) == tohost_word_ && size == 4) {
    if (value & 1u) {
      tohost_value_ = value;
      exit_ = HartExit::kTohost;
      exit_pending_ = true;
      limit_ = 0;
    } else if (value != 0) {
      fatal_ = "tohost: write of " + hex32(value) +
               " (an HTIF system call) is not supported; only (code << 1) | 1 ends the run";
      exit_ = HartExit::kFatal;
      exit_pending_ = true;
      limit_ = 0;
    }
  }
  return MemStatus::kOk;
}

// Split misaligned accesses: one piece per aligned word the access touches, issued one after the
// other (the second when the first has completed plus the load/store issue cycles again). Both
// pieces are always performed, as Ibex does; a piece that faults makes the whole access fault.

Hart::MemStatus Hart::loadSplit(std::uint32_t addr, unsigned size, std::uint32_t& value,
                                std::uint32_t& stall) {
  value = 0;
  stall = 0;
  bool ok = true;
  std::uint32_t latency_sum = 0;
  for (unsigned done = 0; done < size;) {
    const std::uint32_t a = addr + done;
    const unsigned n = std::min(size - done, 4u - (a & 3u));
    if (done != 0) stall += timing_.load;
    std::uint32_t piece = 0;
    std::uint32_t latency = 0;
    if (!loadPiece(a, n, piece, cycle_ + stall, latency)) ok = false;
    stall += latency;
    latency_sum += latency;
    value |= piece << (8u * done);
    done += n;
  }
  stall_cycles_ += latency_sum;
  if (!ok) value = 0;
  return ok ? MemStatus::kOk : MemStatus::kFault;
}

Hart::MemStatus Hart::storeSplit(std::uint32_t addr, unsigned size, std::uint32_t value,
                                 std::uint32_t& stall) {
  stall = 0;
  bool ok = true;
  std::uint32_t latency_sum = 0;
  for (unsigned done = 0; done < size;) {
    const std::uint32_t a = addr + done;
    const unsigned n = std::min(size - done, 4u - (a & 3u));
    if (done != 0) stall += timing_.store;
    std::uint32_t latency = 0;
    if (!storePiece(a, n, value >> (8u * done), cycle_ + stall, latency)) ok = false;
    stall += latency;
    latency_sum += latency;
    done += n;
  }
  stall_cycles_ += latency_sum;
  return ok ? MemStatus::kOk : MemStatus::kFault;
}

bool Hart::loadPiece(std::uint32_t addr, unsigned n, std::uint32_t& value, std::uint64_t issue,
                     std::uint32_t& latency) {
  value = 0;
  latency = 0;
  if (pmp_active_ && !pmpAllows(addr, n, AccessType::kLoad)) return false;
  if (const DmiRegion* r = findDmi(addr, n, false)) {
    std::memcpy(&value, r->host + (addr - r->base), n);
    latency = r->read_latency_cycles;
    last_dmi_read_.note(issue, addr);
    ++dmiAccessCounts(*r, false)[pieceTransactionBytes(addr, n)];
    return true;
  }
  const unsigned lane = addr & 3u;
  BusResult b;
  if (n != 3 && (addr & (n - 1u)) == 0) {
    b = bus_.read(addr, n, value, AccessType::kLoad, issue);
  } else {
    std::uint32_t word = 0;
    b = bus_.readLanes(addr & ~3u, ((1u << n) - 1u) << lane, word, issue);
    value = (word >> (8u * lane)) & ((1u << (8u * n)) - 1u);
  }
  latency = b.latency_cycles;
  if (!b.ok) value = 0;
  return b.ok;
}

bool Hart::storePiece(std::uint32_t addr, unsigned n, std::uint32_t value, std::uint64_t issue,
                      std::uint32_t& latency) {
  latency = 0;
  if (pmp_active_ && !pmpAllows(addr, n, AccessType::kStore)) return false;
  if (const DmiRegion* r = findDmi(addr, n, true)) {
    std::memcpy(r->host + (addr - r->base), &value, n);
    latency = r->write_latency_cycles;
    last_dmi_write_.note(issue, addr);
    ++dmiAccessCounts(*r, true)[pieceTransactionBytes(addr, n)];
  } else {
    const unsigned lane = addr & 3u;
    const std::uint32_t bytes = value & ((1u << (8u * n)) - 1u);
    const BusResult b =
        (n != 3 && (addr & (n - 1u)) == 0)
            ? bus_.write(addr, n, bytes, issue)
            : bus_.writeLanes(addr & ~3u, ((1u << n) - 1u) << lane, bytes << (8u * lane), issue);
    latency = b.latency_cycles;
    if (!b.ok) return false;
  }
  if (page_table_[addr >> kPageShift] != nullptr) invalidateSlots(addr, n);
  return true;
}

void Hart::addWatchpoint(std::uint32_t addr, std::uint32_t len, WatchKind kind) {
  watchpoints_.push_back({addr, len == 0 ? 1u : len, kind});
  // Loads and stores now take the slow path, where the watchpoints are checked.
  rd_ = FastWindow{};
  wr_ = FastWindow{};
}

bool Hart::removeWatchpoint(std::uint32_t addr, std::uint32_t len, WatchKind kind) {
  if (len == 0) len = 1;
  const auto it = std::find_if(watchpoints_.begin(), watchpoints_.end(), [&](const Watchpoint& w) {
    return w.addr == addr && w.len == len && w.kind == kind;
  });
  if (it == watchpoints_.end()) return false;
  watchpoints_.erase(it);
  return true;
}

void Hart::clearWatchpoints() {
  watchpoints_.clear();
}

void Hart::checkWatchpoints(std::uint32_t addr, unsigned size, bool write) {
  const std::uint64_t lo = addr;
  const std::uint64_t hi = lo + size;
  for (const Watchpoint& w : watchpoints_) {
    if (w.kind == (write ? WatchKind::kRead : WatchKind::kWrite)) continue;
    const std::uint64_t wlo = w.addr;
    const std::uint64_t whi = wlo + w.len;
    if (lo >= whi || wlo >= hi) continue;
    watch_hit_.kind = w.kind;
    watch_hit_.address = static_cast<std::uint32_t>(std::max(lo, wlo));
    exit_ = HartExit::kWatchpoint;
    exit_pending_ = true;
    limit_ = 0;
    return;
  }
}

void Hart::addDmiRegion(const DmiRegion& region) {
  if (region.host == nullptr || region.size == 0) return;
  dmi_.push_back(region);  // searched newest first: a fresh grant shadows an older one
  rd_ = FastWindow{};
  wr_ = FastWindow{};
}

void Hart::invalidateDmi(std::uint64_t start, std::uint64_t end) {
  std::erase_if(dmi_, [&](const DmiRegion& r) {
    const std::uint64_t lo = r.base;
    const std::uint64_t hi = std::uint64_t{r.base} + r.size - 1;
    return lo <= end && start <= hi;
  });
  rd_ = FastWindow{};
  wr_ = FastWindow{};
}

bool Hart::takeLastDmiAccess(bool write, std::uint64_t& cycle, std::uint32_t& addr) {
  LastDmiAccess& last = write ? last_dmi_write_ : last_dmi_read_;
  if (last.cycle == LastDmiAccess::kNone) return false;
  cycle = last.cycle;
  addr = last.addr;
  last.cycle = LastDmiAccess::kNone;
  return true;
}

void Hart::clearDmi() {
  dmi_.clear();
  rd_ = FastWindow{};
  wr_ = FastWindow{};
}

void Hart::setTohostAddress(std::optional<std::uint32_t> addr) {
  tohost_word_ = addr ? (*addr & ~3u) : 0xFFFFFFFFu;
}

}  // namespace gleanmer::cpu
