#pragma once
// Waveforms for GTKWave (`gleanmer-vp run --vcd FILE`).
//   VcdWriter  kernel-free: declares signals (scope, name, width), takes value changes in time
//              order and writes IEEE 1364 VCD text (timescale 1 ps, integer times).
//   VcdTracer  samples probes (functions returning the current value of a model quantity: an
//              engine's busy flag, a FIFO level, an interrupt line, whether the CPU sleeps) at the
//              end of every simulated time step in which anything happened, and records the
//              values that changed. It hooks into the kernel as an sc_trace_file (SystemC calls
//              its cycle() at every time step), so models need no signals or extra events, the
//              trace costs nothing when it is off, and it never changes simulated time.
#include <cstdint>
#include <functional>
#include <memory>
#include <ostream>
#include <string>
#include <systemc>
#include <vector>

#include "gleanmer/output_file/output_file.h"

namespace gleanmer::platform {

class VcdWriter {
 public:
  explicit VcdWriter(std::ostream& out) : out_(out) {}
  // Before the first change. width 1 = a wire, else a vector of `width` bits.
  std::size_t declare(const std::string& scope, const std::string& name, unsigned width);
  // Values of every signal at time `ps` (>= the last time); writes only those that changed
  // (and all of them the first time, as $dumpvars).
  void sample(std::uint64_t ps, const std::vector<std::uint64_t>& values);
  std::size_t signals() const { return signals_.size(); }

 private:
  struct Signal {
    std::string scope, name, id;
    unsigned width;
  };
  void header();
  void value(const Signal& s, std::uint64_t v);

  std::ostream& out_;
  std::vector<Signal> signals_;
  std::vector<std::uint64_t> last_;
  bool started_ = false;
  std::uint64_t last_time_ = 0;
};

class VcdTracer {
 public:
  using Probe = std::function<std::uint64_t()>;
  // The file is written through gleanmer::output_file: whole or absent. The first failed write
  // stops the simulation (sc_stop); close() then throws OutputFileError naming the file.
  explicit VcdTracer(const std::string& path);  // OutputFileError if it cannot be created
  ~VcdTracer();
  VcdTracer(const VcdTracer&) = delete;
  VcdTracer& operator=(const VcdTracer&) = delete;

  // Before sc_start.
  void add(const std::string& scope, const std::string& name, unsigned width, Probe probe);
  // Registers with the kernel (call once, after the probes, before sc_start).
  void start();
  // Samples once more at the final time and finishes the file; OutputFileError if a write
  // failed (the partial file is removed). The destructor closes too, without throwing.
  void close();
  // The same without an exception: false (error() says why) where close() would throw.
  bool tryClose();
  // A write failed during the run (error() is its one-line message naming the file).
  bool failed() const;
  const std::string& error() const;
  // Stops tracing and removes the partial file, without throwing.
  void discard();

 private:
  class Hook;
  void sampleNow();

  std::string path_;
  std::unique_ptr<output_file::OutputFile> file_;
  std::unique_ptr<VcdWriter> writer_;
  std::vector<Probe> probes_;
  std::vector<std::uint64_t> values_;
  std::unique_ptr<Hook> hook_;
  bool started_ = false;
  bool closed_ = false;
  std::uint64_t pending_time_ = 0;
  bool pending_ = false;
};

}  // namespace gleanmer::platform
