#pragma once
// A clock domain: the only place where cycles become simulated time. Every model takes its
// latencies in cycles and converts them through the Clock of its domain, so that changing a
// frequency (a DVFS corner, a config value) retimes everything consistently and no model code
// contains nanoseconds.

#include <cstdint>
#include <string>
#include <systemc>

namespace gleanmer::bus {

class Clock {
 public:
  // frequency_hz must be positive and give a period that is a whole number of SystemC time
  // resolution units (1 ps by default): 125 MHz = 8000 ps, 250 MHz = 4000 ps.
  Clock(std::string name, double frequency_hz);

  const std::string& name() const { return name_; }
  double frequencyHz() const { return frequency_hz_; }
  // Changes the frequency (e.g. switching corner between construction and query). The cycle
  // count is continuous: cycles before the change keep their old period, edges after it are
  // aligned to the time of the change (now() and untilEdge() count from there).
  void setFrequencyHz(double frequency_hz);

  const sc_core::sc_time& period() const { return period_; }
  sc_core::sc_time cycles(std::uint64_t n) const { return period_ * static_cast<double>(n); }
  // Whole cycles contained in t (rounded down).
  std::uint64_t cyclesIn(const sc_core::sc_time& t) const;
  // Cycles elapsed since time zero at the current time stamp (periods before a frequency change
  // count with the period they had).
  std::uint64_t now() const { return cycleAt(sc_core::sc_time_stamp()); }
  // Cycle index at time t (t at or after the last frequency change).
  std::uint64_t cycleAt(const sc_core::sc_time& t) const;
  // Time from t up to the next rising edge at or after t.
  sc_core::sc_time untilEdge(const sc_core::sc_time& t) const;

 private:
  std::string name_;
  double frequency_hz_ = 0.0;
  sc_core::sc_time period_;
  sc_core::sc_time epoch_time_ = sc_core::SC_ZERO_TIME;  // time of the last frequency change
  std::uint64_t epoch_cycles_ = 0;                      // cycles elapsed at that time
};

}  // namespace gleanmer::bus
