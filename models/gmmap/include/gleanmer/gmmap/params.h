#pragma once
// GMMap parameters (docs/gmmap.md section 3) and the Gleanmer chip's
// algorithm options (docs/architecture.md "Golden model"). Presets reproduce the reference code's
// shipped configs: example/indoor/tum.json (TUM fr1/room), example/indoor/tartanair.json
// (Soulcity), example/outdoor/tartanair.json (Gascola).

#include <string>

namespace gleanmer::gmmap {

// How free Gaussian bases are produced.
enum class FreeBasesMethod {
  kPixelRays,         // baseline GMMap: per-pixel ray sums accumulated in SS/SF
  kOccupiedGaussians  // Gleanmer: K representative rays sampled from each occupied Gaussian
};

// How the SS stage-2 slope is obtained.
enum class SlopeMode {
  kExact,       // slope from the segment's current LineVec (needs 4-cycle feedback in hardware)
  kApproximate  // slope as it was 4 pixels earlier (the chip's 1-cycle approximation)
};

// Storage precision of Gaussian fields other than the covariance.
enum class NumberFormat {
  kFloat32,
  kFloat19  // 1 sign, 8 exponent, 10 mantissa bits, round to nearest even
};

struct GmmapParams {
  // Sensor limits.
  float max_depth = 20.0f;  // m; pixels beyond are skipped

  // Scanline segmentation (SS).
  float adaptive_thresh_scale = 2.4f;  // 1/b in ICRA Eq. 3
  float noise_floor = 0.08f;           // m, n_min
  float noise_thresh = 0.2f;           // m, max z threshold
  float line_t = 0.3f;                 // m, max x threshold
  int occ_x_t = 10;                    // pixels, max gap to a segment's right end
  int ncheck_t = 16;                   // pixels, stage switch (trend established)
  int max_incomplete_clusters = 2;     // beta, SS queue capacity
  int sparse_t = 5;                    // keep a segment only if N > sparse_t

  // Segment fusion (SF).
  float angle_t = 0.5f;    // |cos| threshold for parallel segments
  int num_line_t = 16;     // keep cluster if NumLines >= num_line_t ...
  int num_pixels_t = 200;  // ... or N >= num_pixels_t

  // Fusion into the global map (squared Hellinger thresholds).
  float hell_thresh_squard_free = 0.07f;
  float hell_thresh_squard_obs_scale = 7.0f;
  float hell_thresh_squard_oversized_gau = 0.3f;
  float hell_thresh_squard_min = 1e-6f;
  float hell_thresh_squard_occ_cap = 0.9f;  // cap on the occupied threshold

  // Geometry.
  float min_gau_len = 0.5f;       // m, d_0
  float frame_max_scale = 4.0f;   // max slab thickness / d_0
  float fusion_max_scale = 8.0f;  // "large Gaussian" box side / d_0
  float gau_bd_scale = 2.0f;      // box half-extent in sigma (gau_fusion_bd = gau_rtree_bd)

  // Regression.
  float unexplored_evidence = 5e5f;   // pi0
  float unexplored_variance = 0.25f;  // sigma0^2

  // Debug scale of the free-basis merge threshold in the reference code ("leave at 1").
  float free_space_dist_scale = 1.0f;

  // Gleanmer algorithm options (defaults = baseline GMMap in float32).
  FreeBasesMethod free_bases = FreeBasesMethod::kPixelRays;
  int free_bases_rays = 7;  // K representative rays per occupied Gaussian: 1, 6 or 7
  SlopeMode slope = SlopeMode::kExact;
  int slope_lag_pixels = 4;  // kApproximate: LineVec as it was this many pixels (cycles) earlier
  NumberFormat number_format = NumberFormat::kFloat32;
  int query_batch = 16;  // coordinates per batch query (1 = one coordinate at a time)

  // alpha^2_h,occ before the cap (the reference's hell_thresh_squard_obs).
  float occupiedThresholdUncapped() const {
    return hell_thresh_squard_free * hell_thresh_squard_obs_scale;
  }
  // max_bbox_len of the reference: side of a "large Gaussian" box.
  float maxBoxLength() const { return min_gau_len * fusion_max_scale; }
};

// Checks every parameter's range; throws InputError naming the first bad key
// ("GmmapParams.noise_floor = -1: must be > 0").
void validateParams(const GmmapParams& p);

// Names used by the CLI and the map file.
const char* toString(FreeBasesMethod m);  // "pixel-rays" | "occupied-gaussians"
const char* toString(SlopeMode m);        // "exact" | "approximate"
const char* toString(NumberFormat f);     // "float32" | "float19"
// Inverse of toString; throws InputError.
FreeBasesMethod freeBasesMethodFromString(const std::string& s);
SlopeMode slopeModeFromString(const std::string& s);
NumberFormat numberFormatFromString(const std::string& s);

// Presets of the shipped configs (section 3 table).
GmmapParams presetTumRoom();
GmmapParams presetTartanAirSoulcity();
GmmapParams presetTartanAirGascola();
// "tum" | "room", "soulcity" | "city", "gascola" | "forest"; throws std::invalid_argument.
GmmapParams presetByName(const std::string& name);

}  // namespace gleanmer::gmmap
