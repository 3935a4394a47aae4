#pragma once
// The OctoMap baseline: an occupancy octree (OctoMap 1.9, its default sensor model) built from
// the same depth frames, poses, intrinsics and max depth as GMMap, queried at the same points
// (docs/gmmap.md "OctoMap baseline"). Every pixel GMMap's depth decoder keeps (0 < d <= max_depth,
// d = units / scale) becomes one endpoint of insertPointCloud; the camera centre is the origin.

#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <stdexcept>
#include <string>

#include "gleanmer/gmmap/math3.h"
#include "gleanmer/gmmap/types.h"

namespace gleanmer::baselines {

// Voxel edges the baseline accepts (metres). Below the minimum one frame's free-space key set
// alone runs into gigabytes (a 20 m ray crosses 2000 voxels at 1 cm, for each of 307 200
// pixels), and OctoMap's 16-bit keys span only +-32768 voxels per axis.
inline constexpr double kMinOctomapResolution = 0.01;
inline constexpr double kMaxOctomapResolution = 10.0;
// Default octree size limit: about 0.8 GB of nodes (memoryUsage() is about 28 B per node).
inline constexpr std::size_t kDefaultOctomapMaxNodes = 30'000'000;

// The octree outgrew its node budget (the run stops: the baseline does not fit).
class NodeBudgetError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// OctoMap's sensor model in probabilities (the library's defaults; nothing here changes them).
struct OctomapSensorModel {
  double prob_hit = 0.0;
  double prob_miss = 0.0;
  double clamping_min = 0.0;
  double clamping_max = 0.0;
  double occupancy_threshold = 0.0;
};

class OctomapBaseline {
 public:
  // Throws std::invalid_argument outside [kMinOctomapResolution, kMaxOctomapResolution] or for
  // max_nodes == 0.
  OctomapBaseline(double resolution_m, const gmmap::CameraIntrinsics& k, float max_depth,
                  std::size_t max_nodes = kDefaultOctomapMaxNodes);
  ~OctomapBaseline();
  OctomapBaseline(const OctomapBaseline&) = delete;
  OctomapBaseline& operator=(const OctomapBaseline&) = delete;

  // Inserts one frame (pose: camera to world). Returns the endpoints inserted. Throws
  // NodeBudgetError when the octree then holds more than max_nodes nodes.
  std::size_t integrate(const gmmap::RawDepthImage& depth, const gmmap::Pose& pose);

  // Occupancy probability at x; unknown space (no node) is 0.5, as GMMap's unexplored prior.
  float occupancy(const gmmap::Vec3& x) const;
  // occupancy() of every coordinate; returns how many were unknown.
  std::size_t queryAll(std::span<const gmmap::Vec3> xs, std::span<float> out) const;

  double resolution() const;
  OctomapSensorModel sensorModel() const;
  std::size_t nodes() const;
  std::size_t leafNodes() const;
  // OcTree::memoryUsage(): the octree's nodes and child arrays in memory.
  std::size_t memoryUsageBytes() const;
  // Size of the .bt file OcTree::writeBinary writes: maximum likelihood, pruned, occupied / free
  // per leaf only (no probabilities); taken from a copy, so this tree keeps its probabilities.
  std::size_t binaryFileBytes() const;
  // Size of the .ot file OcTree::write writes: every node with its log-odds (float).
  std::size_t fullFileBytes() const;
  static std::string octomapVersion();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace gleanmer::baselines
