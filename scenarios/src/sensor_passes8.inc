// The eight-lane sensor passes of sensorRowLanes (steps 3-4, 5-6 and 7-9), included by
// depth_renderer.cpp once per instruction set it compiles them for: GLEANMER_PASS(name) is a
// pass's name in that set, GLEANMER_PASS_TARGET its target attribute, GLEANMER_PASS_GATHER 1
// where the set has AVX2's gathers (the disparity table read in one instruction). The
// operations are the same in each.

// The pass of steps 3-4 of sensorRowLanes eight pixels at a time on AVX CPUs (picked at run
// time): the same operations, each on eight lanes instead of four (no FMA; compares keep SSE's
// ordered / unordered results).
__attribute__((target(GLEANMER_PASS_TARGET))) void GLEANMER_PASS(weakPass8)(
    const SensorFrame& f, int v, const float* zp, const float* weak_up, const float* weak_down,
    const std::uint8_t* lost, int end, float* drop_mask) {
  const __m256 zero = _mm256_setzero_ps();
  const __m256 one = _mm256_set1_ps(1.0f);
  const SensorModel& sensor = *f.k.sensor;
  const bool far_on = sensor.weak_far_end_m > 0.0f;
  const __m256 far_start = _mm256_set1_ps(sensor.weak_far_start_m);
  const __m256 far_end = _mm256_set1_ps(sensor.weak_far_end_m);
  const __m256 far_span = _mm256_set1_ps(sensor.weak_far_end_m - sensor.weak_far_start_m);
  const __m256 bb = _mm256_set1_ps(f.ray_y[v]);
  const __m256 b_minus = _mm256_set1_ps(v > 0 ? f.ray_y[v - 1] : 0.0f);
  const __m256 b_plus = _mm256_set1_ps(v + 1 < f.h ? f.ray_y[v + 1] : 0.0f);
  const __m256 c2s = _mm256_set1_ps(f.cos2_start);
  const __m256 c2e = _mm256_set1_ps(f.cos2_end);
  const __m256 ce = _mm256_set1_ps(f.cos_end);
  const __m256 cspan = _mm256_set1_ps(f.cos_span);
  const int j = v / f.cell;
  const __m256 fv = _mm256_set1_ps(static_cast<float>(v - j * f.cell) * f.inv_cell);
  const float* noise_top = f.weak ? f.noise_rows + static_cast<std::size_t>(j) * f.w : nullptr;
  const float* noise_bottom = f.weak ? noise_top + f.w : nullptr;
  const std::uint16_t* mat = f.material ? f.material + static_cast<std::size_t>(v) * f.w : nullptr;
  // Up to eight materials: their return probabilities in two registers, each half of one holding
  // four of them (permutevar picks within halves).
  const bool in_registers = mat && f.materials <= 8;
  __m256 probability_lo = zero, probability_hi = zero;
  if (in_registers) {
    alignas(32) float table[8] = {};
    std::copy(f.return_probability, f.return_probability + f.materials, table);
    const __m128 lo4 = _mm_load_ps(table);
    const __m128 hi4 = _mm_load_ps(table + 4);
    probability_lo = _mm256_insertf128_ps(_mm256_castps128_ps256(lo4), lo4, 1);
    probability_hi = _mm256_insertf128_ps(_mm256_castps128_ps256(hi4), hi4, 1);
  }
  for (int x = 0; x < end; x += 8) {
    const __m256 d = _mm256_loadu_ps(zp + x + 1);
    __m256 drop = nonZeroBytes8(lost + x);
    if (f.weak) {
      // SensorModel::farFactor.
      __m256 sig = one;
      if (far_on) {
        const __m256 near = _mm256_cmp_ps(d, far_start, _CMP_LE_OQ);
        const __m256 beyond_far = _mm256_cmp_ps(d, far_end, _CMP_GE_OQ);
        // The ramp's division only where a lane is on the ramp.
        const __m256 ramp = _mm256_movemask_ps(_mm256_or_ps(near, beyond_far)) == 0xFF
                                ? zero
                                : _mm256_div_ps(_mm256_sub_ps(far_end, d), far_span);
        sig = select8(near, one, select8(beyond_far, zero, ramp));
      }
      if (mat && in_registers) {
        // The eight pixels' probabilities from the table in registers: an index's low two bits
        // pick within a half (permutevar), bit 2 the half.
        const __m128i m16 = _mm_loadu_si128(reinterpret_cast<const __m128i*>(mat + x));
        const __m128i lo = _mm_cvtepu16_epi32(m16);
        const __m128i hi = _mm_cvtepu16_epi32(_mm_srli_si128(m16, 8));
        const __m256i index = _mm256_insertf128_si256(_mm256_castsi128_si256(lo), hi, 1);
        const __m256 upper = _mm256_insertf128_ps(
            _mm256_castps128_ps256(_mm_castsi128_ps(_mm_srai_epi32(_mm_slli_epi32(lo, 29), 31))),
            _mm_castsi128_ps(_mm_srai_epi32(_mm_slli_epi32(hi, 29), 31)), 1);
        sig = _mm256_mul_ps(sig, select8(upper, _mm256_permutevar_ps(probability_hi, index),
                                         _mm256_permutevar_ps(probability_lo, index)));
      } else if (mat) {
        sig = _mm256_mul_ps(
            sig,
            _mm256_setr_ps(f.return_probability[mat[x]], f.return_probability[mat[x + 1]],
                           f.return_probability[mat[x + 2]], f.return_probability[mat[x + 3]],
                           f.return_probability[mat[x + 4]], f.return_probability[mat[x + 5]],
                           f.return_probability[mat[x + 6]], f.return_probability[mat[x + 7]]));
      }
      if (f.grazing) {
        const __m256 ax = _mm256_loadu_ps(f.ray_x_padded + x + 1);
        const __m256 zl = _mm256_loadu_ps(zp + x);
        const __m256 zr = _mm256_loadu_ps(zp + x + 2);
        const __m256 zt = _mm256_loadu_ps(weak_up + x);
        const __m256 zb = _mm256_loadu_ps(weak_down + x);
        __m256 du_m, du_p, dv_m, dv_p;
        pick8(d, zl, zr, du_m, du_p);
        pick8(d, zt, zb, dv_m, dv_p);
        const __m256 both = _mm256_and_ps(_mm256_or_ps(du_m, du_p), _mm256_or_ps(dv_m, dv_p));
        const __m256 zu = select8(du_m, zl, zr);
        const __m256 zv = select8(dv_m, zt, zb);
        const __m256 au = select8(du_m, _mm256_loadu_ps(f.ray_x_padded + x),
                                  _mm256_loadu_ps(f.ray_x_padded + x + 2));
        const __m256 bv = select8(dv_m, b_minus, b_plus);
        const __m256 tux = _mm256_sub_ps(_mm256_mul_ps(au, zu), _mm256_mul_ps(ax, d));
        const __m256 tuy = _mm256_mul_ps(bb, _mm256_sub_ps(zu, d));
        const __m256 tuz = _mm256_sub_ps(zu, d);
        const __m256 tvx = _mm256_mul_ps(ax, _mm256_sub_ps(zv, d));
        const __m256 tvy = _mm256_sub_ps(_mm256_mul_ps(bv, zv), _mm256_mul_ps(bb, d));
        const __m256 tvz = _mm256_sub_ps(zv, d);
        const __m256 nx = _mm256_sub_ps(_mm256_mul_ps(tuy, tvz), _mm256_mul_ps(tuz, tvy));
        const __m256 ny = _mm256_sub_ps(_mm256_mul_ps(tuz, tvx), _mm256_mul_ps(tux, tvz));
        const __m256 nz = _mm256_sub_ps(_mm256_mul_ps(tux, tvy), _mm256_mul_ps(tuy, tvx));
        const __m256 nn = _mm256_add_ps(_mm256_add_ps(_mm256_mul_ps(nx, nx), _mm256_mul_ps(ny, ny)),
                                        _mm256_mul_ps(nz, nz));
        const __m256 dot = _mm256_mul_ps(
            _mm256_add_ps(_mm256_add_ps(_mm256_mul_ps(nx, ax), _mm256_mul_ps(ny, bb)), nz), d);
        const __m256 pp = _mm256_mul_ps(
            _mm256_mul_ps(
                _mm256_add_ps(_mm256_add_ps(_mm256_mul_ps(ax, ax), _mm256_mul_ps(bb, bb)), one), d),
            d);
        const __m256 dot2 = _mm256_mul_ps(dot, dot);
        const __m256 grazes = _mm256_and_ps(
            _mm256_and_ps(_mm256_cmp_ps(sig, zero, _CMP_GT_OQ), both),
            _mm256_and_ps(
                _mm256_cmp_ps(nn, zero, _CMP_GT_OQ),
                _mm256_cmp_ps(dot2, _mm256_mul_ps(_mm256_mul_ps(c2s, nn), pp), _CMP_LT_OQ)));
        const __m256 beyond =
            _mm256_cmp_ps(dot2, _mm256_mul_ps(_mm256_mul_ps(c2e, nn), pp), _CMP_LE_OQ);
        // The ramp (a square root and two divisions) only where a lane is on it.
        if (_mm256_movemask_ps(_mm256_andnot_ps(beyond, grazes)) != 0) {
          const __m256 c = _mm256_sqrt_ps(_mm256_div_ps(dot2, _mm256_mul_ps(nn, pp)));
          const __m256 ramp = _mm256_mul_ps(sig, _mm256_div_ps(_mm256_sub_ps(c, ce), cspan));
          sig = select8(grazes, select8(beyond, zero, ramp), sig);
        } else {
          sig = select8(grazes, zero, sig);
        }
      }
      const __m256 nt = _mm256_loadu_ps(noise_top + x);
      const __m256 nb = _mm256_loadu_ps(noise_bottom + x);
      const __m256 n = _mm256_add_ps(nt, _mm256_mul_ps(_mm256_sub_ps(nb, nt), fv));
      drop = _mm256_or_ps(drop, _mm256_andnot_ps(_mm256_cmp_ps(n, sig, _CMP_LT_OQ),
                                                 _mm256_cmp_ps(sig, one, _CMP_LT_OQ)));
    }
    _mm256_storeu_ps(drop_mask + x, drop);
  }
}

