#include "gleanmer/core/clock.h"

#include <cmath>
#include <stdexcept>

namespace gleanmer::bus {

Clock::Clock(std::string name, double frequency_hz) : name_(std::move(name)) {
  setFrequencyHz(frequency_hz);
}

void Clock::setFrequencyHz(double frequency_hz) {
  if (!(frequency_hz > 0.0) || !std::isfinite(frequency_hz)) {
    throw std::invalid_argument("clock '" + name_ + "': frequency must be a positive number of Hz");
  }
  const double period_s = 1.0 / frequency_hz;
  const double resolution_s = sc_core::sc_get_time_resolution().to_seconds();
  const double units = period_s / resolution_s;
  const double rounded = std::round(units);
  if (rounded < 1.0 || std::fabs(units - rounded) > 1e-6 * rounded) {
    throw std::invalid_argument("clock '" + name_ + "': period of " + std::to_string(frequency_hz) +
                                " Hz is not a whole number of time-resolution units");
  }
  if (frequency_hz_ > 0.0) {
    // Retiming: the cycles so far keep the old period; edges from now on start here.
    const sc_core::sc_time t = sc_core::sc_time_stamp();
    epoch_cycles_ = cycleAt(t);
    epoch_time_ = t;
  }
  frequency_hz_ = frequency_hz;
  period_ = sc_core::sc_get_time_resolution() * rounded;
}

std::uint64_t Clock::cyclesIn(const sc_core::sc_time& t) const {
  return static_cast<std::uint64_t>(t.value() / period_.value());
}

std::uint64_t Clock::cycleAt(const sc_core::sc_time& t) const {
  if (t <= epoch_time_) return epoch_cycles_;
  return epoch_cycles_ + (t.value() - epoch_time_.value()) / period_.value();
}

sc_core::sc_time Clock::untilEdge(const sc_core::sc_time& t) const {
  if (t <= epoch_time_) return epoch_time_ - t;
  const auto rem = (t.value() - epoch_time_.value()) % period_.value();
  return rem == 0 ? sc_core::SC_ZERO_TIME : period_ - sc_core::sc_time::from_value(rem);
}

}  // namespace gleanmer::bus
