#include "gleanmer/cpu/cpu_core.h"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cstring>
#include <stdexcept>

#include "gleanmer/cpu/clint.h"

namespace gleanmer::cpu {

namespace {

// While the debugger is attached or a wall-clock limit is set, a sleeping CPU wakes up this
// often (simulated time) to look at the host: this never changes the cycles charged.
const sc_core::sc_time kHostPollInterval(1, sc_core::SC_MS);
// Runs of the hart between looks at the host clock / debugger socket.
constexpr unsigned kHostPollEvery = 256;

std::string hex(std::uint64_t v) {
  char buf[24];
  std::snprintf(buf, sizeof(buf), "0x%llx", static_cast<unsigned long long>(v));
  return buf;
}

}  // namespace

sc_core::sc_time CpuCore::QuantumKeeper::compute_local_quantum() {
  // Sync points at multiples of the CPU's own quantum (not the global quantum), tracked
  // incrementally: a division only when time jumped over several quanta (sleep).
  const std::uint64_t q = quantum_.value();
  if (q == 0) return sc_core::SC_ZERO_TIME;
  const std::uint64_t now = sc_core::sc_time_stamp().value();
  if (next_boundary_ <= now) {
    next_boundary_ += q;
    if (next_boundary_ <= now) next_boundary_ = (now / q + 1) * q;
  }
  return sc_core::sc_time::from_value(next_boundary_ - now);
}

CpuCore::CpuCore(sc_core::sc_module_name name, const bus::Clock& clock, const CpuConfig& config)
    : sc_module(name),
      socket("socket"),
      irq_external("irq_external"),
      irq_timer("irq_timer"),
      irq_software("irq_software"),
      clock_(clock),
      config_(config) {
  config_.validate();
  MemoryInterface& bus_view = *this;  // private base: converted here, where it is accessible
  hart_ = std::make_unique<Hart>(config_.timing, bus_view, config_.hart_id, config_.reset_pc);
  hart_->setMisalignedMode(config_.misaligned);
  hart_->configurePmp(config_.pmp.entries, config_.pmp.granularity);
  socket.register_invalidate_direct_mem_ptr(this, &CpuCore::invalidate_direct_mem_ptr);
  gp_.set_extension(&bus_wait_);
  period_ps_ = clock_.period().value();
  SC_HAS_PROCESS(CpuCore);
  SC_THREAD(run);
  set_stack_size(1u << 20);  // the hart, a bus transaction and the gdb stub run on this stack
  SC_METHOD(irqMethod);
  sensitive << irq_external << irq_timer << irq_software;
  dont_initialize();
}

CpuCore::~CpuCore() {
  gp_.clear_extension(&bus_wait_);
}

// ---------------------------------------------------------------------------------------------
// Set-up
// ---------------------------------------------------------------------------------------------

void CpuCore::addMemoryRegion(std::uint64_t base, std::uint64_t size) {
  if (size == 0 || base + size > (std::uint64_t{1} << 32)) {
    throw std::invalid_argument(std::string(name()) + ": memory region [" + hex(base) + ", " +
                                hex(base + size) + ") is not inside the 32-bit address space");
  }
  memory_regions_.emplace_back(base, size);
  hart_->addMemoryRegion(static_cast<std::uint32_t>(base), size);
}

void CpuCore::connectClint(const Clint& clint) {
  clint_ = &clint;
}

void CpuCore::setTohostAddress(std::uint32_t addr) {
  tohost_ = addr;
  hart_->setTohostAddress(addr);
}

void CpuCore::setResetPc(std::uint32_t pc) {
  config_.reset_pc = pc & ~1u;
  hart_->setPc(config_.reset_pc);
}

void CpuCore::enableGdb(int tcp_port) {
  gdb_ = std::make_unique<GdbServer>(tcp_port);
  hart_->setEbreakToDebugger(true);
}

int CpuCore::gdbPort() const {
  return gdb_ ? gdb_->port() : -1;
}

std::vector<LoadTarget> CpuCore::debugLoadTargets() {
  std::vector<LoadTarget> targets;
  for (const auto& [base, size] : memory_regions_) {
    targets.push_back(LoadTarget{
        "memory [" + hex(base) + ", " + hex(base + size) + ")", base, size,
        [this](std::uint64_t addr, const std::uint8_t* data, std::size_t len) {
          if (debugWrite(static_cast<std::uint32_t>(addr), data, len) != len) {
            throw std::runtime_error(std::string(name()) + ": debug write of " +
                                     std::to_string(len) + " bytes at " + hex(addr) + " failed");
          }
        }});
  }
  return targets;
}

// ---------------------------------------------------------------------------------------------
// Time
// ---------------------------------------------------------------------------------------------

sc_core::sc_time CpuCore::timeOf(std::uint64_t cycle) const {
  return sc_core::sc_time::from_value(psOf(cycle));
}

std::uint64_t CpuCore::cycleAtOrAfterPs(std::uint64_t ps) const {
  if (ps <= base_ps_) return base_cycle_;
  return base_cycle_ + (ps - base_ps_ + period_ps_ - 1) / period_ps_;
}

std::uint64_t CpuCore::cycleAtOrAfter(const sc_core::sc_time& t) const {
  return cycleAtOrAfterPs(t.value());
}

void CpuCore::refreshTimer() {
  // The CLINT's crossing is an absolute time that only moves when software writes a CLINT
  // register, so it is converted to a CPU cycle once per write (generation).
  if (clint_ == nullptr || clint_->generation() == clint_generation_) return;
  clint_generation_ = clint_->generation();
  const std::optional<sc_core::sc_time> crossing = clint_->timerCrossing(timeOf(hart_->cycle()));
  timer_cycle_ = crossing ? cycleAtOrAfter(*crossing) : kNever;
}

void CpuCore::refreshSyncPoint() {
  // Sync points are multiples of the quantum (quantum_cycles CPU periods), so moving on by one
  // quantum moves the sync cycle by exactly quantum_cycles: no division on the common path.
  const std::uint64_t nsp = qk_.nextSyncPoint().value();
  if (nsp == next_sync_ps_ + period_ps_ * config_.quantum_cycles && next_sync_ps_ != 0) {
    next_sync_cycle_ += config_.quantum_cycles;
  } else {
    next_sync_cycle_ = cycleAtOrAfterPs(nsp);
  }
  next_sync_ps_ = nsp;
}

std::uint32_t CpuCore::latencyCycles(const sc_core::sc_time& latency) const {
  const std::uint64_t c = (latency.value() + period_ps_ - 1) / period_ps_;
  return static_cast<std::uint32_t>(std::min<std::uint64_t>(c, 0xFFFFFFFFu));
}

void CpuCore::rebase() {
  // Keep the mapping exact across a frequency change of the CPU clock (DVFS): times up to now
  // used the old period, the following cycles use the new one. Latencies converted with the
  // old period (DMI windows, decoded fetch costs) are dropped.
  if (clock_.period().value() != period_ps_) {
    base_ps_ = psOf(hart_->cycle());
    base_cycle_ = hart_->cycle();
    period_ps_ = clock_.period().value();
    qk_.setQuantum(sc_core::sc_time::from_value(period_ps_ * config_.quantum_cycles));
    hart_->clearDmi();
    hart_->flushCodeCache();
    clint_generation_ = kNever;  // recompute the timer crossing in cycles
    next_sync_ps_ = 0;           // and the sync cycle
  }
}

void CpuCore::bookDmiAccesses() {
  // Other masters only run while this thread waits, so booking the last DMI access of each
  // direction before every wait is what the same accesses through b_transport would have left
  // on the channels (decision 0049).
  if (dmi_booking_ == nullptr) return;
  std::uint64_t c = 0;
  std::uint32_t a = 0;
  for (const bool write : {false, true}) {
    if (hart_->takeLastDmiAccess(write, c, a) && c >= base_cycle_) {
      dmi_booking_->bookDmiAccess(dmi_master_, write, a, timeOf(c));
    }
  }
  // And how many there were, so that the bus statistics do not depend on DMI.
  hart_->takeDmiTraffic([this](const DmiTraffic& t) {
    for (std::uint64_t length = 1; length < t.accesses.size(); ++length) {
      if (t.accesses[length] != 0) {
        dmi_booking_->countDmiAccesses(dmi_master_, t.write, t.base, length, t.accesses[length]);
      }
    }
  });
}

void CpuCore::syncTo(std::uint64_t cycle) {
  bookDmiAccesses();
  const std::uint64_t target = psOf(cycle);
  const std::uint64_t now = sc_core::sc_time_stamp().value();
  if (target > now) {
    qk_.set(sc_core::sc_time::from_value(target - now));
    qk_.sync();
  } else {
    qk_.reset();
  }
  ++syncs_;
  base_ps_ = target;
  base_cycle_ = cycle;
  rebase();
  refreshSyncPoint();
}

std::uint64_t CpuCore::limitCycle() {
  refreshTimer();
  const std::uint64_t now = hart_->cycle();
  std::uint64_t limit = std::max(now + 1, next_sync_cycle_);
  if (timer_cycle_ > now) limit = std::min(limit, timer_cycle_);
  if (config_.max_cycles != 0) limit = std::min(limit, std::max(now + 1, config_.max_cycles));
  if (config_.cycle_budget != 0) limit = std::min(limit, std::max(now + 1, config_.cycle_budget));
  return limit;
}

// ---------------------------------------------------------------------------------------------
// Interrupts and sleep
// ---------------------------------------------------------------------------------------------

void CpuCore::irqMethod() {
  wake_event_.notify();
}

void CpuCore::updateInterruptLines() {
  std::uint32_t bits = 0;
  if (irq_external.read()) bits |= irq::kMeip;
  if (clint_ != nullptr) {
    // Exact state at the CPU's own (local) time; the CLINT's signals lag by the run-ahead.
    refreshTimer();
    if (hart_->cycle() >= timer_cycle_) bits |= irq::kMtip;
    if (clint_->softwarePending()) bits |= irq::kMsip;
  } else {
    if (irq_timer.read()) bits |= irq::kMtip;
    if (irq_software.read()) bits |= irq::kMsip;
  }
  hart_->setInterruptLines(bits);
}

void CpuCore::sleep() {
  syncTo(hart_->cycle());
  asleep_ = true;
  while (stop_reason_ == StopReason::kNone) {
    updateInterruptLines();
    if (hart_->wakeupPending()) break;
    const std::uint64_t c = hart_->cycle();
    if (cyclesExhausted(c)) break;
    std::optional<std::uint64_t> deadline;
    refreshTimer();
    if (clint_ != nullptr && timer_cycle_ != kNever && timer_cycle_ > c) deadline = timer_cycle_;
    if (config_.max_cycles != 0)
      deadline = std::min(deadline.value_or(config_.max_cycles), config_.max_cycles);
    if (gdb_ != nullptr || config_.max_seconds > 0.0) {
      const std::uint64_t poll = cycleAtOrAfter(timeOf(c) + kHostPollInterval);
      deadline = std::min(deadline.value_or(poll), poll);
    }
    if (deadline) {
      sc_core::wait(timeOf(*deadline) - sc_core::sc_time_stamp(), wake_event_);
    } else {
      sc_core::wait(wake_event_);
    }
    // Time slept, up to the next CPU clock edge.
    const std::uint64_t now_cycle = std::max(c, cycleAtOrAfter(sc_core::sc_time_stamp()));
    hart_->addSleepCycles(now_cycle - c);
    base_ps_ = psOf(now_cycle);
    base_cycle_ = now_cycle;
    qk_.reset();
    rebase();
    refreshSyncPoint();
    if (!checkWallClock()) break;
    if (gdb_ != nullptr && gdb_->connected() && gdb_->interruptRequested()) {
      asleep_ = false;
      debuggerStop(kGdbSigInt, false);
      asleep_ = true;
    }
  }
  stopped_in_wfi_ = !hart_->wakeupPending();
  asleep_ = false;
}

// ---------------------------------------------------------------------------------------------
// Run loop
// ---------------------------------------------------------------------------------------------

void CpuCore::requestStop(StopReason why, int exit_code) {
  if (stop_reason_ != StopReason::kNone) return;
  stop_reason_ = why;
  exit_code_ = exit_code;
  hart_->requestBreak();
  if (sc_core::sc_is_running()) wake_event_.notify(sc_core::SC_ZERO_TIME);
}

void CpuCore::stop(StopReason why, int code) {
  requestStop(why, code);
}

bool CpuCore::cyclesExhausted(std::uint64_t cycle) {
  if (config_.max_cycles != 0 && cycle >= config_.max_cycles) {
    stop(StopReason::kMaxCycles, 0);
    return true;
  }
  if (config_.cycle_budget != 0 && cycle >= config_.cycle_budget) {
    budget_reached_ = true;
    stop(StopReason::kMaxCycles, 0);
    return true;
  }
  return false;
}

bool CpuCore::checkWallClock() {
  if (config_.max_seconds <= 0.0) return true;
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start_).count();
  if (elapsed < config_.max_seconds) return true;
  stop(StopReason::kMaxSeconds, 0);
  return false;
}

