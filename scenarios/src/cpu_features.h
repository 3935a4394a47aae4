#pragma once
// Which instruction sets the CPU running the renderer has, asked once per process: they pick the
// AVX or AVX-512 (F and VL) versions of the ray packets and the sensor passes.

#if defined(__x86_64__) && defined(__GNUC__)
namespace gleanmer::scenarios::detail {

inline bool cpuHasAvx() {
  static const bool has = __builtin_cpu_supports("avx");
  return has;
}

inline bool cpuHasAvx512() {
  static const bool has = __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512vl");
  return has;
}

}  // namespace gleanmer::scenarios::detail
#endif
