#include "gleanmer/platform/vcd.h"

#include <stdexcept>

namespace gleanmer::platform {

// ---------------------------------------------------------------------------------------------
// VcdWriter
// ---------------------------------------------------------------------------------------------

std::size_t VcdWriter::declare(const std::string& scope, const std::string& name, unsigned width) {
  if (started_)
    throw std::logic_error("VCD: signal '" + name + "' declared after the first sample");
  // Identifier codes: printable ASCII 33..126, shortest first.
  std::size_t n = signals_.size();
  std::string id;
  do {
    id.push_back(static_cast<char>(33 + n % 94));
    n /= 94;
  } while (n-- > 0);
  signals_.push_back(Signal{scope, name, id, width == 0 ? 1u : width});
  return signals_.size() - 1;
}

void VcdWriter::header() {
  out_ << "$version gleanmer-vp $end\n$timescale 1 ps $end\n";
  std::string scope;
  bool open = false;
  for (const Signal& s : signals_) {
    if (!open || s.scope != scope) {
      if (open) out_ << "$upscope $end\n";
      out_ << "$scope module " << s.scope << " $end\n";
      scope = s.scope;
      open = true;
    }
    out_ << "$var wire " << s.width << ' ' << s.id << ' ' << s.name << " $end\n";
  }
  if (open) out_ << "$upscope $end\n";
  out_ << "$enddefinitions $end\n";
}

void VcdWriter::value(const Signal& s, std::uint64_t v) {
  if (s.width == 1) {
    out_ << (v != 0 ? '1' : '0') << s.id << '\n';
    return;
  }
  out_ << 'b';
  bool any = false;
  for (int bit = static_cast<int>(s.width) - 1; bit >= 0; --bit) {
    const bool one = bit < 64 && ((v >> bit) & 1u) != 0;
    if (one) any = true;
    if (any) out_ << (one ? '1' : '0');
  }
  if (!any) out_ << '0';
  out_ << ' ' << s.id << '\n';
}

void VcdWriter::sample(std::uint64_t ps, const std::vector<std::uint64_t>& values) {
  if (values.size() != signals_.size()) throw std::logic_error("VCD: sample of the wrong size");
  if (!started_) {
    header();
    out_ << "#" << ps << "\n$dumpvars\n";
    for (std::size_t i = 0; i < signals_.size(); ++i)
      value(signals_[i], values[i]);
    out_ << "$end\n";
    last_ = values;
    last_time_ = ps;
    started_ = true;
    return;
  }
  bool stamped = false;
  for (std::size_t i = 0; i < signals_.size(); ++i) {
    if (values[i] == last_[i]) continue;
    if (!stamped) {
      if (ps > last_time_) out_ << '#' << ps << '\n';
      last_time_ = ps > last_time_ ? ps : last_time_;
      stamped = true;
    }
    value(signals_[i], values[i]);
    last_[i] = values[i];
  }
}

// ---------------------------------------------------------------------------------------------
// VcdTracer: an sc_trace_file whose cycle() the kernel calls at every time step.
// ---------------------------------------------------------------------------------------------

class VcdTracer::Hook : public sc_core::sc_trace_file {
 public:
  explicit Hook(VcdTracer& owner) : owner_(owner) {}
  // Nothing is traced through the SystemC interface.
#define GLEANMER_NO_TRACE_A(tp) \
  void trace(const tp&, const std::string&) override {}
#define GLEANMER_NO_TRACE_B(tp) \
  void trace(const tp&, const std::string&, int) override {}
  GLEANMER_NO_TRACE_A(sc_core::sc_event)
  GLEANMER_NO_TRACE_A(sc_core::sc_time)
  GLEANMER_NO_TRACE_A(bool)
  GLEANMER_NO_TRACE_A(sc_dt::sc_bit)
  GLEANMER_NO_TRACE_A(sc_dt::sc_logic)
  GLEANMER_NO_TRACE_B(unsigned char)
  GLEANMER_NO_TRACE_B(unsigned short)
  GLEANMER_NO_TRACE_B(unsigned int)
  GLEANMER_NO_TRACE_B(unsigned long)
  GLEANMER_NO_TRACE_B(char)
  GLEANMER_NO_TRACE_B(short)
  GLEANMER_NO_TRACE_B(int)
  GLEANMER_NO_TRACE_B(long)
  GLEANMER_NO_TRACE_B(sc_dt::int64)
  GLEANMER_NO_TRACE_B(sc_dt::uint64)
  GLEANMER_NO_TRACE_A(float)
  GLEANMER_NO_TRACE_A(double)
  GLEANMER_NO_TRACE_A(sc_dt::sc_int_base)
  GLEANMER_NO_TRACE_A(sc_dt::sc_uint_base)
  GLEANMER_NO_TRACE_A(sc_dt::sc_signed)
  GLEANMER_NO_TRACE_A(sc_dt::sc_unsigned)
  GLEANMER_NO_TRACE_A(sc_dt::sc_fxval)
  GLEANMER_NO_TRACE_A(sc_dt::sc_fxval_fast)
  GLEANMER_NO_TRACE_A(sc_dt::sc_fxnum)
  GLEANMER_NO_TRACE_A(sc_dt::sc_fxnum_fast)
  GLEANMER_NO_TRACE_A(sc_dt::sc_bv_base)
  GLEANMER_NO_TRACE_A(sc_dt::sc_lv_base)
#undef GLEANMER_NO_TRACE_A
#undef GLEANMER_NO_TRACE_B
  void trace(const unsigned int&, const std::string&, const char**) override {}
  void write_comment(const std::string&) override {}
  void set_time_unit(double, sc_core::sc_time_unit) override {}

