// The body of CoherentRayCaster's eight-lane walk (castPacketsWide), included by
// coherent_ray_caster.cpp once per instruction set it is compiled for: GLEANMER_WALK_NAME is the
// member's name, GLEANMER_WALK_TARGET its target attribute. The operations are the same in each.

// castPacket's SSE2 walk with the eight rays of a packet in one register: the same tests per
// lane, the same passes; cones one ray at a time and terrain tiles four at a time, as there.
// kPackets consecutive packets share one walk (a lane's result does not depend on the other
// lanes of its walk) with the hint the first ray starts from. A packet whose rays all keep that
// hint takes its results at once; the rays of any other go through resolveRays, which keeps
// the walk's result where it is provably castInto's with the ray's own hint (decision 0086).
template <int kPackets>
__attribute__((target(GLEANMER_WALK_TARGET))) void CoherentRayCaster::GLEANMER_WALK_NAME(
    Packet* const* packets, std::uint32_t& hint) const {
  constexpr int kRays = Packet::kRays;
  static_assert(kRays == 8);
  const std::size_t n = scene_.prims_.size();
  const __m256 zero = _mm256_setzero_ps();
  detail::Rays8 rays[kPackets];
  __m256 limit[kPackets];
  __m256 start[kPackets];
  for (int g = 0; g < kPackets; ++g) {
    const Packet& packet = *packets[g];
    for (int a = 0; a < 3; ++a) {
      // One load of the renderer's one eight-lane store (packetRays8): forwarded from the store.
      rays[g].d[a] = _mm256_load_ps(packet.dir[a]);
      rays[g].inv[a] = detail::safeInverse8(rays[g].d[a]);
    }
    // packetStart in lanes: the same nextUp and the same plane distances (the divisions of the
    // lanes that do not look down are ignored, as the scalar code skips them).
    limit[g] =
        _mm256_insertf128_ps(_mm256_castps128_ps256(detail::nextUp4(_mm_load_ps(packet.max_range))),
                             detail::nextUp4(_mm_load_ps(packet.max_range + 4)), 1);
    start[g] = limit[g];
    const __m256 down = _mm256_cmp_ps(rays[g].d[2], zero, _CMP_LT_OQ);
    for (float hp : scene_.planes_) {
      const __m256 t = _mm256_div_ps(_mm256_set1_ps(hp - origin_.z()), rays[g].d[2]);
      start[g] =
          detail::select8(_mm256_and_ps(down, _mm256_cmp_ps(t, start[g], _CMP_LT_OQ)), t, start[g]);
    }
    if (below_terrain_) {
      alignas(32) float s[kRays];
      _mm256_store_ps(s, start[g]);
      for (int i = 0; i < kRays; ++i)
        s[i] = scene_.terrainUnderside(origin_, packet.direction(i), s[i]);
      start[g] = _mm256_load_ps(s);
    }
  }
  // Primitive k against the rays of packet g in `active`: the lanes it hits nearer than their
  // `bound` (castInto's strict t < bound) in `hit`, their distances in `t`.
  auto hitLanes = [&](std::uint32_t k, int g, const __m256& active, const __m256& bound, __m256& t,
                      __m256& hit) __attribute__((target(GLEANMER_WALK_TARGET), always_inline)) {
    const Primitive& p = scene_.prims_[k];
    if (detail::hasLaneForm(p.kind)) {
      hit = _mm256_and_ps(active, detail::hitCanonical8(p, local_origin_[k], rays[g], bound, t));
    } else if (p.kind == PrimitiveKind::kTerrainTile) {
      const auto field = static_cast<std::size_t>(p.field);
      __m128 t_h[2], hit_h[2];
      for (int q = 0; q < 2; ++q) {
        const __m128 active_h = half(active, q);
        t_h[q] = _mm_setzero_ps();
        hit_h[q] = _mm_setzero_ps();
        if (_mm_movemask_ps(active_h) == 0) continue;
        detail::Rays4 rays_h;
        for (int a = 0; a < 3; ++a) {
          rays_h.d[a] = half(rays[g].d[a], q);
          rays_h.inv[a] = half(rays[g].inv[a], q);
        }
        hit_h[q] = detail::hitTerrainTile4(scene_.fields_[field], scene_.field_inv_cell_[field], p,
                                           origin_, rays_h, half(bound, q), active_h, t_h[q]);
      }
      t = _mm256_insertf128_ps(_mm256_castps128_ps256(t_h[0]), t_h[1], 1);
      hit = _mm256_insertf128_ps(_mm256_castps128_ps256(hit_h[0]), hit_h[1], 1);
    } else {
      const int mask = _mm256_movemask_ps(active);
      alignas(32) float tl[kRays];
      alignas(32) std::int32_t hl[kRays];
      alignas(32) float inv[3][kRays];
      _mm256_store_ps(tl, bound);
      for (int a = 0; a < 3; ++a)
        _mm256_store_ps(inv[a], rays[g].inv[a]);
      hitOneByOne(k, *packets[g], 0, mask, inv, tl, hl);
      t = _mm256_load_ps(tl);
      hit = _mm256_castsi256_ps(_mm256_load_si256(reinterpret_cast<const __m256i*>(hl)));
    }
  };
  alignas(32) float best[kPackets][kRays];
  alignas(32) std::uint32_t index[kPackets][kRays];
  int any[kPackets];
  int other[kPackets];      // rays that hit a primitive other than the walk's hint
  int hint_hits[kPackets];  // rays the walk's hint itself hits (before their start)
  // One walk with hint h for the kPackets packets.
  auto pass = [&](const std::uint32_t h)
      __attribute__((target(GLEANMER_WALK_TARGET), always_inline)) {
    __m256 t_best[kPackets];
    __m256 hit_any[kPackets];
    __m256 hit_other[kPackets];
    __m256 hit_index[kPackets];  // the primitive's index bits
    for (int g = 0; g < kPackets; ++g) {
      t_best[g] = start[g];
      hit_any[g] = zero;
      hit_other[g] = zero;
      hit_index[g] = zero;
    }
    auto test = [&](std::uint32_t k, const __m256(&active)[kPackets])
        __attribute__((target(GLEANMER_WALK_TARGET), always_inline)) {
      const __m256 k_index = _mm256_castsi256_ps(_mm256_set1_epi32(static_cast<int>(k)));
      for (int g = 0; g < kPackets; ++g) {
        if (kPackets > 1 && _mm256_movemask_ps(active[g]) == 0) continue;
        __m256 t;
        __m256 hit;
        hitLanes(k, g, active[g], t_best[g], t, hit);
        t_best[g] = detail::select8(hit, t, t_best[g]);
        hit_index[g] = detail::select8(hit, k_index, hit_index[g]);
        hit_any[g] = _mm256_or_ps(hit_any[g], hit);
        if (k != h) hit_other[g] = _mm256_or_ps(hit_other[g], hit);
      }
    };
    __m256 active[kPackets];
    if (h < n) {
      for (int g = 0; g < kPackets; ++g)
        active[g] = _mm256_castsi256_ps(_mm256_set1_epi32(-1));
      test(h, active);
    }
    for (int g = 0; g < kPackets; ++g)
      hint_hits[g] = _mm256_movemask_ps(hit_any[g]);  // the hint's own hits, before the walk
    bool walked = false;
#if GLEANMER_WALK_ZMM
    if constexpr (kPackets == 2) {
      walked = true;
      // The same walk with both packets' sixteen rays in one register: the same operations on
      // each lane, half the instructions.
      const __m512 inv16[3] = {detail::packetPair16(rays[0].inv[0], rays[1].inv[0]),
                               detail::packetPair16(rays[0].inv[1], rays[1].inv[1]),
                               detail::packetPair16(rays[0].inv[2], rays[1].inv[2])};
      const __m256i all = _mm256_set1_epi32(-1);
      __m512 t_best16 = detail::packetPair16(t_best[0], t_best[1]);
      for (const Candidate& c : candidates_) {
        const __mmask16 nearer = _mm512_cmp_ps_mask(_mm512_set1_ps(c.dist), t_best16, _CMP_LT_OQ);
        if (nearer == 0) break;
        if (c.index == h) continue;
        __m512 t0 = _mm512_setzero_ps();
        __m512 t1 = t_best16;
        for (int a = 0; a < 3; ++a) {
          const __m512 lo = _mm512_mul_ps(_mm512_set1_ps(c.lo[a]), inv16[a]);
          const __m512 hi = _mm512_mul_ps(_mm512_set1_ps(c.hi[a]), inv16[a]);
          t0 = _mm512_max_ps(_mm512_min_ps(hi, lo), t0);
          t1 = _mm512_min_ps(_mm512_max_ps(lo, hi), t1);
        }
        const __mmask16 live = _mm512_mask_cmp_ps_mask(nearer, t0, t1, _CMP_NGT_UQ);
        if (live == 0) continue;
        active[0] = _mm256_castsi256_ps(_mm256_maskz_mov_epi32(live & 0xFF, all));
        active[1] = _mm256_castsi256_ps(_mm256_maskz_mov_epi32(live >> 8, all));
        test(c.index, active);
        t_best16 = detail::packetPair16(t_best[0], t_best[1]);
      }
    }
#endif
    if (!walked) {
      for (const Candidate& c : candidates_) {
        const __m256 dist = _mm256_set1_ps(c.dist);
        int live = 0;
        for (int g = 0; g < kPackets; ++g) {
          active[g] = _mm256_cmp_ps(dist, t_best[g], _CMP_LT_OQ);
          live |= _mm256_movemask_ps(active[g]);
        }
        if (live == 0) break;
        if (c.index == h) continue;
        const __m256 lo_a[3] = {_mm256_set1_ps(c.lo[0]), _mm256_set1_ps(c.lo[1]),
                                _mm256_set1_ps(c.lo[2])};
        const __m256 hi_a[3] = {_mm256_set1_ps(c.hi[0]), _mm256_set1_ps(c.hi[1]),
                                _mm256_set1_ps(c.hi[2])};
        live = 0;
        for (int g = 0; g < kPackets; ++g) {
          __m256 t0 = zero;
          __m256 t1 = t_best[g];
          for (int a = 0; a < 3; ++a) {
            const __m256 lo = _mm256_mul_ps(lo_a[a], rays[g].inv[a]);
            const __m256 hi = _mm256_mul_ps(hi_a[a], rays[g].inv[a]);
            t0 = _mm256_max_ps(_mm256_min_ps(hi, lo), t0);
            t1 = _mm256_min_ps(_mm256_max_ps(lo, hi), t1);
          }
          active[g] = _mm256_andnot_ps(_mm256_cmp_ps(t0, t1, _CMP_GT_OQ), active[g]);
          live |= _mm256_movemask_ps(active[g]);
        }
        if (live == 0) continue;
        test(c.index, active);
      }
    }
    for (int g = 0; g < kPackets; ++g) {
      _mm256_store_ps(best[g], t_best[g]);
      _mm256_store_ps(reinterpret_cast<float*>(index[g]), hit_index[g]);
      any[g] = _mm256_movemask_ps(hit_any[g]);
      other[g] = _mm256_movemask_ps(hit_other[g]);
    }
  };
  const std::uint32_t walk_hint = hint;
  pass(walk_hint);
  for (int g = 0; g < kPackets; ++g) {
    Packet& packet = *packets[g];
    if (other[g] == 0 && hint == walk_hint) {
      // Every ray that hit a primitive hit the hint: every ray's own hint is the walk's, so the
      // walk gives every result and the hint stays.
      const __m256 t_best = _mm256_load_ps(best[g]);
      const __m256 in_range = _mm256_cmp_ps(t_best, limit[g], _CMP_LT_OQ);
      const int hits = _mm256_movemask_ps(in_range);
      _mm256_store_ps(packet.t, t_best);
      storeBools8(hits, packet.hit);
      const __m256 prim =
          _mm256_and_ps(in_range, _mm256_load_ps(reinterpret_cast<float*>(index[g])));
      const __m256 none = _mm256_andnot_ps(
          in_range, _mm256_castsi256_ps(_mm256_set1_epi32(static_cast<int>(kNoPrimitive))));
      // A hit in range without a primitive (a ground plane, a terrain underside): kNoPrimitive.
      const int prim_lanes = hits & any[g];
      __m256 out = _mm256_or_ps(prim, none);
      if (prim_lanes != hits) {
        alignas(32) std::uint32_t p[kRays];
        _mm256_store_ps(reinterpret_cast<float*>(p), out);
        for (int i = 0; i < kRays; ++i) {
          if (((hits >> i) & 1) && !((any[g] >> i) & 1)) p[i] = kNoPrimitive;
        }
        out = _mm256_load_ps(reinterpret_cast<const float*>(p));
      }
      _mm256_store_ps(reinterpret_cast<float*>(packet.primitive), out);
      packet.sole = hits != 0 && prim_lanes == hits ? walk_hint : kNoPrimitive;
      continue;
    }
    alignas(32) float start_l[kRays];
    alignas(32) float limit_l[kRays];
    _mm256_store_ps(start_l, start[g]);
    _mm256_store_ps(limit_l, limit[g]);
    packet.sole = kNoPrimitive;
    resolveRays(packet, walk_hint, best[g], index[g], any[g], hint_hits[g], start_l, limit_l, hint);
  }
}
