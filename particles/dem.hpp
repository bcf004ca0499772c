// The soft-sphere DEM of thesis §2.5 / §4.2 (2D) and §2.6 / §4.3 (3D), one engine for both
// (sim.dimension): contact laws of §2.3, induced aligned dipoles (§2.5.3), gravity, the
// L-shaped container of §2.5.4 (adhesive base at y = 0, left wall at x = 0, open right edge at
// x = L), in 2D the front/back wall models of §2.5.5 and in 3D real front and back walls at
// z = 0 and z = W (contacts, §4.3.1), and velocity-Verlet time stepping (second order,
// symplectic for the conservative forces). In 2D grains move in the x-y plane and rotate
// about z; in 3D they translate and rotate freely.
//
// One step: half kick and drift (particles/integrator.hpp), the pile procedure's container events
// (base adhesion, removal at x > L, insertion; particles/pile_procedure.cpp), neighbour-list
// rebuilds if needed, forces at the new positions (particles/force_field.hpp), half kick.
//
// Multiple time stepping (magnet.mts_every = k > 1): impulse r-RESPA (Tuckerman, Berne
// & Martyna 1992). The dipole force is split smoothly at magnet.mts_split into a near part,
// summed every step with the contacts over its own short list, and a far part (the long tail
// out to the cutoff, most of the pairs), evaluated every k steps and applied as two half kicks
// of k dt / 2 around the k inner steps. Still time-reversible and symplectic for the
// conservative forces; the far force is slowly varying because its pairs are far apart.
#pragma once
#include <cstdint>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "particles/dem_params.hpp"
#include "particles/force_field.hpp"
#include "particles/grains.hpp"
#include "particles/integrator.hpp"
#include "particles/neighbour_list.hpp"

namespace magpile::dem {

// A grain the pile procedure released (§2.5.4): when, which, where, how large.
struct InsertEvent { double time; std::int64_t id; double x, y, d, z; };

class Simulation {
 public:
  explicit Simulation(DemConfig cfg, Container box = {});

  const DemConfig& config() const { return cfg_; }
  Container& container() { return box_; }
  Grains& grains() { return g_; }
  const Grains& grains() const { return g_; }

  // Adds a grain at rest; returns its id. Call refresh() after changing the grain set by hand.
  std::int64_t add_grain(double x, double y, double d, bool fixed = false);
  std::int64_t add_grain(double x, double y, double z, double d, bool fixed);  // 3D (z ignored in 2D: 0)
  bool three_d() const { return cfg_.dim == 3; }
  double sample_diameter();  // truncated Gaussian (§2.5), from the seeded generator
  bool insert_grain();       // one grain at the left above the pile (§2.5.4); false: release point occupied
  void refresh();            // rebuild lists and compute forces (before the first step)
  void step();
  void compute_forces();     // forces at the current positions (lists must be valid); with MTS the fast part
  void compute_far_forces(); // MTS: the far dipole part at the current positions into grains().ffx/ffy/ffz
  // The whole dipole force on each grain at the current positions, into (fx, fy, fz) (sized to
  // the grains; fz untouched in 2D): for observables that need the magnetic force alone (F_a, §4.3.5).
  void magnetic_forces(std::vector<double>& fx, std::vector<double>& fy, std::vector<double>& fz);
  bool multiple_time_stepping() const { return ff_.multiple_time_stepping(); }

  std::int64_t steps() const { return step_; }
  double time() const { return double(step_) * cfg_.dt; }
  std::int64_t inserted() const { return inserted_; }
  std::int64_t removed() const { return removed_; }
  double kinetic_energy() const;  // translational + rotational, mobile grains
  double max_overlap() const { return ff_.deepest_overlap().depth_d; }  // last force call, in d_mean
  const HalfList& contact_list() const { return ff_.contact_list(); }
  // The dipole lists hold their build-time positions and reach but no pairs (HalfList::anchor):
  // the dipole sums find their partners in sorted windows. magnet_pair_list() lists the pairs
  // within the cutoff + skin at the current positions, for observables and reports.
  const HalfList& magnet_list() const { return ff_.magnet_list(); }
  const HalfList& near_list() const { return ff_.near_list(); }  // MTS only
  HalfList magnet_pair_list() const { return ff_.magnet_pair_list(g_); }
  std::vector<InsertEvent> take_insert_events() { return std::exchange(inserts_, {}); }
  // A rebuild forced at this step regardless of the skin (checkpoint steps, so that a resumed
  // run sums forces in the same order as an uninterrupted one).
  void force_rebuild_at(std::int64_t every) { rebuild_every_ = every; }
  // The same for the next step only (a checkpoint taken on a signal, when no natural rebuild comes soon).
  void request_rebuild() { rebuild_requested_ = true; }
  // Whether the last step rebuilt every list from scratch (a grain inserted or removed, or a forced
  // rebuild): a checkpoint taken right after it resumes bit for bit, as restore() rebuilds them alike.
  bool rebuilt_all_lists() const { return rebuilt_all_; }

  // Checkpoint state beyond the grains. xi holds history_stride() numbers per pair (the scalar
  // spring in 2D, the spring vector in 3D).
  using History = ContactHistory;
  std::size_t history_stride() const { return ff_.history_stride(); }
  History history() const { return ff_.history(g_); }
  std::string rng_state() const;
  void restore(std::int64_t step, std::int64_t inserted, std::int64_t removed, std::int64_t next_id,
               std::int64_t insert_owed, const std::string& rng, const History& h);
  // Insertions due but not yet made (their release point was taken): 0 or 1, or with insert.catch_up
  // every interval that passed while waiting.
  std::int64_t insert_owed() const { return insert_owed_; }
  std::int64_t next_id() const { return next_id_; }
  void set_next_id(std::int64_t n) { next_id_ = n; }

 private:
  // The pile procedure (pile_procedure.cpp): what the container did to the grain set this step.
  struct ContainerChanges { bool changed = false, fixed_now = false; };
  ContainerChanges container_events(const DriftCrossings& seen);  // seen: what the drift found (scans if not known)
  void fix_to_base(std::size_t i);  // the adhesive floor takes grain i (RunError if it went through)
  [[noreturn]] void overlap_blow_up() const;

  DemConfig cfg_;
  Container box_;
  Grains g_;
  ForceField ff_;
  std::mt19937_64 rng_;
  std::int64_t step_ = 0, inserted_ = 0, removed_ = 0, next_id_ = 0, rebuild_every_ = 0;
  std::int64_t insert_owed_ = 0;
  bool rebuild_requested_ = false, rebuilt_all_ = false;
  std::vector<InsertEvent> inserts_;
  std::vector<std::uint8_t> gone_;
};

}  // namespace magpile::dem