bool CpuCore::pollDebugger() {
  return gdb_ != nullptr && gdb_->connected() && gdb_->interruptRequested();
}

void CpuCore::run() {
  wall_start_ = std::chrono::steady_clock::now();
  period_ps_ = clock_.period().value();
  base_ps_ = sc_core::sc_time_stamp().value();
  base_cycle_ = hart_->cycle();
  qk_.setQuantum(sc_core::sc_time::from_value(period_ps_ * config_.quantum_cycles));
  qk_.reset();
  refreshSyncPoint();

  if (gdb_ != nullptr) {
    spdlog::info("{}: waiting for gdb on 127.0.0.1:{}", name(), gdb_->port());
    gdb_->waitForConnection();
    spdlog::info("{}: gdb connected", name());
    debuggerStop(kGdbSigTrap, false, false);  // gdb asks with '?'
  }

  unsigned poll_countdown = kHostPollEvery;
  while (stop_reason_ == StopReason::kNone) {
    updateInterruptLines();
    HartExit e;
    if (!trace_sink_ || hart_->cycle() >= trace_end_) {
      e = hart_->run(limitCycle());
    } else if (hart_->cycle() < trace_start_) {
      e = hart_->run(std::min(limitCycle(), trace_start_));
    } else {
      e = tracedStep();
    }
    switch (e) {
      case HartExit::kLimit:
      case HartExit::kBreak:
        break;
      case HartExit::kWfi:
        sleep();
        break;
      case HartExit::kTohost:
        stop(StopReason::kTohost, static_cast<int>(hart_->tohostValue() >> 1));
        break;
      case HartExit::kBreakpoint:
        debuggerStop(kGdbSigTrap, true);
        break;
      case HartExit::kWatchpoint:
        watch_stop_ = true;
        debuggerStop(kGdbSigTrap, false);
        break;
      case HartExit::kEbreak:
        ebreak_stop_ = true;
        ebreak_resume_pc_ = hart_->pc();
        debuggerStop(kGdbSigTrap, false);
        break;
      case HartExit::kFatal:
        fatal_ = hart_->fatalMessage();
        if (gdb_ != nullptr && gdb_->connected()) {
          debuggerStop(kGdbSigSegv, false);
        } else {
          stop(hart_->runaway() ? StopReason::kRunaway : StopReason::kFatal, 0);
        }
        break;
    }
    if (stop_reason_ != StopReason::kNone) break;
    const std::uint64_t c = hart_->cycle();
    if (cyclesExhausted(c)) break;
    if (c >= next_sync_cycle_ || sync_after_device_) {
      sync_after_device_ = false;
      syncTo(c);
    }
    if ((gdb_ != nullptr || config_.max_seconds > 0.0) && --poll_countdown == 0) {
      poll_countdown = kHostPollEvery;
      if (!checkWallClock()) break;
      if (pollDebugger()) debuggerStop(kGdbSigInt, false);
    }
  }

  if ((stop_reason_ == StopReason::kFatal || stop_reason_ == StopReason::kRunaway) &&
      fatal_.empty())
    fatal_ = hart_->fatalMessage();
  syncTo(hart_->cycle());
  if (gdb_ != nullptr && gdb_->connected()) gdb_->reportExit(exit_code_);
  sc_core::sc_stop();
}

