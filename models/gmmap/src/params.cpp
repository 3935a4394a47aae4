#include "gleanmer/gmmap/params.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "gleanmer/gmmap/errors.h"
#include "gleanmer/gmmap/param_overrides.h"
#include "gleanmer/gmmap/types.h"

namespace gleanmer::gmmap {

namespace {

template <class T>
void require(bool ok, const char* key, T value, const char* rule) {
  if (ok) return;
  std::ostringstream os;
  os << "GmmapParams." << key << " = " << value << ": must be " << rule;
  throw InputError(os.str());
}

void requirePositive(float v, const char* key) {
  require(std::isfinite(v) && v > 0.0f, key, v, "finite and > 0");
}
void requireNonNegative(float v, const char* key) {
  require(std::isfinite(v) && v >= 0.0f, key, v, "finite and >= 0");
}

}  // namespace

void applyOverrides(const ParamOverrides& o, GmmapParams& p) {
  if (!o.free_bases.empty()) p.free_bases = freeBasesMethodFromString(o.free_bases);
  if (o.free_bases_rays > 0) p.free_bases_rays = o.free_bases_rays;
  if (!o.slope.empty()) p.slope = slopeModeFromString(o.slope);
  if (o.slope_lag > 0) p.slope_lag_pixels = o.slope_lag;
  if (!o.number_format.empty()) p.number_format = numberFormatFromString(o.number_format);
  if (o.query_batch > 0) p.query_batch = o.query_batch;
  validateParams(p);
}

void validateParams(const GmmapParams& p) {
  requirePositive(p.max_depth, "max_depth");
  requirePositive(p.adaptive_thresh_scale, "adaptive_thresh_scale");
  requirePositive(p.noise_floor, "noise_floor");
  requirePositive(p.noise_thresh, "noise_thresh");
  requirePositive(p.line_t, "line_t");
  require(p.occ_x_t >= 1, "occ_x_t", p.occ_x_t, ">= 1");
  require(p.ncheck_t >= 1, "ncheck_t", p.ncheck_t, ">= 1");
  require(p.max_incomplete_clusters >= 1 && p.max_incomplete_clusters <= 64,
          "max_incomplete_clusters", p.max_incomplete_clusters, "in [1, 64]");
  require(p.sparse_t >= 0, "sparse_t", p.sparse_t, ">= 0");
  require(std::isfinite(p.angle_t) && p.angle_t >= 0.0f && p.angle_t <= 1.0f, "angle_t", p.angle_t,
          "in [0, 1]");
  require(p.num_line_t >= 1, "num_line_t", p.num_line_t, ">= 1");
  require(p.num_pixels_t >= 1, "num_pixels_t", p.num_pixels_t, ">= 1");
  requireNonNegative(p.hell_thresh_squard_free, "hell_thresh_squard_free");
  requireNonNegative(p.hell_thresh_squard_obs_scale, "hell_thresh_squard_obs_scale");
  requireNonNegative(p.hell_thresh_squard_oversized_gau, "hell_thresh_squard_oversized_gau");
  requireNonNegative(p.hell_thresh_squard_min, "hell_thresh_squard_min");
  requireNonNegative(p.hell_thresh_squard_occ_cap, "hell_thresh_squard_occ_cap");
  requirePositive(p.min_gau_len, "min_gau_len");
  require(std::isfinite(p.frame_max_scale) && p.frame_max_scale >= 1.0f, "frame_max_scale",
          p.frame_max_scale, "finite and >= 1");
  requirePositive(p.fusion_max_scale, "fusion_max_scale");
  requirePositive(p.gau_bd_scale, "gau_bd_scale");
  requirePositive(p.unexplored_evidence, "unexplored_evidence");
  requireNonNegative(p.unexplored_variance, "unexplored_variance");
  requireNonNegative(p.free_space_dist_scale, "free_space_dist_scale");
  require(p.free_bases_rays == 1 || p.free_bases_rays == 6 || p.free_bases_rays == 7,
          "free_bases_rays", p.free_bases_rays, "1, 6 or 7");
  require(p.slope_lag_pixels >= 1 && p.slope_lag_pixels <= 16, "slope_lag_pixels",
          p.slope_lag_pixels, "in [1, 16]");
  require(p.query_batch >= 1 && p.query_batch <= 1024, "query_batch", p.query_batch,
          "in [1, 1024]");
  // The slab table must stay small (docs/gmmap.md section 1: 11-14 slabs for the shipped configs).
  require(p.max_depth / p.min_gau_len <= 4096.0f, "max_depth", p.max_depth,
          "<= 4096 * min_gau_len (slab table size)");
}

void validateIntrinsics(const CameraIntrinsics& k) {
  auto fail = [](const char* key, double v, const char* rule) {
    std::ostringstream os;
    os << "CameraIntrinsics." << key << " = " << v << ": must be " << rule;
    throw InputError(os.str());
  };
  if (k.width <= 0 || k.width > 16384) fail("width", k.width, "in [1, 16384]");
  if (k.height <= 0 || k.height > 16384) fail("height", k.height, "in [1, 16384]");
  if (!(std::isfinite(k.fx) && k.fx > 0.0f)) fail("fx", static_cast<double>(k.fx), "finite and > 0");
  if (!(std::isfinite(k.fy) && k.fy > 0.0f)) fail("fy", static_cast<double>(k.fy), "finite and > 0");
  if (!std::isfinite(k.cx)) fail("cx", static_cast<double>(k.cx), "finite");
  if (!std::isfinite(k.cy)) fail("cy", static_cast<double>(k.cy), "finite");
}

const char* toString(FreeBasesMethod m) {
  return m == FreeBasesMethod::kPixelRays ? "pixel-rays" : "occupied-gaussians";
}
const char* toString(SlopeMode m) {
  return m == SlopeMode::kExact ? "exact" : "approximate";
}
const char* toString(NumberFormat f) {
  return f == NumberFormat::kFloat32 ? "float32" : "float19";
}

FreeBasesMethod freeBasesMethodFromString(const std::string& s) {
  if (s == "pixel-rays") return FreeBasesMethod::kPixelRays;
  if (s == "occupied-gaussians") return FreeBasesMethod::kOccupiedGaussians;
  throw InputError("unknown free-bases method '" + s +
                   "' (expected pixel-rays|occupied-gaussians)");
}
SlopeMode slopeModeFromString(const std::string& s) {
  if (s == "exact") return SlopeMode::kExact;
  if (s == "approximate") return SlopeMode::kApproximate;
  throw InputError("unknown slope mode '" + s + "' (expected exact|approximate)");
}
NumberFormat numberFormatFromString(const std::string& s) {
  if (s == "float32") return NumberFormat::kFloat32;
  if (s == "float19") return NumberFormat::kFloat19;
  throw InputError("unknown number format '" + s + "' (expected float32|float19)");
}

GmmapParams presetTumRoom() {
  return GmmapParams{};
}

GmmapParams presetTartanAirSoulcity() {
  GmmapParams p;
  p.adaptive_thresh_scale = 0.70f;
  p.noise_floor = 0.05f;
  p.noise_thresh = 0.2f;
  p.line_t = 0.3f;
  p.sparse_t = 2;
  p.num_line_t = 8;
  p.hell_thresh_squard_free = 0.4f;
  p.hell_thresh_squard_obs_scale = 5.0f;
  p.hell_thresh_squard_oversized_gau = 0.4f;
  p.min_gau_len = 0.5f;
  p.fusion_max_scale = 10.0f;
  return p;
}

GmmapParams presetTartanAirGascola() {
  GmmapParams p = presetTartanAirSoulcity();
  p.noise_floor = 0.25f;
  p.noise_thresh = 0.5f;
  p.sparse_t = 5;
  p.min_gau_len = 0.6f;
  return p;
}

GmmapParams presetByName(const std::string& name) {
  if (name == "tum" || name == "room") return presetTumRoom();
  if (name == "soulcity" || name == "city") return presetTartanAirSoulcity();
  if (name == "gascola" || name == "forest") return presetTartanAirGascola();
  throw std::invalid_argument("unknown GMMap preset '" + name +
                              "' (expected tum|room, soulcity|city, gascola|forest)");
}

}  // namespace gleanmer::gmmap
