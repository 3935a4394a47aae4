#include "gleanmer/scenarios/depth_renderer.h"

#include <algorithm>
#include <atomic>
#include <bit>
#include <cmath>
#include <cstring>
#include <exception>
#include <limits>
#include <mutex>
#include <optional>
#include <thread>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif
#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>
#define GLEANMER_AVX_PASS 1  // the compiler can target AVX per function and test for it
#endif

#include "cpu_features.h"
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

// A pixel ray's length per metre of z-depth, from its slopes x and y, and its inverse: the
// operations of pixelRay, which every other form of a pixel's ray repeats.
struct RayLength {
  float n;
  float inv_n;
};

inline RayLength rayLength(float x, float y) {
  const float n = std::sqrt(x * x + y * y + 1.0f);
  return {n, 1.0f / n};
}

struct SensorConstants {
  bool edges = false, disparity = false, output_step = false;
  float p_drop = 0.0f, p_drop_or_edge = 0.0f;
  float a = 0.0f, b = 0.0f, rel = 0.0f, scale = 1.0f;
  bool random = true;  // any noise or dropout: the pixels' hashes matter
  const SensorModel* sensor = nullptr;
  // With disparity steps: steps 7-9 per disparity level below disparity_levels (the renderer's
  // table), for the lanes.
  const std::uint16_t* disparity_units = nullptr;
  int disparity_levels = 0;
};

// Steps 5-9 of pixel u, as the scalar code always computed it: `d` its true depth, `left` ..
// `down` its neighbours' (a missing neighbour repeats the pixel, which is never an edge),
// `u01` and `normal` its draws (pixelDraws).
inline std::uint16_t sensorPixel(const SensorConstants& k, float d, float left, float right,
                                 float up, float down, bool lost, float u01, float normal) {
  if (d == 0.0f) return 0;
  const float jump = k.rel * d;
  // Bitwise on 0/1 integers: every test is evaluated, without branches, as in the lanes.
  const int edge = int(left == 0.0f) | int(right == 0.0f) | int(up == 0.0f) | int(down == 0.0f) |
                   int(std::fabs(left - d) > jump) | int(std::fabs(right - d) > jump) |
                   int(std::fabs(up - d) > jump) | int(std::fabs(down - d) > jump);
  const bool drop =
      (int(u01 < k.p_drop) | (int(k.edges) & edge & int(u01 < k.p_drop_or_edge)) | int(lost)) != 0;
  float noisy = d + (k.a + k.b * d * d) * normal;
  if (k.disparity) noisy = k.sensor->quantiseDisparity(noisy);
  if (k.output_step) noisy = k.sensor->roundToOutputStep(noisy);
  // Round half up; noise pushing the depth below zero, or beyond 16 bits, gives no return.
  const float units = noisy * k.scale + 0.5f;
  const bool valid = units >= 1.0f && units < 65536.0f && !drop;
  const float clamped = std::min(std::max(units, 0.0f), 65535.0f);  // a defined conversion
  return valid ? static_cast<std::uint16_t>(static_cast<int>(clamped)) : std::uint16_t{0};
}

// What steps 3-9 need of one frame; the threads share it.
struct SensorFrame {
  SensorConstants k;
  int w = 0, h = 0;
  const float* z = nullptr;                 // true depth, row-major
  const std::uint16_t* material = nullptr;  // per pixel; nullptr when materials do not matter
  std::uint64_t key = 0;                    // frameKey of the pixel hashes
  const float* ray_x = nullptr;             // per column
  const float* ray_y = nullptr;             // per row
  const float* ray_x_padded = nullptr;      // ray_x with a 0 before and after
  const float* zero_row = nullptr;          // w zeros: the neighbours beyond the image for step 4
  // Step 3: fx times the projector baseline; 0 = no shadow.
  float fb = 0.0f;
  // Step 4.
  bool weak = false, grazing = false;
  float cos_end = 0.0f, cos_span = 0.0f, cos2_start = 0.0f, cos2_end = 0.0f;
  const float* return_probability = nullptr;  // per material index, with `material`
  int materials = 0;                          // entries of return_probability
  int cell = 1;
  float inv_cell = 1.0f;
  const float* noise_rows = nullptr;  // the noise field along lattice row j: noise_rows + j w
  bool wide_lanes = true;             // RenderExecution::wide_lanes
  bool avx512 = true;                 // RenderExecution::avx512
};

// One thread's row buffers.
struct SensorRowScratch {
  std::vector<float> zero_padded, edge_padded;  // the row with 0 / its end pixels beyond its ends
  std::vector<float> shadow_column;             // step 3: the projector column of each pixel
  std::vector<std::uint8_t> lost;               // steps 3(-4): pixels lost for physical reasons
  std::vector<float> u01, normal;               // the pixels' draws
  std::vector<float> drop, noisy;               // the lanes' passes: drop masks, noisy depths
  void resize(int w) {
    const auto n = static_cast<std::size_t>(w);
    zero_padded.resize(n + 2);
    edge_padded.resize(n + 2);
    shadow_column.resize(n);
    lost.resize(n);
    u01.resize(n);
    normal.resize(n);
    drop.resize(n);
    noisy.resize(n);
  }
};

// The SSE2 lanes also compiled for AVX2 CPUs, picked at load time: the same 128-bit operations in
// the three-operand VEX encoding (fewer register copies). No FMA: "avx2" does not enable it.
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && defined(__ELF__)
#define GLEANMER_VEX_CLONES __attribute__((target_clones("avx2", "default")))
#else
#define GLEANMER_VEX_CLONES
#endif