HartExit CpuCore::tracedStep() {
  TracedInstruction t;
  t.cycle = hart_->cycle();
  t.pc = hart_->pc();
  std::uint8_t bytes[4] = {0, 0, 0, 0};
  debugRead(t.pc, bytes, 2);
  t.encoding = static_cast<std::uint32_t>(bytes[0] | (bytes[1] << 8));
  if (instructionLength(static_cast<std::uint16_t>(t.encoding)) == 4) {
    debugRead(t.pc + 2, bytes + 2, 2);
    t.encoding |=
        static_cast<std::uint32_t>(bytes[2] << 16) | (static_cast<std::uint32_t>(bytes[3]) << 24);
  }
  std::uint32_t before[32];
  for (unsigned r = 0; r < 32; ++r)
    before[r] = hart_->reg(r);
  const std::uint64_t instret = hart_->instret();
  const HartExit e = hart_->step();
  t.next_pc = hart_->pc();
  t.retired = hart_->instret() != instret;
  for (unsigned r = 1; r < 32; ++r) {
    if (hart_->reg(r) != before[r]) t.written.emplace_back(r, hart_->reg(r));
  }
  // A breakpoint or ebreak stop has not executed its instruction: nothing to report yet.
  if (e != HartExit::kBreakpoint && e != HartExit::kEbreak) trace_sink_(t);
  return e;
}

