#include "embree_ray_caster.h"

#include <stdexcept>
#include <string>

#include "cpu_features.h"
#include "primitive_packet_math.h"
#include "scene_hit.h"

namespace gleanmer::scenarios {

// Embree passes the context of rtcIntersect8 to the callback; it also carries the packet's rays
// in lanes (their inverses computed once per packet, as castPacket does).
struct EmbreeRayCaster::Context {
  RTCIntersectContext base;
#if defined(GLEANMER_PACKET_AVX)
  const detail::Rays8* rays = nullptr;
#endif
};

namespace {

#if defined(GLEANMER_PACKET_AVX)
// Primitive k against the valid lanes of an eight-ray packet: hitCanonical8, hits nearer than
// each lane's tfar replace it.
__attribute__((target("avx"))) void intersectLanes(const Primitive& p, const Eigen::Vector3f& o,
                                                   const detail::Rays8& rays, const int* valid,
                                                   float* tfar, unsigned* prim_id,
                                                   unsigned* geom_id, unsigned k, unsigned geom) {
  const __m256 t_max = _mm256_loadu_ps(tfar);
  const __m256 active = _mm256_loadu_ps(reinterpret_cast<const float*>(valid));  // -1 or 0
  __m256 t;
  const __m256 hit = _mm256_and_ps(active, detail::hitCanonical8(p, o, rays, t_max, t));
  const int mask = _mm256_movemask_ps(hit);
  if (mask == 0) return;
  _mm256_storeu_ps(tfar, detail::select8(hit, t, t_max));
  for (int i = 0; i < 8; ++i) {
    if ((mask >> i) & 1) {
      prim_id[i] = k;
      geom_id[i] = geom;
    }
  }
}
#endif

void intersectPacket(RTCScene scene, RTCRayHit8& rh) {
  EmbreeRayCaster::Context context;
  rtcInitIntersectContext(&context.base);
  context.base.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
  const int valid[8] = {-1, -1, -1, -1, -1, -1, -1, -1};
  rtcIntersect8(valid, scene, &context.base, &rh);
}

#if defined(GLEANMER_PACKET_AVX)
// rtcIntersect8 with the packet's rays in lanes for the callback.
__attribute__((target("avx"))) void intersectWithLanes(RTCScene scene,
                                                       const CoherentRayCaster::Packet& packet,
                                                       RTCRayHit8& rh) {
  detail::Rays8 rays;
  for (int a = 0; a < 3; ++a) {
    rays.d[a] = _mm256_load_ps(packet.dir[a]);
    rays.inv[a] = detail::safeInverse8(rays.d[a]);
  }
  EmbreeRayCaster::Context context;
  rtcInitIntersectContext(&context.base);
  context.base.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
  context.rays = &rays;
  const int valid[8] = {-1, -1, -1, -1, -1, -1, -1, -1};
  rtcIntersect8(valid, scene, &context.base, &rh);
}
#endif

}  // namespace

void EmbreeRayCaster::bounds(const RTCBoundsFunctionArguments* args) {
  const auto* self = static_cast<const EmbreeRayCaster*>(args->geometryUserPtr);
  const Eigen::AlignedBox3f& b = self->scene_.prim_bounds_[args->primID];
  RTCBounds* out = args->bounds_o;
  out->lower_x = b.min().x();
  out->lower_y = b.min().y();
  out->lower_z = b.min().z();
  out->upper_x = b.max().x();
  out->upper_y = b.max().y();
  out->upper_z = b.max().z();
}

EmbreeRayCaster::EmbreeRayCaster(const Scene& scene) : scene_(scene) {
  device_ = rtcNewDevice(nullptr);
  if (!device_) throw std::runtime_error("Embree: rtcNewDevice failed");
  rtc_scene_ = rtcNewScene(device_);
  rtcSetSceneBuildQuality(rtc_scene_, RTC_BUILD_QUALITY_HIGH);
  if (!scene_.prims_.empty()) {
    RTCGeometry geom = rtcNewGeometry(device_, RTC_GEOMETRY_TYPE_USER);
    rtcSetGeometryUserPrimitiveCount(geom, static_cast<unsigned>(scene_.prims_.size()));
    rtcSetGeometryUserData(geom, this);  // both callbacks' geometryUserPtr
    rtcSetGeometryBoundsFunction(geom, bounds, nullptr);
    rtcSetGeometryIntersectFunction(geom, intersect);
    rtcCommitGeometry(geom);
    rtcAttachGeometry(rtc_scene_, geom);
    rtcReleaseGeometry(geom);
  }
  rtcCommitScene(rtc_scene_);
  const RTCError error = rtcGetDeviceError(device_);
  if (error != RTC_ERROR_NONE)
    throw std::runtime_error("Embree: scene build failed (error " + std::to_string(error) + ")");
  local_origin_.resize(scene_.prims_.size());
}

EmbreeRayCaster::~EmbreeRayCaster() {
  rtcReleaseScene(rtc_scene_);
  rtcReleaseDevice(device_);
}

void EmbreeRayCaster::setOrigin(const Eigen::Vector3f& origin) {
  origin_ = origin;
  inside_ground_ = scene_.insideTerrain(origin);
  for (float h : scene_.planes_) {
    if (origin.z() <= h) inside_ground_ = true;
  }
  below_terrain_ = scene_.belowTerrainBottom(origin);
  for (std::size_t k = 0; k < scene_.prims_.size(); ++k) {
    const Primitive& p = scene_.prims_[k];
    local_origin_[k] = p.kind == PrimitiveKind::kTerrainTile ? origin : p.localPoint(origin);
  }
}

void EmbreeRayCaster::intersect(const RTCIntersectFunctionNArguments* args) {
  const auto* self = static_cast<const EmbreeRayCaster*>(args->geometryUserPtr);
  const Scene& scene = self->scene_;
  const unsigned k = args->primID;
  const unsigned n = args->N;
  RTCRayN* ray = RTCRayHitN_RayN(args->rayhit, n);
  RTCHitN* hit = RTCRayHitN_HitN(args->rayhit, n);
  const Primitive& p = scene.prims_[k];
#if defined(GLEANMER_PACKET_AVX)
  const auto* context = reinterpret_cast<const Context*>(args->context);
  if (n == 8 && context->rays && detail::hasLaneForm(p.kind)) {
    intersectLanes(p, self->local_origin_[k], *context->rays, args->valid, &RTCRayN_tfar(ray, n, 0),
                   &RTCHitN_primID(hit, n, 0), &RTCHitN_geomID(hit, n, 0), k, args->geomID);
    return;
  }
#endif
  for (unsigned i = 0; i < n; ++i) {
    if (args->valid[i] != -1) continue;
    const Eigen::Vector3f d(RTCRayN_dir_x(ray, n, i), RTCRayN_dir_y(ray, n, i),
                            RTCRayN_dir_z(ray, n, i));
    float t;
    if (scene.hitPrimitive(k, self->origin_, d, safeInverse(d), self->local_origin_[k],
                           RTCRayN_tfar(ray, n, i), t)) {
      RTCRayN_tfar(ray, n, i) = t;
      RTCHitN_primID(hit, n, i) = k;
      RTCHitN_geomID(hit, n, i) = args->geomID;
    }
  }
}

void EmbreeRayCaster::castPacket(CoherentRayCaster::Packet& packet, bool single) const {
  constexpr int kRays = CoherentRayCaster::Packet::kRays;
  static_assert(kRays == 8);
  if (inside_ground_) {
    for (int i = 0; i < kRays; ++i) {
      packet.hit[i] = true;
      packet.t[i] = 0.0f;
      packet.primitive[i] = CoherentRayCaster::kNoPrimitive;
    }
    return;
  }
  alignas(32) RTCRayHit8 rh;
  float limit[kRays];
  for (int i = 0; i < kRays; ++i) {
    const Eigen::Vector3f dir = packet.direction(i);
    limit[i] = detail::nextUp(packet.max_range[i]);
    float start = limit[i];
    for (float h : scene_.planes_) {
      if (dir.z() < 0.0f) {
        const float t = (h - origin_.z()) / dir.z();
        if (t < start) start = t;
      }
    }
    if (below_terrain_) start = scene_.terrainUnderside(origin_, dir, start);
    rh.ray.org_x[i] = origin_.x();
    rh.ray.org_y[i] = origin_.y();
    rh.ray.org_z[i] = origin_.z();
    rh.ray.dir_x[i] = dir.x();
    rh.ray.dir_y[i] = dir.y();
    rh.ray.dir_z[i] = dir.z();
    rh.ray.tnear[i] = 0.0f;
    rh.ray.tfar[i] = start;
    rh.ray.time[i] = 0.0f;
    rh.ray.mask[i] = 0xFFFFFFFFu;
    rh.ray.id[i] = static_cast<unsigned>(i);
    rh.ray.flags[i] = 0;
    rh.hit.geomID[i] = RTC_INVALID_GEOMETRY_ID;
    rh.hit.primID[i] = RTC_INVALID_GEOMETRY_ID;
    rh.hit.instID[0][i] = RTC_INVALID_GEOMETRY_ID;
  }
  if (single) {
    EmbreeRayCaster::Context context;
    rtcInitIntersectContext(&context.base);
    for (int i = 0; i < kRays; ++i) {
      RTCRayHit one;
      one.ray.org_x = rh.ray.org_x[i];
      one.ray.org_y = rh.ray.org_y[i];
      one.ray.org_z = rh.ray.org_z[i];
      one.ray.dir_x = rh.ray.dir_x[i];
      one.ray.dir_y = rh.ray.dir_y[i];
      one.ray.dir_z = rh.ray.dir_z[i];
      one.ray.tnear = 0.0f;
      one.ray.tfar = rh.ray.tfar[i];
      one.ray.time = 0.0f;
      one.ray.mask = 0xFFFFFFFFu;
      one.ray.id = static_cast<unsigned>(i);
      one.ray.flags = 0;
      one.hit.geomID = RTC_INVALID_GEOMETRY_ID;
      one.hit.primID = RTC_INVALID_GEOMETRY_ID;
      one.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
      rtcIntersect1(rtc_scene_, &context.base, &one);
      rh.ray.tfar[i] = one.ray.tfar;
      rh.hit.geomID[i] = one.hit.geomID;
      rh.hit.primID[i] = one.hit.primID;
    }
  } else {
#if defined(GLEANMER_PACKET_AVX)
    if (detail::cpuHasAvx()) {
      intersectWithLanes(rtc_scene_, packet, rh);
    } else {
      intersectPacket(rtc_scene_, rh);
    }
#else
    intersectPacket(rtc_scene_, rh);
#endif
  }
  for (int i = 0; i < kRays; ++i) {
    const float t = rh.ray.tfar[i];
    packet.t[i] = t;
    packet.hit[i] = t < limit[i];
    packet.primitive[i] = packet.hit[i] && rh.hit.geomID[i] != RTC_INVALID_GEOMETRY_ID
                              ? rh.hit.primID[i]
                              : CoherentRayCaster::kNoPrimitive;
  }
}

}  // namespace gleanmer::scenarios
