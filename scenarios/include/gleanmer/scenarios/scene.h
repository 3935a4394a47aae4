#pragma once
// Analytic ground truth of a synthetic scenario: solid primitives, infinite ground planes and
// height-field terrains, indexed by a bounding-volume hierarchy for fast ray casting.
//
// A Scene is immutable once built (SceneBuilder::build), so concurrent const queries are safe.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "gleanmer/scenarios/bvh.h"
#include "gleanmer/scenarios/height_field.h"
#include "gleanmer/scenarios/primitive.h"

namespace gleanmer::scenarios {

// How a depth sensor sees a surface. Geometry and ground truth never depend on it.
struct Material {
  std::string name = "default";
  // Probability that an active depth sensor (structured light) gets a return from this surface
  // at short range and normal incidence: 1 for matte, light surfaces; low for black, glossy or
  // specular ones (monitor screens, black plastic, chrome). Combined with range and incidence
  // in SensorModel's weak-return model; ignored by sensors without it (synthetic depth).
  float return_probability = 1.0f;
};

class Scene {
 public:
  Scene() = default;  // an empty scene: nothing is occupied, every ray misses

  // Inside an obstacle (closed solids: points on a surface count as inside)?
  bool occupied(const Eigen::Vector3f& p_world) const;
  // Distance along a unit ray to the first surface, or nullopt (no return within max_range).
  // A ray starting inside an obstacle returns 0.
  std::optional<float> castRay(const Eigen::Vector3f& origin, const Eigen::Vector3f& dir,
                               float max_range) const;
  // Same, with a hint: the index of a primitive likely to be hit (e.g. the neighbouring pixel's),
  // tested first to shorten the search; updated to the primitive hit (or left unchanged). The
  // result is exactly castRay's: the hint only changes the search order.
  std::optional<float> castRayHinted(const Eigen::Vector3f& origin, const Eigen::Vector3f& dir,
                                     float max_range, std::uint32_t& hint) const;
  // Extent of the scene's finite parts (primitives, terrains; ground planes add their height).
  Eigen::AlignedBox3f bounds() const;
  // Highest ground (planes and terrains, not objects) under (x, y), or nullopt if none.
  std::optional<float> groundHeight(float x, float y) const;

  std::size_t primitiveCount() const { return prims_.size(); }  // incl. terrain tiles
  // Materials: index 0 is the default (return probability 1); primitives refer to them by index.
  const std::vector<Material>& materials() const { return materials_; }
  // Material index of primitive `index` (as returned by the ray casters' hit index).
  std::uint16_t primitiveMaterial(std::uint32_t index) const { return prims_[index].material; }
  std::size_t planeCount() const { return planes_.size(); }
  std::size_t bvhNodeCount() const { return bvh_.size(); }

 private:
  friend class SceneBuilder;
  friend class CoherentRayCaster;
  friend class EmbreeRayCaster;  // the comparison in bench_scenarios_render (decision 0084)
  // Hit of primitive `index` with t < t_max. `inv` = safeInverse(d); `o_local` = the primitive's
  // localPoint(o) (ignored for terrain tiles).
  bool hitPrimitive(std::uint32_t index, const Eigen::Vector3f& o, const Eigen::Vector3f& d,
                    const Eigen::Vector3f& inv, const Eigen::Vector3f& o_local, float t_max,
                    float& t) const;
  bool containsPrimitive(std::uint32_t index, const Eigen::Vector3f& p) const;
  bool insideTerrain(const Eigen::Vector3f& p) const;
  bool belowTerrainBottom(const Eigen::Vector3f& p) const;
  // Closer of t_best and where the ray enters a terrain through its underside.
  float terrainUnderside(const Eigen::Vector3f& o, const Eigen::Vector3f& d, float t_best) const;
  bool hitTerrainTile(const Primitive& tile, const Eigen::Vector3f& o, const Eigen::Vector3f& d,
                      const Eigen::Vector3f& inv, float t_max, float& t) const;

  std::vector<Primitive> prims_;  // in BVH leaf order
  std::vector<Eigen::AlignedBox3f> prim_bounds_;
  std::vector<HeightField> fields_;
  std::vector<float> field_inv_cell_;  // 1 / cell per height field
  std::vector<float> planes_;          // ground planes z = h, solid below
  std::vector<BvhNode> bvh_;
  Eigen::AlignedBox3f bounds_;
  std::vector<Material> materials_{Material{}};
};

// Collects primitives, then builds the Scene (and its BVH) once.
class SceneBuilder {
 public:
  void add(const Primitive& p);       // not a terrain tile
  void addGroundPlane(float height);  // z <= height is solid, everywhere
  // Adds a terrain; it is split into tiles of `tile_cells` x `tile_cells` cells for the BVH.
  void addTerrain(HeightField field, int tile_cells = 4);
  // Adds a material and returns its index for Primitive::material (0 is the default material).
  std::uint16_t addMaterial(const Material& m);
  std::size_t size() const { return prims_.size(); }
  Scene build() &&;

 private:
  std::vector<Primitive> prims_;
  std::vector<HeightField> fields_;
  std::vector<float> planes_;
  std::vector<Material> materials_{Material{}};
};

}  // namespace gleanmer::scenarios
