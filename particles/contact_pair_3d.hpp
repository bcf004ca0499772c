// One 3D contact of the DEM's contact list as a stateless kernel (thesis §2.6; lever arms eq. 2.10):
// the force on the second grain j (the first, i, gets minus it), both torques, |F_n| and the overlap,
// for a pair known to touch. The relative velocity at the contact point is dv - (l_i w_i + l_j w_j) x n
// and its tangential part a vector; with z = 0 and w = w_z e_z it reduces to contact_pair_2d.hpp.
#pragma once
#include <cmath>
#include <cstddef>
#include <cstdint>

#include "particles/contact_laws.hpp"

namespace magpile::dem {

// What the kernel reads: the grains' state, the list's second grains and per-entry constants,
// the static-friction springs (three per entry; written by a law with a spring) and the laws' numbers.
struct ContactArrays3D {
  const double *x, *y, *z, *vx, *vy, *vz, *wx, *wy, *wz, *rad;
  const std::uint32_t* j;
  const double *rstar, *damp, *lambda;
  double* xi;
  ContactParams p;
};

// A contact's terms: the force on j, the torques on i and j (about z: ti, tj; about x, y: the rest),
// |F_n| and the overlap. A 2D contact fills the first six.
struct PairTerms {
  double fx, fy, ti, tj, fn, delta;
  double fz, tix, tiy, tjx, tjy;
};

// N, D, T: the normal, damping and tangential evaluators (contact_models.hpp); Rl: NoRolling or
// RollingResistance.
template <class N, class D, class T, class Rl = NoRolling>
inline void contact_terms_3d(const ContactArrays3D& a, std::size_t i, std::uint32_t c, PairTerms& o) {
  const std::uint32_t j = a.j[c];
  const double d[3] = {a.x[j] - a.x[i], a.y[j] - a.y[i], a.z[j] - a.z[i]};
  const double rs = a.rad[i] + a.rad[j];
  const double r2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
  const double r = std::sqrt(r2), inv_r = 1.0 / r;
  const double nv[3] = {d[0] * inv_r, d[1] * inv_r, d[2] * inv_r};
  const double delta = rs - r;
  const double li = a.rad[i] - 0.5 * delta, lj = a.rad[j] - 0.5 * delta;
  const double rstar = a.rstar[c];
  const double dv[3] = {a.vx[j] - a.vx[i], a.vy[j] - a.vy[i], a.vz[j] - a.vz[i]};
  const double vn = dv[0] * nv[0] + dv[1] * nv[1] + dv[2] * nv[2];
  const double Wv[3] = {li * a.wx[i] + lj * a.wx[j], li * a.wy[i] + lj * a.wy[j], li * a.wz[i] + lj * a.wz[j]};
  const double Wxn[3] = {Wv[1] * nv[2] - Wv[2] * nv[1], Wv[2] * nv[0] - Wv[0] * nv[2], Wv[0] * nv[1] - Wv[1] * nv[0]};
  double vt[3];
  for (int k = 0; k < 3; ++k) vt[k] = dv[k] - vn * nv[k] - Wxn[k];  // (W x n) . n = 0
  const double eta = D::eta(a.p.coef, a.damp[c], rstar, delta);
  const double fn = N::force(a.p, delta, rstar) - eta * vn;
  const double fna = std::fabs(fn);
  double ft[3];
  T::force_vec(T::has_spring ? a.xi + 3 * c : nullptr, vt, nv, a.p, fna, a.p.mu, a.lambda[c], ft);
  // Torques: F_t acts on j at -l_j n and -F_t on i at +l_i n, so tau = -l (n x F_t) on both.
  const double nxf[3] = {nv[1] * ft[2] - nv[2] * ft[1], nv[2] * ft[0] - nv[0] * ft[2], nv[0] * ft[1] - nv[1] * ft[0]};
  o = {fn * nv[0] + ft[0], fn * nv[1] + ft[1], -li * nxf[2], -lj * nxf[2], fna, delta,
       fn * nv[2] + ft[2], -li * nxf[0], -li * nxf[1], -lj * nxf[0], -lj * nxf[1]};
  if constexpr (Rl::enabled) {
    const double wr[3] = {a.wx[i] - a.wx[j], a.wy[i] - a.wy[j], a.wz[i] - a.wz[j]};
    double M[3];
    Rl::torque(wr, rstar, fna, a.p, M);
    o.tix += M[0]; o.tiy += M[1]; o.ti += M[2];
    o.tjx -= M[0]; o.tjy -= M[1]; o.tj -= M[2];
  }
}

// Many touching entries at once (entry[q] of grain row[q], q < count), each one's terms into the
// arrays of `out` at q: one `omp simd` loop over contact_terms_3d, compiled for every SIMD target
// (contact_terms_many.cpp). The 3D counterpart of contact_terms_2d_many.
struct ContactTerms3D { double *fx, *fy, *ti, *tj, *fn, *delta, *fz, *tix, *tiy, *tjx, *tjy; };
void contact_terms_3d_many(const ContactLaws& laws, const ContactArrays3D& a, const std::uint32_t* row,
                           const std::uint32_t* entry, std::size_t count, const ContactTerms3D& out);

}  // namespace magpile::dem
