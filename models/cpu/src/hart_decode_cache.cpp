// Hart: instruction fetch, decoding and the decode cache (docs/decisions/0027-decode-cache.md).
#include <algorithm>
#include <cstring>
#include <memory>

#include "hart_private.h"

namespace gleanmer::cpu {

namespace {

std::uint16_t saturate16(std::uint64_t v) {
  return static_cast<std::uint16_t>(v > 0xFFFFu ? 0xFFFFu : v);
}

}  // namespace

bool Hart::inMemoryRegion(std::uint32_t addr) const {
  for (const auto& [base, size] : memory_regions_) {
    if (addr >= base && addr - base < size) return true;
  }
  return false;
}

Hart::CodePage* Hart::codePageFor(std::uint32_t pc) {
  const std::uint32_t index = pc >> kPageShift;
  if (CodePage* p = page_table_[index]) return p;
  if (!inMemoryRegion(pc)) return nullptr;
  pages_.push_back(std::make_unique<CodePage>());
  page_table_[index] = pages_.back().get();
  return page_table_[index];
}

bool Hart::fetchWord(std::uint32_t addr, std::uint64_t issue, std::uint32_t& word,
                     std::uint32_t& latency, std::uint32_t& wait) {
  bool ok = true;
  wait = 0;
  if (pmp_active_ && !pmpAllows(addr, 4, AccessType::kFetch)) {
    word = 0;
    latency = 0;
    return false;
  }
  if (const DmiRegion* r = findDmi(addr, 4, false)) {
    std::memcpy(&word, r->host + (addr - r->base), 4);
    latency = r->read_latency_cycles;
    last_dmi_read_.note(issue, addr);
    ++dmiAccessCounts(*r, false)[4];
  } else {
    word = 0;
    const BusResult b = bus_.read(addr, 4, word, AccessType::kFetch, issue);
    latency = b.latency_cycles;
    wait = std::min(b.wait_cycles, b.latency_cycles);
    ok = b.ok;
  }
  return ok;
}

const Hart::Slot* Hart::decodeAt(Slot* slot, std::uint32_t pc, bool honour_breakpoints) {
  if (honour_breakpoints && breakpoints_.count(pc) != 0) {
    // Not decoded (first execution, or invalidated by a store): the instruction's fetch is still
    // to come when it executes.
    bp_slots_.erase(pc);
    *slot = Slot{};
    slot->op = Op::kDebugBreak;
    slot->len = 2;
    return slot;
  }
  if (slot != &scratch_ && !inMemoryRegion(pc)) slot = &scratch_;
  std::uint32_t word = 0;
  std::uint32_t latency = 0;
  std::uint32_t wait = 0;  // of the latency, cycles waited for other masters (not steady state)
  // A decode miss fetches the instruction's aligned word(s), one access after the other, and
  // the instruction executes once they arrived: the miss costs the whole fetch latency, on top
  // of the steady-state fetch stall in the slot's cost. The CPU thus never overlaps its own bus
  // accesses, and DMI and b_transport see the same sequence of accesses at the same cycles.
  if (!fetchWord(pc & ~3u, cycle_, word, latency, wait)) {
    enterTrap(cause::kFetchAccess, pc, pc);
    return nullptr;
  }
  std::uint32_t raw = (pc & 2u) ? (word >> 16) : word;
  if (instructionLength(static_cast<std::uint16_t>(raw)) == 4 && (pc & 2u)) {
    // The instruction straddles two words: fetch the next one too.
    std::uint32_t next = 0;
    std::uint32_t latency_next = 0;
    std::uint32_t wait_next = 0;
    if (!fetchWord(pc + 2, cycle_ + latency, next, latency_next, wait_next)) {
      enterTrap(cause::kFetchAccess, pc + 2, pc);
      return nullptr;
    }
    raw = (raw & 0xFFFFu) | (next << 16);
    latency += latency_next;
    wait += wait_next;
    // A cached instruction crossing into the next page needs that page to exist, so that stores
    // there invalidate it (invalidateSlots looks at the page of the stored address).
    if (slot != &scratch_ && ((pc + 2) & (kPageSize - 1)) == 0 && codePageFor(pc + 2) == nullptr) {
      slot = &scratch_;
    }
  }
  // The steady-state fetch stall comes from the uncontended latency: a miss that waited for
  // another master pays the wait once (decision 0049), as with DMI, which never waits.
  fillSlot(*slot, decode(raw), latency - wait);
  cycle_ += latency;
  return slot;
}

void Hart::fillSlot(Slot& slot, const DecodedInsn& d, std::uint32_t fetch_latency) const {
  const std::uint32_t fetch_stall =
      fetch_latency > timing_.fetch_hidden_cycles ? fetch_latency - timing_.fetch_hidden_cycles : 0;
  std::uint32_t base = 0;
  switch (opClass(d.op)) {
    case InstrClass::kAlu:
      base = timing_.alu;
      break;
    case InstrClass::kBranchTaken:
    case InstrClass::kBranchNotTaken:
      base = timing_.branch_not_taken;
      break;
    case InstrClass::kJump:
      base = timing_.jump;
      break;
    case InstrClass::kLoad:
      base = timing_.load;
      break;
    case InstrClass::kStore:
      base = timing_.store;
      break;
    case InstrClass::kMul:
      base = timing_.mul;
      break;
    case InstrClass::kDiv:
      base = timing_.div;
      break;
    case InstrClass::kCsr:
      base = timing_.csr;
      break;
    case InstrClass::kSystem:
    case InstrClass::kCount:
      base = timing_.system;
      break;
  }
  slot.op = d.op;
  slot.rd = d.rd == 0 ? static_cast<std::uint8_t>(kSink) : d.rd;
  slot.rs1 = d.rs1;
  slot.rs2 = d.rs2;
  slot.imm = d.op == Op::kIllegal ? static_cast<std::int32_t>(d.raw) : d.imm;
  slot.len = d.len;
  slot.cost = saturate16(std::uint64_t{base} + fetch_stall);
  slot.cost_taken = saturate16(std::uint64_t{timing_.branch_taken} + fetch_stall);
}

void Hart::invalidateCode(std::uint32_t addr, std::uint64_t len) {
  if (len == 0) return;
  std::uint64_t done = 0;
  while (done < len) {
    const std::uint64_t chunk = len - done < 0x10000u ? len - done : 0x10000u;
    const auto a = static_cast<std::uint32_t>(addr + done);
    // Whole pages are cleared directly; partial ranges slot by slot.
    for (std::uint64_t off = 0; off < chunk; off += 2) {
      invalidateSlots(static_cast<std::uint32_t>(a + off), 2);
    }
    done += chunk;
  }
}

void Hart::addMemoryRegion(std::uint32_t base, std::uint64_t size) {
  memory_regions_.emplace_back(base, size);
  cur_page_ = nullptr;  // the uncached page may now be cacheable
}

}  // namespace gleanmer::cpu
