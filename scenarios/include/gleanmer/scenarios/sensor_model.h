#pragma once
// Depth sensor model: pinhole intrinsics, range limits, a structured-light (Kinect v1) model,
// noise, dropout and 16-bit quantisation (docs/scenarios.md section 5, decision 0023).
//
// A rendered pixel goes through these steps (depth_renderer.h):
//  1. ray cast through the pixel centre ((u - cx) / fx, (v - cy) / fy, 1); true z-depth z, or
//     no return if nothing is hit with z <= max_range_m (sky, open space);
//  2. no return if z < min_range_m;
//  3. projector shadow (projector_baseline_m != 0): no return where the surface point cannot be
//     seen from the pattern projector, offset by the baseline along the camera's x axis (the
//     band beside every foreground object that a structured-light sensor never illuminates);
//  4. weak returns (when enabled): the signal s = material return probability x range factor
//     (1 up to weak_far_start_m, falling linearly to 0 at weak_far_end_m) x incidence factor (1
//     up to grazing_start_deg, falling linearly in cos(angle) to 0 at grazing_end_deg); the pixel
//     returns only if a smooth per-frame noise field n(u, v) in [0, 1) (value noise with cells of
//     weak_blob_px pixels) is below s, so weak surfaces lose blotchy patches as in Kinect data;
//  5. random dropout with `dropout_probability`; at depth edges (a 4-neighbour with no return or
//     whose true depth differs by more than `edge_threshold` * z) dropout with
//     `edge_dropout_probability` (holes along silhouettes);
//  6. noise of standard deviation sigma(z) = noise_sigma_m + noise_sigma_per_m2 z^2, shaped as an
//     Irwin-Hall sum of three uniforms (close to a Gaussian, bounded at +-3 sigma);
//  7. disparity quantisation (disparity_step_per_m2 = k > 0): the sensor measures disparity in
//     integer units d, z = 1 / (k d), so depth comes in steps of about k z^2 (Kinect v1: k =
//     2.85e-3 / m, 2.9 mm at 1 m, 46 mm at 4 m); z becomes 1 / (k round(1 / (k z))) (round half
//     up);
//  8. output rounding (output_step_m > 0): the driver's depth unit (OpenNI: 1 mm), z rounded to
//     a multiple of it;
//  9. quantisation to round(z * depth_scale) units; 0 or more than 65535 units = no return.
// Each pixel's random draws come from one hash of (seed, frame index, pixel), the weak-return
// field from hashes of (seed, frame index, cell), so frame i is the same whenever and in whatever
// order it is rendered.

#include <cmath>
#include <cstdint>

#include "gleanmer/gmmap/types.h"

namespace gleanmer::scenarios {

struct SensorModel {
  gmmap::CameraIntrinsics intrinsics;
  float depth_scale = 5000.0f;  // units per metre (TUM: 5000)
  float min_range_m = 0.0f;     // z-depth below this: no return
  float max_range_m = 10.0f;  // z-depth beyond this: no return (max_range_m * depth_scale <= 65535)
  float noise_sigma_m = 0.0f;       // m
  float noise_sigma_per_m2 = 0.0f;  // 1/m (sigma grows with z^2)
  float dropout_probability = 0.0f;
  float edge_threshold = 0.0f;  // relative depth jump that makes a pixel an edge; 0 = off
  float edge_dropout_probability = 0.0f;
  // Structured light (all off by default: TartanAir-like synthetic depth has none of these).
  float disparity_step_per_m2 = 0.0f;  // k (1/m): depth step of one disparity unit = k z^2
  float output_step_m = 0.0f;          // depth unit of the driver (OpenNI: 0.001 m); 0 = off
  float projector_baseline_m = 0.0f;   // projector position on the camera's x axis; 0 = off
  // Weak returns: range and incidence factors (0 = that factor is off) and the noise cell size.
  float weak_far_start_m = 0.0f;
  float weak_far_end_m = 0.0f;
  float grazing_start_deg = 0.0f;
  float grazing_end_deg = 0.0f;
  int weak_blob_px = 8;
  // Surfaces' material return probabilities take part in step 4 (the sensor is active).
  bool material_returns = false;

