// One block of the 2D dipole sum (DipoleSum::sum_blocks) written with AVX-512 intrinsics: the
// whole force (k = 1), or the near or far part of multiple time stepping. It computes
// what the portable `omp simd` loops of dipole_sum.cpp compute, with the same pair arithmetic
// (dipole::pair_force_2d, pair_force_2d_inv_r, near_weight), over the same windows, but
//  * each grain's partner ranges are cut into one flat list of 8-lane chunks (DipoleSum::prepare;
//    lanes past a range's end get K = 0), so the chunk loop ends once per grain. Ranges hold 1-2
//    chunks in the near sum, and ending a loop per range costs a branch misprediction each. In the
//    near sum a chunk may span two ranges (Two: two parts), which cuts the near chunks by a quarter;
//  * the i-side accumulators stay in registers and are reduced once per grain by a shuffle tree.
//    GCC keeps the portable near loop's per-lane sums in a stack array and reloads them as eight
//    scalars per grain, loads the store buffer cannot forward.
// What each of these buys, and what bounds the kernel: docs/benchmarks.md, "What bounds the dipole
// kernel" and "AVX-512 block kernel".
//
// The order of the i-side additions and the folded constants below differ from the portable loops,
// so the forces agree to rounding (tests/test_dem_perf_dipole.cpp and test_dem_mts.cpp: against the reference pair
// kernel and near + far = whole sum, 1e-12); the blocks are the same, so the result is still
// independent of the thread count (tested).
#pragma once
#if defined(__AVX512F__)
#include <immintrin.h>

#include <cstddef>
#include <cstdint>

#include "particles/dipole_sum.hpp"