// Steps 5-6 of sensorRowLanes eight pixels at a time on AVX CPUs (see weakPass8).
__attribute__((target(GLEANMER_PASS_TARGET))) void GLEANMER_PASS(noisePass8)(
    const SensorConstants& k, const float* zp, const float* ep, const float* edge_up,
    const float* edge_down, const float* u01_row, const float* normal_row, int end,
    float* drop_mask, float* noisy_row) {
  const __m256 zero = _mm256_setzero_ps();
  const __m256 sign = _mm256_set1_ps(-0.0f);
  const __m256 rel = _mm256_set1_ps(k.rel);
  const __m256 p_drop = _mm256_set1_ps(k.p_drop);
  const __m256 p_drop_or_edge = _mm256_set1_ps(k.p_drop_or_edge);
  const __m256 edges = _mm256_castsi256_ps(_mm256_set1_epi32(k.edges ? -1 : 0));
  const __m256 a = _mm256_set1_ps(k.a);
  const __m256 b = _mm256_set1_ps(k.b);
  for (int x = 0; x < end; x += 8) {
    const __m256 d = _mm256_loadu_ps(zp + x + 1);
    __m256 drop = _mm256_loadu_ps(drop_mask + x);
    const __m256 left = _mm256_loadu_ps(ep + x);
    const __m256 right = _mm256_loadu_ps(ep + x + 2);
    const __m256 upd = _mm256_loadu_ps(edge_up + x);
    const __m256 downd = _mm256_loadu_ps(edge_down + x);
    const __m256 jump = _mm256_mul_ps(rel, d);
    const __m256 far_l =
        _mm256_cmp_ps(_mm256_andnot_ps(sign, _mm256_sub_ps(left, d)), jump, _CMP_GT_OQ);
    const __m256 far_r =
        _mm256_cmp_ps(_mm256_andnot_ps(sign, _mm256_sub_ps(right, d)), jump, _CMP_GT_OQ);
    const __m256 far_u =
        _mm256_cmp_ps(_mm256_andnot_ps(sign, _mm256_sub_ps(upd, d)), jump, _CMP_GT_OQ);
    const __m256 far_d =
        _mm256_cmp_ps(_mm256_andnot_ps(sign, _mm256_sub_ps(downd, d)), jump, _CMP_GT_OQ);
    const __m256 edge =
        _mm256_or_ps(_mm256_or_ps(_mm256_or_ps(_mm256_cmp_ps(left, zero, _CMP_EQ_OQ),
                                               _mm256_cmp_ps(right, zero, _CMP_EQ_OQ)),
                                  _mm256_or_ps(_mm256_cmp_ps(upd, zero, _CMP_EQ_OQ),
                                               _mm256_cmp_ps(downd, zero, _CMP_EQ_OQ))),
                     _mm256_or_ps(_mm256_or_ps(far_l, far_r), _mm256_or_ps(far_u, far_d)));
    const __m256 u01 = _mm256_loadu_ps(u01_row + x);
    const __m256 normal = _mm256_loadu_ps(normal_row + x);
    drop = _mm256_or_ps(_mm256_or_ps(_mm256_cmp_ps(u01, p_drop, _CMP_LT_OQ),
                                     _mm256_and_ps(_mm256_and_ps(edges, edge),
                                                   _mm256_cmp_ps(u01, p_drop_or_edge, _CMP_LT_OQ))),
                        drop);
    const __m256 noisy = _mm256_add_ps(
        d, _mm256_mul_ps(_mm256_add_ps(a, _mm256_mul_ps(_mm256_mul_ps(b, d), d)), normal));
    _mm256_storeu_ps(drop_mask + x, _mm256_or_ps(drop, _mm256_cmp_ps(d, zero, _CMP_EQ_OQ)));
    _mm256_storeu_ps(noisy_row + x, noisy);
  }
}

