#include "gleanmer/accel/ss_engine.h"

namespace gleanmer::accel {

SsEngine::SsEngine(sc_core::sc_module_name name, const bus::Clock& clock, AccelRegisterBlock* regs,
                   const SsEngineConfig& config, PointFifo& input, SegmentFifo& output)
    : Engine(name, clock, regs, GLEANMER_ACCEL_PAGE_SS),
      config_(config),
      input_(input),
      output_(output) {
  if (config_.cost.pixels_per_cycle == 0) config_.cost.pixels_per_cycle = 1;
  if (config_.cost.interleave_rows == 0) config_.cost.interleave_rows = 1;
  setFifoProbes([this] { return input_.size(); }, [this] { return output_.size(); });
  addCounter(GLEANMER_SS_POINTS, "POINTS", [this] { return totals_.points; });
  addCounter(GLEANMER_SS_SEGMENTS, "SEGMENTS", [this] { return totals_.segments_emitted; });
  addReadOnly(GLEANMER_SS_INTERLEAVE, "INTERLEAVE",
              [this] { return config_.cost.interleave_rows; });
  SC_THREAD(run);
}

void SsEngine::processGroup() {
  if (group_.empty()) return;
  syncToEdge();
  std::vector<SegmentRow> out(group_.size());
  gmmap::Count segments = 0;
  for (std::size_t i = 0; i < group_.size(); ++i) {
    PointRow& row = group_[i];
    gmmap::ScanlineSegmenter& kernel = kernel_.prepare(*row.setup);
    gmmap::SegmentationCounters c;
    SegmentRow& s = out[i];
    kernel.processRow(row.points, s.segments, c);
    s.frame_index = row.frame_index;
    s.v = row.v;
    s.last_row = row.v + 1 == row.height;
    s.setup = row.setup;
    segments += c.segments_emitted;
    totals_ += c;
  }
  work(ssGroupCycles(config_.cost, static_cast<std::uint32_t>(group_.size()), group_[0].pixels,
                     segments));
  enter(EngineState::kStallOut);
  for (SegmentRow& s : out)
    output_.push(std::move(s));
  group_.clear();
}

void SsEngine::run() {
  for (;;) {
    enter(group_.empty() ? EngineState::kIdle : EngineState::kStallIn);
    PointRow row = input_.pop();
    if (row.kind == PointRow::Kind::kEndOfFrame) {
      processGroup();  // a short last group
      forwardEndOfFrame(row, output_);
      continue;
    }
    if (record_) recorded_.push_back(row);
    group_.push_back(std::move(row));
    if (group_.size() >= config_.cost.interleave_rows) processGroup();
  }
}

}  // namespace gleanmer::accel
