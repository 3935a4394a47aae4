#include "gleanmer/scenarios/depth_renderer.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "gleanmer/scenarios/coherent_ray_caster.h"

namespace gleanmer::scenarios {

namespace {

// Which neighbour (-1 or +1, 0 if neither has depth) to take a surface tangent from: the one
// whose depth is closer to this pixel's.
inline int pickNeighbour(float here, float minus, float plus) {
  const bool ok_m = minus != 0.0f;
  const bool ok_p = plus != 0.0f;
  if (ok_m && (!ok_p || std::fabs(minus - here) <= std::fabs(plus - here))) return -1;
  return ok_p ? 1 : 0;
}

}  // namespace

DepthRenderer::DepthRenderer(const Scene& scene, const SensorModel& sensor, std::uint64_t seed)
    : scene_(scene), sensor_(sensor), seed_(seed) {
  const auto& k = sensor_.intrinsics;
  ray_x_.resize(static_cast<std::size_t>(k.width));
  ray_y_.resize(static_cast<std::size_t>(k.height));
  for (int u = 0; u < k.width; ++u)
    ray_x_[u] = (static_cast<float>(u) - k.cx) / k.fx;
  for (int v = 0; v < k.height; ++v)
    ray_y_[v] = (static_cast<float>(v) - k.cy) / k.fy;
}

DepthRenderer::PixelRay DepthRenderer::pixelRay(const gmmap::Pose& pose, int u, int v) const {
  const Eigen::Vector3f c0 = pose.rotation.col(0);
  const Eigen::Vector3f c1 = pose.rotation.col(1);
  const Eigen::Vector3f c2 = pose.rotation.col(2);
  const float x = ray_x_[static_cast<std::size_t>(u)];
  const float y = ray_y_[static_cast<std::size_t>(v)];
  PixelRay r;
  r.length = std::sqrt(x * x + y * y + 1.0f);
  r.inv_length = 1.0f / r.length;
  r.dir = (c0 * x + (c1 * y + c2)) * r.inv_length;
  return r;
}

void DepthRenderer::renderTrueDepth(const gmmap::Pose& pose, std::vector<float>& z,
                                    std::vector<std::uint16_t>* material) const {
  const int w = sensor_.intrinsics.width;
  const int h = sensor_.intrinsics.height;
  z.assign(static_cast<std::size_t>(w) * h, 0.0f);
  if (material) material->assign(z.size(), 0);
  const Eigen::Vector3f c0 = pose.rotation.col(0);
  const Eigen::Vector3f c1 = pose.rotation.col(1);
  const Eigen::Vector3f c2 = pose.rotation.col(2);
  const float max_z = sensor_.max_range_m;
  const float min_z = sensor_.min_range_m;
  // Unit world direction of pixel (u, v) and its ray length per metre of z-depth (pixelRay,
  // inline). The corner rays of a tile use the same function, so every pixel ray lies inside its
  // tile's bundle.
  auto ray = [&](int u, int v, float& n, float& inv_n) {
    const float x = ray_x_[u];
    const float y = ray_y_[v];
    n = std::sqrt(x * x + y * y + 1.0f);
    inv_n = 1.0f / n;
    return Eigen::Vector3f((c0 * x + (c1 * y + c2)) * inv_n);
  };
  // The longest ray of the image is at a corner.
  float n_max = 0.0f;
  float n, inv_n;
  for (int v : {0, h - 1}) {
    for (int u : {0, w - 1}) {
      ray(u, v, n, inv_n);
      n_max = std::max(n_max, n);
    }
  }
  CoherentRayCaster caster(scene_, pose.translation);
  std::uint32_t hint = std::numeric_limits<std::uint32_t>::max();
  // Bundles of kTile x kTile pixels walk the BVH; sub-bundles of kSubTile x kSubTile filter
  // their bundle's candidates.
  for (int v0 = 0; v0 < h; v0 += kTile) {
    const int v1 = std::min(v0 + kTile, h) - 1;
    for (int u0 = 0; u0 < w; u0 += kTile) {
      const int u1 = std::min(u0 + kTile, w) - 1;
      const Eigen::Vector3f corners[4] = {ray(u0, v0, n, inv_n), ray(u1, v0, n, inv_n),
                                          ray(u1, v1, n, inv_n), ray(u0, v1, n, inv_n)};
      caster.setBundle(corners, max_z * n_max);
      for (int sv0 = v0; sv0 <= v1; sv0 += kSubTile) {
        const int sv1 = std::min(sv0 + kSubTile - 1, v1);
        for (int su0 = u0; su0 <= u1; su0 += kSubTile) {
          const int su1 = std::min(su0 + kSubTile - 1, u1);
          const Eigen::Vector3f sub[4] = {ray(su0, sv0, n, inv_n), ray(su1, sv0, n, inv_n),
                                          ray(su1, sv1, n, inv_n), ray(su0, sv1, n, inv_n)};
          caster.narrowBundle(sub);
          for (int v = sv0; v <= sv1; ++v) {
            float* out = z.data() + static_cast<std::size_t>(v) * w;
            std::uint16_t* mat =
                material ? material->data() + static_cast<std::size_t>(v) * w : nullptr;
            for (int u = su0; u <= su1; ++u) {
              const Eigen::Vector3f d = ray(u, v, n, inv_n);
              std::uint32_t prim = CoherentRayCaster::kNoPrimitive;
              const auto t = caster.cast(d, max_z * n, hint, mat ? &prim : nullptr);
              if (!t) continue;
              const float depth = *t * inv_n;
              if (depth > max_z || depth < min_z || !(depth > 0.0f)) continue;
              out[u] = depth;
              if (mat && prim != CoherentRayCaster::kNoPrimitive)
                mat[u] = scene_.primitiveMaterial(prim);
            }
          }
        }
      }
    }
  }
}

void DepthRenderer::markProjectorShadow(const std::vector<float>& z, int width, int height,
                                        float fx, float baseline_m,
                                        std::vector<std::uint8_t>& lost) {
  // The projector at x = b sees the camera's pixel u (depth z) at column u - fx b / z (same row:
  // camera and projector are rectified along x). Walking away from the projector's side (right
  // to left for b > 0), a point is visible to the projector only if its projector column is left
  // of every column seen so far: otherwise a surface nearer to the projector covers it.
  const float fb = fx * baseline_m;
  if (fb == 0.0f) return;
  for (int v = 0; v < height; ++v) {
    const float* row = z.data() + static_cast<std::size_t>(v) * width;
    std::uint8_t* out = lost.data() + static_cast<std::size_t>(v) * width;
    if (fb > 0.0f) {
      float seen = std::numeric_limits<float>::infinity();  // smallest projector column so far
      for (int u = width - 1; u >= 0; --u) {
        const float d = row[u];
        if (d == 0.0f) continue;
        const float col = static_cast<float>(u) - fb / d;
        if (col >= seen) {
          out[u] = 1;
        } else {
          seen = col;
        }
      }
    } else {
      float seen = -std::numeric_limits<float>::infinity();  // largest projector column so far
      for (int u = 0; u < width; ++u) {
        const float d = row[u];
        if (d == 0.0f) continue;
        const float col = static_cast<float>(u) - fb / d;
        if (col <= seen) {
          out[u] = 1;
        } else {
          seen = col;
        }
      }
    }
  }
}

float DepthRenderer::weakLattice(int i, int j, int frame_index) const {
  const std::uint64_t key =
      frameKey(seed_ ^ 0x5745414B5245ull, static_cast<std::uint64_t>(frame_index));  // "WEAKRE"
  const std::uint64_t item = (static_cast<std::uint64_t>(static_cast<std::uint32_t>(i)) << 32) |
                             static_cast<std::uint32_t>(j);
  return unitFloat(static_cast<std::uint32_t>(itemHash(key, item) >> 32));
}

float DepthRenderer::weakReturnNoise(int u, int v, int frame_index) const {
  // Value noise: uniform lattice values every `cell` pixels, bilinearly interpolated. Its
  // distribution is symmetric about 0.5 and spans [0, 1).
  const int cell = std::max(1, sensor_.weak_blob_px);
  const int i = u / cell;
  const int j = v / cell;
  const float inv_cell = 1.0f / static_cast<float>(cell);
  const float fu = static_cast<float>(u - i * cell) * inv_cell;
  const float fv = static_cast<float>(v - j * cell) * inv_cell;
  const float l00 = weakLattice(i, j, frame_index);
  const float l10 = weakLattice(i + 1, j, frame_index);
  const float l01 = weakLattice(i, j + 1, frame_index);
  const float l11 = weakLattice(i + 1, j + 1, frame_index);
  const float top = l00 + (l10 - l00) * fu;
  const float bottom = l01 + (l11 - l01) * fu;
  return top + (bottom - top) * fv;
}

// Step 4: weak returns (range, material, grazing angle) lost where the frame's smooth noise
// field is not below the return strength.
void DepthRenderer::markWeakReturns(const std::vector<float>& z,
                                    const std::vector<std::uint16_t>* material, int frame_index,
                                    std::vector<std::uint8_t>& lost) const {
  const int w = sensor_.intrinsics.width;
  const int h = sensor_.intrinsics.height;
  const bool use_materials = material != nullptr;
  const std::uint16_t* mat = use_materials ? material->data() : nullptr;
  const bool grazing = sensor_.grazing_end_deg > 0.0f;
  constexpr float kDeg = 3.14159265358979f / 180.0f;
  const float cos_start = std::cos(sensor_.grazing_start_deg * kDeg);
  const float cos_end = std::cos(sensor_.grazing_end_deg * kDeg);
  const float cos_span = cos_start - cos_end;
  const float cos2_start = cos_start * cos_start;
  const float cos2_end = cos_end * cos_end;
  const std::vector<Material>& materials = scene_.materials();
  // The noise field's lattice for this frame (weakReturnNoise computes the same values).
  const int cell = std::max(1, sensor_.weak_blob_px);
  const int lw = w / cell + 2;
  const int lh = h / cell + 2;
  thread_local std::vector<float> lattice;
  lattice.resize(static_cast<std::size_t>(lw) * lh);
  for (int j = 0; j < lh; ++j)
    for (int i = 0; i < lw; ++i)
      lattice[static_cast<std::size_t>(j) * lw + i] = weakLattice(i, j, frame_index);
  const float inv_cell = 1.0f / static_cast<float>(cell);
  for (int v = 0; v < h; ++v) {
    const float* row = z.data() + static_cast<std::size_t>(v) * w;
    const float* up = v > 0 ? row - w : nullptr;
    const float* down = v + 1 < h ? row + w : nullptr;
    const float b = ray_y_[static_cast<std::size_t>(v)];
    const int j = v / cell;
    const float fv = static_cast<float>(v - j * cell) * inv_cell;
    const float* l0 = lattice.data() + static_cast<std::size_t>(j) * lw;
    const float* l1 = l0 + lw;
    for (int u = 0; u < w; ++u) {
      const std::size_t p = static_cast<std::size_t>(v) * w + u;
      const float d = row[u];
      if (d == 0.0f || lost[p]) continue;
      float s = sensor_.farFactor(d);
      if (use_materials) s *= materials[mat[p]].return_probability;
      if (grazing && s > 0.0f) {
        // Surface normal from the back-projected neighbours (the one with the smaller depth
        // change on each axis, so a silhouette does not bend the normal).
        const float a = ray_x_[static_cast<std::size_t>(u)];
        const float zl = u > 0 ? row[u - 1] : 0.0f;
        const float zr = u + 1 < w ? row[u + 1] : 0.0f;
        const float zt = up ? up[u] : 0.0f;
        const float zb = down ? down[u] : 0.0f;
        const int du = pickNeighbour(d, zl, zr);
        const int dv = pickNeighbour(d, zt, zb);
        if (du != 0 && dv != 0) {
          const int un = u + du;
          const float zu = du < 0 ? zl : zr;
          const float zv = dv < 0 ? zt : zb;
          const float au = ray_x_[static_cast<std::size_t>(un)];
          const float bv = ray_y_[static_cast<std::size_t>(v + dv)];
          // tu = P(u + du) - P(u), tv = P(v + dv) - P(v), P = z (a, b, 1); n = tu x tv.
          const float tux = au * zu - a * d, tuy = b * (zu - d), tuz = zu - d;
          const float tvx = a * (zv - d), tvy = bv * zv - b * d, tvz = zv - d;
          const float nx = tuy * tvz - tuz * tvy;
          const float ny = tuz * tvx - tux * tvz;
          const float nz = tux * tvy - tuy * tvx;
          const float nn = nx * nx + ny * ny + nz * nz;
          const float dot = (nx * a + ny * b + nz) * d;
          const float pp = (a * a + b * b + 1.0f) * d * d;
          const float dot2 = dot * dot;
          // cos^2 = dot^2 / (nn pp), compared without dividing; the ramp needs the cosine.
          if (nn > 0.0f && dot2 < cos2_start * nn * pp) {
            if (dot2 <= cos2_end * nn * pp) {
              s = 0.0f;
            } else {
              const float c = std::sqrt(dot2 / (nn * pp));
              s *= (c - cos_end) / cos_span;
            }
          }
        }
      }
      if (s < 1.0f) {
        const int i = u / cell;
        const float fu = static_cast<float>(u - i * cell) * inv_cell;
        const float top = l0[i] + (l0[i + 1] - l0[i]) * fu;
        const float bottom = l1[i] + (l1[i + 1] - l1[i]) * fu;
        if (!(top + (bottom - top) * fv < s)) lost[p] = 1;
      }
    }
  }
}

gmmap::RawDepthImage DepthRenderer::render(const gmmap::Pose& pose, int frame_index) const {
  const int w = sensor_.intrinsics.width;
  const int h = sensor_.intrinsics.height;
  // Per-thread scratch: avoids fresh allocations (and their page faults) per frame.
  thread_local std::vector<float> z;
  thread_local std::vector<std::uint16_t> mat;
  thread_local std::vector<std::uint8_t> lost;
  const bool use_materials = sensor_.material_returns && scene_.materials().size() > 1;
  renderTrueDepth(pose, z, use_materials ? &mat : nullptr);

  // Steps 3-4: pixels the sensor loses for physical reasons (shadow, weak signal).
  const bool shadow = sensor_.projector_baseline_m != 0.0f;
  const bool weak = sensor_.weakReturns();
  lost.assign(z.size(), 0);
  if (shadow)
    markProjectorShadow(z, w, h, sensor_.intrinsics.fx, sensor_.projector_baseline_m, lost);
  if (weak) markWeakReturns(z, use_materials ? &mat : nullptr, frame_index, lost);

  gmmap::RawDepthImage img;
  img.width = w;
  img.height = h;
  img.scale = sensor_.depth_scale;
  img.units.assign(z.size(), 0);

  const bool edges = sensor_.edge_threshold > 0.0f && sensor_.edge_dropout_probability > 0.0f;
  const float p_drop = sensor_.dropout_probability;
  // Given no random dropout, an edge pixel drops with edge_dropout_probability: one uniform u
  // decides both, random if u < p_drop, edge if p_drop <= u < p_drop_or_edge.
  const float p_drop_or_edge =
      edges ? p_drop + (1.0f - p_drop) * sensor_.edge_dropout_probability : p_drop;
  const float a = sensor_.noise_sigma_m;
  const float b = sensor_.noise_sigma_per_m2;
  const float rel = sensor_.edge_threshold;
  const float scale = sensor_.depth_scale;
  const bool disparity = sensor_.disparity_step_per_m2 > 0.0f;
  const bool output_step = sensor_.output_step_m > 0.0f;
  const std::uint64_t key = frameKey(seed_, static_cast<std::uint64_t>(frame_index));
  // Written without data-dependent branches in the pixel loop (the random draws would make them
  // mispredict): every test is computed and combined with bitwise operators.
  for (int v = 0; v < h; ++v) {
    const float* row = z.data() + static_cast<std::size_t>(v) * w;
    const float* up = v > 0 ? row - w : row;        // a missing neighbour repeats the pixel,
    const float* down = v + 1 < h ? row + w : row;  // which is never an edge
    const std::uint8_t* lost_row = lost.data() + static_cast<std::size_t>(v) * w;
    std::uint16_t* out = img.units.data() + static_cast<std::size_t>(v) * w;
    for (int u = 0; u < w; ++u) {
      const float d = row[u];
      if (d == 0.0f) continue;
      const std::size_t p = static_cast<std::size_t>(v) * w + u;
      // One hash per pixel: bits 0-15 decide dropout, bits 16-63 make the noise.
      const std::uint64_t r = itemHash(key, p);
      const float u01 = static_cast<float>(r & 0xFFFF) * (1.0f / 65536.0f);
      const float left = u > 0 ? row[u - 1] : d;
      const float right = u + 1 < w ? row[u + 1] : d;
      const float jump = rel * d;
      const bool edge = (left == 0.0f) | (right == 0.0f) | (up[u] == 0.0f) | (down[u] == 0.0f) |
                        (std::fabs(left - d) > jump) | (std::fabs(right - d) > jump) |
                        (std::fabs(up[u] - d) > jump) | (std::fabs(down[u] - d) > jump);
      const bool drop =
          (u01 < p_drop) | (edges & edge & (u01 < p_drop_or_edge)) | (lost_row[u] != 0);
      float noisy = d + (a + b * d * d) * approxNormal3(r >> 16);
      if (disparity) noisy = sensor_.quantiseDisparity(noisy);    // a predictable branch
      if (output_step) noisy = sensor_.roundToOutputStep(noisy);  // likewise
      // Round half up; noise pushing the depth below zero, or beyond 16 bits, gives no return.
      const float units = noisy * scale + 0.5f;
      const bool valid = (units >= 1.0f) & (units < 65536.0f) & !drop;
      const float clamped = std::min(std::max(units, 0.0f), 65535.0f);  // a defined conversion
      out[u] = valid ? static_cast<std::uint16_t>(static_cast<int>(clamped)) : std::uint16_t{0};
    }
  }
  return img;
}

}  // namespace gleanmer::scenarios
