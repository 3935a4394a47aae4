#pragma once
// SsEngine: the scanline segmentation unit (docs/architecture.md "Accelerator engines"; register
// page GLEANMER_ACCEL_PAGE_SS). Per row of points from the depth decoder it runs the golden kernel
// (gmmap::ScanlineSegmenter::processRow) and pushes the row's segments to SF.
//
// Timing (cost_model.h ssGroupCycles): 1 pixel per cycle. With the exact slope the stage-2
// feedback takes 4 cycles per pixel, so the unit interleaves `interleave_rows` (4) rows: it
// waits until a group of 4 rows is buffered (the 4-row interleave buffer; the last group of a
// frame may be shorter), works through them at one pixel per cycle in total, and emits the
// group's segments when the group is done. The approximation (slope from 4 pixels earlier)
// needs no feedback: one row at a time. The kernel is the same in both timing modes (the slope
// option itself is a kernel parameter, so results follow the option, never the timing).
#include <cstdint>
#include <systemc>
#include <vector>

#include "gleanmer/accel/cost_model.h"
#include "gleanmer/accel/engine.h"
#include "gleanmer/accel/engine_streams.h"
#include "gleanmer/accel/epoch_kernel.h"
#include "gleanmer/gmmap/scanline_segmenter.h"

namespace gleanmer::accel {

struct SsEngineConfig {
  SsCostParams cost;
};

class SsEngine : public Engine {
 public:
  SC_HAS_PROCESS(SsEngine);
  SsEngine(sc_core::sc_module_name name, const bus::Clock& clock, AccelRegisterBlock* regs,
           const SsEngineConfig& config, PointFifo& input, SegmentFifo& output);

  const gmmap::SegmentationCounters& totals() const { return totals_; }
  const SsEngineConfig& config() const { return config_; }
  void reset() { group_.clear(); }
  // Keeps a copy of every input row (tests compare them with the golden back-projection).
  void setRecord(bool record) { record_ = record; }
  const std::vector<PointRow>& recorded() const { return recorded_; }

 private:
  void run();
  void processGroup();

  SsEngineConfig config_;
  PointFifo& input_;
  SegmentFifo& output_;
  EpochKernel<gmmap::ScanlineSegmenter> kernel_;
  std::vector<PointRow> group_;
  gmmap::SegmentationCounters totals_;
  bool record_ = false;
  std::vector<PointRow> recorded_;
};

}  // namespace gleanmer::accel