// The draws of pixels first .. first + count - 1 from their hashes itemHash(key, pixel): bits
// 0-15 give the dropout uniform, bits 16-63 the noise. Integer operations and exact conversions
// of integers below 2^18 to float, then the scalar float steps, so every instruction set gives
// the same bits: where the compiler and the loader support it, a clone for CPUs with
// 64-bit vector multiplies (x86-64-v4: AVX-512) or 256-bit integer lanes (v3: AVX2) is picked
// at load time.
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && defined(__ELF__)
__attribute__((target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default")))
#endif
void pixelDraws(std::uint64_t key, std::size_t first, int count, float* u01, float* normal) {
  for (int i = 0; i < count; ++i) {
    const std::uint64_t r = itemHash(key, first + static_cast<std::size_t>(i));
    u01[i] = static_cast<float>(r & 0xFFFF) * (1.0f / 65536.0f);
    normal[i] = approxNormal3(r >> 16);
  }
}

// Step 3 for one row: marks (sets to 1) the pixels the projector does not illuminate.
void shadowRow(const float* row, int width, float fb, std::uint8_t* out) {
  // The projector at x = b sees the camera's pixel u (depth z) at column u - fx b / z (same row:
  // camera and projector are rectified along x). Walking away from the projector's side (right
  // to left for b > 0), a point is visible to the projector only if its projector column is left
  // of every column seen so far: otherwise a surface nearer to the projector covers it.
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

// Step 4 for pixel u of row v (true depth d != 0, not lost in step 3): whether its weak return
// is lost.
bool weakReturnLost(const SensorFrame& f, const float* row, const float* up, const float* down,
                    int v, int u) {
  const std::size_t p = static_cast<std::size_t>(v) * f.w + u;
  const float d = row[u];
  float s = f.k.sensor->farFactor(d);
  if (f.material) s *= f.return_probability[f.material[p]];
  if (f.grazing && s > 0.0f) {
    // Surface normal from the back-projected neighbours (the one with the smaller depth change
    // on each axis, so a silhouette does not bend the normal).
    const float a = f.ray_x[u];
    const float b = f.ray_y[v];
    const float zl = u > 0 ? row[u - 1] : 0.0f;
    const float zr = u + 1 < f.w ? row[u + 1] : 0.0f;
    const float zt = up ? up[u] : 0.0f;
    const float zb = down ? down[u] : 0.0f;
    const int du = pickNeighbour(d, zl, zr);
    const int dv = pickNeighbour(d, zt, zb);
    if (du != 0 && dv != 0) {
      const float zu = du < 0 ? zl : zr;
      const float zv = dv < 0 ? zt : zb;
      const float au = f.ray_x[u + du];
      const float bv = f.ray_y[v + dv];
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
      if (nn > 0.0f && dot2 < f.cos2_start * nn * pp) {
        if (dot2 <= f.cos2_end * nn * pp) {
          s = 0.0f;
        } else {
          const float c = std::sqrt(dot2 / (nn * pp));
          s *= (c - f.cos_end) / f.cos_span;
        }
      }
    }
  }
  if (!(s < 1.0f)) return false;
  const int j = v / f.cell;
  const float fv = static_cast<float>(v - j * f.cell) * f.inv_cell;
  const float top = f.noise_rows[static_cast<std::size_t>(j) * f.w + u];
  const float bottom = f.noise_rows[static_cast<std::size_t>(j + 1) * f.w + u];
  return !(top + (bottom - top) * fv < s);
}

#if defined(__SSE2__)
// std::floor of four floats (none NaN) with SSE2 only: truncate, step down where that rounded
// up, keep the sign of a zero, and leave |x| >= 2^23 (integers already, or infinite) unchanged.
// Equal to std::floor for every non-NaN float (checked for all 2^32 bit patterns).
inline __m128 floor4(__m128 x) {
  const __m128 big = _mm_set1_ps(8388608.0f);  // 2^23
  const __m128 sign = _mm_set1_ps(-0.0f);
  const __m128 c = _mm_min_ps(_mm_max_ps(x, _mm_sub_ps(_mm_setzero_ps(), big)), big);
  const __m128 t = _mm_cvtepi32_ps(_mm_cvttps_epi32(c));
  const __m128 up = _mm_cmpgt_ps(t, c);
  const __m128 down = _mm_sub_ps(t, _mm_and_ps(up, _mm_set1_ps(1.0f)));
  const __m128 signed_down = _mm_or_ps(_mm_andnot_ps(sign, down), _mm_and_ps(sign, x));
  const __m128 small = _mm_cmplt_ps(_mm_andnot_ps(sign, x), big);
  return _mm_or_ps(_mm_and_ps(small, signed_down), _mm_andnot_ps(small, x));
}

inline __m128 select4(__m128 mask, __m128 a, __m128 b) {
  return _mm_or_ps(_mm_and_ps(mask, a), _mm_andnot_ps(mask, b));
}

// Lane i all ones where bytes[i] != 0: four bytes widened in registers (four scalar stores read
// back as one vector would stall on store forwarding).
inline __m128 nonZeroBytes4(const std::uint8_t* bytes) {
  std::int32_t word;
  std::memcpy(&word, bytes, sizeof word);
  const __m128i zero = _mm_setzero_si128();
  const __m128i wide = _mm_unpacklo_epi16(_mm_unpacklo_epi8(_mm_cvtsi32_si128(word), zero), zero);
  return _mm_castsi128_ps(_mm_cmpgt_epi32(wide, zero));
}

// Step 3 for one row, the projector columns four at a time (the same division) and the walk
// without branches: a pixel without depth gets column +-infinity, which never moves the bound
// (its lost flag does not matter: it has no return anyway).
void shadowRowLanes(const float* row, int width, float fb, float* column, std::uint8_t* out) {
  const __m128 fb4 = _mm_set1_ps(fb);
  const __m128 none = _mm_set1_ps(fb > 0.0f ? std::numeric_limits<float>::infinity()
                                            : -std::numeric_limits<float>::infinity());
  const __m128 step = _mm_set1_ps(4.0f);
  __m128 index = _mm_setr_ps(0.0f, 1.0f, 2.0f, 3.0f);
  int u = 0;
  for (; u + 4 <= width; u += 4) {
    const __m128 d = _mm_loadu_ps(row + u);
    const __m128 col = _mm_sub_ps(index, _mm_div_ps(fb4, d));
    _mm_storeu_ps(column + u, select4(_mm_cmpeq_ps(d, _mm_setzero_ps()), none, col));
    index = _mm_add_ps(index, step);
  }
  for (; u < width; ++u) {
    const float d = row[u];
    column[u] = d == 0.0f ? (fb > 0.0f ? std::numeric_limits<float>::infinity()
                                       : -std::numeric_limits<float>::infinity())
                          : static_cast<float>(u) - fb / d;
  }
  // The walk as a scan four columns at a time: within a block the running bound by two shifted
  // minima (maxima), then the bound carried in from the blocks before. min and max are exact, so
  // the bounds (and the flags) are the walk's.
  const __m128 none_fill = none;
  auto storeFlags = [](std::uint8_t* dst, __m128 mask) {  // four 0/1 bytes
    const __m128i words = _mm_packs_epi32(_mm_castps_si128(mask), _mm_castps_si128(mask));
    const __m128i bytes = _mm_and_si128(_mm_packs_epi16(words, words), _mm_set1_epi8(1));
    const std::int32_t flags = _mm_cvtsi128_si32(bytes);
    std::memcpy(dst, &flags, sizeof flags);
  };
  if (fb > 0.0f) {
    float seen = std::numeric_limits<float>::infinity();
    int x = width - 1;
    for (; (x + 1) % 4 != 0; --x) {
      const float col = column[x];
      out[x] = col >= seen;
      seen = std::min(seen, col);
    }
    // Lanes i <- i + 1 (i + 2), the last from `fill`.
    auto down1 = [](__m128 m, __m128 fill) {
      return _mm_shuffle_ps(m, _mm_shuffle_ps(m, fill, _MM_SHUFFLE(0, 0, 3, 3)),
                            _MM_SHUFFLE(2, 0, 2, 1));
    };
    auto down2 = [](__m128 m, __m128 fill) {
      return _mm_shuffle_ps(m, fill, _MM_SHUFFLE(0, 0, 3, 2));
    };
    __m128 carry = _mm_set1_ps(seen);
    for (x -= 3; x >= 0; x -= 4) {
      const __m128 col = _mm_loadu_ps(column + x);
      const __m128 m1 = _mm_min_ps(col, down1(col, none_fill));
      const __m128 incl = _mm_min_ps(_mm_min_ps(m1, down2(m1, none_fill)), carry);
      storeFlags(out + x, _mm_cmpge_ps(col, down1(incl, carry)));
      carry = _mm_shuffle_ps(incl, incl, _MM_SHUFFLE(0, 0, 0, 0));
    }
  } else {
    // Lanes i <- i - 1 (i - 2), the first from `fill`.
    auto up1 = [](__m128 m, __m128 fill) {
      return _mm_shuffle_ps(_mm_shuffle_ps(fill, m, _MM_SHUFFLE(0, 0, 0, 0)), m,
                            _MM_SHUFFLE(2, 1, 2, 0));
    };
    auto up2 = [](__m128 m, __m128 fill) {
      return _mm_shuffle_ps(fill, m, _MM_SHUFFLE(1, 0, 0, 0));
    };
    __m128 carry = _mm_set1_ps(-std::numeric_limits<float>::infinity());
    int x = 0;
    for (; x + 4 <= width; x += 4) {
      const __m128 col = _mm_loadu_ps(column + x);
      const __m128 m1 = _mm_max_ps(col, up1(col, none_fill));
      const __m128 incl = _mm_max_ps(_mm_max_ps(m1, up2(m1, none_fill)), carry);
      storeFlags(out + x, _mm_cmple_ps(col, up1(incl, carry)));
      carry = _mm_shuffle_ps(incl, incl, _MM_SHUFFLE(3, 3, 3, 3));
    }
    float seen = _mm_cvtss_f32(carry);
    for (; x < width; ++x) {
      const float col = column[x];
      out[x] = col <= seen;
      seen = std::max(seen, col);
    }
  }
}
#endif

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
  // sensorPixel's steps 7-9 from a level d: z = 1 / (k d), 0 for d = 0.
  if (sensor_.disparity_step_per_m2 > 0.0f) {
    // One entry more than the levels: a 32-bit gather of the last level reads two bytes past it.
    disparity_units_.assign(kDisparityLevels + 1, std::uint16_t{0});
    const float dk = sensor_.disparity_step_per_m2;
    for (int level = 0; level < kDisparityLevels; ++level) {
      const auto d = static_cast<float>(level);
      const float z = sensor_.roundToOutputStep(d >= 1.0f ? 1.0f / (dk * d) : 0.0f);
      const float units = z * sensor_.depth_scale + 0.5f;
      const bool valid = (units >= 1.0f) & (units < 65536.0f);
      const float clamped = std::min(std::max(units, 0.0f), 65535.0f);
      disparity_units_[static_cast<std::size_t>(level)] =
          valid ? static_cast<std::uint16_t>(static_cast<int>(clamped)) : std::uint16_t{0};
    }
  }
}

DepthRenderer::PixelRay DepthRenderer::pixelRay(const gmmap::Pose& pose, int u, int v) const {
  const Eigen::Vector3f c0 = pose.rotation.col(0);
  const Eigen::Vector3f c1 = pose.rotation.col(1);
  const Eigen::Vector3f c2 = pose.rotation.col(2);
  const float x = ray_x_[static_cast<std::size_t>(u)];
  const float y = ray_y_[static_cast<std::size_t>(v)];
  const RayLength len = rayLength(x, y);
  PixelRay r;
  r.length = len.n;
  r.inv_length = len.inv_n;
  r.dir = (c0 * x + (c1 * y + c2)) * r.inv_length;
  return r;
}

// One frame's rays (pixelRay, inline: the corner rays of a tile use the same function, so every
// pixel ray lies inside its tile's bundle) and where its pixels go.
struct DepthRenderer::TrueDepthFrame {
  Eigen::Vector3f c0, c1, c2;
  int w = 0, h = 0;
  float max_z = 0.0f, min_z = 0.0f;
  float bundle_range = 0.0f;  // max_z times the longest ray (at a corner)
  bool packets = true;
  bool wide = false;  // packetRays in AVX lanes
  float* z = nullptr;
  std::uint16_t* material = nullptr;
};

#if defined(GLEANMER_AVX_PASS)
namespace {

// packetRays' lanes in one AVX register: the same operations on eight lanes.
__attribute__((target("avx"))) void packetRays8(const float* x_row, float y,
                                                const Eigen::Vector3f& c0, const float (&c1y_c2)[3],
                                                float max_z, CoherentRayCaster::Packet& packet,
                                                float* inv_n) {
  const __m256 x = _mm256_loadu_ps(x_row);
  const __m256 one = _mm256_set1_ps(1.0f);
  const __m256 n =
      _mm256_sqrt_ps(_mm256_add_ps(_mm256_add_ps(_mm256_mul_ps(x, x), _mm256_set1_ps(y * y)), one));
  const __m256 inv = _mm256_div_ps(one, n);
  for (int a = 0; a < 3; ++a) {
    const __m256 d =
        _mm256_add_ps(_mm256_mul_ps(_mm256_set1_ps(c0[a]), x), _mm256_set1_ps(c1y_c2[a]));
    _mm256_store_ps(packet.dir[a], _mm256_mul_ps(d, inv));
  }
  _mm256_storeu_ps(inv_n, inv);
  _mm256_store_ps(packet.max_range, _mm256_mul_ps(_mm256_set1_ps(max_z), n));
}

}  // namespace
#endif

// The rays of pixels (u .. u + Packet::kRays - 1, v), as `ray` in castTileRow computes them one
// at a time (the same operations per component), and their inverse lengths.
void DepthRenderer::packetRays(const TrueDepthFrame& f, int u, int v,
                               CoherentRayCaster::Packet& packet,
                               float (&inv_n)[CoherentRayCaster::Packet::kRays]) const {
  constexpr int kRays = CoherentRayCaster::Packet::kRays;
  const float y = ray_y_[static_cast<std::size_t>(v)];
#if defined(__SSE2__)
  static_assert(kRays % 4 == 0);
  float c1y_c2[3];
  for (int a = 0; a < 3; ++a)
    c1y_c2[a] = f.c1[a] * y + f.c2[a];
#if defined(GLEANMER_AVX_PASS)
  if (f.wide) {
    static_assert(kRays == 8);
    packetRays8(ray_x_.data() + u, y, f.c0, c1y_c2, f.max_z, packet, inv_n);
    return;
  }
#endif
  const __m128 y2_4 = _mm_set1_ps(y * y);
  const __m128 one = _mm_set1_ps(1.0f);
  for (int g = 0; g < kRays; g += 4) {
    const __m128 x = _mm_loadu_ps(ray_x_.data() + u + g);
    // rayLength's operations, in its order (sqrt and division are exact in lanes too).
    const __m128 n = _mm_sqrt_ps(_mm_add_ps(_mm_add_ps(_mm_mul_ps(x, x), y2_4), one));
    const __m128 inv = _mm_div_ps(one, n);
    for (int a = 0; a < 3; ++a) {
      const __m128 d = _mm_add_ps(_mm_mul_ps(_mm_set1_ps(f.c0[a]), x), _mm_set1_ps(c1y_c2[a]));
      _mm_store_ps(packet.dir[a] + g, _mm_mul_ps(d, inv));
    }
    _mm_storeu_ps(inv_n + g, inv);
    _mm_store_ps(packet.max_range + g, _mm_mul_ps(_mm_set1_ps(f.max_z), n));
  }
#else
  for (int i = 0; i < kRays; ++i) {
    const float x = ray_x_[static_cast<std::size_t>(u + i)];
    const RayLength len = rayLength(x, y);
    const Eigen::Vector3f d = (f.c0 * x + (f.c1 * y + f.c2)) * len.inv_n;
    for (int a = 0; a < 3; ++a)
      packet.dir[a][i] = d[a];
    inv_n[i] = len.inv_n;
    packet.max_range[i] = f.max_z * len.n;
  }
#endif
}

// Tiles of kTile x kTile pixels walk the BVH; their rays go sub-tile by sub-tile (kSubTile x
// kSubTile, row-major in the tile), inside a sub-tile row by row, left to right, in packets
// where packets are on (eight, a sub-tile's row). `hint` runs through them in that order. With
// `hint_log`, the hint after every cast (packet or single ray) is appended. With `stop_at` (the log
// of an earlier pass over the same row that started from another hint) the pass stops, returning
// true, after the first cast that leaves the hint the earlier pass had there: from that point on
// the earlier pass's pixels are the ones this pass would compute.
bool DepthRenderer::castTileRow(const TrueDepthFrame& f, CoherentRayCaster& caster, int v0,
                                std::uint32_t& hint, std::vector<std::uint32_t>* hint_log,
                                const std::vector<std::uint32_t>* stop_at) const {
  const int w = f.w;
  auto ray = [&](int u, int v, float& inv_n, float& n) {
    const float x = ray_x_[u];
    const float y = ray_y_[v];
    const RayLength len = rayLength(x, y);
    n = len.n;
    inv_n = len.inv_n;
    return Eigen::Vector3f((f.c0 * x + (f.c1 * y + f.c2)) * inv_n);
  };
  auto store = [&](float* out, std::uint16_t* mat, int u, bool hit, float t, float inv_n,
                   std::uint32_t prim) {
    float value = 0.0f;
    std::uint16_t m = 0;
    if (hit) {
      const float depth = t * inv_n;
      if (!(depth > f.max_z || depth < f.min_z || !(depth > 0.0f))) {
        value = depth;
        if (prim != CoherentRayCaster::kNoPrimitive) m = scene_.primitiveMaterial(prim);
      }
    }
    out[u] = value;
    if (mat) mat[u] = m;
  };
  std::size_t step = 0;
  auto stepDone = [&] {
    if (hint_log) hint_log->push_back(hint);
    return stop_at && step < stop_at->size() && (*stop_at)[step++] == hint;
  };
  float n, inv_n;
  constexpr int kRays = CoherentRayCaster::Packet::kRays;
  CoherentRayCaster::Packet packets[2];
  float packet_inv[2][kRays];
#if defined(__SSE2__)
  const __m128 max_z4 = _mm_set1_ps(f.max_z);
  const __m128 min_z4 = _mm_set1_ps(f.min_z);
#endif
  // The results of a cast packet (rays u .. u + kRays - 1 of row v) into the images.
  auto storePacket = [&](const CoherentRayCaster::Packet& packet, const float(&inv)[kRays], int u,
                         int v) {
    float* out = f.z + static_cast<std::size_t>(v) * w;
    std::uint16_t* mat = f.material ? f.material + static_cast<std::size_t>(v) * w : nullptr;
#if defined(__SSE2__)
    // `store` four rays at a time, without its branches.
    __m128i ok[kRays / 4];
    int ok_bits = 0;
    for (int g = 0; g < kRays; g += 4) {
      const __m128 depth = _mm_mul_ps(_mm_load_ps(packet.t + g), _mm_loadu_ps(inv + g));
      const __m128 bad =
          _mm_or_ps(_mm_or_ps(_mm_cmpgt_ps(depth, max_z4), _mm_cmplt_ps(depth, min_z4)),
                    _mm_cmpngt_ps(depth, _mm_setzero_ps()));
      const __m128 ok_g =
          _mm_andnot_ps(bad, nonZeroBytes4(reinterpret_cast<const std::uint8_t*>(packet.hit + g)));
      _mm_storeu_ps(out + u + g, _mm_and_ps(ok_g, depth));
      ok[g / 4] = _mm_castps_si128(ok_g);
      ok_bits |= _mm_movemask_ps(ok_g) << g;
    }
    if (mat && packet.sole != CoherentRayCaster::kNoPrimitive) {
      // Every return hit one primitive: its material for all of them.
      const std::uint16_t m = scene_.primitiveMaterial(packet.sole);
      _mm_storeu_si128(
          reinterpret_cast<__m128i*>(mat + u),
          _mm_and_si128(_mm_set1_epi16(static_cast<short>(m)), _mm_packs_epi32(ok[0], ok[1])));
    } else if (mat) {
      static_assert(kRays == 8);
      // A packet's returns mostly hit one primitive: then one material for all of them.
      const std::uint32_t first = ok_bits != 0
                                      ? packet.primitive[std::countr_zero(unsigned(ok_bits))]
                                      : CoherentRayCaster::kNoPrimitive;
      const __m128i first4 = _mm_set1_epi32(static_cast<int>(first));
      const int same =
          _mm_movemask_ps(_mm_castsi128_ps(_mm_cmpeq_epi32(
              _mm_load_si128(reinterpret_cast<const __m128i*>(packet.primitive)), first4))) |
          _mm_movemask_ps(_mm_castsi128_ps(_mm_cmpeq_epi32(
              _mm_load_si128(reinterpret_cast<const __m128i*>(packet.primitive + 4)), first4)))
              << 4;
      if (ok_bits == 0 ||
          (first != CoherentRayCaster::kNoPrimitive && (same & ok_bits) == ok_bits)) {
        const std::uint16_t m = ok_bits != 0 ? scene_.primitiveMaterial(first) : std::uint16_t{0};
        _mm_storeu_si128(
            reinterpret_cast<__m128i*>(mat + u),
            _mm_and_si128(_mm_set1_epi16(static_cast<short>(m)), _mm_packs_epi32(ok[0], ok[1])));
      } else {
        for (int i = 0; i < kRays; ++i) {
          const std::uint32_t prim = packet.primitive[i];
          mat[u + i] = ((ok_bits >> i) & 1) && prim != CoherentRayCaster::kNoPrimitive
                           ? scene_.primitiveMaterial(prim)
                           : std::uint16_t{0};
        }
      }
    }
#else
    for (int i = 0; i < kRays; ++i)
      store(out, mat, u + i, packet.hit[i], packet.t[i], inv[i], packet.primitive[i]);
#endif
  };
  const int v1 = std::min(v0 + kTile, f.h) - 1;
  for (int u0 = 0; u0 < w; u0 += kTile) {
    const int u1 = std::min(u0 + kTile, w) - 1;
    const Eigen::Vector3f corners[4] = {ray(u0, v0, inv_n, n), ray(u1, v0, inv_n, n),
                                        ray(u1, v1, inv_n, n), ray(u0, v1, inv_n, n)};
    caster.setBundle(corners, f.bundle_range);
    for (int sv0 = v0; sv0 <= v1; sv0 += kSubTile) {
      const int sv1 = std::min(sv0 + kSubTile - 1, v1);
      for (int su0 = u0; su0 <= u1; su0 += kSubTile) {
        const int su1 = std::min(su0 + kSubTile - 1, u1);
        // Sub-tile rows one packet wide go two at a time (castPackets: one walk for both).
        const bool pairs = f.packets && su1 - su0 + 1 == kRays;
        for (int v = sv0; v <= sv1; ++v) {
          if (pairs && v + 1 <= sv1) {
            packetRays(f, su0, v, packets[0], packet_inv[0]);
            packetRays(f, su0, v + 1, packets[1], packet_inv[1]);
            caster.castPackets(packets[0], packets[1], hint);
            storePacket(packets[0], packet_inv[0], su0, v);
            storePacket(packets[1], packet_inv[1], su0, v + 1);
            ++v;
            if (stepDone()) return true;
            continue;
          }
          float* out = f.z + static_cast<std::size_t>(v) * w;
          std::uint16_t* mat = f.material ? f.material + static_cast<std::size_t>(v) * w : nullptr;
          int u = su0;
          if (f.packets) {
            for (; u + kRays - 1 <= su1; u += kRays) {
              packetRays(f, u, v, packets[0], packet_inv[0]);
              caster.castPacket(packets[0], hint);
              storePacket(packets[0], packet_inv[0], u, v);
              if (stepDone()) return true;
            }
          }
          for (; u <= su1; ++u) {
            const Eigen::Vector3f d = ray(u, v, inv_n, n);
            std::uint32_t prim = CoherentRayCaster::kNoPrimitive;
            float t;
            const bool hit = caster.castInto(d, f.max_z * n, hint, &prim, t);
            store(out, mat, u, hit, t, inv_n, prim);
            if (stepDone()) return true;
          }
        }
      }
    }
  }
  return false;
}

void DepthRenderer::renderTrueDepth(const gmmap::Pose& pose, std::vector<float>& z,
                                    std::vector<std::uint16_t>* material,
                                    const RenderExecution& execution) const {
  const int w = sensor_.intrinsics.width;
  const int h = sensor_.intrinsics.height;
  // Every pixel is stored by its tile: no clearing.
  z.resize(static_cast<std::size_t>(w) * h);
  if (material) material->resize(z.size());
  TrueDepthFrame f;
  f.c0 = pose.rotation.col(0);
  f.c1 = pose.rotation.col(1);
  f.c2 = pose.rotation.col(2);
  f.w = w;
  f.h = h;
  f.max_z = sensor_.max_range_m;
  f.min_z = sensor_.min_range_m;
  f.packets = execution.packets;
#if defined(GLEANMER_AVX_PASS)
  f.wide = execution.wide_lanes && detail::cpuHasAvx();
#endif
  f.z = z.data();
  f.material = material ? material->data() : nullptr;
  // The longest ray of the image is at a corner.
  float n_max = 0.0f;
  for (int v : {0, h - 1}) {
    for (int u : {0, w - 1})
      n_max = std::max(
          n_max,
          rayLength(ray_x_[static_cast<std::size_t>(u)], ray_y_[static_cast<std::size_t>(v)]).n);
  }
  f.bundle_range = f.max_z * n_max;
  constexpr std::uint32_t kNoHint = std::numeric_limits<std::uint32_t>::max();
  const int tile_rows = (h + kTile - 1) / kTile;
  const int threads = std::min(std::max(execution.threads, 1), tile_rows);
  if (threads == 1) {
    CoherentRayCaster caster(scene_, pose.translation, execution.wide_lanes, execution.avx512);
    std::uint32_t hint = kNoHint;
    for (int r = 0; r < tile_rows; ++r)
      castTileRow(f, caster, r * kTile, hint, nullptr, nullptr);
    return;
  }
  // In parallel, every row of tiles but the first starts without a hint, logging the hints it
  // leaves. Then, in order, a row whose true incoming hint (the previous row's last) is another
  // is cast again from it until its hints meet the log (normally after one packet), so the
  // pixels are those of the sequential pass.
  thread_local std::vector<std::vector<std::uint32_t>> log_scratch;
  // A reference the helper threads can use (a thread_local named in them would be their own).
  std::vector<std::vector<std::uint32_t>>& logs = log_scratch;
  logs.resize(static_cast<std::size_t>(tile_rows));
  std::vector<std::uint32_t> last_hint(static_cast<std::size_t>(tile_rows), kNoHint);
  std::atomic<int> next{0};
  std::exception_ptr error;
  std::mutex error_mutex;
  auto work = [&] {
    try {
      CoherentRayCaster caster(scene_, pose.translation, execution.wide_lanes, execution.avx512);
      for (int r; (r = next.fetch_add(1)) < tile_rows;) {
        auto& log = logs[static_cast<std::size_t>(r)];
        log.clear();
        std::uint32_t hint = kNoHint;
        castTileRow(f, caster, r * kTile, hint, r > 0 ? &log : nullptr, nullptr);
        last_hint[static_cast<std::size_t>(r)] = hint;
      }
    } catch (...) {
      const std::lock_guard<std::mutex> lock(error_mutex);
      error = std::current_exception();
    }
  };
  std::vector<std::thread> helpers;
  for (int t = 1; t < threads; ++t)
    helpers.emplace_back(work);
  work();
  for (std::thread& t : helpers)
    t.join();
  if (error) std::rethrow_exception(error);
  std::uint32_t hint = last_hint[0];
  std::optional<CoherentRayCaster> caster;
  for (int r = 1; r < tile_rows; ++r) {
    const auto& log = logs[static_cast<std::size_t>(r)];
    if (hint != kNoHint) {
      if (!caster) caster.emplace(scene_, pose.translation, execution.wide_lanes, execution.avx512);
      std::uint32_t own = hint;
      if (!castTileRow(f, *caster, r * kTile, own, nullptr, &log)) {
        hint = own;  // never met the log: the whole row is cast again
        continue;
      }
    }
    hint = last_hint[static_cast<std::size_t>(r)];
  }
}

namespace {

#if defined(__SSE2__)
#if defined(GLEANMER_AVX_PASS)
// The eight-lane helpers of the sensor passes (sensor_passes8.inc).
__attribute__((target("avx"))) inline __m256 select8(__m256 mask, __m256 x, __m256 y) {
  return _mm256_or_ps(_mm256_and_ps(mask, x), _mm256_andnot_ps(mask, y));
}

__attribute__((target("avx"))) inline __m256 nonZeroBytes8(const std::uint8_t* bytes) {
  std::int64_t word;
  std::memcpy(&word, bytes, sizeof word);
  const __m128i zero = _mm_setzero_si128();
  const __m128i b16 = _mm_unpacklo_epi8(_mm_cvtsi64_si128(word), zero);
  const __m128i lo = _mm_cmpgt_epi32(_mm_unpacklo_epi16(b16, zero), zero);
  const __m128i hi = _mm_cmpgt_epi32(_mm_unpackhi_epi16(b16, zero), zero);
  return _mm256_insertf128_ps(_mm256_castps128_ps256(_mm_castsi128_ps(lo)), _mm_castsi128_ps(hi),
                              1);
}

// pickNeighbour: -1 (mask `minus`) or +1 (mask `plus`), neither if both are 0.
__attribute__((target("avx"))) inline void pick8(__m256 here, __m256 m, __m256 p, __m256& minus,
                                                 __m256& plus) {
  const __m256 zero = _mm256_setzero_ps();
  const __m256 sign = _mm256_set1_ps(-0.0f);
  const __m256 all = _mm256_castsi256_ps(_mm256_set1_epi32(-1));
  const __m256 ok_m = _mm256_cmp_ps(m, zero, _CMP_NEQ_UQ);
  const __m256 ok_p = _mm256_cmp_ps(p, zero, _CMP_NEQ_UQ);
  const __m256 closer = _mm256_cmp_ps(_mm256_andnot_ps(sign, _mm256_sub_ps(m, here)),
                                      _mm256_andnot_ps(sign, _mm256_sub_ps(p, here)), _CMP_LE_OQ);
  minus = _mm256_and_ps(ok_m, _mm256_or_ps(_mm256_andnot_ps(ok_p, all), closer));
  plus = _mm256_andnot_ps(minus, ok_p);
}

__attribute__((target("avx"))) inline __m256 floor8(__m256 x) {
  return _mm256_round_ps(x, _MM_FROUND_TO_NEG_INF | _MM_FROUND_NO_EXC);
}

// weakPass8, noisePass8 and quantisePass8 for AVX, and the same passes with the suffix Avx512
// for CPUs with AVX-512 (F and VL), from one source: the EVEX encoding's 32 registers hold the
// weak-return pass's state without spills. No FMA in either (-ffp-contract=off).
#define GLEANMER_PASS_TARGET "avx"
#define GLEANMER_PASS(name) name
#define GLEANMER_PASS_GATHER 0
#include "sensor_passes8.inc"
#undef GLEANMER_PASS_TARGET
#undef GLEANMER_PASS
#undef GLEANMER_PASS_GATHER
#define GLEANMER_PASS_TARGET "avx,avx2,avx512f,avx512vl"
#define GLEANMER_PASS(name) name##Avx512
#define GLEANMER_PASS_GATHER 1
#include "sensor_passes8.inc"
#undef GLEANMER_PASS_TARGET
#undef GLEANMER_PASS
#undef GLEANMER_PASS_GATHER

#endif

// Steps 4-9 of row v eight pixels at a time, up to the last full eight (returned): the scalar
// operations in their order on every pixel, with selects for their branches (a pixel's weak-return
// test is computed whether or not it is needed; only the selected lanes count). Step 4's loss is
// or-ed into the pixel's drop directly: a lost pixel is never examined again.
GLEANMER_VEX_CLONES
int sensorRowLanes(const SensorFrame& f, int v, SensorRowScratch& s, std::uint16_t* out) {
  const SensorConstants& k = f.k;
  const int w = f.w;
  const float* row = f.z + static_cast<std::size_t>(v) * w;
  const float* zp = s.zero_padded.data();
  const float* ep = s.edge_padded.data();
  // Step 4's neighbours beyond the image are 0; step 5's repeat the pixel (never an edge).
  const float* weak_up = v > 0 ? row - w : f.zero_row;
  const float* weak_down = v + 1 < f.h ? row + w : f.zero_row;
  const float* edge_up = v > 0 ? row - w : row;
  const float* edge_down = v + 1 < f.h ? row + w : row;
  const std::uint16_t* mat = f.material ? f.material + static_cast<std::size_t>(v) * w : nullptr;
  const std::uint8_t* lost = s.lost.data();

  const __m128 zero = _mm_setzero_ps();
  const __m128 all = _mm_castsi128_ps(_mm_set1_epi32(-1));
  const __m128 one = _mm_set1_ps(1.0f);
  const __m128 half = _mm_set1_ps(0.5f);
  const __m128 sign = _mm_set1_ps(-0.0f);
  // Step 4.
  const SensorModel& sensor = *k.sensor;
  const bool far_on = sensor.weak_far_end_m > 0.0f;
  const __m128 far_start = _mm_set1_ps(sensor.weak_far_start_m);
  const __m128 far_end = _mm_set1_ps(sensor.weak_far_end_m);
  const __m128 far_span = _mm_set1_ps(sensor.weak_far_end_m - sensor.weak_far_start_m);
  const __m128 bb = _mm_set1_ps(f.ray_y[v]);
  const __m128 b_minus = _mm_set1_ps(v > 0 ? f.ray_y[v - 1] : 0.0f);
  const __m128 b_plus = _mm_set1_ps(v + 1 < f.h ? f.ray_y[v + 1] : 0.0f);
  const __m128 c2s = _mm_set1_ps(f.cos2_start);
  const __m128 c2e = _mm_set1_ps(f.cos2_end);
  const __m128 ce = _mm_set1_ps(f.cos_end);
  const __m128 cspan = _mm_set1_ps(f.cos_span);
  const int j = v / f.cell;
  const __m128 fv = _mm_set1_ps(static_cast<float>(v - j * f.cell) * f.inv_cell);
  const float* noise_top = f.weak ? f.noise_rows + static_cast<std::size_t>(j) * w : nullptr;
  const float* noise_bottom = f.weak ? noise_top + w : nullptr;
  // pickNeighbour: -1 (mask `minus`) or +1 (mask `plus`), neither if both are 0.
  auto pick = [&](__m128 here, __m128 m, __m128 p, __m128& minus, __m128& plus) {
    const __m128 ok_m = _mm_cmpneq_ps(m, zero);
    const __m128 ok_p = _mm_cmpneq_ps(p, zero);
    const __m128 closer = _mm_cmple_ps(_mm_andnot_ps(sign, _mm_sub_ps(m, here)),
                                       _mm_andnot_ps(sign, _mm_sub_ps(p, here)));
    minus = _mm_and_ps(ok_m, _mm_or_ps(_mm_andnot_ps(ok_p, all), closer));
    plus = _mm_andnot_ps(minus, ok_p);
  };
  // Steps 5-9.
  const __m128 rel = _mm_set1_ps(k.rel);
  const __m128 p_drop = _mm_set1_ps(k.p_drop);
  const __m128 p_drop_or_edge = _mm_set1_ps(k.p_drop_or_edge);
  const __m128 edges = _mm_castsi128_ps(_mm_set1_epi32(k.edges ? -1 : 0));
  const __m128 a = _mm_set1_ps(k.a);
  const __m128 b = _mm_set1_ps(k.b);
  const __m128 scale = _mm_set1_ps(k.scale);
  const __m128 top = _mm_set1_ps(65536.0f);
  const __m128 max_units = _mm_set1_ps(65535.0f);
  const __m128 dk = _mm_set1_ps(sensor.disparity_step_per_m2);
  const __m128 out_step = _mm_set1_ps(sensor.output_step_m);
  const __m128 levels = _mm_set1_ps(static_cast<float>(k.disparity_levels));
  const __m128i bias = _mm_set1_epi32(32768);
  const __m128i flip = _mm_set1_epi16(static_cast<short>(0x8000));

  // Three passes over the row, each short enough for the out-of-order core to overlap its
  // iterations (one pass of all steps is bound by its long chain of dependent operations).
  const int end = w - w % 8;
  float* drop_mask = s.drop.data();  // all ones where the pixel returns nothing
  float* noisy_row = s.noisy.data();
  // Step 3's and 4's losses.
#if defined(GLEANMER_AVX_PASS)
  const bool avx = detail::cpuHasAvx() && f.wide_lanes;
  const bool avx512 = avx && detail::cpuHasAvx512() && f.avx512;
  if (avx512) {
    weakPass8Avx512(f, v, zp, weak_up, weak_down, lost, end, drop_mask);
  } else if (avx) {
    weakPass8(f, v, zp, weak_up, weak_down, lost, end, drop_mask);
  }
#else
  constexpr bool avx = false;
#endif
  for (int x = 0; x < end && !avx; x += 4) {
    const __m128 d = _mm_loadu_ps(zp + x + 1);
    __m128 drop = nonZeroBytes4(lost + x);
    if (f.weak) {
      // SensorModel::farFactor.
      __m128 sig = one;
      if (far_on) {
        const __m128 near = _mm_cmple_ps(d, far_start);
        const __m128 beyond_far = _mm_cmpge_ps(d, far_end);
        // The ramp's division only where a lane is on the ramp.
        const __m128 ramp = _mm_movemask_ps(_mm_or_ps(near, beyond_far)) == 0xF
                                ? zero
                                : _mm_div_ps(_mm_sub_ps(far_end, d), far_span);
        sig = select4(near, one, select4(beyond_far, zero, ramp));
      }
      if (mat) {
        sig = _mm_mul_ps(
            sig, _mm_setr_ps(f.return_probability[mat[x]], f.return_probability[mat[x + 1]],
                             f.return_probability[mat[x + 2]], f.return_probability[mat[x + 3]]));
      }
      if (f.grazing) {
        const __m128 ax = _mm_loadu_ps(f.ray_x_padded + x + 1);
        const __m128 zl = _mm_loadu_ps(zp + x);
        const __m128 zr = _mm_loadu_ps(zp + x + 2);
        const __m128 zt = _mm_loadu_ps(weak_up + x);
        const __m128 zb = _mm_loadu_ps(weak_down + x);
        __m128 du_m, du_p, dv_m, dv_p;
        pick(d, zl, zr, du_m, du_p);
        pick(d, zt, zb, dv_m, dv_p);
        const __m128 both = _mm_and_ps(_mm_or_ps(du_m, du_p), _mm_or_ps(dv_m, dv_p));
        const __m128 zu = select4(du_m, zl, zr);
        const __m128 zv = select4(dv_m, zt, zb);
        const __m128 au =
            select4(du_m, _mm_loadu_ps(f.ray_x_padded + x), _mm_loadu_ps(f.ray_x_padded + x + 2));
        const __m128 bv = select4(dv_m, b_minus, b_plus);
        const __m128 tux = _mm_sub_ps(_mm_mul_ps(au, zu), _mm_mul_ps(ax, d));
        const __m128 tuy = _mm_mul_ps(bb, _mm_sub_ps(zu, d));
        const __m128 tuz = _mm_sub_ps(zu, d);
        const __m128 tvx = _mm_mul_ps(ax, _mm_sub_ps(zv, d));
        const __m128 tvy = _mm_sub_ps(_mm_mul_ps(bv, zv), _mm_mul_ps(bb, d));
        const __m128 tvz = _mm_sub_ps(zv, d);
        const __m128 nx = _mm_sub_ps(_mm_mul_ps(tuy, tvz), _mm_mul_ps(tuz, tvy));
        const __m128 ny = _mm_sub_ps(_mm_mul_ps(tuz, tvx), _mm_mul_ps(tux, tvz));
        const __m128 nz = _mm_sub_ps(_mm_mul_ps(tux, tvy), _mm_mul_ps(tuy, tvx));
        const __m128 nn =
            _mm_add_ps(_mm_add_ps(_mm_mul_ps(nx, nx), _mm_mul_ps(ny, ny)), _mm_mul_ps(nz, nz));
        const __m128 dot =
            _mm_mul_ps(_mm_add_ps(_mm_add_ps(_mm_mul_ps(nx, ax), _mm_mul_ps(ny, bb)), nz), d);
        const __m128 pp = _mm_mul_ps(
            _mm_mul_ps(_mm_add_ps(_mm_add_ps(_mm_mul_ps(ax, ax), _mm_mul_ps(bb, bb)), one), d), d);
        const __m128 dot2 = _mm_mul_ps(dot, dot);
        const __m128 grazes =
            _mm_and_ps(_mm_and_ps(_mm_cmpgt_ps(sig, zero), both),
                       _mm_and_ps(_mm_cmpgt_ps(nn, zero),
                                  _mm_cmplt_ps(dot2, _mm_mul_ps(_mm_mul_ps(c2s, nn), pp))));
        const __m128 beyond = _mm_cmple_ps(dot2, _mm_mul_ps(_mm_mul_ps(c2e, nn), pp));
        // The ramp (a square root and two divisions) only where a lane is on it.
        if (_mm_movemask_ps(_mm_andnot_ps(beyond, grazes)) != 0) {
          const __m128 c = _mm_sqrt_ps(_mm_div_ps(dot2, _mm_mul_ps(nn, pp)));
          const __m128 ramp = _mm_mul_ps(sig, _mm_div_ps(_mm_sub_ps(c, ce), cspan));
          sig = select4(grazes, select4(beyond, zero, ramp), sig);
        } else {
          sig = select4(grazes, zero, sig);
        }
      }
      const __m128 nt = _mm_loadu_ps(noise_top + x);
      const __m128 nb = _mm_loadu_ps(noise_bottom + x);
      const __m128 n = _mm_add_ps(nt, _mm_mul_ps(_mm_sub_ps(nb, nt), fv));
      drop = _mm_or_ps(drop, _mm_andnot_ps(_mm_cmplt_ps(n, sig), _mm_cmplt_ps(sig, one)));
    }
    _mm_storeu_ps(drop_mask + x, drop);
  }
  // Steps 5-6: dropout and noise; without either, the true depth (d + 0 * normal is d).
  for (int x = 0; x < end && !k.random; x += 4) {
    const __m128 d = _mm_loadu_ps(zp + x + 1);
    _mm_storeu_ps(drop_mask + x, _mm_or_ps(_mm_loadu_ps(drop_mask + x), _mm_cmpeq_ps(d, zero)));
    _mm_storeu_ps(noisy_row + x, d);
  }
#if defined(GLEANMER_AVX_PASS)
  if (avx512 && k.random) {
    noisePass8Avx512(k, zp, ep, edge_up, edge_down, s.u01.data(), s.normal.data(), end, drop_mask,
                     noisy_row);
  } else if (avx && k.random) {
    noisePass8(k, zp, ep, edge_up, edge_down, s.u01.data(), s.normal.data(), end, drop_mask,
               noisy_row);
  }
#endif
  for (int x = 0; x < end && k.random && !avx; x += 4) {
    const __m128 d = _mm_loadu_ps(zp + x + 1);
    __m128 drop = _mm_loadu_ps(drop_mask + x);
    // Step 5: the edge test against the four neighbours.
    const __m128 left = _mm_loadu_ps(ep + x);
    const __m128 right = _mm_loadu_ps(ep + x + 2);
    const __m128 upd = _mm_loadu_ps(edge_up + x);
    const __m128 downd = _mm_loadu_ps(edge_down + x);
    const __m128 jump = _mm_mul_ps(rel, d);
    auto far = [&](__m128 nb) {
      return _mm_cmpgt_ps(_mm_andnot_ps(sign, _mm_sub_ps(nb, d)), jump);
    };
    const __m128 edge =
        _mm_or_ps(_mm_or_ps(_mm_or_ps(_mm_cmpeq_ps(left, zero), _mm_cmpeq_ps(right, zero)),
                            _mm_or_ps(_mm_cmpeq_ps(upd, zero), _mm_cmpeq_ps(downd, zero))),
                  _mm_or_ps(_mm_or_ps(far(left), far(right)), _mm_or_ps(far(upd), far(downd))));
    const __m128 u01 = _mm_loadu_ps(s.u01.data() + x);
    const __m128 normal = _mm_loadu_ps(s.normal.data() + x);
    drop =
        _mm_or_ps(_mm_or_ps(_mm_cmplt_ps(u01, p_drop),
                            _mm_and_ps(_mm_and_ps(edges, edge), _mm_cmplt_ps(u01, p_drop_or_edge))),
                  drop);
    __m128 noisy =
        _mm_add_ps(d, _mm_mul_ps(_mm_add_ps(a, _mm_mul_ps(_mm_mul_ps(b, d), d)), normal));
    _mm_storeu_ps(drop_mask + x, _mm_or_ps(drop, _mm_cmpeq_ps(d, zero)));
    _mm_storeu_ps(noisy_row + x, noisy);
  }
  // Steps 7-9, eight pixels to one store.
#if defined(GLEANMER_AVX_PASS)
  if (avx512) {
    quantisePass8Avx512(k, noisy_row, drop_mask, end, out);
  } else if (avx) {
    quantisePass8(k, noisy_row, drop_mask, end, out);
  }
#endif
  for (int u = 0; u < end && !avx; u += 8) {
    __m128i units32[2];
    for (int half_i = 0; half_i < 2; ++half_i) {
      const int x = u + 4 * half_i;
      __m128 noisy = _mm_loadu_ps(noisy_row + x);
      const __m128 drop = _mm_loadu_ps(drop_mask + x);
      if (k.disparity_units) {
        // Steps 7-9 from the table where every returning lane's level is in it.
        const __m128 level = floor4(_mm_add_ps(_mm_div_ps(one, _mm_mul_ps(dk, noisy)), half));
        const __m128 in_table = _mm_and_ps(_mm_cmpgt_ps(noisy, zero), _mm_cmplt_ps(level, levels));
        if (_mm_movemask_ps(_mm_or_ps(in_table, drop)) == 0xF) {
          alignas(16) std::int32_t index[4];
          _mm_store_si128(reinterpret_cast<__m128i*>(index),
                          _mm_cvttps_epi32(_mm_and_ps(in_table, level)));
          const std::uint16_t* t = k.disparity_units;
          units32[half_i] =
              _mm_andnot_si128(_mm_castps_si128(drop),
                               _mm_setr_epi32(t[index[0]], t[index[1]], t[index[2]], t[index[3]]));
          continue;
        }
      }
      if (k.disparity) {
        // quantiseDisparity: z itself if z <= 0; 0 beyond the last level.
        const __m128 level = floor4(_mm_add_ps(_mm_div_ps(one, _mm_mul_ps(dk, noisy)), half));
        const __m128 q =
            _mm_and_ps(_mm_cmpge_ps(level, one), _mm_div_ps(one, _mm_mul_ps(dk, level)));
        noisy = select4(_mm_cmpgt_ps(noisy, zero), q, noisy);
      }
      if (k.output_step) {
        noisy = _mm_mul_ps(floor4(_mm_add_ps(_mm_div_ps(noisy, out_step), half)), out_step);
      }
      const __m128 units = _mm_add_ps(_mm_mul_ps(noisy, scale), half);
      const __m128 valid =
          _mm_andnot_ps(drop, _mm_and_ps(_mm_cmpge_ps(units, one), _mm_cmplt_ps(units, top)));
      // std::min(std::max(units, 0), 65535): max/min differ from std:: only in the sign of a
      // zero, which the conversion does not see.
      const __m128 clamped = _mm_min_ps(_mm_max_ps(units, zero), max_units);
      units32[half_i] = _mm_and_si128(_mm_cvttps_epi32(clamped), _mm_castps_si128(valid));
    }
    // 0..65535 to 16 bits with the signed saturating pack: shift to -32768..32767 and back.
    const __m128i packed =
        _mm_packs_epi32(_mm_sub_epi32(units32[0], bias), _mm_sub_epi32(units32[1], bias));
    _mm_storeu_si128(reinterpret_cast<__m128i*>(out + u), _mm_xor_si128(packed, flip));
  }
  return end;
}
#endif

// Steps 3-9 of row v into `out` (w pixels); with `lanes`, the SSE2 paths (the same pixels).
void sensorRow(const SensorFrame& f, int v, bool lanes, SensorRowScratch& s, std::uint16_t* out) {
  const int w = f.w;
  const float* row = f.z + static_cast<std::size_t>(v) * w;
  s.resize(w);
  s.zero_padded[0] = 0.0f;
  std::copy(row, row + w, s.zero_padded.begin() + 1);
  s.zero_padded[static_cast<std::size_t>(w) + 1] = 0.0f;
  s.edge_padded[0] = row[0];
  std::copy(row, row + w, s.edge_padded.begin() + 1);
  s.edge_padded[static_cast<std::size_t>(w) + 1] = row[w - 1];
  // Step 3: pixels the projector does not illuminate.
  std::uint8_t* lost = s.lost.data();
  bool lost_done = false;
#if defined(__SSE2__)
  if (lanes && f.fb != 0.0f) {
    shadowRowLanes(row, w, f.fb, s.shadow_column.data(), lost);
    lost_done = true;
  }
#endif
  if (!lost_done) {
    std::fill(s.lost.begin(), s.lost.end(), std::uint8_t{0});
    if (f.fb != 0.0f) shadowRow(row, w, f.fb, lost);
  }
  const std::size_t p0 = static_cast<std::size_t>(v) * w;
#if defined(__SSE2__)
  // The lanes need no draws when the sensor draws nothing.
  const int draws_from = lanes && !f.k.random ? w - w % 8 : 0;
#else
  const int draws_from = 0;
#endif
  pixelDraws(f.key, p0 + static_cast<std::size_t>(draws_from), w - draws_from,
             s.u01.data() + draws_from, s.normal.data() + draws_from);
  int u = 0;
#if defined(__SSE2__)
  if (lanes) u = sensorRowLanes(f, v, s, out);
#endif
  const float* up = v > 0 ? row - w : nullptr;
  const float* down = v + 1 < f.h ? row + w : nullptr;
  for (; u < w; ++u) {
    const float d = row[u];
    bool lost_u = lost[u] != 0;
    // Step 4: weak returns.
    if (f.weak && d != 0.0f && !lost_u) lost_u = weakReturnLost(f, row, up, down, v, u);
    out[u] = sensorPixel(f.k, d, s.edge_padded[static_cast<std::size_t>(u)],
                         s.edge_padded[static_cast<std::size_t>(u) + 2], up ? up[u] : d,
                         down ? down[u] : d, lost_u, s.u01[static_cast<std::size_t>(u)],
                         s.normal[static_cast<std::size_t>(u)]);
  }
}

}  // namespace

void DepthRenderer::markProjectorShadow(const std::vector<float>& z, int width, int height,
                                        float fx, float baseline_m,
                                        std::vector<std::uint8_t>& lost) {
  const float fb = fx * baseline_m;
  if (fb == 0.0f) return;
  for (int v = 0; v < height; ++v) {
    const std::size_t p0 = static_cast<std::size_t>(v) * width;
    shadowRow(z.data() + p0, width, fb, lost.data() + p0);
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

gmmap::RawDepthImage DepthRenderer::render(const gmmap::Pose& pose, int frame_index,
                                           const RenderExecution& execution) const {
  const int w = sensor_.intrinsics.width;
  const int h = sensor_.intrinsics.height;
  // Per-thread scratch: avoids fresh allocations (and their page faults) per frame.
  thread_local std::vector<float> z_scratch;
  thread_local std::vector<std::uint16_t> mat_scratch;
  thread_local std::vector<float> ray_x_scratch, zero_scratch, noise_scratch, probability_scratch;
  // References the helper threads can use (a thread_local named in them would be their own).
  std::vector<float>& z = z_scratch;
  std::vector<std::uint16_t>& mat = mat_scratch;
  const bool use_materials = sensor_.material_returns && scene_.materials().size() > 1;
  renderTrueDepth(pose, z, use_materials ? &mat : nullptr, execution);

  gmmap::RawDepthImage img;
  img.width = w;
  img.height = h;
  img.scale = sensor_.depth_scale;
  img.units.assign(z.size(), 0);

  SensorFrame f;
  SensorConstants& k = f.k;
  k.sensor = &sensor_;
  k.edges = sensor_.edge_threshold > 0.0f && sensor_.edge_dropout_probability > 0.0f;
  k.p_drop = sensor_.dropout_probability;
  // Given no random dropout, an edge pixel drops with edge_dropout_probability: one uniform u
  // decides both, random if u < p_drop, edge if p_drop <= u < p_drop_or_edge.
  k.p_drop_or_edge =
      k.edges ? k.p_drop + (1.0f - k.p_drop) * sensor_.edge_dropout_probability : k.p_drop;
  k.a = sensor_.noise_sigma_m;
  k.b = sensor_.noise_sigma_per_m2;
  k.rel = sensor_.edge_threshold;
  k.scale = sensor_.depth_scale;
  k.disparity = sensor_.disparity_step_per_m2 > 0.0f;
  k.output_step = sensor_.output_step_m > 0.0f;
  k.random = k.a != 0.0f || k.b != 0.0f || k.p_drop > 0.0f || k.edges;
  if (!disparity_units_.empty()) {
    k.disparity_units = disparity_units_.data();
    k.disparity_levels = kDisparityLevels;
  }
  f.w = w;
  f.h = h;
  f.z = z.data();
  f.material = use_materials ? mat.data() : nullptr;
  f.key = frameKey(seed_, static_cast<std::uint64_t>(frame_index));
  f.ray_x = ray_x_.data();
  f.ray_y = ray_y_.data();
  ray_x_scratch.assign(static_cast<std::size_t>(w) + 2, 0.0f);
  std::copy(ray_x_.begin(), ray_x_.end(), ray_x_scratch.begin() + 1);
  f.ray_x_padded = ray_x_scratch.data();
  zero_scratch.assign(static_cast<std::size_t>(w), 0.0f);
  f.zero_row = zero_scratch.data();
  f.fb = sensor_.projector_baseline_m != 0.0f ? sensor_.intrinsics.fx * sensor_.projector_baseline_m
                                              : 0.0f;
  f.weak = sensor_.weakReturns();
  if (f.weak) {
    f.grazing = sensor_.grazing_end_deg > 0.0f;
    constexpr float kDeg = 3.14159265358979f / 180.0f;
    const float cos_start = std::cos(sensor_.grazing_start_deg * kDeg);
    f.cos_end = std::cos(sensor_.grazing_end_deg * kDeg);
    f.cos_span = cos_start - f.cos_end;
    f.cos2_start = cos_start * cos_start;
    f.cos2_end = f.cos_end * f.cos_end;
    if (use_materials) {
      probability_scratch.clear();
      for (const Material& m : scene_.materials())
        probability_scratch.push_back(m.return_probability);
      f.return_probability = probability_scratch.data();
      f.materials = static_cast<int>(probability_scratch.size());
    }
    // The noise field along every lattice row (weakReturnNoise computes the same values): a
    // pixel's value is interpolated between the rows above and below it.
    f.cell = std::max(1, sensor_.weak_blob_px);
    f.inv_cell = 1.0f / static_cast<float>(f.cell);
    const int lw = w / f.cell + 2;
    const int lh = h / f.cell + 2;
    noise_scratch.resize(static_cast<std::size_t>(lh) * w);
    std::vector<float> lattice(static_cast<std::size_t>(lw));
    // A pixel's weight between its two lattice columns depends only on its offset in its cell.
    std::vector<float> weight(static_cast<std::size_t>(f.cell));
    for (int o = 0; o < f.cell; ++o)
      weight[static_cast<std::size_t>(o)] = static_cast<float>(o) * f.inv_cell;
    for (int j = 0; j < lh; ++j) {
      for (int i = 0; i < lw; ++i)
        lattice[static_cast<std::size_t>(i)] = weakLattice(i, j, frame_index);
      float* out = noise_scratch.data() + static_cast<std::size_t>(j) * w;
      for (int u0 = 0; u0 < w; u0 += f.cell) {
        const auto i = static_cast<std::size_t>(u0 / f.cell);
        const float l0 = lattice[i];
        const float step = lattice[i + 1] - l0;
        const int cell_end = std::min(f.cell, w - u0);
        for (int o = 0; o < cell_end; ++o)
          out[u0 + o] = l0 + step * weight[static_cast<std::size_t>(o)];
      }
    }
    f.noise_rows = noise_scratch.data();
  }
  const bool lanes = execution.lanes;
  f.wide_lanes = execution.wide_lanes;
  f.avx512 = execution.avx512;
  // Steps 3-9 for rows [v_begin, v_end): each row needs only the true depth (complete by now).
  auto sensorRows = [&](int v_begin, int v_end) {
    thread_local SensorRowScratch scratch;
    for (int v = v_begin; v < v_end; ++v)
      sensorRow(f, v, lanes, scratch, img.units.data() + static_cast<std::size_t>(v) * w);
  };
  const int threads = std::min(std::max(execution.threads, 1), std::max(h, 1));
  if (threads == 1) {
    sensorRows(0, h);
    return img;
  }
  // Blocks of rows handed out one at a time, so a thread that gets less of the CPU does less.
  constexpr int kRowsPerBlock = 16;
  const int blocks = (h + kRowsPerBlock - 1) / kRowsPerBlock;
  std::atomic<int> next{0};
  std::vector<std::exception_ptr> errors(static_cast<std::size_t>(threads));
  auto part = [&](int t) {
    try {
      for (int b; (b = next.fetch_add(1)) < blocks;)
        sensorRows(b * kRowsPerBlock, std::min(h, (b + 1) * kRowsPerBlock));
    } catch (...) {
      errors[static_cast<std::size_t>(t)] = std::current_exception();
    }
  };
  std::vector<std::thread> helpers;
  for (int t = 1; t < threads; ++t)
    helpers.emplace_back(part, t);
  part(0);
  for (std::thread& t : helpers)
    t.join();
  for (const std::exception_ptr& e : errors)
    if (e) std::rethrow_exception(e);
  return img;
}

}  // namespace gleanmer::scenarios
