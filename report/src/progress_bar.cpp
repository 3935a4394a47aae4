#include "gleanmer/report/progress_bar.h"

#include <unistd.h>

#include <cstdio>
#include <ostream>

namespace gleanmer::report {

ProgressBar::ProgressBar(std::ostream& out, bool enabled, std::uint64_t total, std::string unit)
    : out_(out), enabled_(enabled), total_(total), unit_(std::move(unit)) {}

bool ProgressBar::stderrIsTerminal() {
  return ::isatty(STDERR_FILENO) == 1;
}

std::string ProgressBar::line(std::uint64_t done, double sim_s, double host_s) const {
  constexpr int kWidth = 20;
  const double frac = total_ ? static_cast<double>(done) / static_cast<double>(total_) : 0.0;
  const int fill = static_cast<int>(frac * kWidth + 1e-9);
  std::string bar(static_cast<std::size_t>(fill), '#');
  bar.resize(kWidth, ' ');
  char buf[160];
  const double rate = sim_s > 0 ? static_cast<double>(done) / sim_s : 0;
  std::string eta = "-";
  if (done > 0 && host_s > 0 && total_ >= done) {
    char e[32];
    std::snprintf(e, sizeof e, "%.0f s",
                  host_s / static_cast<double>(done) * static_cast<double>(total_ - done));
    eta = e;
  }
  std::snprintf(buf, sizeof buf, "[%s] %llu/%llu %s, %.1f simulated %s/s, ETA %s", bar.c_str(),
                static_cast<unsigned long long>(done), static_cast<unsigned long long>(total_),
                unit_.c_str(), rate, unit_.c_str(), eta.c_str());
  return buf;
}

void ProgressBar::update(std::uint64_t done, double sim_s, double host_s) {
  if (!enabled_) return;
  const bool last = done >= total_;
  if (!last && last_draw_ >= 0 && host_s - last_draw_ < min_interval) return;
  last_draw_ = host_s;
  out_ << '\r' << line(done, sim_s, host_s) << "\x1b[K" << std::flush;
  drawn_ = true;
}

void ProgressBar::finish() {
  if (enabled_ && drawn_) out_ << '\n' << std::flush;
  drawn_ = false;
}

}  // namespace gleanmer::report