namespace magpile::dem::avx512 {

// Sorted grains [k0, k1): chunk c of grain k (cstart[k] <= c < cstart[k + 1]) covers the partners
// of DipoleSum::Chunk: lanes t < a are j = ja + t, lanes a <= t < n are j = jb + t. Each array is
// read by one plain load per part, blended, and the forces on the partners add into (ox, oy)
// through masked stores; minus their sum goes into (ox, oy)[k]. Arrays are padded by 8 past the
// last grain.
template <DipolePart P, bool Two>
inline void block_2d(const double* X, const double* Y, const double* M, const std::uint32_t* cstart,
                     const DipoleSum::Chunk* chunks, std::size_t k0, std::size_t k1, double kc, double bx, double by,
                     double rc2, double r_in, double inv_width, double* ox, double* oy) {
  // F = K / r^5 [(1 - 5 (b.r)^2 / r^2) r + 2 (b.r) b] with the constants folded into b: with
  // s = sqrt(5) b.r, 5 (b.r)^2 = s^2 and 2 (b.r) b = s (2 / sqrt(5)) b (two multiplies fewer per
  // chunk; the last bits differ from dipole::pair_force_2d, tested to 1e-12).
  const double r5 = 2.23606797749978969641;  // sqrt(5)
  const __m512d v5bx = _mm512_set1_pd(r5 * bx), v5by = _mm512_set1_pd(r5 * by);
  const __m512d v2bx = _mm512_set1_pd(2.0 / r5 * bx), v2by = _mm512_set1_pd(2.0 / r5 * by);
  const __m512d vrc2 = _mm512_set1_pd(rc2);
  const __m512d vrin = _mm512_set1_pd(r_in), viw = _mm512_set1_pd(inv_width);
  const double r_out = P == DipolePart::Far ? r_in + 1.0 / inv_width : 0.0;  // where the switch ends (S = 0 beyond)
  const __m512d vrout2 = _mm512_set1_pd(r_out * r_out);
  const __m512d zero = _mm512_setzero_pd(), one = _mm512_set1_pd(1.0), two = _mm512_set1_pd(2.0);
  const __m512d three = _mm512_set1_pd(3.0);
  // A two-part load is two plain loads and a blend: both stay inside the padded arrays (ja, jb >= 0
  // and below n), and lanes past n keep what the second load found there (real grains farther up
  // the sorted order, or padding: never grain k, so r^2 > 0, and K = 0 there). Two dependent masked
  // loads would lengthen each chunk's dependency chain (same bits, slower).
  auto load = [](const double* v, __mmask8 ma, std::size_t ja, std::size_t jb) {
    if constexpr (Two) return _mm512_mask_blend_pd(ma, _mm512_loadu_pd(v + jb), _mm512_loadu_pd(v + ja));
    else return (void)jb, _mm512_loadu_pd(v + ja);  // past n: real grains or padding
  };
  for (std::size_t k = k0; k < k1; ++k) {
    const __m512d xi = _mm512_set1_pd(X[k]), yi = _mm512_set1_pd(Y[k]), ki = _mm512_set1_pd(kc * M[k]);
    __m512d ax = zero, ay = zero;
    for (std::uint32_t c = cstart[k]; c < cstart[k + 1]; ++c) {
      const DipoleSum::Chunk ch = chunks[c];
      const std::size_t ja = ch.ja, jb = ch.jb;
      const __mmask8 ma = __mmask8((1u << ch.a) - 1u), live = __mmask8((1u << ch.n) - 1u);
      const __mmask8 mb = live & __mmask8(~ma);
      const __m512d dx = _mm512_sub_pd(load(X, ma, ja, jb), xi);
      const __m512d dy = _mm512_sub_pd(load(Y, ma, ja, jb), yi);
      const __m512d r2 = _mm512_fmadd_pd(dy, dy, _mm512_mul_pd(dx, dx));
      const __mmask8 in = live & _mm512_cmp_pd_mask(r2, vrc2, _CMP_LT_OQ);
      // A chunk with no partner inside the cutoff adds exact zeros: skipped (the windows' ends, where
      // the reach's skin lies; same bits).
      if (!in) continue;
      const __m512d kij = _mm512_mul_pd(ki, load(M, ma, ja, jb));
      __m512d K, inv_r, inv_r2;
      // The far part of a chunk with no live partner inside the switch's outer end has weight
      // 1 - S = 1 in every lane, so it takes the whole sum's arithmetic, without the switch polynomial
      // and the square root before the division (~90 % of the far list's chunks).
      if (P == DipolePart::All ||
          (P == DipolePart::Far && !(live & _mm512_cmp_pd_mask(r2, vrout2, _CMP_LT_OQ)))) {
        K = _mm512_maskz_mov_pd(in, kij);
        inv_r2 = _mm512_div_pd(one, r2);  // pair_force_2d's order: 1/r^2, then its root
        inv_r = _mm512_sqrt_pd(inv_r2);
      } else {
        const __m512d dist = _mm512_sqrt_pd(r2);
        // near_weight: x = clamp((r - r_in) / w, 0, 1), S = 1 - x^2 (3 - 2 x).
        __m512d x = _mm512_mul_pd(_mm512_sub_pd(dist, vrin), viw);
        x = _mm512_min_pd(_mm512_max_pd(x, zero), one);
        const __m512d S = _mm512_fnmadd_pd(_mm512_mul_pd(x, x), _mm512_fnmadd_pd(two, x, three), one);
        K = _mm512_maskz_mul_pd(in, kij, P == DipolePart::Near ? S : _mm512_sub_pd(one, S));
        inv_r = _mm512_div_pd(one, dist);
        inv_r2 = _mm512_mul_pd(inv_r, inv_r);
      }
      const __m512d inv_r5 = _mm512_mul_pd(_mm512_mul_pd(inv_r2, inv_r2), inv_r);
      const __m512d sr = _mm512_fmadd_pd(v5by, dy, _mm512_mul_pd(v5bx, dx));
      const __m512d Kr5 = _mm512_mul_pd(K, inv_r5);
      const __m512d a = _mm512_mul_pd(Kr5, _mm512_fnmadd_pd(_mm512_mul_pd(sr, sr), inv_r2, one));
      const __m512d bc = _mm512_mul_pd(Kr5, sr);
      const __m512d fx = _mm512_fmadd_pd(a, dx, _mm512_mul_pd(bc, v2bx));
      const __m512d fy = _mm512_fmadd_pd(a, dy, _mm512_mul_pd(bc, v2by));
      if constexpr (Two) {
        const __m512d sx = _mm512_add_pd(load(ox, ma, ja, jb), fx);
        const __m512d sy = _mm512_add_pd(load(oy, ma, ja, jb), fy);
        _mm512_mask_storeu_pd(ox + ja, ma, sx);
        _mm512_mask_storeu_pd(ox + jb, mb, sx);
        _mm512_mask_storeu_pd(oy + ja, ma, sy);
        _mm512_mask_storeu_pd(oy + jb, mb, sy);
      } else {  // empty lanes carry an exact 0
        _mm512_storeu_pd(ox + ja, _mm512_add_pd(_mm512_loadu_pd(ox + ja), fx));
        _mm512_storeu_pd(oy + ja, _mm512_add_pd(_mm512_loadu_pd(oy + ja), fy));
      }
      ax = _mm512_add_pd(ax, fx);
      ay = _mm512_add_pd(ay, fy);
    }
    // Both sums in one tree: (x0+x1, y0+y1, x2+x3, ...), then the halves folded onto (x, y).
    const __m512d p = _mm512_add_pd(_mm512_unpacklo_pd(ax, ay), _mm512_unpackhi_pd(ax, ay));
    const __m256d q = _mm256_add_pd(_mm512_castpd512_pd256(p), _mm512_extractf64x4_pd(p, 1));
    const __m128d xy = _mm_add_pd(_mm256_castpd256_pd128(q), _mm256_extractf128_pd(q, 1));
    ox[k] -= _mm_cvtsd_f64(xy);
    oy[k] -= _mm_cvtsd_f64(_mm_unpackhi_pd(xy, xy));
  }
}

}  // namespace magpile::dem::avx512
#endif
