// Contact forces of the 2D DEM (thesis §2.3, §2.5.4): pairs on the half contact list and the
// left wall, with the laws chosen by keyword (one loop compiled per law combination).
//
// Up to kParallelGrains grains (particles/threads.hpp) the pair loop is one serial pass that
// applies Newton's third law at once. Above, it runs in two passes so that it spreads over
// threads with no data race and gives bit-identical forces at any thread count:
//  1. per listed pair (parallel over grains i): the contact force, its two torques and |F_n|
//     into per-entry slots; the static-friction spring of entry c is updated in place (only
//     entry c owns it);
//  2. per grain (parallel): its entries as the first body (-F), then the entries that name it
//     as the second body (+F), in the fixed order of the reverse index built with the list.
// Each grain's sum has one order, fixed by the list, whichever thread computes it.
#include <algorithm>
#include <cmath>

#include "particles/dem.hpp"
#include "particles/threads.hpp"

namespace magpile::dem {

void Simulation::index_contacts() {
  const std::size_t n = g_.size(), m = clist_.pairs();
  auto& t = cterms_;
  t.fx.assign(m, 0.0); t.fy.assign(m, 0.0); t.ti.assign(m, 0.0); t.tj.assign(m, 0.0); t.fn.assign(m, 0.0);
  t.touch.assign(m, 0);
  t.rstart.assign(n + 1, 0);
  for (std::size_t c = 0; c < m; ++c) ++t.rstart[clist_.j[c] + 1];
  for (std::size_t k = 0; k < n; ++k) t.rstart[k + 1] += t.rstart[k];
  t.rc.resize(m);
  std::vector<std::uint32_t> fill(t.rstart.begin(), t.rstart.end() - 1);
  for (std::size_t i = 0; i < n; ++i)
    for (std::uint32_t c = clist_.start[i]; c < clist_.start[i + 1]; ++c) t.rc[fill[clist_.j[c]]++] = c;
}

template <NormalLaw N, DampingLaw D, TangentialLaw T>
void Simulation::contact_loop() {
  const ContactLaws& L = cfg_.laws;
  const double Es = L.Estar(), dt = cfg_.dt, coef = L.damping_coef;
  const std::size_t n = g_.size();
  const double* x = g_.x.data(); const double* y = g_.y.data();
  const double* vx = g_.vx.data(); const double* vy = g_.vy.data(); const double* w = g_.w.data();
  const double* rad = g_.radius.data(); const double* im = g_.inv_mass.data();
  const std::uint8_t* fixed = g_.fixed.data();
  double* fx = g_.fx.data(); double* fy = g_.fy.data(); double* tq = g_.torque.data();
  double* fns = g_.fn_sum.data();
  std::int32_t* nc = g_.contacts.data();
  // Effective tangential mass of a sphere contact with rolling: 1/m_t = sum (1/m + r^2/I) = 3.5 sum 1/m.
  auto lambda_eff = [&](double inv_m_sum) {
    return L.viscous_implicit ? L.lambda / (1.0 + L.lambda * dt * 3.5 * inv_m_sum) : L.lambda;
  };
  // One listed pair: false if not touching, else its force on j and the two torques. Shared by
  // both accumulation schemes below, so there is one copy of the contact physics.
  struct Terms { double fx, fy, ti, tj, fn, delta; };
  auto pair = [&](std::size_t i, std::uint32_t c, Terms& o) {
    const std::uint32_t j = clist_.j[c];
    const double dx = x[j] - x[i], dy = y[j] - y[i];
    const double rs = rad[i] + rad[j];
    const double r2 = dx * dx + dy * dy;
    if (r2 >= rs * rs || (fixed[i] & fixed[j])) {
      if constexpr (T == TangentialLaw::Static) xi_[c] = 0.0;
      return false;
    }
    const double r = std::sqrt(r2), inv_r = 1.0 / r;
    const double nx = dx * inv_r, ny = dy * inv_r, tx = -ny, ty = nx;
    const double delta = rs - r;
    // Lever arms to the contact point, the middle of the overlap (eq. 2.10: r is the vector
    // from the centre to the contact point); with them angular momentum is conserved exactly.
    const double li = rad[i] - 0.5 * delta, lj = rad[j] - 0.5 * delta;
    const double rstar = rad[i] * rad[j] / rs;
    const double inv_m = (fixed[i] ? 0.0 : im[i]) + (fixed[j] ? 0.0 : im[j]);
    const double meff = 1.0 / inv_m;
    const double dvx = vx[j] - vx[i], dvy = vy[j] - vy[i];
    const double vn = dvx * nx + dvy * ny;
    const double vt = dvx * tx + dvy * ty - (w[i] * li + w[j] * lj);
    const double fn = normal_elastic(N, delta, L.k, Es, rstar) - damping_eta(D, coef, meff, L.k, Es, rstar, delta) * vn;
    const double fna = std::fabs(fn);
    double ft;
    if constexpr (T == TangentialLaw::Viscous) ft = viscous_friction(vt, fna, L.mu, lambda_eff(inv_m));
    else ft = static_friction(xi_[c], vt, dt, fna, L.mu, L.kt);
    o = {fn * nx + ft * tx, fn * ny + ft * ty, -ft * li, -ft * lj, fna, delta};
    return true;
  };
  double worst = 0;
  std::size_t worst_c = SIZE_MAX;
  if (n <= kParallelGrains) {
    // One pass, Newton's third law scattered at once (serial: the cheapest for small piles).
    Terms o;
    for (std::size_t i = 0; i < n; ++i)
      for (std::uint32_t c = clist_.start[i]; c < clist_.start[i + 1]; ++c) {
        if (!pair(i, c, o)) continue;
        const std::uint32_t j = clist_.j[c];
        if (o.delta > worst) { worst = o.delta; worst_c = c; }
        fx[j] += o.fx; fy[j] += o.fy; fx[i] -= o.fx; fy[i] -= o.fy;
        tq[i] += o.ti; tq[j] += o.tj;
        fns[i] += o.fn; fns[j] += o.fn;
        ++nc[i]; ++nc[j];
      }
  } else {
    if (cterms_.fx.size() != clist_.pairs() || cterms_.rstart.size() != n + 1) index_contacts();
    auto& t = cterms_;
#pragma omp parallel num_threads(threads())
    {
      double my_worst = 0;
      std::size_t my_c = SIZE_MAX;
      Terms o;
#pragma omp for schedule(static)
      for (std::size_t i = 0; i < n; ++i)
        for (std::uint32_t c = clist_.start[i]; c < clist_.start[i + 1]; ++c) {
          t.touch[c] = pair(i, c, o) ? 1 : 0;
          if (!t.touch[c]) continue;
          if (o.delta > my_worst) { my_worst = o.delta; my_c = c; }
          t.fx[c] = o.fx; t.fy[c] = o.fy; t.ti[c] = o.ti; t.tj[c] = o.tj; t.fn[c] = o.fn;
        }
      // The deepest overlap: the largest delta, ties to the first entry (independent of threads).
#pragma omp critical(magpile_contact_worst)
      if (my_c != SIZE_MAX && (my_worst > worst || (my_worst == worst && my_c < worst_c))) {
        worst = my_worst;
        worst_c = my_c;
      }
#pragma omp for schedule(static)
      for (std::size_t k = 0; k < n; ++k) {
        double sx = fx[k], sy = fy[k], st = tq[k], sf = fns[k];
        std::int32_t cnt = nc[k];
        for (std::uint32_t c = clist_.start[k]; c < clist_.start[k + 1]; ++c)
          if (t.touch[c]) { sx -= t.fx[c]; sy -= t.fy[c]; st += t.ti[c]; sf += t.fn[c]; ++cnt; }
        for (std::uint32_t r = t.rstart[k]; r < t.rstart[k + 1]; ++r) {
          const std::uint32_t c = t.rc[r];
          if (t.touch[c]) { sx += t.fx[c]; sy += t.fy[c]; st += t.tj[c]; sf += t.fn[c]; ++cnt; }
        }
        fx[k] = sx; fy[k] = sy; tq[k] = st; fns[k] = sf; nc[k] = cnt;
      }
    }
  }
  std::int64_t worst_id = -1, worst_other = -1;
  if (worst_c != SIZE_MAX) {
    const auto row = std::upper_bound(clist_.start.begin(), clist_.start.end(), std::uint32_t(worst_c)) - clist_.start.begin() - 1;
    worst_id = g_.id[std::size_t(row)];
    worst_other = g_.id[clist_.j[worst_c]];
  }
  // Left wall at x = 0: same laws with r* = r, m* = m, wall of the grains' material.
  if (box_.left_wall)
    for (std::size_t i = 0; i < n; ++i) {
      const double delta = rad[i] - x[i];
      if (delta <= 0 || fixed[i]) {
        g_.wall_xi[i] = 0;
        continue;
      }
      if (delta > worst) { worst = delta; worst_id = g_.id[i]; worst_other = -1; }
      const double meff = 1.0 / im[i];
      const double li = rad[i] - 0.5 * delta;
      const double vn = vx[i];  // wall as the first body, n = +x: approaching gives v_n < 0, as for pairs
      const double fn = normal_elastic(N, delta, L.k, Es, rad[i]) - damping_eta(D, coef, meff, L.k, Es, rad[i], delta) * vn;
      const double fna = std::fabs(fn);
      const double vt = vy[i] - w[i] * li;  // contact point at (-li, 0)
      double ft;
      if constexpr (T == TangentialLaw::Viscous) ft = viscous_friction(vt, fna, L.mu_wall, lambda_eff(im[i]));
      else ft = static_friction(g_.wall_xi[i], vt, dt, fna, L.mu_wall, L.kt);
      fx[i] += fn;
      fy[i] += ft;
      tq[i] -= ft * li;
      fns[i] += fna;
      ++nc[i];
    }
  max_overlap_ = worst / cfg_.d_mean;
  max_overlap_id_ = worst_id;
  max_overlap_other_ = worst_other;
}

void Simulation::contact_forces() {
  const auto& L = cfg_.laws;
  // Dispatch once per call to the loop compiled for this law combination.
  const int key = int(L.normal) * 4 + int(L.damping) * 2 + int(L.tangential);
  switch (key) {
#define MAGPILE_CASE(Nn, Dd, Tt)                                                         \
  case int(NormalLaw::Nn) * 4 + int(DampingLaw::Dd) * 2 + int(TangentialLaw::Tt):        \
    contact_loop<NormalLaw::Nn, DampingLaw::Dd, TangentialLaw::Tt>();                    \
    break;
    MAGPILE_CASE(Linear, Linear, Viscous) MAGPILE_CASE(Linear, Linear, Static)
    MAGPILE_CASE(Linear, Nonlinear, Viscous) MAGPILE_CASE(Linear, Nonlinear, Static)
    MAGPILE_CASE(Hertz, Linear, Viscous) MAGPILE_CASE(Hertz, Linear, Static)
    MAGPILE_CASE(Hertz, Nonlinear, Viscous) MAGPILE_CASE(Hertz, Nonlinear, Static)
#undef MAGPILE_CASE
  }
}

}  // namespace magpile::dem