const CpuStats& CpuCore::stats() const {
  stats_ = hart_->stats();
  stats_.device_accesses = device_accesses_;
  stats_.syncs = syncs_;
  return stats_;
}

// ---------------------------------------------------------------------------------------------
// Debugger
// ---------------------------------------------------------------------------------------------

void CpuCore::debuggerStop(int signal, bool breakpoint, bool report) {
  if (gdb_ == nullptr || !gdb_->connected()) {
    stop(StopReason::kGdbDetach, 0);
    return;
  }
  syncTo(hart_->cycle());
  if (report && watch_stop_) {
    gdb_->reportWatchpoint(hart_->watchHit());
  } else if (report) {
    gdb_->reportStop(signal, breakpoint);
  }
  watch_stop_ = false;
  for (;;) {
    bool has_addr = false;
    std::uint32_t addr = 0;
    const GdbAction action = gdb_->serve(*this, has_addr, addr);
    if (action == GdbAction::kKill) {
      stop(StopReason::kGdbDetach, 0);
      return;
    }
    if (action == GdbAction::kDetach) {
      hart_->clearBreakpoints();
      hart_->clearWatchpoints();
      hart_->setEbreakToDebugger(false);
      return;
    }
    if (has_addr) hart_->setPc(addr);
    if (ebreak_stop_ && hart_->pc() == ebreak_resume_pc_) {
      // Resuming from the program's own ebreak: continue after it, as a debugger would.
      std::uint8_t low[2] = {0, 0};
      debugRead(hart_->pc(), low, 2);
      hart_->setPc(hart_->pc() +
                   instructionLength(static_cast<std::uint16_t>(low[0] | (low[1] << 8))));
    }
    ebreak_stop_ = false;
    hart_->resumeOverBreakpoint();
    if (action == GdbAction::kContinue) return;
    // Single step.
    updateInterruptLines();
    const HartExit e = hart_->step();
    if (e == HartExit::kWfi) sleep();
    if (e == HartExit::kTohost) {
      stop(StopReason::kTohost, static_cast<int>(hart_->tohostValue() >> 1));
    }
    if (stop_reason_ != StopReason::kNone) return;
    int sig = kGdbSigTrap;
    if (e == HartExit::kEbreak) {
      ebreak_stop_ = true;
      ebreak_resume_pc_ = hart_->pc();
    } else if (e == HartExit::kFatal) {
      fatal_ = hart_->fatalMessage();
      sig = kGdbSigSegv;
    }
    syncTo(hart_->cycle());
    if (e == HartExit::kWatchpoint) {
      gdb_->reportWatchpoint(hart_->watchHit());
    } else {
      gdb_->reportStop(sig, e == HartExit::kBreakpoint);
    }
  }
}

