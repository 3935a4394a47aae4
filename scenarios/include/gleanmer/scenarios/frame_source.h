#pragma once
// A sequence of depth frames: a synthetic scenario or a recorded dataset.

#include "gleanmer/io/frame_source.h"

namespace gleanmer::scenarios {

using Frame = io::Frame;

class Scene;

// The io interface (what HostLink streams) plus what only scenarios know: ground truth, and
// the source under wrappers.
class FrameSource : public io::FrameSource {
 public:
  // Exact ground truth when the source is synthetic; nullptr for recorded data.
  virtual const Scene* scene() const { return nullptr; }
  // The source this one wraps, all the way down (itself unless it is a wrapper such as the
  // --frames limit or PrefetchSource); e.g. dynamic_cast<const Scenario*>(&src.innermost()).
  virtual const FrameSource& innermost() const { return *this; }
};

}  // namespace gleanmer::scenarios
