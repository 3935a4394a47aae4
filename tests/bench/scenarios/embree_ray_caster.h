#pragma once
// The depth renderer's ray packets cast through Intel Embree (Debian libembree-dev), the field's
// standard CPU ray tracer, to compare its traversal with CoherentRayCaster's (decision 0084):
// Embree's BVH over the primitives' bounds, with the scene's own exact tests as Embree user
// geometry (boxes, ellipsoids and cylinders in the coherent caster's AVX lanes, eight rays per
// call; cones and terrain tiles one ray at a time), so only the traversal differs. Ground planes
// and terrain undersides start each ray's search as in CoherentRayCaster::castPacket.

#include <embree3/rtcore.h>

#include <Eigen/Core>
#include <vector>

#include "gleanmer/scenarios/coherent_ray_caster.h"
#include "gleanmer/scenarios/scene.h"

namespace gleanmer::scenarios {

class EmbreeRayCaster {
 public:
  // Builds Embree's BVH over `scene` (kept by reference) at its highest build quality.
  explicit EmbreeRayCaster(const Scene& scene);
  ~EmbreeRayCaster();
  EmbreeRayCaster(const EmbreeRayCaster&) = delete;
  EmbreeRayCaster& operator=(const EmbreeRayCaster&) = delete;

  // The rays' common origin, for the casts that follow (per frame: the camera centre).
  void setOrigin(const Eigen::Vector3f& origin);
  // Each ray's nearest surface within its max_range, with castPacket's results (hit, t,
  // primitive); a tie between two primitives at the same distance may resolve the other way.
  // `single`: the eight rays one at a time (rtcIntersect1), else as one packet (rtcIntersect8).
  void castPacket(CoherentRayCaster::Packet& packet, bool single = false) const;

  struct Context;  // the intersect callback's view of one cast (embree_ray_caster.cpp)

 private:
  static void bounds(const RTCBoundsFunctionArguments* args);
  static void intersect(const RTCIntersectFunctionNArguments* args);

  const Scene& scene_;
  RTCDevice device_ = nullptr;
  RTCScene rtc_scene_ = nullptr;
  Eigen::Vector3f origin_ = Eigen::Vector3f::Zero();
  bool inside_ground_ = false;
  bool below_terrain_ = false;
  std::vector<Eigen::Vector3f> local_origin_;
};

}  // namespace gleanmer::scenarios
