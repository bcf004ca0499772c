// The dipole sum's block kernel (particles/dipole_block.hpp), one source for every SIMD target:
// Highway compiles the HWY_NAMESPACE part below once per target (foreach_target.h) and
// dipole_block() calls the one the CPU supports best (core/simd.hpp).
#include "particles/dipole_block.hpp"

#include "particles/dipole_kernel.hpp"

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "particles/dipole_block.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep
#include <hwy/highway.h>

HWY_BEFORE_NAMESPACE();
namespace magpile::dem::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

// Highway's operations under the names dipole::folded_force uses.
template <class D>
struct VectorOps {
  using V = decltype(hn::Zero(D()));
  static V mul(V a, V b) { return hn::Mul(a, b); }
  static V mul_add(V a, V b, V c) { return hn::MulAdd(a, b, c); }
  static V neg_mul_add(V a, V b, V c) { return hn::NegMulAdd(a, b, c); }
};

template <DipolePart P, bool Two, bool D3>
void BlockOf(const DipoleBlock& b) {
  const hn::ScalableTag<double> d;
  using V = decltype(hn::Zero(d));
  const std::size_t N = hn::Lanes(d);
#if HWY_HAVE_SCALABLE
  constexpr bool kWhole = false;
#else
  constexpr bool kWhole = hn::MaxLanes(decltype(d)()) >= DipoleSum::kLanes;
#endif
  // The pair force is dipole::folded_force (dipole_kernel.hpp) on vectors: b folded with sqrt(5) and 2 / sqrt(5).
  const double r5 = dipole::kSqrt5;
  const V b5[3] = {hn::Set(d, r5 * b.bx), hn::Set(d, r5 * b.by), hn::Set(d, D3 ? r5 * b.bz : 0.0)};
  const V b2[3] = {hn::Set(d, 2.0 / r5 * b.bx), hn::Set(d, 2.0 / r5 * b.by), hn::Set(d, D3 ? 2.0 / r5 * b.bz : 0.0)};
  const VectorOps<decltype(d)> op;
  const V vrc2 = hn::Set(d, b.rc2), vrin = hn::Set(d, b.r_in), viw = hn::Set(d, b.inv_width);
  const double r_out = P == DipolePart::Far ? b.r_in + 1.0 / b.inv_width : 0.0;  // where the switch ends (S = 0 beyond)
  const V vrout2 = hn::Set(d, r_out * r_out);
  const V zero = hn::Zero(d), one = hn::Set(d, 1.0), two = hn::Set(d, 2.0), three = hn::Set(d, 3.0);
  const double *X = b.X, *Y = b.Y, *Z = b.Z, *M = b.M;
  double *ox = b.ox, *oy = b.oy, *oz = b.oz;
  for (std::size_t k = b.k0; k < b.k1; ++k) {
    const V xi = hn::Set(d, X[k]), yi = hn::Set(d, Y[k]), zi = hn::Set(d, D3 ? Z[k] : 0.0);
    const V ki = hn::Set(d, b.kc * M[k]);
    V ax = zero, ay = zero, az = zero;
    for (std::uint32_t c = b.cstart[k]; c < b.cstart[k + 1]; ++c) {
      const DipoleSum::Chunk ch = b.chunks[c];
      // Inlined on every target: called in a loop (narrower vectors), GCC kept it out of line, and every
      // call reloaded the constants through the closure (AVX2: the near sum 2.5x slower than AVX-512).
      auto vector_at = [&](std::size_t o) __attribute__((always_inline)) {
        const std::size_t ja = ch.ja + o, jb = ch.jb + o;
        const auto live = hn::FirstN(d, ch.n - o);
        const auto ma = hn::FirstN(d, ch.a > o ? ch.a - o : 0);
        // A two-part load is two plain loads and a blend: both stay inside the padded arrays, and
        // lanes past n keep what the second load found there (real grains farther up the sorted
        // order, or padding: never grain k, so r^2 > 0, and K = 0 there).
        auto load = [&](const double* v) {
          if constexpr (Two) return hn::IfThenElse(ma, hn::LoadU(d, v + ja), hn::LoadU(d, v + jb));
          else return hn::LoadU(d, v + ja);
        };
        const V dx = hn::Sub(load(X), xi), dy = hn::Sub(load(Y), yi);
        const V dz = D3 ? hn::Sub(load(Z), zi) : zero;
        V r2 = hn::MulAdd(dy, dy, hn::Mul(dx, dx));
        if constexpr (D3) r2 = hn::MulAdd(dz, dz, r2);
        const auto in = hn::And(live, hn::Lt(r2, vrc2));
        // No partner inside the cutoff: it would add exact zeros (the windows' ends, where the
        // reach's skin lies; same bits).
        if (hn::AllFalse(d, in)) return;
        const V kij = hn::Mul(ki, load(M));
        V K, inv_r, inv_r2;
        // The far part with no live partner inside the switch's outer end has weight 1 - S = 1 in
        // every lane: the whole sum's arithmetic, without the switch polynomial and the square root
        // before the division (~90 % of the far list's chunks).
        if (P == DipolePart::All || (P == DipolePart::Far && hn::AllFalse(d, hn::And(live, hn::Lt(r2, vrout2))))) {
          K = hn::IfThenElseZero(in, kij);
          inv_r2 = hn::Div(one, r2);  // dipole::pair_force's order: 1/r^2, then its root
          inv_r = hn::Sqrt(inv_r2);
        } else {
          const V dist = hn::Sqrt(r2);
          // near_weight: x = clamp((r - r_in) / w, 0, 1), S = 1 - x^2 (3 - 2 x).
          V x = hn::Mul(hn::Sub(dist, vrin), viw);
          x = hn::Min(hn::Max(x, zero), one);
          const V S = hn::NegMulAdd(hn::Mul(x, x), hn::NegMulAdd(two, x, three), one);
          K = hn::IfThenElseZero(in, hn::Mul(kij, P == DipolePart::Near ? S : hn::Sub(one, S)));
          inv_r = hn::Div(one, dist);  // the split's 1/r form (dipole::pair_force_inv_r)
          inv_r2 = hn::Mul(inv_r, inv_r);
        }
        V force[3] = {zero, zero, zero};
        dipole::folded_force<D3>(op, dx, dy, dz, inv_r, inv_r2, b5, b2, K, one, force);
        const V fx = force[0], fy = force[1], fz = force[2];
        auto add_to = [&](double* out, V f) {
          if constexpr (Two) {
            const V s = hn::Add(load(out), f);
            hn::BlendedStore(s, ma, d, out + ja);
            hn::BlendedStore(s, hn::AndNot(ma, live), d, out + jb);
          } else {  // empty lanes carry an exact 0
            hn::StoreU(hn::Add(hn::LoadU(d, out + ja), f), d, out + ja);
          }
        };
        add_to(ox, fx);
        add_to(oy, fy);
        if constexpr (D3) add_to(oz, fz);
        ax = hn::Add(ax, fx);
        ay = hn::Add(ay, fy);
        if constexpr (D3) az = hn::Add(az, fz);
      };
      // A vector as wide as a chunk (AVX-512) takes it whole; a narrower one in kLanes / N steps.
      if constexpr (kWhole) vector_at(0);
      else for (std::size_t o = 0; o < ch.n; o += N) vector_at(o);
    }
    ox[k] -= hn::GetLane(hn::SumOfLanes(d, ax));
    oy[k] -= hn::GetLane(hn::SumOfLanes(d, ay));
    if constexpr (D3) oz[k] -= hn::GetLane(hn::SumOfLanes(d, az));
  }
}

template <DipolePart P>
void BlockPart(const DipoleBlock& b, bool two, bool d3) {
  if (d3) two ? BlockOf<P, true, true>(b) : BlockOf<P, false, true>(b);
  else two ? BlockOf<P, true, false>(b) : BlockOf<P, false, false>(b);
}

void Block(const DipoleBlock& b, int part, bool two, bool d3) {
  switch (DipolePart(part)) {
    case DipolePart::All: BlockPart<DipolePart::All>(b, two, d3); break;
    case DipolePart::Near: BlockPart<DipolePart::Near>(b, two, d3); break;
    case DipolePart::Far: BlockPart<DipolePart::Far>(b, two, d3); break;
  }
}
}  // namespace magpile::dem::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace magpile::dem {
HWY_EXPORT(Block);

void dipole_block(const DipoleBlock& blk, DipolePart part, bool two, bool d3) {
  HWY_DYNAMIC_DISPATCH(Block)(blk, int(part), two, d3);
}
}  // namespace magpile::dem
#endif
