#include "gleanmer/accel/accelerator.h"

#include <algorithm>
#include <bit>
#include <cmath>

#include "gleanmer/gmmap/errors.h"
#include "gleanmer/gmmap/gaussian.h"
#include "gleanmer/gmmap/record_codec.h"
#include "gleanmer/io_regs.h"

namespace gleanmer::accel {

using bus::RegisterAccess;
using Register = bus::RegisterDevice::Register;

namespace {

constexpr unsigned kTop = GLEANMER_ACCEL_PAGE_TOP;

float asFloat(std::uint32_t bits) {
  return std::bit_cast<float>(bits);
}

// A frame's record takes the decoder's counters of that frame.
void takeDecoderCounters(AccelFrameRecord& rec, const DecoderFrameCounters& d) {
  rec.frame_index = d.frame_index;
  rec.decode = d.decode;
  rec.stall_in_cycles = d.stall_in_cycles;
  rec.stall_out_cycles = d.stall_out_cycles;
}

}  // namespace

const char* accelPhaseName(AccelPhase p) {
  return p == AccelPhase::kQuery ? "query" : "construction";
}

Accelerator::Accelerator(sc_core::sc_module_name name, const bus::Clock& bus_clock,
                         const AcceleratorConfig& config, io::DepthFifo& depth_input,
                         io::QueryFifo* query_in, io::ResultFifo* query_out)
    : sc_module(name),
      bus_clock_(bus_clock),
      config_(config),
      clock_(std::string(this->name()) + ".clock", config.construction_hz) {
  build(depth_input, query_in, query_out);
}

void Accelerator::build(io::DepthFifo& depth_input, io::QueryFifo* query_in,
                        io::ResultFifo* query_out) {
  const AcceleratorConfig& config = config_;
  const std::string n = this->name();
  regs_ = std::make_unique<AccelRegisterBlock>("regs", bus_clock_, config.register_latency_cycles);
  decoder_out_ =
      std::make_unique<PointFifo>(n + ".decoder_out", clock_, config.decoder_out_fifo_rows);
  ss_out_ = std::make_unique<SegmentFifo>(n + ".ss_out", clock_, config.ss_out_fifo_rows);
  sf_out_ = std::make_unique<ClusterFifo>(n + ".sf_out", clock_, config.sf_out_fifo_entries);
  fgbg_out_ = std::make_unique<FusionFifo>(n + ".fgbg_out", clock_, config.fgbg_out_fifo_entries);
  gm_jobs_ = std::make_unique<GmJobFifo>(n + ".gm_jobs", clock_, config.gm_job_fifo_entries);
  if (query_in == nullptr) {
    own_query_in_ = std::make_unique<io::QueryFifo>(n + ".query_in", clock_, 1);
    query_in = own_query_in_.get();
  }
  if (query_out == nullptr) {
    own_query_out_ = std::make_unique<io::ResultFifo>(n + ".query_out", clock_, 1);
    query_out = own_query_out_.get();
  }
  AccelRegisterBlock* r = regs_.get();
  decoder_ = std::make_unique<DepthDecoderEngine>("decoder", clock_, r, config.decoder, depth_input,
                                                  *decoder_out_);
  ss_ = std::make_unique<SsEngine>("ss", clock_, r, config.ss, *decoder_out_, *ss_out_);
  sf_ = std::make_unique<SfEngine>("sf", clock_, r, config.sf, *ss_out_, *sf_out_);
  fgbg_ = std::make_unique<FgbgEngine>("fgbg", clock_, r, config.fgbg, *sf_out_, *fgbg_out_);
  FusionEngineConfig fusion = config.fusion;
  fusion.frame_buffers = config.frame_pipeline_depth;
  fusion_ = std::make_unique<FusionEngine>("fusion", clock_, r, fusion, *fgbg_out_, *gm_jobs_);
  gm_ = std::make_unique<GaussianManagementEngine>("gm", clock_, r, config.gm, *gm_jobs_);
  // The regression unit loads Gaussian records of the chip's number format.
  RegressionEngineConfig regression = config.regression;
  regression.cost.gaussian_record_bytes = gmmap::gaussianRecordBytes(config.options.number_format);
  regression_ = std::make_unique<RegressionEngine>("regression", clock_, r, regression, *query_in,
                                                   *query_out, *gm_jobs_);
  for (const auto& e : engines())
    const_cast<Engine*>(e.second)->setHost(this);

  // --- Top page ---
  AccelRegisterBlock& reg = *regs_;
  reg.addReadOnly(kTop, GLEANMER_ACCEL_ID, "ID", [] { return GLEANMER_ACCEL_ID_VALUE; });
  reg.addReadOnly(kTop, GLEANMER_ACCEL_VERSION, "VERSION",
                  [] { return GLEANMER_ACCEL_VERSION_VALUE; });
  reg.addPageRegister(
      kTop, GLEANMER_ACCEL_CONTROL,
      Register{"CONTROL", RegisterAccess::kWriteOnly, nullptr,
               [this](std::uint32_t v) { return control(v); }, nullptr, bus::kWidth4});
  reg.addReadOnly(kTop, GLEANMER_ACCEL_STATUS, "STATUS", [this] { return status(); });
  reg.addPageRegister(
      kTop, GLEANMER_ACCEL_IRQ_ENABLE,
      Register{"IRQ_ENABLE", RegisterAccess::kReadWrite, [this] { return irq_enable_; },
               [this](std::uint32_t v) {
                 if ((v & ~(GLEANMER_ACCEL_IRQ_DONE | GLEANMER_ACCEL_IRQ_ERROR)) != 0) {
                   return false;
                 }
                 irq_enable_ = v;
                 updateLines();
                 return true;
               },
               nullptr, bus::kWidth4});
  reg.addPageRegister(
      kTop, GLEANMER_ACCEL_IRQ_STATUS,
      Register{"IRQ_STATUS", RegisterAccess::kReadWrite, [this] { return irq_status_; },
               [this](std::uint32_t v) {  // write 1 to clear
                 irq_status_ &= ~v;
                 updateLines();
                 return true;
               },
               nullptr, bus::kWidth4});
  reg.addReadOnly(kTop, GLEANMER_ACCEL_ERROR_INFO, "ERROR_INFO", [this] { return error_info_; });
  reg.addReadOnly(kTop, GLEANMER_ACCEL_FRAME_INDEX, "FRAME_INDEX", [this] { return frame_index_; });
  reg.addReadOnly(kTop, GLEANMER_ACCEL_FRAMES_DONE, "FRAMES_DONE", [this] { return frames_done_; });
  reg.addReadOnly(kTop, GLEANMER_ACCEL_OPTIONS, "OPTIONS", [this] {
    const AcceleratorOptions& o = config_.options;
    std::uint32_t v = 0;
    if (o.number_format == gmmap::NumberFormat::kFloat19) v |= GLEANMER_ACCEL_OPTIONS_FLOAT19;
    if (o.free_bases == gmmap::FreeBasesMethod::kOccupiedGaussians)
      v |= GLEANMER_ACCEL_OPTIONS_FGBG_GAUSS;
    if (o.slope == gmmap::SlopeMode::kApproximate) v |= GLEANMER_ACCEL_OPTIONS_SLOPE_APPROX;
    if (config_.gm.cache.capacity_bytes != 0) v |= GLEANMER_ACCEL_OPTIONS_CACHE;
    return v;
  });
  reg.addReadOnly(kTop, GLEANMER_ACCEL_PHASE, "PHASE",
                  [this] { return static_cast<std::uint32_t>(phase_); });
  reg.addCounter(kTop, GLEANMER_ACCEL_FRAME_CYCLES, "FRAME_CYCLES",
                 [this] { return last_.cycles; });
  reg.addCounter(kTop, GLEANMER_ACCEL_FRAME_PIXELS, "FRAME_PIXELS",
                 [this] { return last_.decode.pixels; });
  reg.addCounter(kTop, GLEANMER_ACCEL_FRAME_VALID, "FRAME_VALID",
                 [this] { return last_.decode.valid_pixels; });
  reg.addCounter(kTop, GLEANMER_ACCEL_FRAME_NO_RETURN, "FRAME_NO_RETURN",
                 [this] { return last_.decode.invalid_zero; });
  reg.addCounter(kTop, GLEANMER_ACCEL_FRAME_TOO_FAR, "FRAME_TOO_FAR",
                 [this] { return last_.decode.invalid_far; });
  reg.addCounter(kTop, GLEANMER_ACCEL_FRAME_ROWS, "FRAME_ROWS",
                 [this] { return last_.decode.rows; });
  reg.addCounter(kTop, GLEANMER_ACCEL_FRAME_STALL_IN, "FRAME_STALL_IN",
                 [this] { return last_.stall_in_cycles; });
  reg.addCounter(kTop, GLEANMER_ACCEL_FRAME_STALL_OUT, "FRAME_STALL_OUT",
                 [this] { return last_.stall_out_cycles; });
  for (std::uint32_t i = 0; i < GLEANMER_ACCEL_POSE_WORDS; ++i) {
    addTopRegister(GLEANMER_ACCEL_POSE + 4 * i, "POSE", &pose_[i]);
  }
  addTopRegister(GLEANMER_ACCEL_WIDTH, "WIDTH", &width_);
  addTopRegister(GLEANMER_ACCEL_HEIGHT, "HEIGHT", &height_);
  addTopRegister(GLEANMER_ACCEL_FX, "FX", &fx_);
  addTopRegister(GLEANMER_ACCEL_FY, "FY", &fy_);
  addTopRegister(GLEANMER_ACCEL_CX, "CX", &cx_);
  addTopRegister(GLEANMER_ACCEL_CY, "CY", &cy_);
  addTopRegister(GLEANMER_ACCEL_DEPTH_SCALE, "DEPTH_SCALE", &depth_scale_);
  addTopRegister(GLEANMER_ACCEL_MAX_DEPTH, "MAX_DEPTH", &max_depth_);
  for (std::uint32_t i = 0; i < GLEANMER_THR_COUNT; ++i) {
    addTopRegister(GLEANMER_ACCEL_THRESHOLDS + 4 * i, "THRESHOLD", &thresholds_[i]);
  }
}

Accelerator::~Accelerator() = default;

void Accelerator::addTopRegister(std::uint32_t offset, const char* name, std::uint32_t* storage) {
  regs_->addPageRegister(kTop, offset,
                         Register{name, RegisterAccess::kReadWrite, [storage] { return *storage; },
                                  [storage](std::uint32_t v) {
                                    *storage = v;
                                    return true;
                                  },
                                  nullptr, bus::kWidth4});
}

bool Accelerator::readyForFrame() const {
  return !busy_ && in_flight_.size() < std::max<std::uint32_t>(config_.frame_pipeline_depth, 1);
}

std::uint32_t Accelerator::status() const {
  std::uint32_t s = 0;
  if (busy()) s |= GLEANMER_ACCEL_STATUS_BUSY;
  if (readyForFrame()) s |= GLEANMER_ACCEL_STATUS_READY;
  if (done_) s |= GLEANMER_ACCEL_STATUS_DONE;
  if (error_code_ != 0) s |= GLEANMER_ACCEL_STATUS_ERROR;
  s |= (error_code_ & GLEANMER_ACCEL_STATUS_ERROR_MASK) << GLEANMER_ACCEL_STATUS_ERROR_SHIFT;
  s |= (error_page_ & GLEANMER_ACCEL_STATUS_PAGE_MASK) << GLEANMER_ACCEL_STATUS_PAGE_SHIFT;
  return s;
}

void Accelerator::updateLines() {
  done_line_.set((irq_status_ & irq_enable_ & GLEANMER_ACCEL_IRQ_DONE) != 0);
  error_line_.set((irq_status_ & irq_enable_ & GLEANMER_ACCEL_IRQ_ERROR) != 0);
}

bool Accelerator::control(std::uint32_t value) {
  constexpr std::uint32_t kKnown = GLEANMER_ACCEL_CONTROL_START_FRAME |
                                   GLEANMER_ACCEL_CONTROL_START_QUERY |
                                   GLEANMER_ACCEL_CONTROL_RESET | GLEANMER_ACCEL_CONTROL_FLUSH;
  if ((value & ~kKnown) != 0 || std::popcount(value) != 1) return false;  // one command a write
  if ((value & GLEANMER_ACCEL_CONTROL_START_FRAME) != 0) {
    return readyForFrame() && startFrame();  // refused while every frame slot is taken
  }
  // A flush only needs the map: frames an error cancelled may still stream through.
  const bool only_cancelled = std::all_of(in_flight_.begin(), in_flight_.end(),
                                          [](const InFlightFrame& f) { return f.cancelled(); });
  if ((value & GLEANMER_ACCEL_CONTROL_FLUSH) != 0 && !busy_ && only_cancelled) {
    return startFlush();
  }
  if (busy()) return false;  // refused while a frame, a query phase or a flush is in flight
  if ((value & GLEANMER_ACCEL_CONTROL_RESET) != 0) {
    done_ = false;
    error_code_ = error_page_ = error_info_ = 0;
    irq_status_ = 0;
    frames_done_ = 0;
    last_ = AccelFrameRecord{};
    last_frame_end_ = clock_.now();
    decoder_out_->clear();
    ss_out_->clear();
    sf_out_->clear();
    fgbg_out_->clear();
    ss_->reset();
    sf_->reset();
    fgbg_->reset();
    fusion_->reset();
    regression_->reset();
    gm_->discardMap();
    updateLines();
    return true;
  }
  if ((value & GLEANMER_ACCEL_CONTROL_START_QUERY) != 0) return startQuery();
  return startFlush();
}

void Accelerator::snapshotPhase() {
  const auto list = engines();
  const std::uint64_t now = clock_.now();
  for (std::size_t e = 0; e < list.size(); ++e) {
    for (std::size_t st = 0; st < kEngineStates; ++st) {
      const std::uint64_t c = list[e].second->cycles(static_cast<EngineState>(st));
      phase_res_[static_cast<std::size_t>(phase_)][e][st] += c - open_res_[e][st];
      open_res_[e][st] = c;
    }
  }
  phase_cycles_[static_cast<std::size_t>(phase_)] += now - open_cycle_;
  open_cycle_ = now;
}

void Accelerator::switchPhase(AccelPhase p) {
  if (p == phase_) return;
  snapshotPhase();
  if (phase_observer_) phase_observer_(phase_);
  // Only while idle: every engine waits on a FIFO, none in a timed wait.
  clock_.setFrequencyHz(p == AccelPhase::kQuery ? config_.query_hz : config_.construction_hz);
  phase_ = p;
}

std::uint64_t Accelerator::phaseResidency(AccelPhase p, std::size_t engine,
                                          EngineState state) const {
  const auto list = engines();
  if (engine >= list.size()) return 0;
  const std::size_t st = static_cast<std::size_t>(state);
  std::uint64_t c = phase_res_[static_cast<std::size_t>(p)][engine][st];
  if (p == phase_) c += list[engine].second->cycles(state) - open_res_[engine][st];
  return c;
}

std::uint64_t Accelerator::phaseCycles(AccelPhase p) const {
  std::uint64_t c = phase_cycles_[static_cast<std::size_t>(p)];
  if (p == phase_) c += clock_.now() - open_cycle_;
  return c;
}

std::vector<std::pair<const char*, const Engine*>> Accelerator::engines() const {
  return {{"depth_decoder", decoder_.get()},
          {"ss", ss_.get()},
          {"sf", sf_.get()},
          {"fgbg", fgbg_.get()},
          {"fusion", fusion_.get()},
          {"rtree", gm_.get()},
          {"regression", regression_.get()}};
}

bool Accelerator::startFrame() {
  switchPhase(AccelPhase::kConstruction);  // frames in flight: already there
  done_ = false;
  error_code_ = error_page_ = error_info_ = 0;
  AccelFrameRecord rec;
  rec.start_cycle = clock_.now();
  // Check the configuration; the first bad register is named in ERROR_INFO.
  auto finite_positive = [](std::uint32_t bits) {
    const float f = asFloat(bits);
    return std::isfinite(f) && f > 0.0f;
  };
  std::uint32_t bad = ~0u;
  if (width_ < 1 || width_ > GLEANMER_DEPTH_MAX_WIDTH) {
    bad = GLEANMER_ACCEL_WIDTH;
  } else if (height_ < 1 || height_ > GLEANMER_DEPTH_MAX_HEIGHT) {
    bad = GLEANMER_ACCEL_HEIGHT;
  } else if (!finite_positive(fx_)) {
    bad = GLEANMER_ACCEL_FX;
  } else if (!finite_positive(fy_)) {
    bad = GLEANMER_ACCEL_FY;
  } else if (!std::isfinite(asFloat(cx_))) {
    bad = GLEANMER_ACCEL_CX;
  } else if (!std::isfinite(asFloat(cy_))) {
    bad = GLEANMER_ACCEL_CY;
  } else if (!finite_positive(depth_scale_)) {
    bad = GLEANMER_ACCEL_DEPTH_SCALE;
  } else if (!finite_positive(max_depth_)) {
    bad = GLEANMER_ACCEL_MAX_DEPTH;
  }
  if (bad != ~0u) {
    failFrame(rec, decoder_->frameCounters(), GLEANMER_ACCEL_ERR_BAD_CONFIG, kTop, bad);
    return true;  // the write is legal; the frame fails with a status
  }
  auto setup = std::make_shared<FrameSetup>();
  FrameConfig& cfg = setup->config;
  cfg.intrinsics.width = static_cast<int>(width_);
  cfg.intrinsics.height = static_cast<int>(height_);
  cfg.intrinsics.fx = asFloat(fx_);
  cfg.intrinsics.fy = asFloat(fy_);
  cfg.intrinsics.cx = asFloat(cx_);
  cfg.intrinsics.cy = asFloat(cy_);
  cfg.depth_scale = asFloat(depth_scale_);
  cfg.max_depth = asFloat(max_depth_);
  cfg.pose = pose_;
  cfg.thresholds = thresholds_;
  setup->params = frameParams(cfg, config_.options);
  setup->pose = framePose(cfg);
  try {
    gmmap::validateParams(setup->params);
  } catch (const gmmap::InputError&) {
    failFrame(rec, decoder_->frameCounters(), GLEANMER_ACCEL_ERR_BAD_CONFIG, kTop,
              GLEANMER_ACCEL_THRESHOLDS);
    return true;
  }
  try {
    gmmap::validatePose(setup->pose, "pose");
  } catch (const gmmap::InputError&) {
    failFrame(rec, decoder_->frameCounters(), GLEANMER_ACCEL_ERR_BAD_CONFIG, kTop,
              GLEANMER_ACCEL_POSE);
    return true;
  }
  // The kernels are rebuilt only when what they are built from changes.
  const bool same = last_setup_ && last_setup_->config.thresholds == cfg.thresholds &&
                    last_setup_->config.max_depth == cfg.max_depth &&
                    last_setup_->config.intrinsics.width == cfg.intrinsics.width &&
                    last_setup_->config.intrinsics.height == cfg.intrinsics.height &&
                    last_setup_->config.intrinsics.fx == cfg.intrinsics.fx &&
                    last_setup_->config.intrinsics.fy == cfg.intrinsics.fy &&
                    last_setup_->config.intrinsics.cx == cfg.intrinsics.cx &&
                    last_setup_->config.intrinsics.cy == cfg.intrinsics.cy;
  if (!same) ++kernel_epoch_;
  setup->kernel_epoch = kernel_epoch_;
  last_setup_ = setup;
  in_flight_.push_back(InFlightFrame{setup, rec});
  decoder_->start(cfg, setup);
  return true;
}

bool Accelerator::startQuery() {
  done_ = false;
  error_code_ = error_page_ = error_info_ = 0;
  switchPhase(AccelPhase::kQuery);
  current_ = AccelFrameRecord{};
  current_.kind = AccelFrameRecord::Kind::kQuery;
  current_.start_cycle = clock_.now();
  if (!gm_->hasMap()) {
    finish(GLEANMER_ACCEL_ERR_NO_MAP, GLEANMER_ACCEL_PAGE_REGRESSION, 0);
    return true;
  }
  if (regression_->count() == 0) {
    finish(0, kTop, 0);
    return true;
  }
  busy_ = true;
  regression_->start();
  return true;
}

bool Accelerator::startFlush() {
  auto job = std::make_shared<GmJob>();
  job->kind = GmJob::Kind::kFlush;
  job->done = [this](const GmJobPtr& j) {
    if (j->error != 0) {
      finish(j->error, GLEANMER_ACCEL_PAGE_GMGMT, j->error_info);
    } else {
      finish(0, kTop, 0);
    }
  };
  if (!gm_jobs_->tryPush(job)) return false;
  switchPhase(AccelPhase::kConstruction);  // flushes run at the construction corner
  done_ = false;
  error_code_ = error_page_ = error_info_ = 0;
  current_ = AccelFrameRecord{};
  current_.kind = AccelFrameRecord::Kind::kFlush;
  current_.start_cycle = clock_.now();
  busy_ = true;
  return true;
}

void Accelerator::finish(std::uint32_t error, unsigned page, std::uint32_t info) {
  busy_ = false;
  current_.end_cycle = clock_.now();
  current_.cycles = current_.latency_cycles = current_.end_cycle - current_.start_cycle;
  if (current_.kind == AccelFrameRecord::Kind::kQuery) {
    current_.frame_index = static_cast<std::uint32_t>(regression_->phase().coordinates);
  }
  close(current_, error, page, info);
}

void Accelerator::close(AccelFrameRecord& rec, std::uint32_t error, unsigned page,
                        std::uint32_t info) {
  if (rec.kind == AccelFrameRecord::Kind::kFrame) {
    rec.end_cycle = clock_.now();
    rec.latency_cycles = rec.end_cycle - rec.start_cycle;
    rec.cycles = rec.end_cycle - std::max(rec.start_cycle, last_frame_end_);
    last_frame_end_ = rec.end_cycle;
  }
  if (gm_->hasMap()) {
    rec.map_occupied = gm_->map().occupiedCount();
    rec.map_free = gm_->map().freeCount();
    rec.map_high_water = gm_->map().store().highWaterBytes();
  }
  rec.error = error;
  last_ = rec;
  frames_.push_back(rec);
  if (observer_) observer_(frames_.back());
  if (error == 0) {
    done_ = true;
    if (rec.kind == AccelFrameRecord::Kind::kFrame) frames_done_++;
    irq_status_ |= GLEANMER_ACCEL_IRQ_DONE;
  } else {
    error_code_ = error;
    error_page_ = page;
    error_info_ = info;
    irq_status_ |= GLEANMER_ACCEL_IRQ_ERROR;
  }
  updateLines();
}

void Accelerator::failFrame(AccelFrameRecord rec, const DecoderFrameCounters& d,
                            std::uint32_t error, unsigned page, std::uint32_t info) {
  for (const InFlightFrame& f : in_flight_)
    f.setup->progress->cancelled = true;
  takeDecoderCounters(rec, d);
  frame_index_ = d.frame_index;
  close(rec, error, page, info);
}

void Accelerator::engineError(unsigned page, std::uint32_t code, std::uint32_t info) {
  if (busy_) {  // a query phase or a flush
    finish(code, page, info);
    return;
  }
  if (in_flight_.empty()) return;
  // The decoder's errors are of the frame it decodes; the map's (fusion, Gaussian management)
  // of the oldest frame, the one being fused.
  auto it = in_flight_.begin();
  if (page == GLEANMER_ACCEL_PAGE_DECODER) {
    it = std::find_if(in_flight_.begin(), in_flight_.end(), [this](const InFlightFrame& f) {
      return f.setup == decoder_->currentSetup();
    });
    if (it == in_flight_.end()) it = in_flight_.begin();
  }
  const InFlightFrame failed = *it;
  in_flight_.erase(it);
  if (failed.cancelled()) return;  // already ended by an earlier error
  // The decoder's counters: of the frame it decodes (its own errors) or of the frame fused.
  failFrame(failed.record,
            page == GLEANMER_ACCEL_PAGE_DECODER ? decoder_->frameCounters()
                                                : failed.setup->progress->decoded,
            code, page, info);
}

void Accelerator::engineFrameDone(unsigned /*page*/, std::uint32_t frame_index) {
  if (busy_) {  // the regression unit's end of a query phase
    finish(0, kTop, 0);
    return;
  }
  if (in_flight_.empty()) return;
  const InFlightFrame f = in_flight_.front();  // frames are fused in order
  in_flight_.pop_front();
  if (f.cancelled()) {  // its fusion had begun before the error: committed, counted, not signalled
    frames_done_++;
    return;
  }
  AccelFrameRecord rec = f.record;
  takeDecoderCounters(rec, f.setup->progress->decoded);
  frame_index_ = frame_index;
  close(rec, 0, kTop, 0);
}

void Accelerator::engineFrameDropped(unsigned /*page*/) {
  if (!in_flight_.empty() && in_flight_.front().cancelled()) in_flight_.pop_front();
}

void Accelerator::forEachActivity(
    const std::function<void(const char*, const char*, std::uint64_t)>& f) const {
  const gmmap::DecodeCounters& t = decoder_->totals();
  f("depth_decoder", "pixel_decoded", t.pixels);
  f("depth_decoder", "point_backprojected", t.valid_pixels);
}

}  // namespace gleanmer::accel
