#pragma once
// Deterministic procedural randomness for scenario content: uniform draws and value noise.

#include <cmath>
#include <cstdint>

#include "gleanmer/scenarios/sensor_model.h"

namespace gleanmer::scenarios::detail {

// Deterministic uniform draws for procedural content.
struct Draws {
  std::uint64_t key;
  std::uint64_t n = 0;
  explicit Draws(std::uint64_t seed) : key(frameKey(seed, 0x53434154ull)) {}
  float uniform() { return unitFloat(static_cast<std::uint32_t>(itemHash(key, n++) >> 32)); }
  float uniform(float lo, float hi) { return lo + (hi - lo) * uniform(); }
};

// Value noise in [-1, 1] on an integer lattice, smoothly interpolated; fBm of `octaves`.
inline float latticeValue(std::uint64_t seed, int i, int j) {
  const std::uint64_t h =
      hashKey(seed, static_cast<std::uint32_t>(i), static_cast<std::uint32_t>(j));
  return 2.0f * unitFloat(static_cast<std::uint32_t>(h >> 32)) - 1.0f;
}
inline float valueNoise(std::uint64_t seed, float x, float y) {
  const float fx = std::floor(x);
  const float fy = std::floor(y);
  const int i = static_cast<int>(fx);
  const int j = static_cast<int>(fy);
  const float u = x - fx;
  const float v = y - fy;
  const float su = u * u * (3.0f - 2.0f * u);
  const float sv = v * v * (3.0f - 2.0f * v);
  const float a = latticeValue(seed, i, j);
  const float b = latticeValue(seed, i + 1, j);
  const float c = latticeValue(seed, i, j + 1);
  const float d = latticeValue(seed, i + 1, j + 1);
  return (a + (b - a) * su) * (1.0f - sv) + (c + (d - c) * su) * sv;
}
inline float fbm(std::uint64_t seed, float x, float y, int octaves) {
  float sum = 0.0f;
  float norm = 0.0f;
  float amp = 1.0f;
  float freq = 1.0f;
  for (int o = 0; o < octaves; ++o) {
    sum += amp * valueNoise(seed + static_cast<std::uint64_t>(o), x * freq, y * freq);
    norm += amp;
    amp *= 0.5f;
    freq *= 2.0f;
  }
  return sum / norm;
}

}  // namespace gleanmer::scenarios::detail
