#pragma once
// Stage 1: depth decode + back-projection, one image row at a time (docs/gmmap.md section 1).
//
// Raw 16-bit units become metres (units / scale); a pixel with d <= 0, d > max_depth or NaN is
// skipped entirely (it produces no point; it does not terminate a segment). A valid pixel
// (row v, column u, depth d) back-projects to p = (((u - cx) / fx) d, ((v - cy) / fy) d, d): the
// per-column and per-row ray slopes are constants, so a pixel costs two multiplications (the
// reference divides per pixel; docs/decisions/0007).

#include <cstdint>
#include <vector>

#include "gleanmer/gmmap/counters.h"
#include "gleanmer/gmmap/math3.h"
#include "gleanmer/gmmap/types.h"

namespace gleanmer::gmmap {

// One back-projected valid pixel of a row, in column order.
struct RowPoint {
  Vec3 p;     // camera frame, metres
  int u = 0;  // column
};

// Whether the decoder keeps some pixel of `depth` (units / scale > 0 and not beyond max_depth).
// A frame without one adds nothing to a map; a bad scale is left to the decoder's own check
// (true).
bool hasValidPixel(const RawDepthImage& depth, float max_depth);

class DepthDecoder {
 public:
  DepthDecoder(const CameraIntrinsics& k, float max_depth);

  // Row v of a raw frame -> the row's valid points (out is cleared first).
  void decodeRow(const RawDepthImage& img, int v, std::vector<RowPoint>& out,
                 DecodeCounters& c) const;
  // Row v of a frame in metres (NaN allowed).
  void decodeRow(const DepthImage& img, int v, std::vector<RowPoint>& out, DecodeCounters& c) const;
  // Row v from a row of depths in metres.
  void backProjectRow(const float* depth_m, int width, int v, std::vector<RowPoint>& out,
                      DecodeCounters& c) const;

  float metresFromUnits(std::uint16_t units, float scale) const {
    return static_cast<float>(units) / scale;
  }
  const CameraIntrinsics& intrinsics() const { return k_; }

 private:
  CameraIntrinsics k_;
  float max_depth_;
  std::vector<float> ray_x_;  // (u - cx) / fx per column
  mutable std::vector<float> scratch_;
};

}  // namespace gleanmer::gmmap