bool CpuCore::readRegister(unsigned regno, std::uint32_t& value) {
  if (regno < 32) {
    value = hart_->reg(regno);
    return true;
  }
  if (regno == 32) {
    value = hart_->pc();
    return true;
  }
  if (regno >= 65 && regno < 65 + 4096) {
    const auto v = hart_->readCsr(static_cast<std::uint16_t>(regno - 65));
    if (!v) return false;
    value = *v;
    return true;
  }
  return false;
}

bool CpuCore::writeRegister(unsigned regno, std::uint32_t value) {
  if (regno < 32) {
    hart_->setReg(regno, value);
    return true;
  }
  if (regno == 32) {
    hart_->setPc(value);
    return true;
  }
  if (regno >= 65 && regno < 65 + 4096) {
    return hart_->writeCsr(static_cast<std::uint16_t>(regno - 65), value);
  }
  return false;
}

std::size_t CpuCore::readMemory(std::uint32_t addr, std::uint8_t* data, std::size_t len) {
  return debugRead(addr, data, len);
}

std::size_t CpuCore::writeMemory(std::uint32_t addr, const std::uint8_t* data, std::size_t len) {
  return debugWrite(addr, data, len);
}

void CpuCore::setBreakpoint(std::uint32_t addr, bool insert) {
  if (insert) {
    hart_->addBreakpoint(addr);
  } else {
    hart_->removeBreakpoint(addr);
  }
}