 protected:
  void cycle(bool /*delta_cycle*/) override {
    owner_.sampleNow();
  }

 private:
  VcdTracer& owner_;
};

VcdTracer::VcdTracer(const std::string& path)
    : path_(path), file_(std::make_unique<output_file::OutputFile>(path)) {
  // A waveform that cannot be written is not worth the rest of the run.
  file_->onFailure([] {
    if (sc_core::sc_is_running()) sc_core::sc_stop();
  });
  writer_ = std::make_unique<VcdWriter>(file_->stream());
}

VcdTracer::~VcdTracer() {
  // Destroyed while unwinding or after a failed close(): the partial file is already gone.
  (void)tryClose();
}

void VcdTracer::add(const std::string& scope, const std::string& name, unsigned width,
                    Probe probe) {
  writer_->declare(scope, name, width);
  probes_.push_back(std::move(probe));
}

void VcdTracer::start() {
  if (started_) return;
  started_ = true;
  values_.assign(probes_.size(), 0);
  hook_ = std::make_unique<Hook>(*this);
  sc_core::sc_get_curr_simcontext()->add_trace_file(hook_.get());
}

void VcdTracer::sampleNow() {
  // Called one or more times per time step (delta cycles): the last call of a time step wins.
  const std::uint64_t now = sc_core::sc_time_stamp().value();
  if (pending_ && now != pending_time_) writer_->sample(pending_time_, values_);
  for (std::size_t i = 0; i < probes_.size(); ++i)
    values_[i] = probes_[i]();
  pending_time_ = now;
  pending_ = true;
}

void VcdTracer::close() {
  if (!tryClose()) throw output_file::OutputFileError(file_->error());
}

bool VcdTracer::tryClose() {
  if (closed_) return !file_->failed();
  closed_ = true;
  if (started_) {
    sampleNow();
    writer_->sample(pending_time_, values_);
    sc_core::sc_get_curr_simcontext()->remove_trace_file(hook_.get());
  }
  return file_->tryCommit();
}

bool VcdTracer::failed() const {
  return file_->failed();
}

const std::string& VcdTracer::error() const {
  return file_->error();
}

void VcdTracer::discard() {
  if (closed_) return;
  closed_ = true;
  if (started_) sc_core::sc_get_curr_simcontext()->remove_trace_file(hook_.get());
  file_->discard();
}

}  // namespace gleanmer::platform
