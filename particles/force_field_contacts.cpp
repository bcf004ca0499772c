// Contact forces of the DEM (thesis §2.3, §2.5.4, §2.6): pairs on the half contact list, the
// left wall and, in 3D, the front and back walls, with the evaluators the laws select
// (contact_models.hpp; one loop compiled per combination of the registry's lists and per
// dimension, through visit_laws). The pair physics is the stateless kernels of
// contact_pair_2d.hpp and contact_pair_3d.hpp. The walls are contacts with a body of infinite
// mass and radius (§4.3.1): r* = r, m* = m, friction walls.mu.
//
// Up to kParallelGrains grains (particles/threads.hpp) the pair loop is serial and applies Newton's
// third law at once, in three passes: the touching entries, picked without a branch; in 2D their
// terms, as one vectorised loop (contact_pair_2d.hpp); the sums onto the grains in list order
// (about half the listed pairs touch, in no order a branch predictor can learn; docs/benchmarks.md,
// "Contact loop"). Above, it runs in two passes
// so that it spreads over threads with no data race and gives bit-identical forces at any thread
// count:
//  1. per listed pair (parallel over grains i): the contact force, its two torques and |F_n|
//     into per-entry slots; the static-friction spring of entry c is updated in place (only
//     entry c owns it);
//  2. per grain (parallel): its entries as the first body (-F), then the entries that name it
//     as the second body (+F), in the fixed order of the reverse index built with the list.
// Each grain's sum has one order, fixed by the list, whichever thread computes it. 3D runs (the
// thesis's have 1000-2500 grains) always take the serial pass, its selection and terms in fixed chunks
// that several threads share when the contacts are the whole force pass (R = 0); the sums stay serial.
#include <algorithm>
#include <cmath>

#include "particles/contact_pair_2d.hpp"
#include "particles/contact_pair_3d.hpp"
#include "particles/force_field.hpp"
#include "particles/threads.hpp"

