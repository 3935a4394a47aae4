#include "gleanmer/scenarios/scene.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "primitive_math.h"
#include "scene_hit.h"
#include "terrain_tile.h"

namespace gleanmer::scenarios {
namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();

// A ray prepared for box tests (inv = safeInverse(dir), so slabs never compute 0 * inf).
struct PreparedRay {
  Eigen::Vector3f o;
  Eigen::Vector3f inv;

  PreparedRay(const Eigen::Vector3f& origin, const Eigen::Vector3f& inv_dir)
      : o(origin), inv(inv_dir) {}

  // Entry distance into the node's box, clipped to [0, t_max]; false if it is missed.
  bool hits(const BvhNode& n, float t_max, float& t_near) const {
    float t0 = 0.0f;
    float t1 = t_max;
    for (int a = 0; a < 3; ++a) {
      float lo = (n.lo[a] - o[a]) * inv[a];
      float hi = (n.hi[a] - o[a]) * inv[a];
      if (lo > hi) std::swap(lo, hi);
      t0 = lo > t0 ? lo : t0;
      t1 = hi < t1 ? hi : t1;
    }
    t_near = t0;
    return t0 <= t1;
  }
};

bool boxContains(const BvhNode& n, const Eigen::Vector3f& p) {
  return p.x() >= n.lo[0] && p.x() <= n.hi[0] && p.y() >= n.lo[1] && p.y() <= n.hi[1] &&
         p.z() >= n.lo[2] && p.z() <= n.hi[2];
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// Building

void SceneBuilder::add(const Primitive& p) {
  if (p.kind == PrimitiveKind::kTerrainTile) {
    throw std::invalid_argument("SceneBuilder::add: use addTerrain for terrain");
  }
  prims_.push_back(p);
}

void SceneBuilder::addGroundPlane(float height) {
  planes_.push_back(height);
}

void SceneBuilder::addTerrain(HeightField field, int tile_cells) {
  if (field.nx < 2 || field.ny < 2 || !(field.cell > 0.0f) ||
      field.heights.size() != static_cast<std::size_t>(field.nx) * field.ny) {
    throw std::invalid_argument("SceneBuilder::addTerrain: malformed height field");
  }
  tile_cells = std::max(1, tile_cells);
  const int index = static_cast<int>(fields_.size());
  const int cx = field.nx - 1;
  const int cy = field.ny - 1;
  fields_.push_back(std::move(field));
  for (int j = 0; j < cy; j += tile_cells) {
    for (int i = 0; i < cx; i += tile_cells) {
      Primitive t;
      t.kind = PrimitiveKind::kTerrainTile;
      t.field = index;
      t.cell_i = i;
      t.cell_j = j;
      // Tiles at the far edges may be smaller; store the real extent per axis in size.
      t.cells = tile_cells;
      t.size = Eigen::Vector3f(static_cast<float>(std::min(tile_cells, cx - i)),
                               static_cast<float>(std::min(tile_cells, cy - j)), 0.0f);
      prims_.push_back(t);
    }
  }
}

std::uint16_t SceneBuilder::addMaterial(const Material& m) {
  if (materials_.size() >= 65535) throw std::invalid_argument("SceneBuilder: too many materials");
  if (!(m.return_probability >= 0.0f && m.return_probability <= 1.0f)) {
    throw std::invalid_argument("SceneBuilder::addMaterial: return_probability must be in [0, 1]");
  }
  materials_.push_back(m);
  return static_cast<std::uint16_t>(materials_.size() - 1);
}

Scene SceneBuilder::build() && {
  Scene s;
  for (const Primitive& p : prims_) {
    if (p.material >= materials_.size()) {
      throw std::invalid_argument("SceneBuilder::build: primitive refers to an unknown material");
    }
  }
  s.materials_ = std::move(materials_);
  s.fields_ = std::move(fields_);
  for (const HeightField& f : s.fields_)
    s.field_inv_cell_.push_back(1.0f / f.cell);
  s.planes_ = std::move(planes_);
  std::vector<Eigen::AlignedBox3f> boxes;
  boxes.reserve(prims_.size());
  Eigen::AlignedBox3f exact;  // the scene's bounds without the safety margins
  for (Primitive& p : prims_) {
    if (p.kind != PrimitiveKind::kTerrainTile) {
      // Inflated slightly so that rounding in the exact intersection never puts a hit outside
      // its primitive's box (the BVH and the bundle culling rely on the boxes being conservative).
      Eigen::AlignedBox3f b = p.bounds();
      exact.extend(b);
      const float eps =
          1e-5f + 1e-6f * std::max(b.min().cwiseAbs().maxCoeff(), b.max().cwiseAbs().maxCoeff());
      boxes.emplace_back(b.min() - Eigen::Vector3f::Constant(eps),
                         b.max() + Eigen::Vector3f::Constant(eps));
      continue;
    }
    const HeightField& f = s.fields_[static_cast<std::size_t>(p.field)];
    const int ni = static_cast<int>(p.size.x());
    const int nj = static_cast<int>(p.size.y());
    float lo, hi;
    f.heightRange(p.cell_i, p.cell_j, p.cell_i + ni, p.cell_j + nj, lo, hi);
    p.size.z() = hi;  // the tile's top, for the ray walk
    const float x0 = f.origin.x() + f.cell * static_cast<float>(p.cell_i);
    const float y0 = f.origin.y() + f.cell * static_cast<float>(p.cell_j);
    const float x1 = x0 + f.cell * static_cast<float>(ni);
    const float y1 = y0 + f.cell * static_cast<float>(nj);
    exact.extend(Eigen::Vector3f(x0, y0, std::min(f.bottom, lo)));
    exact.extend(Eigen::Vector3f(x1, y1, hi));
    const float eps = 1e-5f + 1e-6f * std::max({std::fabs(x0), std::fabs(x1), std::fabs(y0),
                                                std::fabs(y1), std::fabs(hi), std::fabs(lo)});
    // For ray casting, an interior tile only needs its surface's height range: a ray from
    // outside the solid enters it through the top surface (inside some tile's range), a side wall
    // (border tiles keep the full height down to the bottom) or the underside (Scene::
    // terrainUnderside). Tall boxes would make every far tile a candidate for every ray.
    const bool border =
        p.cell_i == 0 || p.cell_j == 0 || p.cell_i + ni == f.nx - 1 || p.cell_j + nj == f.ny - 1;
    const float z_lo = border ? std::min(f.bottom, lo) : lo;
    boxes.emplace_back(Eigen::Vector3f(x0 - eps, y0 - eps, z_lo - eps),
                       Eigen::Vector3f(x1 + eps, y1 + eps, hi + eps));
  }
  std::vector<std::uint32_t> order;
  s.bvh_ = buildBvh(boxes, order);
  s.prims_.reserve(prims_.size());
  s.prim_bounds_.reserve(prims_.size());
  for (std::uint32_t k : order) {
    s.prims_.push_back(prims_[k]);
    s.prim_bounds_.push_back(boxes[k]);
  }
  s.bounds_ = exact;
  for (float h : s.planes_) {
    if (s.bounds_.isEmpty()) {
      s.bounds_.extend(Eigen::Vector3f(0.0f, 0.0f, h));
    } else {
      Eigen::Vector3f lo = s.bounds_.min();
      Eigen::Vector3f hi = s.bounds_.max();
      lo.z() = std::min(lo.z(), h);
      hi.z() = std::max(hi.z(), h);
      s.bounds_ = Eigen::AlignedBox3f(lo, hi);
    }
  }
  return s;
}

// ---------------------------------------------------------------------------------------------
// Queries

Eigen::AlignedBox3f Scene::bounds() const {
  return bounds_;
}

std::optional<float> Scene::groundHeight(float x, float y) const {
  std::optional<float> best;
  for (float h : planes_) {
    if (!best || h > *best) best = h;
  }
  for (const HeightField& f : fields_) {
    const auto h = f.heightAt(x, y);
    if (h && (!best || *h > *best)) best = h;
  }
  return best;
}

bool Scene::containsPrimitive(std::uint32_t index, const Eigen::Vector3f& p) const {
  const Primitive& prim = prims_[index];
  // Terrain tiles index the surface for ray casting only; insideTerrain answers point tests.
  return prim.kind != PrimitiveKind::kTerrainTile && prim.contains(p);
}

bool Scene::insideTerrain(const Eigen::Vector3f& p) const {
  for (const HeightField& f : fields_) {
    if (p.z() < f.bottom) continue;
    const auto h = f.heightAt(p.x(), p.y());
    if (h && p.z() <= *h) return true;
  }
  return false;
}

bool Scene::belowTerrainBottom(const Eigen::Vector3f& p) const {
  for (const HeightField& f : fields_) {
    if (p.z() < f.bottom) return true;
  }
  return false;
}

float Scene::terrainUnderside(const Eigen::Vector3f& o, const Eigen::Vector3f& d,
                              float t_best) const {
  if (!(d.z() > 0.0f)) return t_best;
  for (const HeightField& f : fields_) {
    if (!(o.z() < f.bottom)) continue;
    const float t = (f.bottom - o.z()) / d.z();
    if (!(t < t_best)) continue;
    const float x = o.x() + t * d.x();
    const float y = o.y() + t * d.y();
    if (x >= f.origin.x() && x <= f.maxX() && y >= f.origin.y() && y <= f.maxY()) t_best = t;
  }
  return t_best;
}

bool Scene::occupied(const Eigen::Vector3f& p) const {
  for (float h : planes_) {
    if (p.z() <= h) return true;
  }
  if (insideTerrain(p)) return true;
  if (bvh_.empty()) return false;
  std::uint32_t stack[2 * kMaxBvhDepth + 2];
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const BvhNode& n = bvh_[stack[--top]];
    if (!boxContains(n, p)) continue;
    if (n.count > 0) {
      for (std::uint32_t k = n.next; k < n.next + n.count; ++k) {
        if (containsPrimitive(k, p)) return true;
      }
    } else {
      const auto self = static_cast<std::uint32_t>(&n - bvh_.data());
      stack[top++] = n.next;
      stack[top++] = self + 1;
    }
  }
  return false;
}

// First t in [0, t_max) where the ray enters the terrain solid inside this tile. `inv` is
// safeInverse(d). The result depends only on the ray and the tile (not on t_max, which only ends
// the walk early), so every search finds the same float for the same ray.
bool Scene::hitTerrainTile(const Primitive& tile, const Eigen::Vector3f& o,
                           const Eigen::Vector3f& d, const Eigen::Vector3f& inv, float t_max,
                           float& t_hit) const {
  const HeightField& f = fields_[static_cast<std::size_t>(tile.field)];
  const float inv_cell = field_inv_cell_[static_cast<std::size_t>(tile.field)];
  const auto [i_lo, j_lo, i_hi, j_hi, x0, y0, x1, y1] = detail::tileRect(f, tile);

  // Clip the ray to the tile's xy rectangle and to z >= bottom.
  float t0 = 0.0f;
  float t1 = kInf;
  if (!detail::slab(o.x(), inv.x(), x0, x1, t0, t1) ||
      !detail::slab(o.y(), inv.y(), y0, y1, t0, t1)) {
    return false;
  }
  // ... and to the slab between the bottom and the tile's highest vertex (no surface above it).
  const float top = tile.size.z();
  if (d.z() < 0.0f) {
    t0 = std::max(t0, (top - o.z()) * inv.z());
    t1 = std::min(t1, (f.bottom - o.z()) * inv.z());
  } else {
    if (o.z() > top) return false;
    if (o.z() < f.bottom) t0 = std::max(t0, (f.bottom - o.z()) * inv.z());
    t1 = std::min(t1, (top - o.z()) * inv.z());
  }
  if (t0 > t1 || !(t0 < t_max)) return false;

  // 2D DDA over the cells the ray crosses between t0 and t1.
  // Truncation is floor here: the clamp fixes the only case where they differ (just below 0).
  int i = std::clamp(static_cast<int>((o.x() + t0 * d.x() - f.origin.x()) * inv_cell), i_lo, i_hi);
  int j = std::clamp(static_cast<int>((o.y() + t0 * d.y() - f.origin.y()) * inv_cell), j_lo, j_hi);
  // Step by the sign of inv (not of d): for a zero component safeInverse picks +-1e30 by the
  // sign bit, and the boundary ahead must be the one that gives a positive distance.
  const int step_i = inv.x() > 0.0f ? 1 : -1;
  const int step_j = inv.y() > 0.0f ? 1 : -1;
  float tx = (f.origin.x() + f.cell * static_cast<float>(step_i > 0 ? i + 1 : i) - o.x()) * inv.x();
  float ty = (f.origin.y() + f.cell * static_cast<float>(step_j > 0 ? j + 1 : j) - o.y()) * inv.y();
  const float dtx = f.cell * std::fabs(inv.x());
  const float dty = f.cell * std::fabs(inv.y());
  const float ddiag = d.x() - d.y();
  const bool crosses_diagonals = std::fabs(ddiag) > 1e-12f;
  const float inv_ddiag = crosses_diagonals ? 1.0f / ddiag : 0.0f;

  float ta = t0;
  for (;;) {
    const float tb = std::min({tx, ty, t1});
    // g(t) = ray height above the surface: linear on each triangle, so piecewise linear in the
    // cell, split where the ray crosses the cell diagonal (fx == fy).
    const float cx = f.origin.x() + f.cell * static_cast<float>(i);
    const float cy = f.origin.y() + f.cell * static_cast<float>(j);
    const float ox = (o.x() - cx) * inv_cell;  // the ray in cell units: fx(t) = ox + t * dx
    const float oy = (o.y() - cy) * inv_cell;
    const float dx = d.x() * inv_cell;
    const float dy = d.y() * inv_cell;
    float pieces[3] = {ta, tb, tb};
    int np = 1;
    if (crosses_diagonals) {
      const float tm = ((cx - o.x()) - (cy - o.y())) * inv_ddiag;
      if (tm > ta && tm < tb) {
        pieces[1] = tm;
        np = 2;
      }
    }
    const float h00 = f.vertex(i, j);
    const float h11 = f.vertex(i + 1, j + 1);
    for (int k = 0; k < np; ++k) {
      const float pa = pieces[k];
      const float pb = pieces[k + 1];
      const float pm = 0.5f * (pa + pb);
      // Both ends on the plane of the triangle holding the piece's midpoint.
      const bool lower = ox + pm * dx >= oy + pm * dy;  // fx >= fy: (i,j)-(i+1,j)-(i+1,j+1)
      float a, b;
      if (lower) {
        const float h10 = f.vertex(i + 1, j);
        a = h10 - h00;
        b = h11 - h10;
      } else {
        const float h01 = f.vertex(i, j + 1);
        a = h11 - h01;
        b = h01 - h00;
      }
      auto g = [&](float t) {
        return o.z() + t * d.z() - (h00 + a * (ox + t * dx) + b * (oy + t * dy));
      };
      const float ga = g(pa);
      if (ga <= 0.0f) {
        t_hit = pa;
        return true;
      }
      const float gb = g(pb);
      if (gb <= 0.0f) {
        t_hit = pa + (pb - pa) * (ga / (ga - gb));
        return true;
      }
    }
    if (tb >= t1 || tb >= t_max) return false;
    if (tx <= ty) {
      i += step_i;
      tx += dtx;
      if (i < i_lo || i > i_hi) return false;
    } else {
      j += step_j;
      ty += dty;
      if (j < j_lo || j > j_hi) return false;
    }
    ta = tb;
  }
}

std::optional<float> Scene::castRay(const Eigen::Vector3f& origin, const Eigen::Vector3f& dir,
                                    float max_range) const {
  std::uint32_t hint = std::numeric_limits<std::uint32_t>::max();
  return castRayHinted(origin, dir, max_range, hint);
}

std::optional<float> Scene::castRayHinted(const Eigen::Vector3f& origin, const Eigen::Vector3f& dir,
                                          float max_range, std::uint32_t& hint) const {
  // Hits strictly closer than t_best replace it; start just beyond max_range so a surface at
  // exactly max_range still counts.
  const float limit = detail::nextUp(max_range);
  float t_best = limit;
  for (float h : planes_) {
    if (origin.z() <= h) return 0.0f;
    if (dir.z() < 0.0f) {
      const float t = (h - origin.z()) / dir.z();
      if (t < t_best) t_best = t;
    }
  }
  if (!fields_.empty()) {
    if (insideTerrain(origin)) return 0.0f;
    t_best = terrainUnderside(origin, dir, t_best);
  }
  bool hit_prim = false;
  std::uint32_t hit_index = 0;
  float t;
  const Eigen::Vector3f inv = safeInverse(dir);
  auto localOrigin = [&](std::uint32_t k) {
    const Primitive& p = prims_[k];
    return p.kind == PrimitiveKind::kTerrainTile ? origin : p.localPoint(origin);
  };
  if (hint < prims_.size() && hitPrimitive(hint, origin, dir, inv, localOrigin(hint), t_best, t)) {
    t_best = t;
    hit_prim = true;
    hit_index = hint;
  }
  if (!bvh_.empty()) {
    const PreparedRay ray(origin, inv);
    // Stack of (node, entry distance); the BVH is at most kMaxBvhDepth deep (bvh.cpp).
    std::uint32_t stack[2 * kMaxBvhDepth + 2];
    float stack_t[2 * kMaxBvhDepth + 2];
    int top = 0;
    float t_near;
    if (ray.hits(bvh_[0], t_best, t_near)) {
      stack[top] = 0;
      stack_t[top++] = t_near;
    }
    while (top > 0) {
      --top;
      if (stack_t[top] > t_best) continue;  // a closer hit was found since it was pushed
      const std::uint32_t ni = stack[top];
      const BvhNode& n = bvh_[ni];
      if (n.count > 0) {
        for (std::uint32_t k = n.next; k < n.next + n.count; ++k) {
          if (k != hint && hitPrimitive(k, origin, dir, inv, localOrigin(k), t_best, t)) {
            t_best = t;
            hit_prim = true;
            hit_index = k;
          }
        }
        continue;
      }
      // Push the farther child first so the nearer one is visited first.
      const std::uint32_t a = ni + 1;
      const std::uint32_t b = n.next;
      float ta, tb;
      const bool ha = ray.hits(bvh_[a], t_best, ta);
      const bool hb = ray.hits(bvh_[b], t_best, tb);
      if (ha && hb) {
        const bool a_first = ta <= tb;
        stack[top] = a_first ? b : a;
        stack_t[top++] = a_first ? tb : ta;
        stack[top] = a_first ? a : b;
        stack_t[top++] = a_first ? ta : tb;
      } else if (ha) {
        stack[top] = a;
        stack_t[top++] = ta;
      } else if (hb) {
        stack[top] = b;
        stack_t[top++] = tb;
      }
    }
  }
  if (hit_prim) hint = hit_index;
  if (t_best < limit) return t_best;
  return std::nullopt;
}

}  // namespace gleanmer::scenarios