// Steps 7-9 of sensorRowLanes eight pixels at a time on AVX CPUs (see weakPass8); the floor is
// roundps's, which is std::floor.
__attribute__((target(GLEANMER_PASS_TARGET))) void GLEANMER_PASS(quantisePass8)(
    const SensorConstants& k, const float* noisy_row, const float* drop_mask, int end,
    std::uint16_t* out) {
  const SensorModel& sensor = *k.sensor;
  const __m256 zero = _mm256_setzero_ps();
  const __m256 one = _mm256_set1_ps(1.0f);
  const __m256 half = _mm256_set1_ps(0.5f);
  const __m256 scale = _mm256_set1_ps(k.scale);
  const __m256 top = _mm256_set1_ps(65536.0f);
  const __m256 max_units = _mm256_set1_ps(65535.0f);
  const __m256 dk = _mm256_set1_ps(sensor.disparity_step_per_m2);
  const __m256 out_step = _mm256_set1_ps(sensor.output_step_m);
  const __m256 levels = _mm256_set1_ps(static_cast<float>(k.disparity_levels));
  const __m128i bias = _mm_set1_epi32(32768);
  const __m128i flip = _mm_set1_epi16(static_cast<short>(0x8000));
  for (int u = 0; u < end; u += 8) {
    __m256 noisy = _mm256_loadu_ps(noisy_row + u);
    const __m256 drop = _mm256_loadu_ps(drop_mask + u);
    __m128i lo, hi;
    bool done = false;
    if (k.disparity_units) {
      // Steps 7-9 from the table where every returning lane's level is in it.
      const __m256 level =
          floor8(_mm256_add_ps(_mm256_div_ps(one, _mm256_mul_ps(dk, noisy)), half));
      const __m256 in_table = _mm256_and_ps(_mm256_cmp_ps(noisy, zero, _CMP_GT_OQ),
                                            _mm256_cmp_ps(level, levels, _CMP_LT_OQ));
      if (_mm256_movemask_ps(_mm256_or_ps(in_table, drop)) == 0xFF) {
        const __m256i index = _mm256_cvttps_epi32(_mm256_and_ps(in_table, level));
        const std::uint16_t* t = k.disparity_units;
#if GLEANMER_PASS_GATHER
        // Eight 32-bit reads at the entries (the table has one entry of padding), low halves kept.
        const __m256i units =
            _mm256_and_si256(_mm256_i32gather_epi32(reinterpret_cast<const int*>(t), index, 2),
                             _mm256_set1_epi32(0xFFFF));
        const __m256i kept = _mm256_andnot_si256(_mm256_castps_si256(drop), units);
        lo = _mm256_castsi256_si128(kept);
        hi = _mm256_extracti128_si256(kept, 1);
#else
        alignas(32) std::int32_t at[8];
        _mm256_store_si256(reinterpret_cast<__m256i*>(at), index);
        lo = _mm_andnot_si128(_mm_castps_si128(_mm256_castps256_ps128(drop)),
                              _mm_setr_epi32(t[at[0]], t[at[1]], t[at[2]], t[at[3]]));
        hi = _mm_andnot_si128(_mm_castps_si128(_mm256_extractf128_ps(drop, 1)),
                              _mm_setr_epi32(t[at[4]], t[at[5]], t[at[6]], t[at[7]]));
#endif
        done = true;
      }
    }
    if (!done) {
      if (k.disparity) {
        // quantiseDisparity: z itself if z <= 0; 0 beyond the last level.
        const __m256 level =
            floor8(_mm256_add_ps(_mm256_div_ps(one, _mm256_mul_ps(dk, noisy)), half));
        const __m256 q = _mm256_and_ps(_mm256_cmp_ps(level, one, _CMP_GE_OQ),
                                       _mm256_div_ps(one, _mm256_mul_ps(dk, level)));
        noisy = _mm256_blendv_ps(noisy, q, _mm256_cmp_ps(noisy, zero, _CMP_GT_OQ));
      }
      if (k.output_step) {
        noisy =
            _mm256_mul_ps(floor8(_mm256_add_ps(_mm256_div_ps(noisy, out_step), half)), out_step);
      }
      const __m256 units = _mm256_add_ps(_mm256_mul_ps(noisy, scale), half);
      const __m256 valid =
          _mm256_andnot_ps(drop, _mm256_and_ps(_mm256_cmp_ps(units, one, _CMP_GE_OQ),
                                               _mm256_cmp_ps(units, top, _CMP_LT_OQ)));
      const __m256 clamped = _mm256_min_ps(_mm256_max_ps(units, zero), max_units);
      const __m256i units32 = _mm256_castps_si256(
          _mm256_and_ps(_mm256_castsi256_ps(_mm256_cvttps_epi32(clamped)), valid));
      lo = _mm256_castsi256_si128(units32);
      hi = _mm256_extractf128_si256(units32, 1);
    }
    // 0..65535 to 16 bits with the signed saturating pack: shift to -32768..32767 and back.
    const __m128i packed = _mm_packs_epi32(_mm_sub_epi32(lo, bias), _mm_sub_epi32(hi, bias));
    _mm_storeu_si128(reinterpret_cast<__m128i*>(out + u), _mm_xor_si128(packed, flip));
  }
}
