#pragma once
// One depth frame as a sensor (or a recorded sequence) delivers it.

#include "gleanmer/gmmap/types.h"

namespace gleanmer::io {

struct Frame {
  int index = 0;
  double timestamp_s = 0.0;
  gmmap::RawDepthImage depth;  // 16-bit units, depth.scale units per metre, 0 = no return
  gmmap::Pose pose;            // camera-to-world (camera: x right, y down, z forward)
};

}  // namespace gleanmer::io
