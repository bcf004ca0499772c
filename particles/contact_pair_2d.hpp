// One 2D contact of the DEM's contact list as a stateless kernel (thesis §2.3; lever arms eq. 2.10):
// the force on the second grain j (the first, i, gets minus it), both torques, |F_n| and the overlap,
// for a pair known to touch. The contact loop (force_field_contacts.cpp) calls it per pair, and
// contact_terms_2d_many runs it over all touching entries of a call as one vectorised loop.
#pragma once
#include <cmath>
#include <cstddef>
#include <cstdint>

#include "particles/contact_laws.hpp"

namespace magpile::dem {

// What the kernel reads: the grains' state, the list's second grains and per-entry constants
// (index_pair_constants), the static-friction springs (written by a law with a spring) and the
// laws' numbers.
struct ContactArrays2D {
  const double *x, *y, *vx, *vy, *w, *rad;
  const std::uint32_t* j;
  const double *rstar, *damp, *lambda;
  double* xi;
  ContactParams p;
};

// Per touching entry: force on j, torques on i and j, |F_n| and the overlap delta.
struct ContactTerms2D { double *fx, *fy, *ti, *tj, *fn, *delta; };

// N, D, T: the normal, damping and tangential evaluators (contact_models.hpp).
template <class N, class D, class T>
inline void contact_terms_2d(const ContactArrays2D& a, std::size_t i, std::uint32_t c, double& fx_out, double& fy_out,
                             double& ti_out, double& tj_out, double& fn_out, double& delta_out) {
  const std::uint32_t j = a.j[c];
  const double dx = a.x[j] - a.x[i], dy = a.y[j] - a.y[i];
  const double rs = a.rad[i] + a.rad[j];
  const double r2 = dx * dx + dy * dy;
  const double r = std::sqrt(r2), inv_r = 1.0 / r;
  const double nx = dx * inv_r, ny = dy * inv_r, tx = -ny, ty = nx;
  const double delta = rs - r;
  // Lever arms to the contact point, the middle of the overlap (eq. 2.10: r is the vector from
  // the centre to the contact point); with them angular momentum is conserved exactly.
  const double li = a.rad[i] - 0.5 * delta, lj = a.rad[j] - 0.5 * delta;
  const double rstar = a.rstar[c];
  const double dvx = a.vx[j] - a.vx[i], dvy = a.vy[j] - a.vy[i];
  const double vn = dvx * nx + dvy * ny;
  const double vt = dvx * tx + dvy * ty - (a.w[i] * li + a.w[j] * lj);
  const double fn = N::force(a.p, delta, rstar) - D::eta(a.p.coef, a.damp[c], rstar, delta) * vn;
  const double fna = std::fabs(fn);
  double spare = 0;  // a law without a spring gets a slot it ignores
  const double ft = T::force(T::has_spring ? a.xi[c] : spare, vt, a.p, fna, a.p.mu, a.lambda[c]);
  fx_out = fn * nx + ft * tx;
  fy_out = fn * ny + ft * ty;
  ti_out = -ft * li;
  tj_out = -ft * lj;
  fn_out = fna;
  delta_out = delta;
}

// The kernel over `count` touching entries (entry[q] of row[q]), into out[q], with the laws `laws`
// selects. Defined in contact_terms_many.cpp, which is compiled without errno for sqrt so that the
// loop vectorises; it compiles the loop for every combination of the registry's lists. The
// results agree with the per-pair calls to rounding (tested to 1e-13): GCC fuses some multiplies
// and adds differently in the vector loop, which moves the last bit of some terms.
void contact_terms_2d_many(const ContactLaws& laws, const ContactArrays2D& a, const std::uint32_t* row,
                           const std::uint32_t* entry, std::size_t count, const ContactTerms2D& out);

}  // namespace magpile::dem
