#include "gleanmer/gmmap/depth_decoder.h"

#include <bit>
#include <cmath>
#include <cstddef>
#include <cstring>

#include "gleanmer/gmmap/lanes4.h"

namespace gleanmer::gmmap {

bool hasValidPixel(const RawDepthImage& depth, float max_depth) {
  if (!(depth.scale > 0.0f)) return true;
  for (const std::uint16_t u : depth.units) {
    const float d = static_cast<float>(u) / depth.scale;
    if (d > 0.0f && d <= max_depth) return true;
  }
  return false;
}

DepthDecoder::DepthDecoder(const CameraIntrinsics& k, float max_depth)
    : k_(k), max_depth_(max_depth) {
  ray_x_.resize(static_cast<std::size_t>(k.width));
  for (int u = 0; u < k.width; ++u) {
    ray_x_[static_cast<std::size_t>(u)] = (static_cast<float>(u) - k.cx) / k.fx;
  }
}

void DepthDecoder::backProjectRow(const float* depth_m, int width, int v,
                                  std::vector<RowPoint>& out, DecodeCounters& c) const {
  static_assert(sizeof(RowPoint) == 16 && offsetof(RowPoint, p) == 0 &&
                offsetof(RowPoint, u) == 12);
  // Room for every pixel first (only the growth beyond the previous row's points is
  // initialised), then the valid points are written in column order and the rest cut off.
  out.resize(static_cast<std::size_t>(width));
  RowPoint* const o = out.data();
  std::size_t n = 0;
  const float ray_y = (static_cast<float>(v) - k_.cy) / k_.fy;
  const float* const ray_x = ray_x_.data();
  c.rows += 1;
  c.pixels += static_cast<Count>(width);
  // One pixel: valid iff d > 0 and not beyond max_depth (NaN fails the first test).
  auto pixel = [&](int u, float d) {
    if (!(d > 0.0f)) {
      if (std::isnan(d)) {
        c.invalid_nan += 1;
      } else {
        c.invalid_zero += 1;
      }
      return;
    }
    if (d > max_depth_) {
      c.invalid_far += 1;
      return;
    }
    RowPoint& rp = o[n++];
    rp.p.x = ray_x[u] * d;
    rp.p.y = ray_y * d;
    rp.p.z = d;
    rp.u = u;
  };
  // Four pixels per vector operation (the same products lane by lane). Every lane's point is
  // written at the next free place and the count advances only for valid lanes, so an invalid
  // pixel is overwritten by the next point: no branch on the data. The invalid kinds are counted
  // by lane masks (each set lane is -1).
  const Lanes4 ray_y4 = splat4(ray_y), zero{}, max_depth4 = splat4(max_depth_);
  Mask4 n_nan{}, n_zero{}, n_far{};
  int u = 0;
  for (; u + 4 <= width; u += 4) {
    Lanes4 d, rx;
    std::memcpy(&d, depth_m + u, sizeof d);
    std::memcpy(&rx, ray_x + u, sizeof rx);
    const Mask4 positive = d > zero, nan = d != d, far = d > max_depth4;
    const Mask4 valid = positive & ~far;
    n_nan += nan;
    n_zero += ~positive & ~nan;
    n_far += far;
    Lanes4 pts[4];
    transpose4(rx * d, ray_y4 * d, d, std::bit_cast<Lanes4>(Mask4{u, u + 1, u + 2, u + 3}), pts);
    for (int k = 0; k < 4; ++k) {
      std::memcpy(static_cast<void*>(o + n), &pts[k],
                  sizeof pts[k]);  // RowPoint: trivially copyable
      n += static_cast<std::size_t>(valid[k] & 1);
    }
  }
  auto laneSum = [](Mask4 m) { return static_cast<Count>(-(m[0] + m[1] + m[2] + m[3])); };
  c.invalid_nan += laneSum(n_nan);
  c.invalid_zero += laneSum(n_zero);
  c.invalid_far += laneSum(n_far);
  for (; u < width; ++u)
    pixel(u, depth_m[u]);
  out.resize(n);
  c.valid_pixels += n;
}

void DepthDecoder::decodeRow(const RawDepthImage& img, int v, std::vector<RowPoint>& out,
                             DecodeCounters& c) const {
  // Decode into a row of metres first (the decoder's output stream), then back-project.
  std::vector<float>& row = scratch_;
  row.resize(static_cast<std::size_t>(img.width));
  const std::uint16_t* src = img.units.data() + static_cast<std::size_t>(v) * img.width;
  for (int u = 0; u < img.width; ++u)
    row[static_cast<std::size_t>(u)] = metresFromUnits(src[u], img.scale);
  backProjectRow(row.data(), img.width, v, out, c);
}

void DepthDecoder::decodeRow(const DepthImage& img, int v, std::vector<RowPoint>& out,
                             DecodeCounters& c) const {
  backProjectRow(img.metres.data() + static_cast<std::size_t>(v) * img.width, img.width, v, out, c);
}

}  // namespace gleanmer::gmmap
