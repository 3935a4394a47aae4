#pragma once
// The golden model in the Python process: a map built from a frame source the way gleanmer-ref
// builds it (the source's parameters with the CLI's algorithm options, frames integrated in order,
// a frame without a valid depth pixel adds nothing), then queried. No pybind11 here: the module
// (golden_module.cpp) only converts arrays and exceptions.

#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "gleanmer/gmmap/host.h"
#include "gleanmer/scenarios/frame_source.h"
#include "gleanmer/scenarios/source_options.h"

namespace gleanmer::python {

// gleanmer-ref's options that change the map ("" / 0 = the source's parameter).
struct GoldenOptions {
  scenarios::SourceOptions source;
  std::string free_bases;     // pixel-rays | occupied-gaussians
  int free_bases_rays = 0;    // 1, 6 or 7
  std::string slope;          // exact | approximate
  int slope_lag = 0;          // pixels
  std::string number_format;  // float32 | float19
  int query_batch = 0;        // coordinates per batch query
  std::uint32_t capacity_kb = 65536;
  bool skip_bad_frames = false;
};

// One map Gaussian as the arrays show it: its fields and its stored R-tree box.
struct GaussianRecord {
  gmmap::Gaussian gaussian;
  gmmap::Box3 box;
};

class GoldenMap {
 public:
  // Opens the source and integrates every frame. Throws gmmap::InputError (bad option, bad
  // frame), scenarios::InputError (bad source) or gmmap::BufferFullError (capacity_kb too small).
  explicit GoldenMap(const GoldenOptions& options);

  const std::string& source() const { return source_; }
  int framesDone() const { return frames_done_; }
  int framesSkipped() const { return frames_skipped_; }
  // Host seconds spent integrating frames (rendering or loading them is not timed), as
  // gleanmer-ref's construction_fps measures.
  double constructionSeconds() const { return build_s_; }
  const gmmap::GmmapParams& params() const { return map_->params(); }
  const gmmap::CameraIntrinsics& intrinsics() const { return map_->intrinsics(); }
  gmmap::MapSize size() const { return map_->size(); }
  // Every Gaussian in R-tree leaf order (inspection: not counted as model work).
  std::vector<GaussianRecord> gaussians() const;
  // Occupancy and variance at each coordinate, in batches of params().query_batch. Throws
  // gmmap::InputError on a non-finite coordinate.
  std::vector<gmmap::Occupancy> query(std::span<const gmmap::Vec3> xs);

 private:
  bool integrateFrame(gmmap::HostMapBuilder& builder, const scenarios::FrameSource& src, int i);

  GoldenOptions options_;
  std::string source_;
  gmmap::HostByteStorage storage_;
  std::unique_ptr<gmmap::HostMap> map_;
  int frames_done_ = 0;
  int frames_skipped_ = 0;
  double build_s_ = 0.0;
};

}  // namespace gleanmer::python
