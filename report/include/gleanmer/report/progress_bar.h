#pragma once
// ProgressBar: one self-overwriting line on a terminal during long runs (frames done,
// simulated fps, ETA), silent when the stream is not a terminal. Kernel-free: the caller passes
// the work done, the simulated seconds so far and the host seconds so far (the VP measures host
// time; the model never reads a clock).
#include <cstdint>
#include <iosfwd>
#include <string>

namespace gleanmer::report {

class ProgressBar {
 public:
  // `enabled` is usually isatty(fileno(stderr)); `unit` names the work ("frames", "queries").
  ProgressBar(std::ostream& out, bool enabled, std::uint64_t total, std::string unit = "frames");
  // Redraws at most every `min_interval` host seconds (and always on the last item).
  void update(std::uint64_t done, double simulated_seconds, double host_seconds);
  // Ends the line (if anything was drawn).
  void finish();
  // The text of one update, without the carriage return: "[#####     ] 120/601 frames,
  // 331.2 simulated fps, ETA 12 s". Exposed for tests.
  std::string line(std::uint64_t done, double simulated_seconds, double host_seconds) const;
  static bool stderrIsTerminal();

  double min_interval = 0.2;

 private:
  std::ostream& out_;
  bool enabled_;
  std::uint64_t total_;
  std::string unit_;
  double last_draw_ = -1;
  bool drawn_ = false;
};

}  // namespace gleanmer::report
