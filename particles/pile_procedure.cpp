// The pile procedure of thesis §2.5.4: seeded diameters and release points, the adhesive base,
// removal at the open edge and insertion (what a Simulation step does between its drift and its
// force call), and the blow-up reports with their advice (a grain through the base or the left
// wall, an overlap past time.max_overlap).
#include <algorithm>
#include <cmath>
#include <sstream>

#include "core/errors.hpp"
#include "core/format.hpp"
#include "particles/dem.hpp"

namespace magpile::dem {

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

// The container's events after a drift (§2.5.4): grains reaching the base stick to it, grains
// past the open edge leave, and a due insertion releases a grain.
Simulation::ContainerChanges Simulation::container_events(const DriftCrossings& seen) {
  ContainerChanges c;
  const std::size_t n = g_.size();
  // A test first, the drift's where it looked (its vector loop sees every new position): grains reach the
  // base rarely, and the loop that sticks them reloads the arrays after each store (a char flag may alias
  // anything).
  std::int64_t at_base = box_.base && seen.known && seen.at_floor ? 1 : 0;
  if (box_.base && !seen.known) {
    const double *y = g_.y.data(), *r = g_.radius.data();
    const std::uint8_t* fx = g_.fixed.data();
#pragma omp simd reduction(+ : at_base)
    for (std::size_t i = 0; i < n; ++i) at_base += (fx[i] == 0) & (y[i] - r[i] <= 0.0) ? 1 : 0;
  }
  if (at_base)
    for (std::size_t i = 0; i < n; ++i)
      if (!g_.fixed[i] && g_.y[i] - g_.radius[i] <= 0.0) {
        fix_to_base(i);
        c.fixed_now = true;
      }
  if (box_.open_edge && (!seen.known || seen.past_edge)) {
    std::int64_t out = 0;
    const double L = cfg_.length, *x = g_.x.data();
#pragma omp simd reduction(+ : out)
    for (std::size_t i = 0; i < n; ++i) out += x[i] > L ? 1 : 0;
    if (out) {
      gone_.assign(n, 0);
      for (std::size_t i = 0; i < n; ++i) gone_[i] = x[i] > L ? 1 : 0;
      ff_.stash_history(g_);
      g_.remove_flagged(gone_);
      removed_ += out;
      c.changed = true;
    }
  }
  // §2.5.4: one grain per insert.interval. A release point still holding the previous grain delays the
  // insertion; by default an interval that passes meanwhile is not made up (the thesis's protocol loses a
  // few in 12 000), with insert.catch_up it is owed, so that every pile is fed at the same rate whatever
  // its R (slowly falling grains at R = 0 would otherwise halve the feed of a fast-fed pile).
  if (box_.insertion && cfg_.insert.interval > 0 && step_ % cfg_.insert.interval == 0)
    insert_owed_ = cfg_.insert.catch_up ? insert_owed_ + 1 : 1;
  if (insert_owed_ > 0) {
    ff_.stash_history(g_);
    if (insert_grain()) {
      --insert_owed_;
      c.changed = true;
    }
  }
  return c;
}

namespace {
std::string short_number(double v) { return format_number(v, 4); }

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
  const DeepestOverlap& o = ff_.deepest_overlap();
  throw RunError("blow-up at step " + std::to_string(step_) + ": grain id " + std::to_string(o.id) +
                 (o.other >= 0 ? " and grain id " + std::to_string(o.other) : std::string(" and a wall")) +
                 " overlap by " + short_number(o.depth_d) + " d (limit time.max_overlap = " + short_number(cfg_.max_overlap) +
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

}  // namespace magpile::dem
