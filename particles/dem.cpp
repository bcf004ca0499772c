#include "particles/dem.hpp"

#include <cmath>
#include <sstream>

#include "core/errors.hpp"
#include "particles/integrator.hpp"

namespace magpile::dem {

Simulation::Simulation(DemConfig cfg, Container box) : cfg_(std::move(cfg)), box_(box), ff_(cfg_), rng_(cfg_.seed) {
  g_.dim = cfg_.dim;
}

std::int64_t Simulation::add_grain(double x, double y, double d, bool fixed) {
  return add_grain(x, y, three_d() ? 0.5 * cfg_.width : 0.0, d, fixed);
}

std::int64_t Simulation::add_grain(double x, double y, double z, double d, bool fixed) {
  const std::int64_t id = next_id_++;
  g_.add(id, x, y, three_d() ? z : 0.0, d, cfg_.density, cfg_.magnetisation);
  g_.fixed.back() = fixed ? 1 : 0;
  return id;
}

void Simulation::refresh() {
  ff_.rebuild_contacts(g_);
  if (cfg_.R > 0) ff_.rebuild_magnets(g_);
  compute_forces();
  if (multiple_time_stepping()) compute_far_forces();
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
  ff_.restore_history(h);
  ff_.rebuild_contacts(g_);
  if (cfg_.R > 0) ff_.rebuild_magnets(g_);
}

void Simulation::compute_forces() {
  ff_.compute(g_, box_);
  if (max_overlap() > cfg_.max_overlap) overlap_blow_up();
}

void Simulation::compute_far_forces() { ff_.compute_far(g_); }

void Simulation::magnetic_forces(std::vector<double>& fx, std::vector<double>& fy, std::vector<double>& fz) {
  ff_.magnetic_forces(g_, fx, fy, fz);
}

void Simulation::step() {
  const double dt = cfg_.dt, h = 0.5 * dt, h_far = 0.5 * double(cfg_.mts_every) * cfg_.dt;
  const bool mts = multiple_time_stepping();
  if (mts && step_ % cfg_.mts_every == 0) far_kick(g_, h_far);  // opening half kick of the outer step
  const DriftCrossings seen = half_kick_and_drift(g_, h, dt, box_.open_edge ? cfg_.length : HUGE_VAL);
  ++step_;
  const ContainerChanges c = container_events(seen);
  const bool scheduled = (rebuild_every_ > 0 && step_ % rebuild_every_ == 0) || std::exchange(rebuild_requested_, false);
  rebuilt_all_ = c.changed || scheduled;
  // A grain stuck to the base changes its pairs' cached m*: refresh them.
  if (c.changed || scheduled || ff_.contacts_stale(g_)) ff_.rebuild_contacts(g_);
  else if (c.fixed_now) ff_.pair_constants_changed(g_);
  if (cfg_.R > 0 && (c.changed || scheduled || ff_.magnets_stale(g_))) ff_.rebuild_magnets(g_);
  else if (mts && ff_.near_stale(g_)) ff_.rebuild_near(g_);
  compute_forces();
  bool bad = half_kick(g_, h);
  const std::size_t m = g_.size();
  if (mts && step_ % cfg_.mts_every == 0) {  // closing half kick with the far forces at the new positions
    compute_far_forces();
    far_kick(g_, h_far);
    for (std::size_t i = 0; i < m; ++i) bad |= !std::isfinite(g_.vx[i] + g_.vy[i] + g_.vz[i]);
  }
  if (bad)
    for (std::size_t i = 0; i < m; ++i)
      if (!std::isfinite(g_.x[i] + g_.y[i] + g_.vx[i] + g_.vy[i] + g_.w[i] + g_.z[i] + g_.vz[i] + g_.wx[i] + g_.wy[i]))
        throw RunError("blow-up at step " + std::to_string(step_) + ": grain id " + std::to_string(g_.id[i]) +
                       " has a non-finite position or velocity");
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
