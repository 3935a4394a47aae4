#pragma once
// Ray-casting depth renderer: one 16-bit depth image per camera pose (sensor_model.h).

#include <cstdint>
#include <vector>

#include "gleanmer/gmmap/types.h"
#include "gleanmer/scenarios/coherent_ray_caster.h"
#include "gleanmer/scenarios/scene.h"
#include "gleanmer/scenarios/sensor_model.h"

namespace gleanmer::scenarios {

// How DepthRenderer computes one frame. Every choice gives the same pixels.
struct RenderExecution {
  // Threads working on the frame: the caller's and threads - 1 started for the frame. Leave 1
  // where frames already render in parallel (the prefetch workers).
  int threads = 1;
  // Rays cast in packets of eight (SSE2 lanes); false casts them one at a time (the reference).
  bool packets = true;
  // The sensor steps (3-9) four pixels at a time (SSE2 lanes); false computes one pixel at a
  // time (the reference).
  bool lanes = true;
  // Where the CPU has AVX: with packets, a packet's eight rays in one register; with lanes,
  // eight pixels at a time. false keeps four (SSE2) for both.
  bool wide_lanes = true;
  // With wide lanes, where the CPU has AVX-512 (F and VL): the packets' walk compiled for it;
  // false keeps the AVX walk (tested too).
  bool avx512 = true;
};

class DepthRenderer {
 public:
  // Part of every frame-cache key: increment it whenever a change makes any rendered pixel
  // differ (tests/scenarios pins the pixels of a few frames to catch a forgotten increment).
  static constexpr std::uint64_t kVersion = 1;

  // Keeps references: `scene` and `sensor` must outlive the renderer.
  DepthRenderer(const Scene& scene, const SensorModel& sensor, std::uint64_t seed);

  // The ray of pixel (u, v): unit world direction through ((u - cx) / fx, (v - cy) / fy, 1) and
  // the ray's length per metre of z-depth (and its inverse).
  struct PixelRay {
    Eigen::Vector3f dir;
    float length;
    float inv_length;
  };
  PixelRay pixelRay(const gmmap::Pose& pose, int u, int v) const;
  // Noise-free z-depth in metres per pixel (row-major), 0 where there is no return (steps 1-2).
  // Pixel (u, v) is exactly t * inv_length with t = Scene::castRay(pose.translation, r.dir,
  // max_range_m * r.length) and r = pixelRay(pose, u, v). With `material`, also the material
  // index of the surface each pixel sees (0 for ground planes, terrain undersides and no return).
  void renderTrueDepth(const gmmap::Pose& pose, std::vector<float>& z,
                       std::vector<std::uint16_t>* material = nullptr) const {
    renderTrueDepth(pose, z, material, RenderExecution{});
  }
  void renderTrueDepth(const gmmap::Pose& pose, std::vector<float>& z,
                       std::vector<std::uint16_t>* material,
                       const RenderExecution& execution) const;
  // The sensor image for frame `frame_index` (steps 1-9). Pure function of (pose, frame_index).
  gmmap::RawDepthImage render(const gmmap::Pose& pose, int frame_index,
                              const RenderExecution& execution = {}) const;
  // Step 3 alone: marks (sets to 1) the pixels of a true-depth image (row-major, 0 = no return)
  // that the projector at `projector_baseline_m` on the camera's x axis does not illuminate.
  static void markProjectorShadow(const std::vector<float>& z, int width, int height, float fx,
                                  float baseline_m, std::vector<std::uint8_t>& lost);
  // Step 4's smooth noise field n(u, v) in [0, 1) of frame `frame_index`.
  float weakReturnNoise(int u, int v, int frame_index) const;
  // Its lattice value at cell (i, j): uniform in [0, 1), a hash of (seed, frame, i, j).
  float weakLattice(int i, int j, int frame_index) const;

 private:
  // Steps 1-2 (depth_renderer.cpp): one frame's rays and outputs; the rays of one packet; one
  // row of tiles (pixel rows v0 .. v0 + kTile - 1).
  struct TrueDepthFrame;
  void packetRays(const TrueDepthFrame& frame, int u, int v, CoherentRayCaster::Packet& packet,
                  float (&inv_n)[CoherentRayCaster::Packet::kRays]) const;
  bool castTileRow(const TrueDepthFrame& frame, CoherentRayCaster& caster, int v0,
                   std::uint32_t& hint, std::vector<std::uint32_t>* hint_log,
                   const std::vector<std::uint32_t>* stop_at) const;

  static constexpr int kTile = 32;    // pixels per side of a ray bundle (BVH walk)
  static constexpr int kSubTile = 8;  // pixels per side of a sub-tile (scan order, packets)

  const Scene& scene_;
  const SensorModel& sensor_;
  std::uint64_t seed_;
  std::vector<float> ray_x_, ray_y_;  // camera-frame ray slopes per column / row
  // A pixel's ray length per metre of z-depth, sqrt(x^2 + y^2 + 1) of its slopes, and its inverse
  // are computed where they are needed (in lanes for a packet): a per-pixel table of them is
  // larger than the L2 cache, and a tile's rows read it at the image's stride.
  // With disparity steps: the 16-bit value (0 = no return) of each disparity level below
  // kDisparityLevels, after steps 7-9 (the level's depth, output rounding, quantisation).
  static constexpr int kDisparityLevels = 4096;
  std::vector<std::uint16_t> disparity_units_;
};

}  // namespace gleanmer::scenarios
