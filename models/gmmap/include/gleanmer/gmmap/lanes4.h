#pragma once
// Four float lanes (GCC/Clang vector extension) and the few lane operations the hot row loops
// share. Arithmetic is element-wise IEEE single precision, one operation per lane, so every lane
// is bit-identical to the scalar computation; shuffles only move bits.

namespace gleanmer::gmmap {

typedef float Lanes4 __attribute__((vector_size(16)));
typedef int Mask4 __attribute__((vector_size(16)));  // lane masks (-1 / 0) and lane indices

#if defined(__clang__)
// Clang (the fuzz build) has no __builtin_shuffle with a mask vector: the same lane moves, done
// lane by lane. GCC builds the library with its own builtin.
template <class V>
inline V __builtin_shuffle(V a, V b, Mask4 m) {
  V r{};
  for (int i = 0; i < 4; ++i) r[i] = (m[i] & 7) < 4 ? a[m[i] & 3] : b[m[i] & 3];
  return r;
}
template <class V>
inline V __builtin_shuffle(V a, Mask4 m) {
  V r{};
  for (int i = 0; i < 4; ++i) r[i] = a[m[i] & 3];
  return r;
}
#endif

inline Lanes4 splat4(float v) {
  return Lanes4{v, v, v, v};
}

// True when every lane of a comparison mask is set.
inline bool allLanes(Mask4 m) {
  return (m[0] & m[1] & m[2] & m[3]) != 0;
}

// Rows (a0..3), (b0..3), (c0..3), (d0..3) -> columns out[k] = (a_k, b_k, c_k, d_k).
[[gnu::always_inline]] inline void transpose4(Lanes4 a, Lanes4 b, Lanes4 c, Lanes4 d,
                                              Lanes4 out[4]) {
  const Lanes4 t0 = __builtin_shuffle(a, b, Mask4{0, 4, 1, 5});
  const Lanes4 t1 = __builtin_shuffle(a, b, Mask4{2, 6, 3, 7});
  const Lanes4 t2 = __builtin_shuffle(c, d, Mask4{0, 4, 1, 5});
  const Lanes4 t3 = __builtin_shuffle(c, d, Mask4{2, 6, 3, 7});
  out[0] = __builtin_shuffle(t0, t2, Mask4{0, 1, 4, 5});
  out[1] = __builtin_shuffle(t0, t2, Mask4{2, 3, 6, 7});
  out[2] = __builtin_shuffle(t1, t3, Mask4{0, 1, 4, 5});
  out[3] = __builtin_shuffle(t1, t3, Mask4{2, 3, 6, 7});
}

}  // namespace gleanmer::gmmap
