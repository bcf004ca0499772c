#include "particles/force_field.hpp"

#include <algorithm>
#include <cmath>

#include "core/errors.hpp"
#include "particles/dipole_kernel.hpp"
#include "particles/threads.hpp"

namespace magpile::dem {
namespace {
std::uint64_t pair_key(std::int64_t a, std::int64_t b) {
  if (a > b) std::swap(a, b);
  return (std::uint64_t(a) << 32) | std::uint64_t(b);
}
}  // namespace

void ForceField::stash_history(const Grains& g) {
  if (stashed_) return;
  stash_.clear();
  const std::size_t s = history_stride();
  if (cfg_.laws.uses<StaticFriction>() && clist_.start.size() == g.size() + 1) {
    for (std::size_t i = 0; i < g.size(); ++i)
      for (std::uint32_t c = clist_.start[i]; c < clist_.start[i + 1]; ++c) {
        std::array<double, 3> v{0, 0, 0};
        bool any = false;
        for (std::size_t a = 0; a < s; ++a) any |= (v[a] = xi_[s * c + a]) != 0.0;
        if (any) stash_[pair_key(g.id[i], g.id[clist_.j[c]])] = v;
      }
  }
  stashed_ = true;
}

void ForceField::rebuild_contacts(const Grains& g) {
  stash_history(g);
  clist_.build(g.x, g.y, zs(g), g.radius.data(), 0.0, cfg_.contact_skin * cfg_.d_mean);
  const std::size_t s = history_stride();
  xi_.assign(s * clist_.pairs(), 0.0);
  if (cfg_.dim != 3 && g.size() > kParallelGrains) index_contacts(g);  // the threaded contact loop's slots (force_field_contacts.cpp)
  else cterms_.rstart.clear();
  index_pair_constants(g);
  near_walls_.clear();
  {
    const double skin = cfg_.contact_skin * cfg_.d_mean, W = cfg_.width;
    for (std::size_t i = 0; i < g.size(); ++i) {
      const double r = g.radius[i];
      const bool near = g.x[i] - r <= skin || (cfg_.dim == 3 && (g.z[i] - r <= skin || W - g.z[i] - r <= skin));
      if (near) near_walls_.push_back(std::uint32_t(i));
    }
  }
  wall_grains_ = g.size();
  if (!stash_.empty())
    for (std::size_t i = 0; i < g.size(); ++i)
      for (std::uint32_t c = clist_.start[i]; c < clist_.start[i + 1]; ++c) {
        const auto it = stash_.find(pair_key(g.id[i], g.id[clist_.j[c]]));
        if (it != stash_.end())
          for (std::size_t a = 0; a < s; ++a) xi_[s * c + a] = it->second[a];
      }
  stash_.clear();
  stashed_ = false;
}

void ForceField::rebuild_magnets(const Grains& g) {
  mlist_.anchor(g.x, g.y, zs(g), cfg_.cutoff, cfg_.magnet_skin * cfg_.d_mean);
  dsum_.prepare(mlist_, g.size());
  if (multiple_time_stepping()) rebuild_near(g);
}

void ForceField::rebuild_near(const Grains& g) {
  // Its own, thinner skin: the near sum runs every step, so its windows are worth keeping tight.
  nlist_.anchor(g.x, g.y, zs(g), cfg_.mts_split, cfg_.near_skin * cfg_.d_mean);
  dsum_near_.prepare(nlist_, g.size());
}

HalfList ForceField::magnet_pair_list(const Grains& g) const {
  HalfList l;
  l.build(g.x, g.y, zs(g), nullptr, cfg_.cutoff, cfg_.magnet_skin * cfg_.d_mean);
  return l;
}

ContactHistory ForceField::history(const Grains& g) const {
  ContactHistory h;
  if (clist_.start.size() != g.size() + 1) return h;
  const std::size_t s = history_stride();
  for (std::size_t i = 0; i < g.size(); ++i)
    for (std::uint32_t c = clist_.start[i]; c < clist_.start[i + 1]; ++c) {
      bool any = false;
      for (std::size_t a = 0; a < s; ++a) any |= xi_[s * c + a] != 0.0;
      if (!any) continue;
      h.a.push_back(g.id[i]);
      h.b.push_back(g.id[clist_.j[c]]);
      for (std::size_t a = 0; a < s; ++a) h.xi.push_back(xi_[s * c + a]);
    }
  return h;
}

DipoleSplit split_of(const EngineConfig& c, DipolePart part) {
  return {part, c.mts_split - c.mts_switch, c.mts_switch > 0 ? 1.0 / c.mts_switch : 1e300};
}

void ForceField::magnet_loop(Grains& g, const std::function<void()>& alongside) {
  // K_ij = 3 mu0 m_i m_j / (4 pi); moments are induced and aligned with b (no torque).
  if (mlist_.start.size() != g.size() + 1) rebuild_magnets(g);  // grains changed without refresh()
  if (cfg_.dim == 3) {
    const double kc = dipole::prefactor(1.0, 1.0);
    const double b[3] = {cfg_.field_dir.x, cfg_.field_dir.y, cfg_.field_dir.z};
    if (multiple_time_stepping()) {
      if (nlist_.start.size() != g.size() + 1) rebuild_near(g);
      dsum_near_.add_forces_3d(g.x.data(), g.y.data(), g.z.data(), g.moment.data(), kc, b,
                               cfg_.mts_split * cfg_.mts_split, g.fx.data(), g.fy.data(), g.fz.data(),
                               split_of(cfg_, DipolePart::Near), alongside);
    } else {
      dsum_.add_forces_3d(g.x.data(), g.y.data(), g.z.data(), g.moment.data(), kc, b, cfg_.cutoff * cfg_.cutoff,
                          g.fx.data(), g.fy.data(), g.fz.data(), {}, alongside);
    }
    return;
  }
  if (multiple_time_stepping()) {
    if (nlist_.start.size() != g.size() + 1) rebuild_near(g);
    dsum_near_.add_forces(g.x.data(), g.y.data(), g.moment.data(), dipole::prefactor(1.0, 1.0), cfg_.field_dir.x,
                          cfg_.field_dir.y, cfg_.mts_split * cfg_.mts_split, g.fx.data(), g.fy.data(),
                          split_of(cfg_, DipolePart::Near), alongside);
  } else {
    dsum_.add_forces(g.x.data(), g.y.data(), g.moment.data(), dipole::prefactor(1.0, 1.0), cfg_.field_dir.x,
                     cfg_.field_dir.y, cfg_.cutoff * cfg_.cutoff, g.fx.data(), g.fy.data(), {}, alongside);
  }
}

void ForceField::compute_far(Grains& g) {
  if (mlist_.start.size() != g.size() + 1) rebuild_magnets(g);
  std::fill(g.ffx.begin(), g.ffx.end(), 0.0);
  std::fill(g.ffy.begin(), g.ffy.end(), 0.0);
  std::fill(g.ffz.begin(), g.ffz.end(), 0.0);
  if (cfg_.dim == 3) {
    const double b[3] = {cfg_.field_dir.x, cfg_.field_dir.y, cfg_.field_dir.z};
    dsum_.add_forces_3d(g.x.data(), g.y.data(), g.z.data(), g.moment.data(), dipole::prefactor(1.0, 1.0), b,
                        cfg_.cutoff * cfg_.cutoff, g.ffx.data(), g.ffy.data(), g.ffz.data(),
                        split_of(cfg_, DipolePart::Far));
    return;
  }
  dsum_.add_forces(g.x.data(), g.y.data(), g.moment.data(), dipole::prefactor(1.0, 1.0), cfg_.field_dir.x,
                   cfg_.field_dir.y, cfg_.cutoff * cfg_.cutoff, g.ffx.data(), g.ffy.data(),
                   split_of(cfg_, DipolePart::Far));
}

void ForceField::magnetic_forces(Grains& g, std::vector<double>& fx, std::vector<double>& fy, std::vector<double>& fz) {
  const std::size_t n = g.size();
  fx.assign(n, 0.0);
  fy.assign(n, 0.0);
  fz.assign(n, 0.0);
  if (cfg_.R <= 0 || n == 0) return;
  if (mlist_.start.size() != n + 1 || mlist_.needs_rebuild(g.x, g.y, zs(g))) rebuild_magnets(g);
  const double kc = dipole::prefactor(1.0, 1.0), rc2 = cfg_.cutoff * cfg_.cutoff;
  const double b[3] = {cfg_.field_dir.x, cfg_.field_dir.y, cfg_.field_dir.z};
  if (cfg_.dim == 3)
    dsum_.add_forces_3d(g.x.data(), g.y.data(), g.z.data(), g.moment.data(), kc, b, rc2, fx.data(), fy.data(), fz.data());
  else
    dsum_.add_forces(g.x.data(), g.y.data(), g.moment.data(), kc, b[0], b[1], rc2, fx.data(), fy.data());
}

void ForceField::compute(Grains& g, const Container& box) {
  const std::size_t n = g.size();
  // Gravity, then the contacts (on the grains' accumulators), then the dipole sum.
  auto gravity_and_contacts = [this, &g, &box, n] {
    std::fill(g.torque.begin(), g.torque.end(), 0.0);
    std::fill(g.fn_sum.begin(), g.fn_sum.end(), 0.0);
    std::fill(g.contacts.begin(), g.contacts.end(), 0);
    const double gx = cfg_.g * cfg_.g_dir.x, gy = cfg_.g * cfg_.g_dir.y;
    for (std::size_t i = 0; i < n; ++i) {
      g.fx[i] = g.mass[i] * gx;
      g.fy[i] = g.mass[i] * gy;
    }
    if (cfg_.dim == 3) {
      const double gz = cfg_.g * cfg_.g_dir.z;
      for (std::size_t i = 0; i < n; ++i) g.fz[i] = g.mass[i] * gz;
      for (auto* v : {&g.tqx, &g.tqy, &g.f_wall}) std::fill(v->begin(), v->end(), 0.0);
    }
    contact_forces(g, box);
  };
  // Up to kParallelGrains the contact loop is one serial pass (force_field_contacts.cpp): it then runs, with
  // gravity, on one thread while the other threads start on the dipole sum, which adds its forces
  // after it (the same order of additions as on one thread: bit-identical at any thread count,
  // tested). What two threads gain: docs/benchmarks.md, "Two threads".
  if (cfg_.R > 0 && n <= kParallelGrains) {
    magnet_loop(g, gravity_and_contacts);
  } else {
    gravity_and_contacts();
    if (cfg_.R > 0) magnet_loop(g);
  }
  // Front/back walls (§2.5.5): a friction force against each grain's motion, of magnitude
  // mu_w p sum|F_n| (fraction) or beta m g (drag). Its impulse over one step is capped at the
  // grain's momentum, so that it stops a grain rather than reversing it (the discrete form of
  // kinetic friction that lets a grain come to rest).
  if (cfg_.walls != WallModel::None)
    for (std::size_t i = 0; i < n; ++i) {
      if (g.fixed[i]) continue;
      const double v = std::hypot(g.vx[i], g.vy[i]);
      if (v == 0) continue;
      double f = cfg_.walls == WallModel::Fraction ? cfg_.walls_mu * cfg_.walls_p * g.fn_sum[i]
                                                          : cfg_.walls_beta * g.mass[i] * cfg_.g;
      f = std::min(f, g.mass[i] * v / cfg_.dt);
      g.fx[i] -= f * g.vx[i] / v;
      g.fy[i] -= f * g.vy[i] / v;
    }
}

void ForceField::restore_history(const ContactHistory& h) {
  stash_.clear();
  const std::size_t s = history_stride();
  if (h.xi.size() != s * h.a.size() || h.b.size() != h.a.size())
    throw InputError("checkpoint: the static-friction history has " + std::to_string(h.xi.size()) + " values for " +
                     std::to_string(h.a.size()) + " pairs (expected " + std::to_string(s) + " per pair in " +
                     std::to_string(cfg_.dim) + "D)");
  for (std::size_t k = 0; k < h.a.size(); ++k) {
    std::array<double, 3> v{0, 0, 0};
    for (std::size_t a = 0; a < s; ++a) v[a] = h.xi[s * k + a];
    stash_[pair_key(h.a[k], h.b[k])] = v;
  }
  stashed_ = true;
}

}  // namespace magpile::dem
