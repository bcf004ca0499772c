#include "particles/dem.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>

#include "core/errors.hpp"
#include "core/magnetism.hpp"
#include "particles/dipole_kernel.hpp"
#include "particles/threads.hpp"

namespace magpile::dem {
namespace {
std::uint64_t pair_key(std::int64_t a, std::int64_t b) {
  if (a > b) std::swap(a, b);
  return (std::uint64_t(a) << 32) | std::uint64_t(b);
}
}  // namespace

Simulation::Simulation(DemConfig cfg, Container box) : cfg_(std::move(cfg)), box_(box), rng_(cfg_.seed) { g_.dim = cfg_.dim; }

std::int64_t Simulation::add_grain(double x, double y, double d, bool fixed) {
  return add_grain(x, y, three_d() ? 0.5 * cfg_.width : 0.0, d, fixed);
}

std::int64_t Simulation::add_grain(double x, double y, double z, double d, bool fixed) {
  const std::int64_t id = next_id_++;
  g_.add(id, x, y, three_d() ? z : 0.0, d, cfg_.density, cfg_.magnetisation);
  g_.fixed.back() = fixed ? 1 : 0;
  return id;
}

double Simulation::sample_diameter() {
  if (cfg_.d_sigma <= 0) return cfg_.d_mean;
  std::normal_distribution<double> n(0.0, 1.0);
  double z;
  do z = n(rng_);
  while (std::fabs(z) > cfg_.d_cut);
  return cfg_.d_mean + cfg_.d_sigma * z;
}

bool Simulation::insert_grain() {
  const double d = sample_diameter();
  // "Just above the highest grain of the pile" (§2.5.4): grains in free flight (no contact) do
  // not count, or each release would go above the previous, still falling, grain and the
  // release height would run away.
  double top = 0;
  for (std::size_t i = 0; i < g_.size(); ++i)
    if (g_.fixed[i] || g_.contacts[i] > 0) top = std::max(top, g_.y[i] + g_.radius[i]);
  // A seeded random release position between touching the wall and x_range further right:
  // released at one fixed x, grains stack into an exactly vertical column that nothing topples.
  // In 3D the release point is also drawn across the width, between touching the front and the
  // back wall (§2.6 says only "on the left side of the container").
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double x = 0.5 * d + cfg_.insert.x_range * cfg_.d_mean * u(rng_);
  const double y = top + 0.5 * d + cfg_.insert.gap * cfg_.d_mean;
  const double z = three_d() ? 0.5 * d + (cfg_.width - d) * u(rng_) : 0.0;
  // The release point may still hold the previous grain: then the insertion waits (retried
  // next step, with a fresh draw), rather than creating an overlap; with insert.catch_up the grain is
  // released just above the one in the way instead, so that no interval passes without its grain.
  double y_free = y;
  for (int tries = 0; tries < 64; ++tries) {
    double above = -1;
    for (std::size_t i = 0; i < g_.size(); ++i) {
      const double dx = g_.x[i] - x, dy = g_.y[i] - y_free, dz = g_.z[i] - z, rr = g_.radius[i] + 0.5 * d;
      if (dx * dx + dy * dy + dz * dz < rr * rr) above = std::max(above, g_.y[i] + g_.radius[i] + 0.5 * d + cfg_.insert.gap * cfg_.d_mean);
    }
    if (above < 0) break;
    if (!cfg_.insert.catch_up) return false;
    y_free = above;
  }
  const double y_release = y_free;
  const std::int64_t id = add_grain(x, y_release, z, d, false);
  ++inserted_;
  inserts_.push_back({time(), id, x, y_release, d, z});
  return true;
}

void Simulation::stash_history() {
  if (stashed_) return;
  stash_.clear();
  const std::size_t s = history_stride();
  if (cfg_.laws.uses<StaticFriction>() && clist_.start.size() == g_.size() + 1) {
    for (std::size_t i = 0; i < g_.size(); ++i)
      for (std::uint32_t c = clist_.start[i]; c < clist_.start[i + 1]; ++c) {
        std::array<double, 3> v{0, 0, 0};
        bool any = false;
        for (std::size_t a = 0; a < s; ++a) any |= (v[a] = xi_[s * c + a]) != 0.0;
        if (any) stash_[pair_key(g_.id[i], g_.id[clist_.j[c]])] = v;
      }
  }
  stashed_ = true;
}

void Simulation::rebuild_contacts() {
  stash_history();
  clist_.build(g_.x, g_.y, zs(), g_.radius.data(), 0.0, cfg_.contact_skin * cfg_.d_mean);
  const std::size_t s = history_stride();
  xi_.assign(s * clist_.pairs(), 0.0);
  if (!three_d() && g_.size() > kParallelGrains) index_contacts();  // the threaded contact loop's slots (dem_contacts.cpp)
  else cterms_.rstart.clear();
  index_pair_constants();
  if (!stash_.empty())
    for (std::size_t i = 0; i < g_.size(); ++i)
      for (std::uint32_t c = clist_.start[i]; c < clist_.start[i + 1]; ++c) {
        const auto it = stash_.find(pair_key(g_.id[i], g_.id[clist_.j[c]]));
        if (it != stash_.end())
          for (std::size_t a = 0; a < s; ++a) xi_[s * c + a] = it->second[a];
      }
  stash_.clear();
  stashed_ = false;
}

void Simulation::rebuild_magnets() {
  mlist_.anchor(g_.x, g_.y, zs(), cfg_.cutoff, cfg_.magnet_skin * cfg_.d_mean);
  dsum_.prepare(mlist_, g_.size());
  if (multiple_time_stepping()) rebuild_near();
}

void Simulation::rebuild_near() {
  // Its own, thinner skin: the near sum runs every step, so its windows are worth keeping tight.
  nlist_.anchor(g_.x, g_.y, zs(), cfg_.mts_split, cfg_.near_skin * cfg_.d_mean);
  dsum_near_.prepare(nlist_, g_.size());
}

HalfList Simulation::magnet_pair_list() const {
  HalfList l;
  l.build(g_.x, g_.y, zs(), nullptr, cfg_.cutoff, cfg_.magnet_skin * cfg_.d_mean);
  return l;
}

void Simulation::refresh() {
  rebuild_contacts();
  if (cfg_.R > 0) rebuild_magnets();
  compute_forces();
  if (multiple_time_stepping()) compute_far_forces();
}

Simulation::History Simulation::history() const {
  History h;
  if (clist_.start.size() != g_.size() + 1) return h;
  const std::size_t s = history_stride();
  for (std::size_t i = 0; i < g_.size(); ++i)
    for (std::uint32_t c = clist_.start[i]; c < clist_.start[i + 1]; ++c) {
      bool any = false;
      for (std::size_t a = 0; a < s; ++a) any |= xi_[s * c + a] != 0.0;
      if (!any) continue;
      h.a.push_back(g_.id[i]);
      h.b.push_back(g_.id[clist_.j[c]]);
      for (std::size_t a = 0; a < s; ++a) h.xi.push_back(xi_[s * c + a]);
    }
  return h;
}

std::string Simulation::rng_state() const {
  std::ostringstream o;
  o << rng_;
  return o.str();
}

void Simulation::restore(std::int64_t step, std::int64_t inserted, std::int64_t removed, std::int64_t next_id,
                         std::int64_t insert_owed, const std::string& rng, const History& h) {
  step_ = step;
  insert_owed_ = insert_owed;
  inserted_ = inserted;
  removed_ = removed;
  next_id_ = next_id;
  std::istringstream in(rng);
  in >> rng_;
  if (!in) throw InputError("checkpoint: unreadable random generator state");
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
  rebuild_contacts();
  if (cfg_.R > 0) rebuild_magnets();
}

DipoleSplit split_of(const DemConfig& c, DipolePart part) {
  return {part, c.mts_split - c.mts_switch, c.mts_switch > 0 ? 1.0 / c.mts_switch : 1e300};
}

void Simulation::magnet_loop(const std::function<void()>& alongside) {
  // K_ij = 3 mu0 m_i m_j / (4 pi); moments are induced and aligned with b (no torque).
  if (mlist_.start.size() != g_.size() + 1) rebuild_magnets();  // grains changed without refresh()
  if (three_d()) {
    const double kc = dipole::prefactor(1.0, 1.0);
    const double b[3] = {cfg_.field_dir.x, cfg_.field_dir.y, cfg_.field_dir.z};
    if (multiple_time_stepping()) {
      if (nlist_.start.size() != g_.size() + 1) rebuild_near();
      dsum_near_.add_forces_3d(g_.x.data(), g_.y.data(), g_.z.data(), g_.moment.data(), kc, b,
                               cfg_.mts_split * cfg_.mts_split, g_.fx.data(), g_.fy.data(), g_.fz.data(),
                               split_of(cfg_, DipolePart::Near), alongside);
    } else {
      dsum_.add_forces_3d(g_.x.data(), g_.y.data(), g_.z.data(), g_.moment.data(), kc, b, cfg_.cutoff * cfg_.cutoff,
                          g_.fx.data(), g_.fy.data(), g_.fz.data(), {}, alongside);
    }
    return;
  }
  if (multiple_time_stepping()) {
    if (nlist_.start.size() != g_.size() + 1) rebuild_near();
    dsum_near_.add_forces(g_.x.data(), g_.y.data(), g_.moment.data(), dipole::prefactor(1.0, 1.0), cfg_.field_dir.x,
                          cfg_.field_dir.y, cfg_.mts_split * cfg_.mts_split, g_.fx.data(), g_.fy.data(),
                          split_of(cfg_, DipolePart::Near), alongside);
  } else {
    dsum_.add_forces(g_.x.data(), g_.y.data(), g_.moment.data(), dipole::prefactor(1.0, 1.0), cfg_.field_dir.x,
                     cfg_.field_dir.y, cfg_.cutoff * cfg_.cutoff, g_.fx.data(), g_.fy.data(), {}, alongside);
  }
}

void Simulation::compute_far_forces() {
  if (mlist_.start.size() != g_.size() + 1) rebuild_magnets();
  std::fill(g_.ffx.begin(), g_.ffx.end(), 0.0);
  std::fill(g_.ffy.begin(), g_.ffy.end(), 0.0);
  std::fill(g_.ffz.begin(), g_.ffz.end(), 0.0);
  if (three_d()) {
    const double b[3] = {cfg_.field_dir.x, cfg_.field_dir.y, cfg_.field_dir.z};
    dsum_.add_forces_3d(g_.x.data(), g_.y.data(), g_.z.data(), g_.moment.data(), dipole::prefactor(1.0, 1.0), b,
                        cfg_.cutoff * cfg_.cutoff, g_.ffx.data(), g_.ffy.data(), g_.ffz.data(),
                        split_of(cfg_, DipolePart::Far));
    return;
  }
  dsum_.add_forces(g_.x.data(), g_.y.data(), g_.moment.data(), dipole::prefactor(1.0, 1.0), cfg_.field_dir.x,
                   cfg_.field_dir.y, cfg_.cutoff * cfg_.cutoff, g_.ffx.data(), g_.ffy.data(),
                   split_of(cfg_, DipolePart::Far));
}

void Simulation::magnetic_forces(std::vector<double>& fx, std::vector<double>& fy, std::vector<double>& fz) {
  const std::size_t n = g_.size();
  fx.assign(n, 0.0);
  fy.assign(n, 0.0);
  fz.assign(n, 0.0);
  if (cfg_.R <= 0 || n == 0) return;
  if (mlist_.start.size() != n + 1 || mlist_.needs_rebuild(g_.x, g_.y, zs())) rebuild_magnets();
  const double kc = dipole::prefactor(1.0, 1.0), rc2 = cfg_.cutoff * cfg_.cutoff;
  const double b[3] = {cfg_.field_dir.x, cfg_.field_dir.y, cfg_.field_dir.z};
  if (three_d())
    dsum_.add_forces_3d(g_.x.data(), g_.y.data(), g_.z.data(), g_.moment.data(), kc, b, rc2, fx.data(), fy.data(), fz.data());
  else
    dsum_.add_forces(g_.x.data(), g_.y.data(), g_.moment.data(), kc, b[0], b[1], rc2, fx.data(), fy.data());
}

void Simulation::far_kick() {
  const double h = 0.5 * double(cfg_.mts_every) * cfg_.dt;
  const bool d3 = three_d();
  for (std::size_t i = 0; i < g_.size(); ++i) {
    if (g_.fixed[i]) continue;
    g_.vx[i] += h * g_.ffx[i] * g_.inv_mass[i];
    g_.vy[i] += h * g_.ffy[i] * g_.inv_mass[i];
    if (d3) g_.vz[i] += h * g_.ffz[i] * g_.inv_mass[i];
  }
}

void Simulation::compute_forces() {
  const std::size_t n = g_.size();
  // Gravity, then the contacts (on the grains' accumulators), then the dipole sum.
  auto gravity_and_contacts = [this, n] {
    std::fill(g_.torque.begin(), g_.torque.end(), 0.0);
    std::fill(g_.fn_sum.begin(), g_.fn_sum.end(), 0.0);
    std::fill(g_.contacts.begin(), g_.contacts.end(), 0);
    const double gx = cfg_.g * cfg_.g_dir.x, gy = cfg_.g * cfg_.g_dir.y;
    for (std::size_t i = 0; i < n; ++i) {
      g_.fx[i] = g_.mass[i] * gx;
      g_.fy[i] = g_.mass[i] * gy;
    }
    if (three_d()) {
      const double gz = cfg_.g * cfg_.g_dir.z;
      for (std::size_t i = 0; i < n; ++i) g_.fz[i] = g_.mass[i] * gz;
      for (auto* v : {&g_.tqx, &g_.tqy, &g_.f_wall}) std::fill(v->begin(), v->end(), 0.0);
    }
    contact_forces();
  };
  // Up to kParallelGrains the contact loop is one serial pass (dem_contacts.cpp): it then runs, with
  // gravity, on one thread while the other threads start on the dipole sum, which adds its forces
  // after it (the same order of additions as on one thread: bit-identical at any thread count,
  // tested). What two threads gain: docs/benchmarks.md, "Two threads".
  if (cfg_.R > 0 && n <= kParallelGrains) {
    magnet_loop(gravity_and_contacts);
  } else {
    gravity_and_contacts();
    if (cfg_.R > 0) magnet_loop();
  }
  // Front/back walls (§2.5.5): a friction force against each grain's motion, of magnitude
  // mu_w p sum|F_n| (fraction) or beta m g (drag). Its impulse over one step is capped at the
  // grain's momentum, so that it stops a grain rather than reversing it (the discrete form of
  // kinetic friction that lets a grain come to rest).
  if (cfg_.walls != DemConfig::Walls::None)
    for (std::size_t i = 0; i < n; ++i) {
      if (g_.fixed[i]) continue;
      const double v = std::hypot(g_.vx[i], g_.vy[i]);
      if (v == 0) continue;
      double f = cfg_.walls == DemConfig::Walls::Fraction ? cfg_.walls_mu * cfg_.walls_p * g_.fn_sum[i]
                                                          : cfg_.walls_beta * g_.mass[i] * cfg_.g;
      f = std::min(f, g_.mass[i] * v / cfg_.dt);
      g_.fx[i] -= f * g_.vx[i] / v;
      g_.fy[i] -= f * g_.vy[i] / v;
    }
  if (max_overlap_ > cfg_.max_overlap) overlap_blow_up();
}

namespace {
std::string short_number(double v) {
  std::ostringstream os;
  os.precision(4);
  os << v;
  return os.str();
}

// What to change depends on which side of the time-step limit the run is: near it, the step; well
// below it, the contacts are too soft for the load (or the overlap limit too strict).
std::string blow_up_advice(const DemConfig& c) {
  const TimeStepLimit lim = time_step_limit(c);
  const char* stiffness = nullptr;
  visit_laws(c.laws, [&]<class N, class, class>() { stiffness = N::stiffness_key; });
  const std::string soft = "raise " + std::string(stiffness) +
                           " if the contacts are too soft for the load (magnet.R, pile height), or time.max_overlap";
  if (c.dt > 0.5 * lim.limit_s)
    return "reduce time.dt (" + short_number(c.dt) + " s; the stable limit for these contacts is " + short_number(lim.limit_s) +
           " s), or " + soft;
  return soft + " (time.dt = " + short_number(c.dt) + " s is well below its limit " + short_number(lim.limit_s) + " s)";
}
}  // namespace

void Simulation::overlap_blow_up() const {
  throw RunError("blow-up at step " + std::to_string(step_) + ": grain id " + std::to_string(max_overlap_id_) +
                 (max_overlap_other_ >= 0 ? " and grain id " + std::to_string(max_overlap_other_) : std::string(" and a wall")) +
                 " overlap by " + short_number(max_overlap_) + " d (limit time.max_overlap = " + short_number(cfg_.max_overlap) +
                 " d); " + blow_up_advice(cfg_));
}

void Simulation::fix_to_base(std::size_t i) {
  // A grain reaches the floor within one step by a few thousandths of d; one whose bottom is deeper
  // than the overlap limit has gone through it, and must not be glued metres below the container.
  // A fixed grain is no longer checked against the left wall, so a grain that crossed both in the
  // same step is caught here too.
  const double depth = (g_.radius[i] - g_.y[i]) / cfg_.d_mean;
  const double behind_wall = box_.left_wall ? (g_.radius[i] - g_.x[i]) / cfg_.d_mean : 0.0;
  const auto crossed = [&](const char* what, double d) {
    throw RunError("blow-up at step " + std::to_string(step_) + ": grain id " + std::to_string(g_.id[i]) + " went through the " +
                   what + " (by " + short_number(d) + " d, limit time.max_overlap = " + short_number(cfg_.max_overlap) + " d); " +
                   blow_up_advice(cfg_));
  };
  if (!(depth <= cfg_.max_overlap)) crossed("base", depth);
  if (!(behind_wall <= cfg_.max_overlap)) crossed("left wall", behind_wall);
  g_.fixed[i] = 1;
  g_.vx[i] = g_.vy[i] = g_.w[i] = 0.0;
  g_.vz[i] = g_.wx[i] = g_.wy[i] = 0.0;
}

namespace {
// The grain arrays of a step's kick and drift loops as plain pointers, and one grain's update in
// each (Simulation::step). As functions of a local copy, so that GCC sees the pointers fixed over
// the loop: as lambdas capturing them, it reloads them per grain and keeps both loops scalar.
struct StepArrays {
  double *vx, *vy, *w, *x, *y, *phi;
  const double *fx, *fy, *tq, *im, *ii;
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
}  // namespace

void Simulation::step() {
  const double dt = cfg_.dt, h = 0.5 * dt;
  const bool mts = multiple_time_stepping();
  if (mts && step_ % cfg_.mts_every == 0) far_kick();  // opening half kick of the outer step
  const std::size_t n = g_.size();
  const bool d3 = three_d();
  // Plain pointers: through the vectors, every store makes GCC reload the arrays' addresses (a
  // grain's `fixed` flag is a char, which may alias anything), and the loops run scalar. Taken
  // again after the container events, which may change the grain set. A fixed grain keeps its
  // old values by a select on a 64-bit flag: with `continue` GCC uses masked stores, with a
  // select on the char flag it keeps the loop scalar (both slower).
  auto arrays = [this] {
    return StepArrays{g_.vx.data(), g_.vy.data(), g_.w.data(), g_.x.data(), g_.y.data(), g_.phi.data(), g_.fx.data(),
                  g_.fy.data(), g_.torque.data(), g_.inv_mass.data(), g_.inv_inertia.data(), g_.fixed.data()};
  };
  {
    const StepArrays a = arrays();
    // Not an `if` clause on the parallel loop: even when false it enters the OpenMP runtime at
    // each call (with the closing kick's loop, ~5 % of a one-thread MTS step).
    if (n > kParallelGrains && threads() > 1) {
#pragma omp parallel for simd num_threads(threads()) schedule(static)
      for (std::size_t i = 0; i < n; ++i) kick_drift(a, i, h, dt);
    } else {
#pragma omp simd
      for (std::size_t i = 0; i < n; ++i) kick_drift(a, i, h, dt);
    }
  }
  if (d3) kick_drift_z(h, dt);
  ++step_;
  // Container events (§2.5.4).
  bool changed = false, fixed_now = false;
  // A vectorised test first: grains reach the base rarely, and the loop that sticks them reloads
  // the arrays after each store (a char flag may alias anything).
  std::int64_t at_base = 0;
  if (box_.base) {
    const double *y = g_.y.data(), *r = g_.radius.data();
    const std::uint8_t* fx = g_.fixed.data();
#pragma omp simd reduction(+ : at_base)
    for (std::size_t i = 0; i < n; ++i) at_base += (fx[i] == 0) & (y[i] - r[i] <= 0.0) ? 1 : 0;
  }
  if (at_base)
    for (std::size_t i = 0; i < n; ++i)
      if (!g_.fixed[i] && g_.y[i] - g_.radius[i] <= 0.0) {
        fix_to_base(i);
        fixed_now = true;
      }
  if (box_.open_edge) {
    std::int64_t out = 0;
    const double L = cfg_.length, *x = g_.x.data();
#pragma omp simd reduction(+ : out)
    for (std::size_t i = 0; i < n; ++i) out += x[i] > L ? 1 : 0;
    if (out) {
      gone_.assign(n, 0);
      for (std::size_t i = 0; i < n; ++i) gone_[i] = x[i] > L ? 1 : 0;
      stash_history();
      g_.remove_flagged(gone_);
      removed_ += out;
      changed = true;
    }
  }
  // §2.5.4: one grain per insert.interval. A release point still holding the previous grain delays the
  // insertion; by default an interval that passes meanwhile is not made up (the thesis's protocol loses a
  // few in 12 000), with insert.catch_up it is owed, so that every pile is fed at the same rate whatever
  // its R (slowly falling grains at R = 0 would otherwise halve the feed of a fast-fed pile).
  if (box_.insertion && cfg_.insert.interval > 0 && step_ % cfg_.insert.interval == 0)
    insert_owed_ = cfg_.insert.catch_up ? insert_owed_ + 1 : 1;
  if (insert_owed_ > 0) {
    stash_history();
    if (insert_grain()) {
      --insert_owed_;
      changed = true;
    }
  }
  const bool scheduled = (rebuild_every_ > 0 && step_ % rebuild_every_ == 0) || std::exchange(rebuild_requested_, false);
  rebuilt_all_ = changed || scheduled;
  // A grain stuck to the base changes its pairs' cached m* (index_pair_constants): refresh them.
  if (changed || scheduled || clist_.needs_rebuild(g_.x, g_.y, zs())) rebuild_contacts();
  else if (fixed_now) index_pair_constants();
  if (cfg_.R > 0 && (changed || scheduled || mlist_.needs_rebuild(g_.x, g_.y, zs()))) rebuild_magnets();
  else if (mts && nlist_.needs_rebuild(g_.x, g_.y, zs())) rebuild_near();
  compute_forces();
  const std::size_t m = g_.size();
  const StepArrays a = arrays();
  int nonfinite = 0;
  if (m > kParallelGrains && threads() > 1) {
#pragma omp parallel for simd num_threads(threads()) schedule(static) reduction(| : nonfinite)
    for (std::size_t i = 0; i < m; ++i) nonfinite |= kick(a, i, h);
  } else {
#pragma omp simd reduction(| : nonfinite)
    for (std::size_t i = 0; i < m; ++i) nonfinite |= kick(a, i, h);
  }
  bool bad = nonfinite != 0;
  if (d3) bad |= kick_z(h);
  if (mts && step_ % cfg_.mts_every == 0) {  // closing half kick with the far forces at the new positions
    compute_far_forces();
    far_kick();
    for (std::size_t i = 0; i < m; ++i) bad |= !std::isfinite(g_.vx[i] + g_.vy[i] + g_.vz[i]);
  }
  if (bad)
    for (std::size_t i = 0; i < m; ++i)
      if (!std::isfinite(g_.x[i] + g_.y[i] + g_.vx[i] + g_.vy[i] + g_.w[i] + g_.z[i] + g_.vz[i] + g_.wx[i] + g_.wy[i]))
        throw RunError("blow-up at step " + std::to_string(step_) + ": grain id " + std::to_string(g_.id[i]) +
                       " has a non-finite position or velocity");
}

// The third translational and the two extra rotational degrees of freedom of a 3D step (the
// x-y-about-z part is the 2D update above, shared): opening half kick and drift, then closing
// half kick (returns true if anything became non-finite). Spheres: I is isotropic, so the
// Euler equations reduce to dw/dt = torque / I.
void Simulation::kick_drift_z(double h, double dt) {
  for (std::size_t i = 0; i < g_.size(); ++i) {
    if (g_.fixed[i]) continue;
    g_.vz[i] += h * g_.fz[i] * g_.inv_mass[i];
    g_.wx[i] += h * g_.tqx[i] * g_.inv_inertia[i];
    g_.wy[i] += h * g_.tqy[i] * g_.inv_inertia[i];
    g_.z[i] += dt * g_.vz[i];
  }
}

bool Simulation::kick_z(double h) {
  bool bad = false;
  for (std::size_t i = 0; i < g_.size(); ++i) {
    if (g_.fixed[i]) continue;
    g_.vz[i] += h * g_.fz[i] * g_.inv_mass[i];
    g_.wx[i] += h * g_.tqx[i] * g_.inv_inertia[i];
    g_.wy[i] += h * g_.tqy[i] * g_.inv_inertia[i];
    bad |= !std::isfinite(g_.z[i] + g_.vz[i] + g_.wx[i] + g_.wy[i]);
  }
  return bad;
}

double Simulation::kinetic_energy() const {
  double e = 0;
  for (std::size_t i = 0; i < g_.size(); ++i)
    if (!g_.fixed[i])
      e += 0.5 * (g_.mass[i] * (g_.vx[i] * g_.vx[i] + g_.vy[i] * g_.vy[i] + g_.vz[i] * g_.vz[i]) +
                  g_.inertia[i] * (g_.w[i] * g_.w[i] + g_.wx[i] * g_.wx[i] + g_.wy[i] * g_.wy[i]));
  return e;
}

}  // namespace magpile::dem
