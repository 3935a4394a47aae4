#pragma once
// Fast casting of many rays that share one origin (a camera centre), as the depth renderer
// does. Per frame it caches every primitive's local-frame origin and distance; per bundle of
// rays (an image tile) it collects, through the BVH, the primitives that intersect the bundle's
// pyramid, sorted by distance, so each ray tests only those, nearest first, and stops as soon as
// the next candidate is farther than the closest hit. Results are bit-identical to
// Scene::castRay for every ray inside the bundle.

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <vector>

#include "gleanmer/scenarios/scene.h"

namespace gleanmer::scenarios {

class CoherentRayCaster {
 public:
  // Keeps a reference to `scene`. `wide_lanes`: castPacket tests its eight rays in one AVX
  // register where the CPU has AVX; false keeps two SSE2 groups of four. `avx512`: with wide
  // lanes, where the CPU has AVX-512 (F and VL), the walk compiled for it (32 registers); false
  // keeps the AVX one. Every choice gives the same results.
  CoherentRayCaster(const Scene& scene, const Eigen::Vector3f& origin, bool wide_lanes = true,
                    bool avx512 = true);

  // Prepares the candidates for rays inside the pyramid spanned by the four corner directions
  // (given in order around it, aperture below 180 degrees) up to `max_range`.
  // (Filtering the list again for smaller pyramids inside the bundle cost more than the tests it
  // saved: the lists of the built-in scenes hold a handful of primitives.)
  void setBundle(const Eigen::Vector3f (&corners)[4], float max_range);
  // Distance along the unit `dir` to the first surface, or nullopt. `dir` must lie inside the
  // current bundle and max_range must not exceed the bundle's. `hint` as in castRayHinted.
  // `hit_primitive`, if given, receives the index of the primitive hit (Scene::
  // primitiveMaterial), or kNoPrimitive when the ray hits a ground plane, a terrain's underside
  // or nothing.
  static constexpr std::uint32_t kNoPrimitive = 0xFFFFFFFFu;
  std::optional<float> cast(const Eigen::Vector3f& dir, float max_range, std::uint32_t& hint,
                            std::uint32_t* hit_primitive = nullptr) const {
    float t;
    if (castInto(dir, max_range, hint, hit_primitive, t)) return t;
    return std::nullopt;
  }
  // The same as cast: true and the distance in `t`, or false. (The renderer's per-pixel call:
  // an optional<float> returned from an out-of-line call is stored and reloaded in pieces.)
  bool castInto(const Eigen::Vector3f& dir, float max_range, std::uint32_t& hint,
                std::uint32_t* hit_primitive, float& t) const;

  // Eight rays of the current bundle at once. The result of every ray is exactly what castInto
  // gives when the eight are cast one after another in order, the hint carried from each to the
  // next (so ties between primitives at the same distance resolve as they do there). With SSE2
  // the rays share one walk over the candidates (the rays after one that hits another primitive
  // than the hint take another walk, with that hint) and every box, ellipsoid and cylinder test
  // runs in lanes, four rays to a register; with AVX, eight to a register and one walk only
  // (resolveRays); elsewhere it is the eight castInto calls.
  struct Packet {
    static constexpr int kRays = 8;
    alignas(32) float dir[3][kRays];  // dir[axis][ray]: unit directions
    alignas(32) float max_range[kRays];
    // Results, as castInto's: hit (return value), distance, and primitive (kNoPrimitive for a
    // ground plane, a terrain underside or no hit).
    bool hit[kRays];
    alignas(32) float t[kRays];
    alignas(32) std::uint32_t primitive[kRays];
    // Where every ray that hit something in range hit one primitive: that primitive (a hint for
    // the caller, set by every cast); else kNoPrimitive.
    std::uint32_t sole = kNoPrimitive;
    Eigen::Vector3f direction(int ray) const {
      return Eigen::Vector3f(dir[0][ray], dir[1][ray], dir[2][ray]);
    }
  };
  void castPacket(Packet& packet, std::uint32_t& hint) const;
  // castPacket(first, hint) and then castPacket(second, hint); with AVX the two packets share
  // one walk over the candidates (two registers of eight rays).
  void castPackets(Packet& first, Packet& second, std::uint32_t& hint) const;

 private:
  // castPacket in one group of eight AVX lanes (only where built and the CPU has AVX).
  void castPacketWide(Packet& packet, std::uint32_t& hint) const;
  template <int kPackets>
  void castPacketsWide(Packet* const* packets, std::uint32_t& hint) const;
  template <int kPackets>
  void castPacketsWideAvx512(Packet* const* packets, std::uint32_t& hint) const;
  // Primitive k against rays first .. first + kLanes - 1 of `packet` one at a time (the kinds
  // without a lane form): for the lanes set in `mask`, with the rays' inverses inv[axis][lane]
  // and bounds t[lane], a hit nearer than the bound replaces it and sets hit[lane] to -1 (else 0).
  template <int kLanes>
  void hitOneByOne(std::uint32_t k, const Packet& packet, int first, int mask,
                   const float (&inv)[3][kLanes], float (&t)[kLanes],
                   std::int32_t (&hit)[kLanes]) const;
  // The results of a packet's rays, each cast with its own hint (the primitive the ray before
  // it hit; `hint` for the first, and on return what the last leaves), from a walk over them
  // with `walk_hint` tested first: per ray its nearest distance `best`, whether a primitive gave
  // it (bit i of `any`) and which (`index`), whether walk_hint itself was hit (bit i of
  // `hint_hits`); `start` and `limit` as packetStart gives them. Where the walk's result is not
  // provably castInto's with the ray's own hint, castInto.
  void resolveRays(Packet& packet, std::uint32_t walk_hint, const float* best,
                   const std::uint32_t* index, int any, int hint_hits, const float* start,
                   const float* limit, std::uint32_t& hint) const;
  // castInto(dir, .., hint) for a ray whose walk with another hint (tested first) found that
  // hint, walk_hint, at `t`, below the ray's `start`. Sets t and `primitive`; false where that
  // cannot be told without castInto.
  bool retie(const Eigen::Vector3f& dir, float start, std::uint32_t hint,
             std::uint32_t walk_hint, float& t, std::uint32_t& primitive) const;
  // Per ray of `packet`: `limit`, the first distance that is no hit (nextUp of its range), and
  // `start`, the distance to beat (the limit, or nearer: a ground plane, a terrain underside).
  void packetStart(const Packet& packet, float (&limit)[Packet::kRays],
                   float (&start)[Packet::kRays]) const;

  struct Candidate {
    float dist;  // distance from the origin to the primitive's bounds: a lower bound of any hit
    std::uint32_t index;
    float lo[3], hi[3];  // the primitive's bounds relative to the origin
  };
  const Scene& scene_;
  Eigen::Vector3f origin_;
  bool inside_plane_ = false;   // origin inside the ground (plane or terrain): every ray returns 0
  bool below_terrain_ = false;  // origin below a terrain's bottom: rays may enter its underside
  bool wide_ = false;           // castPacket runs castPacketWide
  bool avx512_ = false;         // ... which runs castPacketsWideAvx512
  std::vector<Eigen::Vector3f> local_origin_;
  std::vector<float> dist_;       // per primitive: the distance from the origin to its bounds
  std::vector<float> node_dist_;  // the same per BVH node
  std::vector<Candidate> candidates_;  // of the last setBundle, sorted by distance
  std::vector<std::uint32_t> stack_;
};

}  // namespace gleanmer::scenarios
