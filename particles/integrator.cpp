#include "particles/integrator.hpp"

#include <cmath>
#include <cstdint>

#include "particles/threads.hpp"

// Compiled for every SIMD target through Highway's dispatch (core/simd.hpp): the loops below are plain
// `omp simd` loops, which GCC vectorises for each target's instruction set, so a portable build runs
// them with the CPU's widest vectors.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "particles/integrator.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep
#include <hwy/highway.h>

HWY_BEFORE_NAMESPACE();
namespace magpile::dem::HWY_NAMESPACE {
// The grain arrays of a step's kick and drift loops as plain pointers, and one grain's update in
// each. As functions of a local copy, so that GCC sees the pointers fixed over
// the loop: as lambdas capturing them, it reloads them per grain and keeps both loops scalar.
struct StepArrays {
  double *vx, *vy, *w, *x, *y, *phi;
  const double *fx, *fy, *tq, *im, *ii, *r;
  const std::uint8_t* fixed;
};
// Closing half kick (and the opening one's kick); 1 if a mobile grain's state is no longer finite.
inline __attribute__((always_inline)) int kick(const StepArrays& a, std::size_t i, double h) {
  const std::int64_t f = a.fixed[i];
  const double vx0 = a.vx[i], vy0 = a.vy[i], w0 = a.w[i];
  const double vx = vx0 + h * a.fx[i] * a.im[i], vy = vy0 + h * a.fy[i] * a.im[i], w = w0 + h * a.tq[i] * a.ii[i];
  a.vx[i] = f ? vx0 : vx;
  a.vy[i] = f ? vy0 : vy;
  a.w[i] = f ? w0 : w;
  return int(f == 0) & int(!std::isfinite(a.x[i] + a.y[i] + vx + vy + w));  // & rather than ||: no branch
}
// Opening half kick and drift.
inline __attribute__((always_inline)) void kick_drift(const StepArrays& a, std::size_t i, double h, double dt) {
  (void)kick(a, i, h);
  const std::int64_t f = a.fixed[i];
  const double x0 = a.x[i], y0 = a.y[i], p0 = a.phi[i];
  a.x[i] = f ? x0 : x0 + dt * a.vx[i];
  a.y[i] = f ? y0 : y0 + dt * a.vy[i];
  a.phi[i] = f ? p0 : p0 + dt * a.w[i];
}

// The third translational and the two extra rotational degrees of freedom of a 3D step (the
// x-y-about-z part is the 2D update, shared): opening half kick and drift, or the closing half kick
// (returns 1 if a mobile grain's z state became non-finite). Spheres: I is isotropic, so the Euler
// equations reduce to dw/dt = torque / I. Vectorised as kick_lanes below (a blend on the fixed flag).
template <bool Drift>
int kick_z_lanes(Grains& g, double h, double dt) {
  namespace hn = hwy::HWY_NAMESPACE;
  const hn::ScalableTag<double> d;
  const hn::Rebind<std::int32_t, decltype(d)> di;
  const hn::Rebind<std::uint8_t, decltype(d)> d8;
  const std::size_t n = g.size(), N = hn::Lanes(d);
  double *vz = g.vz.data(), *wx = g.wx.data(), *wy = g.wy.data(), *z = g.z.data();
  const double *fz = g.fz.data(), *tqx = g.tqx.data(), *tqy = g.tqy.data(), *im = g.inv_mass.data(), *ii = g.inv_inertia.data();
  const std::uint8_t* fixed = g.fixed.data();
  const auto vh = hn::Set(d, h), vdt = hn::Set(d, dt), zero = hn::Zero(d);
  auto bad = hn::FirstN(d, 0);
  std::size_t i = 0;
  for (; i + N <= n; i += N) {
    const auto mobile = hn::Eq(hn::PromoteTo(d, hn::PromoteTo(di, hn::LoadU(d8, fixed + i))), zero);
    const auto vz0 = hn::LoadU(d, vz + i), wx0 = hn::LoadU(d, wx + i), wy0 = hn::LoadU(d, wy + i), z0 = hn::LoadU(d, z + i);
    const auto ivi = hn::LoadU(d, ii + i);
    const auto vz1 = hn::IfThenElse(mobile, hn::MulAdd(hn::Mul(vh, hn::LoadU(d, fz + i)), hn::LoadU(d, im + i), vz0), vz0);
    const auto wx1 = hn::IfThenElse(mobile, hn::MulAdd(hn::Mul(vh, hn::LoadU(d, tqx + i)), ivi, wx0), wx0);
    const auto wy1 = hn::IfThenElse(mobile, hn::MulAdd(hn::Mul(vh, hn::LoadU(d, tqy + i)), ivi, wy0), wy0);
    hn::StoreU(vz1, d, vz + i);
    hn::StoreU(wx1, d, wx + i);
    hn::StoreU(wy1, d, wy + i);
    if constexpr (Drift) hn::StoreU(hn::IfThenElse(mobile, hn::MulAdd(vdt, vz1, z0), z0), d, z + i);
    else bad = hn::Or(bad, hn::And(mobile, hn::Not(hn::IsFinite(hn::Add(hn::Add(hn::Add(z0, vz1), wx1), wy1)))));
  }
  int nonfinite = hn::AllFalse(d, bad) ? 0 : 1;
  for (; i < n; ++i) {
    if (fixed[i]) continue;
    vz[i] += h * fz[i] * im[i];
    wx[i] += h * tqx[i] * ii[i];
    wy[i] += h * tqy[i] * ii[i];
    if constexpr (Drift) z[i] += dt * vz[i];
    else nonfinite |= !std::isfinite(z[i] + vz[i] + wx[i] + wy[i]);
  }
  return nonfinite;
}

StepArrays arrays(Grains& g) {
  return StepArrays{g.vx.data(), g.vy.data(), g.w.data(), g.x.data(), g.y.data(), g.phi.data(), g.fx.data(),
                    g.fy.data(), g.torque.data(), g.inv_mass.data(), g.inv_inertia.data(), g.radius.data(), g.fixed.data()};
}

namespace hn = hwy::HWY_NAMESPACE;

// The kick (and drift) of N grains at once, written against Highway: GCC's vectoriser keeps the select on
// the fixed flag scalar and branchy where the target lacks cheap masked stores (AVX2, SSE4: the kicks were
// ~14 % of an AVX2 contacts-only step). A fixed grain keeps its old values by a blend on the mask of its flag;
// the arithmetic is the scalar kick's (one fused multiply-add where the target has FMA, as GCC contracts the
// scalar expression), so the vector lanes and the scalar tail agree bit for bit.
// With Drift, the floor and edge crossings after the drift go to `seen` (DriftCrossings).
template <bool Drift>
int kick_lanes(const StepArrays& a, std::size_t n, double h, double dt, double edge = 0, DriftCrossings* seen = nullptr) {
  const hn::ScalableTag<double> d;
  const hn::Rebind<std::int32_t, decltype(d)> di;
  const hn::Rebind<std::uint8_t, decltype(d)> d8;
  const std::size_t N = hn::Lanes(d);
  const auto vh = hn::Set(d, h), vdt = hn::Set(d, dt), zero = hn::Zero(d);
  auto bad = hn::FirstN(d, 0), floor = bad, past = bad;
  const auto vedge = hn::Set(d, edge);
  std::size_t i = 0;
  for (; i + N <= n; i += N) {
    const auto flag = hn::PromoteTo(d, hn::PromoteTo(di, hn::LoadU(d8, a.fixed + i)));
    const auto mobile = hn::Eq(flag, zero);
    const auto vx0 = hn::LoadU(d, a.vx + i), vy0 = hn::LoadU(d, a.vy + i), w0 = hn::LoadU(d, a.w + i);
    const auto im = hn::LoadU(d, a.im + i);
    const auto vx = hn::MulAdd(hn::Mul(vh, hn::LoadU(d, a.fx + i)), im, vx0);
    const auto vy = hn::MulAdd(hn::Mul(vh, hn::LoadU(d, a.fy + i)), im, vy0);
    const auto w = hn::MulAdd(hn::Mul(vh, hn::LoadU(d, a.tq + i)), hn::LoadU(d, a.ii + i), w0);
    hn::StoreU(hn::IfThenElse(mobile, vx, vx0), d, a.vx + i);
    hn::StoreU(hn::IfThenElse(mobile, vy, vy0), d, a.vy + i);
    hn::StoreU(hn::IfThenElse(mobile, w, w0), d, a.w + i);
    const auto x0 = hn::LoadU(d, a.x + i), y0 = hn::LoadU(d, a.y + i);
    if constexpr (Drift) {
      const auto p0 = hn::LoadU(d, a.phi + i);
      const auto x1 = hn::IfThenElse(mobile, hn::MulAdd(vdt, vx, x0), x0), y1 = hn::IfThenElse(mobile, hn::MulAdd(vdt, vy, y0), y0);
      hn::StoreU(x1, d, a.x + i);
      hn::StoreU(y1, d, a.y + i);
      hn::StoreU(hn::IfThenElse(mobile, hn::MulAdd(vdt, w, p0), p0), d, a.phi + i);
      floor = hn::Or(floor, hn::And(mobile, hn::Le(hn::Sub(y1, hn::LoadU(d, a.r + i)), zero)));
      past = hn::Or(past, hn::Gt(x1, vedge));
    } else {
      // Non-finite: x + y + vx + vy + w is NaN or infinite exactly when one of them is (or they overflow).
      const auto s = hn::Add(hn::Add(hn::Add(hn::Add(x0, y0), vx), vy), w);
      bad = hn::Or(bad, hn::And(mobile, hn::Not(hn::IsFinite(s))));
    }
  }
  int nonfinite = hn::AllFalse(d, bad) ? 0 : 1;
  bool at_floor = !hn::AllFalse(d, floor), past_edge = !hn::AllFalse(d, past);
  for (; i < n; ++i) {
    if constexpr (Drift) {
      kick_drift(a, i, h, dt);
      at_floor |= !a.fixed[i] && a.y[i] - a.r[i] <= 0.0;
      past_edge |= a.x[i] > edge;
    } else {
      nonfinite |= kick(a, i, h);
    }
  }
  if (seen) *seen = {true, at_floor, past_edge};
  return nonfinite;
}

// Plain pointers: through the vectors, every store makes GCC reload the arrays' addresses (a
// grain's `fixed` flag is a char, which may alias anything). Above kParallelGrains on several threads,
// the threads share the grains in the plain `omp simd` loop (one grain's update: kick, kick_drift).
DriftCrossings HalfKickAndDrift(Grains& g, double h, double dt, double edge) {
  const std::size_t n = g.size();
  const StepArrays a = arrays(g);
  DriftCrossings seen;
  // Not an `if` clause on the parallel loop: even when false it enters the OpenMP runtime at
  // each call (with the closing kick's loop, ~5 % of a one-thread MTS step).
  if (n > kParallelGrains && threads() > 1) {
#pragma omp parallel for simd num_threads(threads()) schedule(static)
    for (std::size_t i = 0; i < n; ++i) kick_drift(a, i, h, dt);
  } else {
    kick_lanes<true>(a, n, h, dt, edge, &seen);
  }
  if (g.dim == 3) kick_z_lanes<true>(g, h, dt);
  return seen;
}

bool HalfKick(Grains& g, double h) {
  const std::size_t m = g.size();
  const StepArrays a = arrays(g);
  int nonfinite = 0;
  if (m > kParallelGrains && threads() > 1) {
#pragma omp parallel for simd num_threads(threads()) schedule(static) reduction(| : nonfinite)
    for (std::size_t i = 0; i < m; ++i) nonfinite |= kick(a, i, h);
  } else {
    nonfinite = kick_lanes<false>(a, m, h, 0.0);
  }
  bool bad = nonfinite != 0;
  if (g.dim == 3) bad |= kick_z_lanes<false>(g, h, 0.0) != 0;
  return bad;
}

void FarKick(Grains& g, double h) {
  const bool d3 = g.dim == 3;
  for (std::size_t i = 0; i < g.size(); ++i) {
    if (g.fixed[i]) continue;
    g.vx[i] += h * g.ffx[i] * g.inv_mass[i];
    g.vy[i] += h * g.ffy[i] * g.inv_mass[i];
    if (d3) g.vz[i] += h * g.ffz[i] * g.inv_mass[i];
  }
}

}  // namespace magpile::dem::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace magpile::dem {
HWY_EXPORT(HalfKickAndDrift);
HWY_EXPORT(HalfKick);
HWY_EXPORT(FarKick);

DriftCrossings half_kick_and_drift(Grains& g, double h, double dt, double edge) {
  return HWY_DYNAMIC_DISPATCH(HalfKickAndDrift)(g, h, dt, edge);
}
bool half_kick(Grains& g, double h) { return HWY_DYNAMIC_DISPATCH(HalfKick)(g, h); }
void far_kick(Grains& g, double h) { HWY_DYNAMIC_DISPATCH(FarKick)(g, h); }
}  // namespace magpile::dem
#endif
