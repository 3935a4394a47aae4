#include "gleanmer/cpu/clint.h"

#include <cstring>
#include <limits>

namespace gleanmer::cpu {

Clint::Clint(sc_core::sc_module_name name, const bus::Clock& timebase, const bus::Clock& bus_clock,
             const ClintConfig& config)
    : sc_module(name),
      socket("socket"),
      timer_irq("timer_irq"),
      software_irq("software_irq"),
      timebase_(timebase),
      bus_clock_(bus_clock),
      config_(config) {
  socket.register_b_transport(this, &Clint::b_transport);
  socket.register_transport_dbg(this, &Clint::transport_dbg);
  SC_HAS_PROCESS(Clint);
  SC_METHOD(updateOutputs);
}

std::uint64_t Clint::mtimeAt(const sc_core::sc_time& t) const {
  return t.value() / timebase_.period().value() + mtime_offset_;
}

std::optional<sc_core::sc_time> Clint::timerCrossing(const sc_core::sc_time& from) const {
  const std::uint64_t now_mtime = mtimeAt(from);
  if (now_mtime >= mtimecmp_) return from;
  const std::uint64_t ticks_needed = mtimecmp_ - now_mtime;
  const std::uint64_t period = timebase_.period().value();
  const std::uint64_t tick_now = from.value() / period;
  const std::uint64_t max_ticks = std::numeric_limits<std::uint64_t>::max() / period;
  if (ticks_needed > max_ticks - tick_now) return std::nullopt;
  return sc_core::sc_time::from_value((tick_now + ticks_needed) * period);
}

bool Clint::readRegister(std::uint64_t offset, unsigned size, const sc_core::sc_time& at,
                         std::uint64_t& value) const {
  const auto reg64 = [&](std::uint64_t base, std::uint64_t v) {
    if (size == 8 && offset == base) {
      value = v;
      return true;
    }
    if (size == 4 && offset == base) {
      value = v & 0xFFFFFFFFu;
      return true;
    }
    if (size == 4 && offset == base + 4) {
      value = v >> 32;
      return true;
    }
    return false;
  };
  if (size == 4 && offset == kClintMsip) {
    value = msip_ ? 1u : 0u;
    return true;
  }
  return reg64(kClintMtimecmp, mtimecmp_) || reg64(kClintMtime, mtimeAt(at));
}

bool Clint::writeRegister(std::uint64_t offset, unsigned size, const sc_core::sc_time& at,
                          std::uint64_t value) {
  const auto merge = [&](std::uint64_t base, std::uint64_t old, std::uint64_t& out) {
    if (size == 8 && offset == base) {
      out = value;
      return true;
    }
    if (size == 4 && offset == base) {
      out = (old & 0xFFFFFFFF00000000ull) | (value & 0xFFFFFFFFu);
      return true;
    }
    if (size == 4 && offset == base + 4) {
      out = (old & 0xFFFFFFFFu) | (value << 32);
      return true;
    }
    return false;
  };
  if (size == 4 && offset == kClintMsip) {
    msip_ = (value & 1u) != 0;
    return true;
  }
  std::uint64_t v = 0;
  if (merge(kClintMtimecmp, mtimecmp_, v)) {
    mtimecmp_ = v;
    return true;
  }
  if (merge(kClintMtime, mtimeAt(at), v)) {
    mtime_offset_ = v - at.value() / timebase_.period().value();
    return true;
  }
  return false;
}

void Clint::b_transport(tlm::tlm_generic_payload& gp, sc_core::sc_time& delay) {
  ++accesses_;
  const unsigned size = gp.get_data_length();
  const std::uint64_t offset = gp.get_address();
  const sc_core::sc_time at = sc_core::sc_time_stamp() + delay;  // when the access arrives
  delay += bus_clock_.cycles(config_.access_latency_cycles);
  if ((size != 4 && size != 8) || gp.get_byte_enable_ptr() != nullptr ||
      gp.get_streaming_width() < size || (offset & (size - 1)) != 0) {
    gp.set_response_status(tlm::TLM_GENERIC_ERROR_RESPONSE);
    return;
  }
  std::uint64_t value = 0;
  bool ok = false;
  if (gp.is_read()) {
    ok = readRegister(offset, size, at, value);
    if (ok) std::memcpy(gp.get_data_ptr(), &value, size);
  } else if (gp.is_write()) {
    std::memcpy(&value, gp.get_data_ptr(), size);
    ok = writeRegister(offset, size, at, value);
    if (ok) {
      ++generation_;
      changed_.notify();
    }
  }
  gp.set_response_status(ok ? tlm::TLM_OK_RESPONSE : tlm::TLM_GENERIC_ERROR_RESPONSE);
}

unsigned int Clint::transport_dbg(tlm::tlm_generic_payload& gp) {
  // A debugger's access: the same registers and side effects as b_transport (a write moves the
  // timer or sets msip at the current time), no latency, not counted as an access.
  const unsigned size = gp.get_data_length();
  const std::uint64_t offset = gp.get_address();
  if ((size != 4 && size != 8) || (offset & (size - 1)) != 0) return 0;
  std::uint64_t value = 0;
  if (gp.is_read()) {
    if (!readRegister(offset, size, sc_core::sc_time_stamp(), value)) return 0;
    std::memcpy(gp.get_data_ptr(), &value, size);
    return size;
  }
  if (!gp.is_write()) return 0;
  std::memcpy(&value, gp.get_data_ptr(), size);
  if (!writeRegister(offset, size, sc_core::sc_time_stamp(), value)) return 0;
  ++generation_;
  changed_.notify();
  return size;
}

void Clint::updateOutputs() {
  const sc_core::sc_time now = sc_core::sc_time_stamp();
  timer_irq.write(timerPendingAt(now));
  software_irq.write(msip_);
  const std::optional<sc_core::sc_time> crossing = timerCrossing(now);
  if (crossing && *crossing > now) {
    next_trigger(*crossing - now, changed_);
  } else {
    next_trigger(changed_);
  }
}

}  // namespace gleanmer::cpu
