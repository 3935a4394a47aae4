#pragma once
// FrameSource: what the host link streams into the SoC, a sequence of depth frames with the
// camera and GMMap parameters they were taken with. The IO models need nothing more; the
// scenarios library implements it (synthetic scenes, TUM RGB-D and TartanAir sequences) and
// adds ground truth (scenarios::FrameSource).

#include <string>

#include "gleanmer/gmmap/params.h"
#include "gleanmer/gmmap/types.h"
#include "gleanmer/io/frame.h"

namespace gleanmer::io {

class FrameSource {
 public:
  virtual ~FrameSource() = default;
  virtual std::string name() const = 0;
  virtual const gmmap::CameraIntrinsics& intrinsics() const = 0;
  // GMMap parameters of the dataset this source is (or imitates).
  virtual const gmmap::GmmapParams& params() const = 0;
  virtual int frameCount() const = 0;
  // Frame `index` in [0, frameCount()). Deterministic and independent of call order.
  // Throws for unreadable or invalid recorded data, std::out_of_range for a bad index.
  virtual Frame frame(int index) const = 0;
};

}  // namespace gleanmer::io