bool CpuCore::setWatchpoint(WatchKind kind, std::uint32_t addr, std::uint32_t len, bool insert) {
  if (insert) {
    hart_->addWatchpoint(addr, len, kind);
    return true;
  }
  return hart_->removeWatchpoint(addr, len, kind);
}

std::string CpuCore::monitor(const std::string& command) {
  if (command == "help") {
    return "Gleanmer VP monitor commands:\n"
           "  cycles           CPU cycle, simulated time and retired instructions\n" +
           monitor_help_;
  }
  if (command == "cycles") {
    // The debugger stops with the CPU synchronised: its cycle is the SoC's time.
    return fmt::format("cycles {} time {} instructions {}\n", hart_->cycle(),
                       sc_core::sc_time_stamp().to_string(), hart_->instret());
  }
  if (monitor_handler_) {
    if (auto text = monitor_handler_(command)) return *text;
  }
  return "unknown monitor command '" + command + "' (try 'monitor help')\n";
}

// ---------------------------------------------------------------------------------------------
// Bus
// ---------------------------------------------------------------------------------------------

bool CpuCore::isMemory(std::uint32_t addr, unsigned size) const {
  for (const auto& [base, len] : memory_regions_) {
    if (addr >= base && std::uint64_t{addr} + size <= base + len) return true;
  }
  return false;
}