  float noiseSigma(float z) const { return noise_sigma_m + noise_sigma_per_m2 * z * z; }
  bool weakReturns() const {
    return material_returns || weak_far_end_m > 0.0f || grazing_end_deg > 0.0f;
  }
  // Step 7: the depth of the nearest disparity level (z itself when k = 0 or z <= 0).
  float quantiseDisparity(float z) const {
    if (!(disparity_step_per_m2 > 0.0f) || !(z > 0.0f)) return z;
    const float d = std::floor(1.0f / (disparity_step_per_m2 * z) + 0.5f);
    return d >= 1.0f ? 1.0f / (disparity_step_per_m2 * d) : 0.0f;  // d = 0: beyond any level
  }
  // The same sensor without range errors or random losses: no noise (step 6), no disparity or
  // output steps (7-8), no random or edge dropout (5). Range limits, the projector shadow and weak
  // returns (steps 2-4) stay: they remove pixels but never move one. Every valid pixel is then the
  // true depth up to the 16-bit quantisation (step 9), whichever sensor parts a scenario enables.
  SensorModel noiseFree() const {
    SensorModel s = *this;
    s.noise_sigma_m = s.noise_sigma_per_m2 = 0.0f;
    s.disparity_step_per_m2 = s.output_step_m = 0.0f;
    s.dropout_probability = s.edge_dropout_probability = 0.0f;
    return s;
  }
  // Step 8.
  float roundToOutputStep(float z) const {
    if (!(output_step_m > 0.0f)) return z;
    return std::floor(z / output_step_m + 0.5f) * output_step_m;
  }
  // Step 4's range factor at z-depth z.
  float farFactor(float z) const {
    if (!(weak_far_end_m > 0.0f) || z <= weak_far_start_m) return 1.0f;
    if (z >= weak_far_end_m) return 0.0f;
    return (weak_far_end_m - z) / (weak_far_end_m - weak_far_start_m);
  }
};

// Deterministic random numbers: SplitMix64's finalizer, chained over the key. A frame's draws are
// itemHash(frameKey(seed, frame), item): one mix per draw.
inline std::uint64_t splitMix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}
inline std::uint64_t frameKey(std::uint64_t seed, std::uint64_t frame) {
  return splitMix64(splitMix64(seed) ^ frame);
}
inline std::uint64_t itemHash(std::uint64_t frame_key, std::uint64_t item) {
  return splitMix64(frame_key ^ item);
}
inline std::uint64_t hashKey(std::uint64_t seed, std::uint64_t frame, std::uint64_t item) {
  return itemHash(frameKey(seed, frame), item);
}
// Uniform in [0, 1) from the top 24 of 32 bits.
inline float unitFloat(std::uint32_t bits) {
  return static_cast<float>(bits >> 8) * (1.0f / 16777216.0f);
}
// Approximately standard normal from the low 48 of `bits`: the sum of three 16-bit uniforms
// (Irwin-Hall, n = 3), centred and scaled to unit variance. Bounded by +-3; cheap and libm-free.
inline float approxNormal3(std::uint64_t bits) {
  const auto sum =
      static_cast<float>((bits & 0xFFFF) + ((bits >> 16) & 0xFFFF) + ((bits >> 32) & 0xFFFF));
  // Each uniform is (k + 0.5) / 65536 with mean 0.5; the sum has variance 3 / 12 = 1 / 4.
  constexpr float kInv = 1.0f / 65536.0f;
  return ((sum + 1.5f) * kInv - 1.5f) * 2.0f;
}
// Approximately standard normal from 64 random bits: the sum of four 16-bit uniforms (Irwin-Hall,
// n = 4), centred and scaled to unit variance. Bounded by +-3.46; cheap and libm-free.
inline float approxNormal(std::uint64_t bits) {
  const auto sum = static_cast<float>((bits & 0xFFFF) + ((bits >> 16) & 0xFFFF) +
                                      ((bits >> 32) & 0xFFFF) + (bits >> 48));
  // Each uniform is (k + 0.5) / 65536 with mean 0.5; the sum has variance 4 / 12.
  constexpr float kInv = 1.0f / 65536.0f;
  constexpr float kSqrt3 = 1.7320508f;
  return ((sum + 2.0f) * kInv - 2.0f) * kSqrt3;
}

}  // namespace gleanmer::scenarios