namespace magpile::dem {

void ForceField::index_contacts(const Grains& g) {
  const std::size_t n = g.size(), m = clist_.pairs();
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

void ForceField::index_pair_constants(const Grains& g) {
  // The same expressions the pair kernels would evaluate per call (bit-identical), once per list
  // build: the divisions they save bound the 2D loop (docs/benchmarks.md, "Contact loop"). A fixed
  // grain counts as infinitely heavy,
  // so a grain sticking to the base calls this again.
  const ContactLaws& L = cfg_.laws;
  const std::size_t m = clist_.pairs();
  for (auto* v : {&pc_.rstar, &pc_.damp, &pc_.lambda}) v->resize(m);
  const ContactParams p = L.params(cfg_.dt, cfg_.density);
  double (*pair_factor)(const ContactParams&, double, double) = nullptr;
  visit_laws(L, [&]<class N, class D, class T>() { pair_factor = &D::pair_factor; });
  for (std::size_t i = 0; i < g.size(); ++i)
    for (std::uint32_t c = clist_.start[i]; c < clist_.start[i + 1]; ++c) {
      const std::uint32_t j = clist_.j[c];
      const double inv_m = (g.fixed[i] ? 0.0 : g.inv_mass[i]) + (g.fixed[j] ? 0.0 : g.inv_mass[j]);
      const double meff = 1.0 / inv_m;
      pc_.rstar[c] = g.radius[i] * g.radius[j] / (g.radius[i] + g.radius[j]);
      pc_.damp[c] = pair_factor(p, L.damping_coef, meff);
      pc_.lambda[c] = viscous_lambda_eff(L, inv_m, cfg_.dt);
    }
}

// The flat walls of the 3D box (§2.6, §4.3.1): the left wall at x = 0 (normal +x), the front wall
// at z = 0 (+z) and the back wall at z = W (-z), each a contact with a body of infinite mass and
// radius. With n the wall normal into the grain and the contact point at -l n from the centre,
// the contact point moves at v - l (w x n); its normal part is v.n (the wall as the first body:
// approaching gives v_n < 0, as for pairs), the rest is the slip velocity. The front/back normal
// force is also kept per grain (Grains::f_wall: the thesis's F_w, §4.3.3).
template <class N, class D, class T>
void ForceField::walls_3d(Grains& g, const Container& box, double& worst, std::int64_t& worst_id,
                          std::int64_t& worst_other) {
  const ContactLaws& L = cfg_.laws;
  const ContactParams lp = L.params(cfg_.dt, cfg_.density);
  const double dt = cfg_.dt, coef = L.damping_coef, W = cfg_.width;
  struct Wall { int axis; double sign; bool on; std::vector<double>* xi[2]; int t[2]; };
  const Wall walls[3] = {{0, 1.0, box.left_wall, {&g.wall_xi, &g.wall_xi_lz}, {1, 2}},
                         {2, 1.0, box.side_walls, {&g.wall_xi_fx, &g.wall_xi_fy}, {0, 1}},
                         {2, -1.0, box.side_walls, {&g.wall_xi_bx, &g.wall_xi_by}, {0, 1}}};
  // The grains the contact list's build found near a wall (the others touch none, their springs at 0), or
  // every grain when the pile has changed since (a force call before any build).
  const bool listed = wall_grains_ == g.size();
  const std::size_t count = listed ? near_walls_.size() : g.size();
  for (std::size_t k = 0; k < count; ++k) {
    const std::size_t i = listed ? near_walls_[k] : k;
    const double p[3] = {g.x[i], g.y[i], g.z[i]};
    const double v[3] = {g.vx[i], g.vy[i], g.vz[i]}, wv[3] = {g.wx[i], g.wy[i], g.w[i]};
    const double r = g.radius[i];
    for (const Wall& wl : walls) {
      if (!wl.on) continue;
      const double delta = wl.sign > 0 ? r - p[wl.axis] : r - (W - p[wl.axis]);
      if (delta <= 0 || g.fixed[i]) {
        (*wl.xi[0])[i] = (*wl.xi[1])[i] = 0;
        continue;
      }
      if (delta > worst) { worst = delta; worst_id = g.id[i]; worst_other = -1; }
      double n[3] = {0, 0, 0};
      n[wl.axis] = wl.sign;
      const double l = r - 0.5 * delta, meff = 1.0 / g.inv_mass[i];
      const double wxn[3] = {wv[1] * n[2] - wv[2] * n[1], wv[2] * n[0] - wv[0] * n[2], wv[0] * n[1] - wv[1] * n[0]};
      const double vn = v[wl.axis] * wl.sign;
      double vt[3];
      for (int a = 0; a < 3; ++a) vt[a] = v[a] - l * wxn[a] - vn * n[a];
      const double fn = N::force(lp, delta, r) - D::eta(coef, D::pair_factor(lp, coef, meff), r, delta) * vn;
      const double fna = std::fabs(fn);
      double ft[3];
      double xi[3] = {0, 0, 0};  // the wall's spring in its fixed plane: two stored components
      xi[wl.t[0]] = (*wl.xi[0])[i];
      xi[wl.t[1]] = (*wl.xi[1])[i];
      T::force_vec(xi, vt, nullptr, lp, fna, L.mu_wall, viscous_lambda_eff(L, g.inv_mass[i], dt), ft);
      if constexpr (T::has_spring) {
        (*wl.xi[0])[i] = xi[wl.t[0]];
        (*wl.xi[1])[i] = xi[wl.t[1]];
      }
      // Torque of F_t at -l n: -l (n x F_t).
      const double nxf[3] = {n[1] * ft[2] - n[2] * ft[1], n[2] * ft[0] - n[0] * ft[2], n[0] * ft[1] - n[1] * ft[0]};
      g.fx[i] += fn * n[0] + ft[0];
      g.fy[i] += fn * n[1] + ft[1];
      g.fz[i] += fn * n[2] + ft[2];
      g.tqx[i] -= l * nxf[0];
      g.tqy[i] -= l * nxf[1];
      g.torque[i] -= l * nxf[2];
      g.fn_sum[i] += fna;
      if (wl.axis == 2) g.f_wall[i] += fn;
      ++g.contacts[i];
    }
  }
}

// The left wall at x = 0 (2D): the pair laws with r* = r, m* = m, a wall of the grains' material.
template <class N, class D, class T>
void ForceField::left_wall_2d(Grains& g, double& worst, std::int64_t& worst_id, std::int64_t& worst_other) {
  const ContactLaws& L = cfg_.laws;
  const ContactParams p = L.params(cfg_.dt, cfg_.density);
  const double dt = cfg_.dt, coef = L.damping_coef;
  const std::size_t n = g.size();
  const double* x = g.x.data(); const double* vx = g.vx.data(); const double* vy = g.vy.data();
  const double* w = g.w.data(); const double* rad = g.radius.data(); const double* im = g.inv_mass.data();
  const std::uint8_t* fixed = g.fixed.data();
  double* fx = g.fx.data(); double* fy = g.fy.data(); double* tq = g.torque.data(); double* fns = g.fn_sum.data();
  std::int32_t* nc = g.contacts.data();
  auto lambda_eff = [&](double inv_m_sum) { return viscous_lambda_eff(L, inv_m_sum, dt); };
  // The grains the contact list's build found near the wall (the others have delta < 0 and their springs
  // at 0), or every grain when the pile has changed since (a force call before any build).
  const bool listed = wall_grains_ == n;
  const std::size_t count = listed ? near_walls_.size() : n;
  for (std::size_t k = 0; k < count; ++k) {
    const std::size_t i = listed ? near_walls_[k] : k;
    const double delta = rad[i] - x[i];
    if (delta <= 0 || fixed[i]) {
      g.wall_xi[i] = 0;
      continue;
    }
    if (delta > worst) { worst = delta; worst_id = g.id[i]; worst_other = -1; }
    const double meff = 1.0 / im[i];
    const double li = rad[i] - 0.5 * delta;
    const double vn = vx[i];  // wall as the first body, n = +x: approaching gives v_n < 0, as for pairs
    const double fn = N::force(p, delta, rad[i]) - D::eta(coef, D::pair_factor(p, coef, meff), rad[i], delta) * vn;
    const double fna = std::fabs(fn);
    const double vt = vy[i] - w[i] * li;  // contact point at (-li, 0)
    const double ft = T::force(g.wall_xi[i], vt, p, fna, L.mu_wall, lambda_eff(im[i]));
    fx[i] += fn;
    fy[i] += ft;
    tq[i] -= ft * li;
    fns[i] += fna;
    ++nc[i];
  }
}

template <class N, class D, class T, bool D3>
void ForceField::contact_loop(Grains& g, const Container& box) {
  const ContactLaws& L = cfg_.laws;
  const ContactParams p = L.params(cfg_.dt, cfg_.density);
  const std::size_t n = g.size();
  const double* x = g.x.data(); const double* y = g.y.data();
  const double* vx = g.vx.data(); const double* vy = g.vy.data(); const double* w = g.w.data();
  [[maybe_unused]] const double* z = g.z.data(); [[maybe_unused]] const double* vz = g.vz.data();
  [[maybe_unused]] const double* wxa = g.wx.data(); [[maybe_unused]] const double* wya = g.wy.data();
  [[maybe_unused]] double* fz = g.fz.data(); [[maybe_unused]] double* tqx = g.tqx.data();
  [[maybe_unused]] double* tqy = g.tqy.data();
  const double* rad = g.radius.data();
  const std::uint8_t* fixed = g.fixed.data();
  double* fx = g.fx.data(); double* fy = g.fy.data(); double* tq = g.torque.data();
  double* fns = g.fn_sum.data();
  std::int32_t* nc = g.contacts.data();
  // A contact's force on j, the two torques, |F_n| and the overlap: the stateless kernels, shared
  // by both accumulation schemes below, so there is one copy of the contact physics.
  using Terms = PairTerms;
  const ContactArrays2D arr{x, y, vx, vy, w, rad, clist_.j.data(), pc_.rstar.data(), pc_.damp.data(),
                            pc_.lambda.data(), xi_.data(), p};
  [[maybe_unused]] const ContactArrays3D arr3{x, y, z, vx, vy, vz, wxa, wya, w, rad, clist_.j.data(),
                                              pc_.rstar.data(), pc_.damp.data(), pc_.lambda.data(), xi_.data(), p};
  auto terms = [&](std::size_t i, std::uint32_t c, Terms& o) {
    o = {0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0};
    contact_terms_2d<N, D, T>(arr, i, c, o.fx, o.fy, o.ti, o.tj, o.fn, o.delta);
  };
  // Whether listed entry c touches (two fixed grains never do), and the end of its static-friction
  // spring when it does not: the one test every pass below uses.
  // (Captured by value: captured by reference, the pointers are reloaded and the first pass is slower.)
  auto touching = [x, y, z, rad, fixed, jl = clist_.j.data()](std::size_t i, std::uint32_t c)
                      __attribute__((always_inline)) {
    const std::uint32_t j = jl[c];
    const double dx = x[j] - x[i], dy = y[j] - y[i], rs = rad[i] + rad[j];
    double r2;
    if constexpr (D3) {
      const double dz = z[j] - z[i];
      r2 = dx * dx + dy * dy + dz * dz;
    } else {
      r2 = dx * dx + dy * dy;
    }
    return (r2 < rs * rs) & !(fixed[i] & fixed[j]);  // & rather than &&: no branch
  };
  auto keep_spring = [xi = xi_.data()](std::uint32_t c, bool t) __attribute__((always_inline)) {  // a select, not a branch
    if constexpr (T::has_spring) {
      if constexpr (D3)
        for (int a = 0; a < 3; ++a) xi[3 * c + a] = t ? xi[3 * c + a] : 0.0;
      else
        xi[c] = t ? xi[c] : 0.0;
    }
  };
  // One listed pair (the threaded pass): false if not touching, else its terms.
  auto pair = [&](std::size_t i, std::uint32_t c, Terms& o) {
    const bool t = touching(i, c);
    keep_spring(c, t);
    if (t) terms(i, c, o);
    return t;
  };
  double worst = 0;
  std::size_t worst_c = SIZE_MAX;
  if (D3 || n <= kParallelGrains) {
    // Serial, Newton's third law scattered at once (the cheapest for small piles). First the
    // touching entries, without a branch: about half the listed pairs touch, in no order a branch
    // predictor could learn.
    auto& te = touching_;
    te.entry.resize(clist_.pairs());
    te.row.resize(clist_.pairs());
    // Rows [r0, r1): their touching entries, in list order, from slot `at` on; returns how many.
    // (Through plain pointers: stores through the vectors make GCC reload their data pointers per entry.)
    auto select_rows = [&, start = clist_.start.data(), entry = te.entry.data(), row = te.row.data()](std::size_t r0, std::size_t r1,
                                                                                                     std::size_t at) {
      std::size_t k = at;
      for (std::size_t i = r0; i < r1; ++i)
        for (std::uint32_t c = start[i], e = start[i + 1]; c < e; ++c) {
          const bool t = touching(i, c);
          keep_spring(c, t);
          entry[k] = c;
          row[k] = std::uint32_t(i);
          k += t ? 1 : 0;
        }
      return k - at;
    };
    std::size_t nt = 0;
    if constexpr (D3) {
      // 3D piles have a few thousand grains and the heaviest terms: the selection and the terms run in
      // fixed chunks (of rows, then of touching entries), on several threads when the contacts are the
      // whole force pass (R = 0; with magnets they run on one thread beside the dipole sum,
      // ForceField::compute). The chunks do not depend on the thread count, and each chunk's entries are
      // moved into list order before the sums: the same bits on any number of threads. (The wall contacts
      // stay serial: threaded, their small loop cost more in the parallel region than it saved.)
      const bool team = threads() > 1 && cfg_.R <= 0;
      // On one thread, no call into the OpenMP runtime (its overhead shows in a small step).
      auto for_chunks = [team](std::size_t chunks, const auto& body) {
        if (!team) {
          for (std::size_t k = 0; k < chunks; ++k) body(k);
          return;
        }
#pragma omp parallel for schedule(static) num_threads(threads())
        for (std::size_t k = 0; k < chunks; ++k) body(k);
      };
      const std::size_t chunks = (n + kContactRowChunk - 1) / kContactRowChunk;
      auto& count = te.chunk_count;
      count.assign(chunks, 0);
      for_chunks(chunks, [&](std::size_t k) {
        const std::size_t r0 = k * kContactRowChunk, r1 = std::min(n, r0 + kContactRowChunk);
        count[k] = select_rows(r0, r1, clist_.start[r0]);
      });
      for (std::size_t k = 0; k < chunks; ++k) {  // each chunk's compacted entries down to their place
        const std::size_t from = clist_.start[k * kContactRowChunk];
        std::copy_n(te.entry.begin() + std::ptrdiff_t(from), count[k], te.entry.begin() + std::ptrdiff_t(nt));
        std::copy_n(te.row.begin() + std::ptrdiff_t(from), count[k], te.row.begin() + std::ptrdiff_t(nt));
        nt += count[k];
      }
      for (auto* v : {&te.fx, &te.fy, &te.ti, &te.tj, &te.fn, &te.delta, &te.fz, &te.tix, &te.tiy, &te.tjx, &te.tjy})
        v->resize(nt);
      for_chunks((nt + kContactTermChunk - 1) / kContactTermChunk, [&](std::size_t k) {
        const std::size_t q = k * kContactTermChunk, m = std::min(nt - q, kContactTermChunk);
        contact_terms_3d_many(L, arr3, te.row.data() + q, te.entry.data() + q, m,
                              {te.fx.data() + q, te.fy.data() + q, te.ti.data() + q, te.tj.data() + q, te.fn.data() + q,
                               te.delta.data() + q, te.fz.data() + q, te.tix.data() + q, te.tiy.data() + q,
                               te.tjx.data() + q, te.tjy.data() + q});
      });
    } else {
      nt = select_rows(0, n, 0);
      // The terms of all touching entries at once (vectorised for the CPU's SIMD target; they agree with
      // the per-pair kernels to rounding).
      for (auto* v : {&te.fx, &te.fy, &te.ti, &te.tj, &te.fn, &te.delta}) v->resize(nt);
      contact_terms_2d_many(L, arr, te.row.data(), te.entry.data(), nt,
                            {te.fx.data(), te.fy.data(), te.ti.data(), te.tj.data(), te.fn.data(), te.delta.data()});
    }
    Terms o;
    for (std::size_t q = 0; q < nt; ++q) {
      const std::size_t i = te.row[q];
      const std::uint32_t c = te.entry[q];
      o.fx = te.fx[q]; o.fy = te.fy[q]; o.ti = te.ti[q]; o.tj = te.tj[q]; o.fn = te.fn[q]; o.delta = te.delta[q];
      if constexpr (D3) {
        o.fz = te.fz[q]; o.tix = te.tix[q]; o.tiy = te.tiy[q]; o.tjx = te.tjx[q]; o.tjy = te.tjy[q];
      }
      const std::uint32_t j = clist_.j[c];
      if (o.delta > worst) { worst = o.delta; worst_c = c; }
      fx[j] += o.fx; fy[j] += o.fy; fx[i] -= o.fx; fy[i] -= o.fy;
      tq[i] += o.ti; tq[j] += o.tj;
      if constexpr (D3) {
        fz[j] += o.fz; fz[i] -= o.fz;
        tqx[i] += o.tix; tqy[i] += o.tiy; tqx[j] += o.tjx; tqy[j] += o.tjy;
      }
      fns[i] += o.fn; fns[j] += o.fn;
      ++nc[i]; ++nc[j];
    }
  } else {
    if (cterms_.fx.size() != clist_.pairs() || cterms_.rstart.size() != n + 1) index_contacts(g);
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
    worst_id = g.id[std::size_t(row)];
    worst_other = g.id[clist_.j[worst_c]];
  }
  // The walls: in 3D the front, back and left ones (walls_3d), in 2D the left one.
  if constexpr (D3) {
    walls_3d<N, D, T>(g, box, worst, worst_id, worst_other);
  } else if (box.left_wall) {
    left_wall_2d<N, D, T>(g, worst, worst_id, worst_other);
  }
  deepest_ = {worst / cfg_.d_mean, worst_id, worst_other};
}

void ForceField::contact_forces(Grains& g, const Container& box) {
  // Dispatch once per call to the loop compiled for the selected evaluators.
  const bool d3 = cfg_.dim == 3;
  visit_laws(cfg_.laws, [&]<class N, class D, class T>() {
    if (d3) contact_loop<N, D, T, true>(g, box);
    else contact_loop<N, D, T, false>(g, box);
  });
}

}  // namespace magpile::dem
