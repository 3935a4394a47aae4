#include "gleanmer/platform/firmware_diagnosis.h"

#include <fmt/format.h>

#include <algorithm>

#include "gleanmer/accel_regs.h"
#include "gleanmer/intc_regs.h"
#include "gleanmer/platform/soc.h"

namespace gleanmer::platform {

namespace {

std::string hex32(std::uint32_t v) {
  return fmt::format("0x{:08x}", v);
}

const char* accessName(cpu::AccessType t) {
  switch (t) {
    case cpu::AccessType::kFetch:
      return "fetch";
    case cpu::AccessType::kLoad:
      return "load";
    case cpu::AccessType::kStore:
      return "store";
  }
  return "access";
}

const char* accelPageName(std::uint64_t page) {
  static const char* const kNames[] = {"top",  "decoder", "ss",    "sf",
                                       "fgbg", "fusion",  "gmgmt", "regression"};
  return page < std::size(kNames) ? kNames[page] : nullptr;
}

// The value of a register without side effects (its peek, else its read, which for registers
// without a peek has none: RegisterDevice's rule); 0 if it cannot be read.
std::uint32_t peekRegister(const bus::RegisterDevice& dev, std::uint32_t offset) {
  const auto it = dev.registers().find(offset);
  if (it == dev.registers().end() || it->second.access == bus::RegisterAccess::kWriteOnly) return 0;
  const bus::RegisterDevice::Register& r = it->second;
  return r.peek ? r.peek() : (r.read ? r.read() : 0);
}

std::string widthsOf(std::uint32_t widths) {
  std::string s;
  for (unsigned bytes : {1u, 2u, 4u}) {
    if ((widths & (1u << (bytes - 1))) == 0) continue;
    if (!s.empty()) s += '/';
    s += std::to_string(bytes);
  }
  return s + "-byte";
}

// The interrupt controller's sources named in a bit mask, e.g. "ACCEL_DONE FRAME_READY".
std::string sourceNames(std::uint32_t mask) {
  static const char* const kNames[] = {"0",           "ACCEL_DONE", "ACCEL_ERROR", "FRAME_READY",
                                       "QUERY_READY", "TIMER",      "IO_ERROR"};
  std::string s;
  for (unsigned i = 0; i < 32; ++i) {
    if ((mask & (1u << i)) == 0) continue;
    if (!s.empty()) s += ' ';
    s += i < std::size(kNames) ? kNames[i] : "?";
  }
  return s.empty() ? "none" : s;
}

constexpr std::uint32_t accelTop(std::uint32_t offset) {
  return GLEANMER_ACCEL_PAGE_TOP * GLEANMER_ACCEL_PAGE_SIZE + offset;
}

}  // namespace

FirmwareDiagnosis::FirmwareDiagnosis(Soc& soc, const cpu::ElfImage& image)
    : soc_(soc), image_(image), source_(image) {}

FirmwareDiagnosis::Target FirmwareDiagnosis::targetAt(std::uint32_t address) const {
  Target t;
  for (const bus::Region& r : soc_.router().addressMap().regions()) {
    if (address < r.base || address >= r.end()) continue;
    t.name = r.name;
    t.offset = address - r.base + r.offset;
    break;
  }
  if (t.name.empty()) return t;
  const std::pair<const char*, const bus::RegisterDevice*> devices[] = {
      {"intc", &soc_.intc()},           {"accel", &soc_.accelerator().registers()},
      {"simctrl", &soc_.simControl()},  {"console", &soc_.console()},
      {"depth", &soc_.depthInput()},    {"pose", &soc_.poseMailbox()},
      {"query_in", &soc_.queryInput()}, {"query_out", &soc_.queryOutput()}};
  for (const auto& [name, dev] : devices) {
    if (t.name == name) t.device = dev;
  }
  return t;
}

std::vector<std::string> FirmwareDiagnosis::deviceRegisters(const std::string& device) const {
  std::vector<std::string> lines;
  if (device == "clint") {
    const cpu::Clint& clint = soc_.clint();
    lines.push_back(fmt::format("msip     = {}", clint.softwarePending() ? 1 : 0));
    lines.push_back(fmt::format("mtimecmp = {:#x}", clint.mtimecmp()));
    lines.push_back(fmt::format("mtime    = {:#x}", clint.mtimeAt(sc_core::sc_time_stamp())));
    return lines;
  }
  for (const bus::Region& r : soc_.router().addressMap().regions()) {
    if (r.name != device) continue;
    const Target t = targetAt(static_cast<std::uint32_t>(r.base));
    if (t.device == nullptr) return lines;
    for (const auto& [offset, reg] : t.device->registers()) {
      const Target at{t.name, offset, t.device};
      const std::string address = hex32(static_cast<std::uint32_t>(r.base - r.offset + offset));
      if (reg.access == bus::RegisterAccess::kWriteOnly) {
        lines.push_back(fmt::format("{} {} (write-only)", address, registerName(at)));
      } else {
        lines.push_back(fmt::format("{} {} = {:#x}", address, registerName(at),
                                    peekRegister(*t.device, offset)));
      }
    }
    return lines;
  }
  return lines;
}

std::string FirmwareDiagnosis::registerName(const Target& t) const {
  if (t.device == nullptr) return "";
  const auto it = t.device->registers().find(static_cast<std::uint32_t>(t.offset & ~3ull));
  if (it == t.device->registers().end()) return "";
  if (t.name == "accel") {
    const std::uint64_t page = t.offset / GLEANMER_ACCEL_PAGE_SIZE;
    if (page != GLEANMER_ACCEL_PAGE_TOP) {
      const char* pn = accelPageName(page);
      return std::string(pn != nullptr ? pn : "?") + " page " + it->second.name;
    }
  }
  return it->second.name;
}

std::string FirmwareDiagnosis::busError(const cpu::BusErrorEvent& e) const {
  const Target t = targetAt(e.address);
  std::string line = fmt::format("bus error: {} of {} byte{} at {}", accessName(e.type), e.size,
                                 e.size == 1 ? "" : "s", hex32(e.address));
  const std::string reg = registerName(t);
  if (t.name.empty()) {
    line += " (no device)";
  } else {
    line += " (" + t.name + (reg.empty() ? "" : " " + reg) + fmt::format(" +0x{:x})", t.offset);
  }
  std::string reason;
  switch (e.response) {
    case tlm::TLM_ADDRESS_ERROR_RESPONSE:
      reason = t.name.empty() ? "decode error (DECERR): nothing is mapped at this address"
                              : "decode error (DECERR): the access runs past the end of " + t.name;
      break;
    case tlm::TLM_BURST_ERROR_RESPONSE:
      reason = "burst error: malformed AXI attributes";
      break;
    default: {
      reason = "slave error (SLVERR)";
      if (t.device == nullptr) break;
      const auto word = static_cast<std::uint32_t>(t.offset & ~3ull);
      const auto it = t.device->registers().find(word);
      if (it == t.device->registers().end()) {
        reason += fmt::format(": {} has no register at offset 0x{:x}", t.name, word);
        break;
      }
      const bus::RegisterDevice::Register& r = it->second;
      const std::string name = reg.empty() ? r.name : reg;
      if (e.lanes != 0) {
        reason += ": " + name + " takes whole accesses, not byte lanes (a split misaligned access)";
      } else if (t.offset != word) {
        reason += fmt::format(": not at {}'s offset 0x{:x}", name, word);
      } else if (e.size > 4 || (r.widths & (1u << (e.size - 1))) == 0) {
        reason += ": " + name + " takes " + widthsOf(r.widths) + " accesses, not " +
                  std::to_string(e.size) + "-byte ones";
      } else if (e.type == cpu::AccessType::kStore &&
                 (r.access == bus::RegisterAccess::kReadOnly || !r.write)) {
        reason += ": " + name + " is read-only";
      } else if (e.type != cpu::AccessType::kStore &&
                 (r.access == bus::RegisterAccess::kWriteOnly || !r.read)) {
        reason += ": " + name + " is write-only";
      } else if (e.type == cpu::AccessType::kStore) {
        reason += ": " + name + " refused the value " + hex32(e.store_value);
      }
      break;
    }
  }
  line += ": " + reason;
  if (e.type == cpu::AccessType::kFetch) {
    const std::uint32_t ra = soc_.cpu().hart().reg(1);
    line += "; pc " + hex32(e.address) + " in " + where(e.address) + " (ra " + hex32(ra) + " in " +
            where(ra) + ")";
  } else {
    line += "; pc " + hex32(e.pc) + " in " + where(e.pc);
  }
  return line;
}

std::uint32_t FirmwareDiagnosis::callerOf(std::uint32_t pc) const {
  const std::string function = source_.locate(pc).function;
  // A return address: right after a jal/jalr (4 bytes) or c.jal/c.jalr (2) that links ra.
  auto isReturnAddress = [this](std::uint32_t ra) {
    for (const cpu::Segment& s : image_.segments) {
      if ((s.flags & 1u) == 0 || ra < s.paddr + 2 || ra > s.paddr + s.data.size()) continue;
      const std::uint8_t* p = s.data.data() + (ra - s.paddr);
      const auto half = static_cast<std::uint16_t>(p[-2] | (p[-1] << 8));
      const bool c_jalr = (half & 0xF07Fu) == 0x9002u && ((half >> 7) & 0x1Fu) != 0;
      const bool c_jal = (half & 0xE003u) == 0x2001u;
      if (c_jalr || c_jal) return true;
      if (ra < s.paddr + 4) return false;
      const std::uint32_t insn = static_cast<std::uint32_t>(p[-4]) | (p[-3] << 8) | (p[-2] << 16) |
                                 (static_cast<std::uint32_t>(p[-1]) << 24);
      const std::uint32_t op = insn & 0x7Fu;
      return (op == 0x6Fu || op == 0x67u) && ((insn >> 7) & 0x1Fu) == 1;
    }
    return false;
  };
  auto leaves = [&](std::uint32_t ra) {
    return ra != 0 && isReturnAddress(ra) && source_.locate(ra).function != function;
  };
  const cpu::Hart& hart = soc_.cpu().hart();
  if (leaves(hart.reg(1))) return hart.reg(1);
  const std::uint32_t sp = hart.reg(2);
  for (const Soc::MemoryView& m : soc_.programMemories()) {
    if (sp < m.base || sp >= m.base + m.memory->size()) continue;
    const std::uint64_t end = std::min<std::uint64_t>(m.base + m.memory->size(), sp + 256ull);
    for (std::uint64_t a = sp & ~3u; a + 4 <= end; a += 4) {
      std::uint32_t w = 0;
      m.memory->peek(a - m.base, &w, 4);
      if (leaves(w)) return w;
    }
  }
  return 0;
}

bool FirmwareDiagnosis::inWfi() const {
  return soc_.cpu().asleep() || soc_.cpu().stoppedInWfi();
}

std::string FirmwareDiagnosis::cpuState() const {
  const std::uint32_t pc = soc_.cpu().hart().pc();
  std::string s = inWfi() ? "the CPU sleeps in WFI at " : "the CPU runs at ";
  s += where(pc);
  if (const std::uint32_t caller = callerOf(pc); caller != 0)
    s += " (called from " + where(caller) + ")";
  return s;
}

std::vector<std::string> FirmwareDiagnosis::hang() const {
  const cpu::Hart& hart = soc_.cpu().hart();
  const std::uint32_t mie = hart.readCsr(cpu::csr::kMie).value_or(0);
  const std::uint32_t mip = hart.readCsr(cpu::csr::kMip).value_or(0);
  const std::uint32_t mstatus = hart.readCsr(cpu::csr::kMstatus).value_or(0);
  const InterruptController& intc = soc_.intc();
  accel::Accelerator& acc = soc_.accelerator();
  const bus::RegisterDevice& regs = acc.registers();
  const std::uint32_t irq_enable = peekRegister(regs, accelTop(GLEANMER_ACCEL_IRQ_ENABLE));
  const std::uint32_t irq_status = peekRegister(regs, accelTop(GLEANMER_ACCEL_IRQ_STATUS));
  const std::uint32_t status = peekRegister(regs, accelTop(GLEANMER_ACCEL_STATUS));
  const auto frames_done =
      std::count_if(acc.frames().begin(), acc.frames().end(), [](const accel::AccelFrameRecord& r) {
        return r.kind == accel::AccelFrameRecord::Kind::kFrame;
      });
  io::DepthInput& depth = soc_.depthInput();
  const std::size_t rows = depth.fifo().size();
  const std::size_t capacity = depth.fifo().capacity();
  const std::uint32_t frame = depth.header().frame_index;
  const std::uint32_t done_line = 1u << GLEANMER_INTC_SRC_ACCEL_DONE;

  std::string cause;
  if ((irq_status & GLEANMER_ACCEL_IRQ_DONE) != 0 && (irq_enable & GLEANMER_ACCEL_IRQ_DONE) == 0) {
    cause = fmt::format(
        "the accelerator's DONE interrupt is masked: IRQ_STATUS.DONE is set but IRQ_ENABLE is "
        "0x{:x}, so the interrupt controller never sees the frame end",
        irq_enable);
  } else if ((irq_status & GLEANMER_ACCEL_IRQ_DONE) != 0 && (intc.level() & done_line) != 0 &&
             (intc.pending() & done_line) == 0 && inWfi()) {
    cause =
        "the accelerator's DONE was never acknowledged: IRQ_STATUS.DONE stayed set since an "
        "earlier frame, so its interrupt line stays high and a later frame end raises no new "
        "interrupt (write 1 to IRQ_STATUS.DONE to clear it)";
  } else if (!acc.busy() && rows > 0) {
    cause = fmt::format(
        "START_FRAME was never written for frame {}: the accelerator is idle while the frame's "
        "rows wait in the depth FIFO ({} of {} rows)",
        frame, rows, capacity);
  } else if (depth.frameValid()) {
    cause = fmt::format(
        "frame {}'s header was never acknowledged (the depth input's ACK): the host cannot send "
        "the next frame",
        frame);
  } else if (rows >= capacity) {
    cause = fmt::format("the depth FIFO is full ({} of {} rows) and nothing consumes it", rows,
                        capacity);
  } else if (inWfi() && (mie & mip) == 0) {
    cause =
        fmt::format("the CPU sleeps in WFI and no enabled interrupt is pending (mie 0x{:x})", mie);
  } else if (!inWfi()) {
    cause = "the CPU is still running";
  } else {
    cause = "nothing ended the run";
  }
  std::vector<std::string> out;
  out.push_back("diagnosis: " + cause + "; " + cpuState());
  out.push_back(fmt::format("waiting: cpu: {} at {}, mie 0x{:x}, mip 0x{:x}, mstatus.MIE {}",
                            inWfi() ? "asleep in WFI" : "running", where(hart.pc()), mie, mip,
                            (mstatus >> 3) & 1u));
  out.push_back(fmt::format("waiting: intc: enabled {}, pending {}, lines high {}",
                            sourceNames(intc.enabled()), sourceNames(intc.pending()),
                            sourceNames(intc.level())));
  out.push_back(fmt::format(
      "waiting: accelerator: {}, {} frame{} done, STATUS 0x{:x}, IRQ_ENABLE 0x{:x}, IRQ_STATUS "
      "0x{:x}",
      acc.busy() ? "busy" : "idle", frames_done, frames_done == 1 ? "" : "s", status, irq_enable,
      irq_status));
  const std::string header_state =
      depth.headers() == 0
          ? "no header received"
          : fmt::format("{} header{} received, frame {} {}", depth.headers(),
                        depth.headers() == 1 ? "" : "s", frame,
                        depth.frameValid() ? "announced, not acknowledged" : "acknowledged");
  out.push_back(fmt::format("waiting: depth input: {}, depth FIFO {} of {} rows", header_state,
                            rows, capacity));
  const std::string& fault = soc_.hostFault();
  const std::size_t sent = soc_.hostLink().frames().size();
  out.push_back(fmt::format("waiting: host link: {} frame{} sent{}", sent, sent == 1 ? "" : "s",
                            fault.empty() ? "" : ", its watchdog fired"));
  return out;
}

}  // namespace gleanmer::platform