void CpuCore::requestDmi(std::uint32_t addr, bool write) {
  for (const auto& [lo, hi] : dmi_refused_) {
    if (addr >= lo && addr <= hi) return;
  }
  const auto region = std::find_if(memory_regions_.begin(), memory_regions_.end(), [&](auto& r) {
    return addr >= r.first && addr - r.first < r.second;
  });
  if (region == memory_regions_.end()) return;
  tlm::tlm_generic_payload gp;
  gp.set_command(write ? tlm::TLM_WRITE_COMMAND : tlm::TLM_READ_COMMAND);
  gp.set_address(addr);
  bus::DmiBookingExtension booking;  // the router says where to book DMI accesses
  gp.set_extension(&booking);
  tlm::tlm_dmi dmi;
  const bool granted = socket->get_direct_mem_ptr(gp, dmi);
  gp.clear_extension(&booking);
  if (granted && booking.booking != nullptr) {
    dmi_booking_ = booking.booking;
    dmi_master_ = booking.master;
  }
  const std::uint64_t lo = std::max<std::uint64_t>(dmi.get_start_address(), region->first);
  const std::uint64_t hi =
      std::min<std::uint64_t>(dmi.get_end_address(), region->first + region->second - 1);
  if (!granted || dmi.get_dmi_ptr() == nullptr || lo > hi || addr < lo || addr > hi) {
    // Remember the range the target refused (the router refuses a single address while another
    // master shares the channel, decision 0049), or the whole region if it named none.
    if (!granted && lo <= hi && addr >= lo && addr <= hi) {
      dmi_refused_.emplace_back(lo, hi);
    } else {
      dmi_refused_.emplace_back(region->first, region->first + region->second - 1);
    }
    return;
  }
  DmiRegion r;
  r.base = static_cast<std::uint32_t>(lo);
  r.size = hi - lo + 1;
  r.host = dmi.get_dmi_ptr() + (lo - dmi.get_start_address());
  r.readable = dmi.is_read_allowed();
  r.writable = dmi.is_write_allowed();
  r.read_latency_cycles = latencyCycles(dmi.get_read_latency());
  r.write_latency_cycles = latencyCycles(dmi.get_write_latency());
  hart_->addDmiRegion(r);
}

void CpuCore::invalidate_direct_mem_ptr(sc_dt::uint64 start, sc_dt::uint64 end) {
  hart_->invalidateDmi(start, end);
  std::erase_if(dmi_refused_, [&](const auto& r) { return r.first <= end && start <= r.second; });
}

BusResult CpuCore::transport(tlm::tlm_command cmd, std::uint32_t addr, unsigned size,
                             std::uint32_t& value, std::uint64_t cycle, unsigned lanes,
                             AccessType type) {
  const bool device = !isMemory(addr, size);
  bookDmiAccesses();  // b_transport may wait: other masters must see them first
  if (device) {
    syncTo(cycle);
    ++device_accesses_;
  }
  std::uint8_t buf[4] = {0, 0, 0, 0};
  if (cmd == tlm::TLM_WRITE_COMMAND) std::memcpy(buf, &value, size);
  gp_.set_command(cmd);
  gp_.set_address(addr);
  gp_.set_data_ptr(buf);
  gp_.set_data_length(size);
  gp_.set_streaming_width(size);
  std::uint8_t be[4] = {0, 0, 0, 0};
  if (lanes != 0) {
    for (unsigned i = 0; i < 4; ++i)
      be[i] = (lanes & (1u << i)) ? TLM_BYTE_ENABLED : TLM_BYTE_DISABLED;
    gp_.set_byte_enable_ptr(be);
    gp_.set_byte_enable_length(4);
  } else {
    gp_.set_byte_enable_ptr(nullptr);
    gp_.set_byte_enable_length(0);
  }
  gp_.set_dmi_allowed(false);
  gp_.set_response_status(tlm::TLM_INCOMPLETE_RESPONSE);
  const sc_core::sc_time now = sc_core::sc_time_stamp();
  const std::uint64_t at = psOf(cycle);
  sc_core::sc_time delay = (!device && at > now.value())
                               ? sc_core::sc_time::from_value(at - now.value())
                               : sc_core::SC_ZERO_TIME;
  const sc_core::sc_time issued = now + delay;
  bus_wait_.wait = sc_core::SC_ZERO_TIME;
  socket->b_transport(gp_, delay);
  const sc_core::sc_time done = sc_core::sc_time_stamp() + delay;
  BusResult result;
  result.ok = gp_.is_response_ok();
  if (!result.ok && bus_error_observer_) {
    BusErrorEvent e;
    e.pc = hart_->pc();
    e.address = addr;
    e.size = size;
    e.lanes = lanes;
    e.type = cmd == tlm::TLM_WRITE_COMMAND ? AccessType::kStore : type;
    e.store_value = cmd == tlm::TLM_WRITE_COMMAND ? value : 0;
    e.response = gp_.get_response_status();
    e.cycle = cycle;
    bus_error_observer_(e);
  }
  const sc_core::sc_time took = done > issued ? done - issued : sc_core::SC_ZERO_TIME;
  result.latency_cycles = latencyCycles(took);
  if (bus_wait_.wait != sc_core::SC_ZERO_TIME) {
    // The router's wait for other masters (decision 0049): the uncontended latency is the rest.
    const sc_core::sc_time uncontended =
        took > bus_wait_.wait ? took - bus_wait_.wait : sc_core::SC_ZERO_TIME;
    result.wait_cycles = result.latency_cycles - latencyCycles(uncontended);
  }
  if (cmd == tlm::TLM_READ_COMMAND) {
    value = 0;
    if (result.ok) std::memcpy(&value, buf, size);
    if (lanes != 0) {
      for (unsigned i = 0; i < 4; ++i) {
        if ((lanes & (1u << i)) == 0) value &= ~(0xFFu << (8 * i));
      }
    }
  }
  gp_.set_byte_enable_ptr(nullptr);
  gp_.set_byte_enable_length(0);
  if (device) {
    sc_core::wait(sc_core::SC_ZERO_TIME);  // let the device's interrupt lines settle
    updateInterruptLines();
    hart_->requestBreak();  // re-plan the run (a timer may have been reprogrammed)
    // Resume synchronised at the end of this instruction: whatever the access started (an
    // engine's bus traffic) runs at its own time before the CPU books anything later, as with a
    // quantum of one cycle (decision 0049).
    sync_after_device_ = true;
  } else if (config_.dmi && result.ok && gp_.is_dmi_allowed()) {
    requestDmi(addr, cmd == tlm::TLM_WRITE_COMMAND);
  }
  return result;
}

BusResult CpuCore::read(std::uint32_t addr, unsigned size, std::uint32_t& value, AccessType type,
                        std::uint64_t cycle) {
  return transport(tlm::TLM_READ_COMMAND, addr, size, value, cycle, 0, type);
}

BusResult CpuCore::write(std::uint32_t addr, unsigned size, std::uint32_t value,
                         std::uint64_t cycle) {
  return transport(tlm::TLM_WRITE_COMMAND, addr, size, value, cycle);
}

BusResult CpuCore::readLanes(std::uint32_t word_addr, unsigned lanes, std::uint32_t& value,
                             std::uint64_t cycle) {
  return transport(tlm::TLM_READ_COMMAND, word_addr, 4, value, cycle, lanes & 0xFu);
}

BusResult CpuCore::writeLanes(std::uint32_t word_addr, unsigned lanes, std::uint32_t value,
                              std::uint64_t cycle) {
  return transport(tlm::TLM_WRITE_COMMAND, word_addr, 4, value, cycle, lanes & 0xFu);
}

std::size_t CpuCore::debugRead(std::uint32_t addr, std::uint8_t* data, std::size_t len) {
  tlm::tlm_generic_payload gp;
  gp.set_command(tlm::TLM_READ_COMMAND);
  gp.set_address(addr);
  gp.set_data_ptr(data);
  gp.set_data_length(static_cast<unsigned>(len));
  gp.set_streaming_width(static_cast<unsigned>(len));
  return socket->transport_dbg(gp);
}

std::size_t CpuCore::debugWrite(std::uint32_t addr, const std::uint8_t* data, std::size_t len) {
  tlm::tlm_generic_payload gp;
  gp.set_command(tlm::TLM_WRITE_COMMAND);
  gp.set_address(addr);
  gp.set_data_ptr(const_cast<std::uint8_t*>(data));
  gp.set_data_length(static_cast<unsigned>(len));
  gp.set_streaming_width(static_cast<unsigned>(len));
  const unsigned n = socket->transport_dbg(gp);
  if (n != 0) hart_->invalidateCode(addr, n);
  return n;
}

}  // namespace gleanmer::cpu
