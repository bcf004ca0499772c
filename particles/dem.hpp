// The soft-sphere DEM of thesis §2.5 / §4.2 (2D) and §2.6 / §4.3 (3D), one engine for both
// (sim.dimension): contact laws of §2.3, induced aligned dipoles (§2.5.3), gravity, the
// L-shaped container of §2.5.4 (adhesive base at y = 0, left wall at x = 0, open right edge at
// x = L), in 2D the front/back wall models of §2.5.5 and in 3D real front and back walls at
// z = 0 and z = W (contacts, §4.3.1), and velocity-Verlet time stepping (second order,
// symplectic for the conservative forces). In 2D grains move in the x-y plane and rotate
// about z; in 3D they translate and rotate freely.
//
// One step: half kick, drift, container events (base adhesion, removal at x > L, insertion),
// neighbour-list rebuilds if needed, forces at the new positions, half kick. Velocity-dependent
// forces (damping, friction, wall drag) use the half-step velocities, as LAMMPS does.
//
// Multiple time stepping (magnet.mts_every = k > 1): impulse r-RESPA (Tuckerman, Berne
// & Martyna 1992). The dipole force is split smoothly at magnet.mts_split into a near part,
// summed every step with the contacts over its own short list, and a far part (the long tail
// out to the cutoff, most of the pairs), evaluated every k steps and applied as two half kicks
// of k dt / 2 around the k inner steps. Still time-reversible and symplectic for the
// conservative forces; the far force is slowly varying because its pairs are far apart.
#pragma once
#include <functional>
#include <array>
#include <cstdint>
#include <random>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include "particles/dem_params.hpp"
#include "particles/dipole_sum.hpp"
#include "particles/grains.hpp"
#include "particles/neighbour_list.hpp"

namespace magpile::dem {

struct InsertEvent { double time; std::int64_t id; double x, y, d, z; };

// Container switches (not user parameters: tests turn the container off for free collisions).
// side_walls: the 3D front and back walls.
struct Container { bool base = true, left_wall = true, open_edge = true, insertion = true, side_walls = true; };

// The part of the dipole sum a call adds, with the configuration's r-RESPA switch (magnet.mts_split,
// magnet.mts_switch): what the simulation passes to DipoleSum::add_forces.
DipoleSplit split_of(const DemConfig& c, DipolePart part);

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
  bool multiple_time_stepping() const { return cfg_.mts_every > 1 && cfg_.R > 0; }

  std::int64_t steps() const { return step_; }
  double time() const { return double(step_) * cfg_.dt; }
  std::int64_t inserted() const { return inserted_; }
  std::int64_t removed() const { return removed_; }
  double kinetic_energy() const;  // translational + rotational, mobile grains
  double max_overlap() const { return max_overlap_; }  // last force call, in d_mean
  const HalfList& contact_list() const { return clist_; }
  // The dipole lists hold their build-time positions and reach but no pairs (HalfList::anchor):
  // the dipole sums find their partners in sorted windows. magnet_pair_list() lists the pairs
  // within the cutoff + skin at the current positions, for observables and reports.
  const HalfList& magnet_list() const { return mlist_; }
  const HalfList& near_list() const { return nlist_; }  // MTS only
  HalfList magnet_pair_list() const;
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
  struct History { std::vector<std::int64_t> a, b; std::vector<double> xi; };
  std::size_t history_stride() const { return three_d() ? 3 : 1; }
  History history() const;
  std::string rng_state() const;
  void restore(std::int64_t step, std::int64_t inserted, std::int64_t removed, std::int64_t next_id,
               std::int64_t insert_owed, const std::string& rng, const History& h);
  // Insertions due but not yet made (their release point was taken): 0 or 1, or with insert.catch_up
  // every interval that passed while waiting.
  std::int64_t insert_owed() const { return insert_owed_; }
  std::int64_t next_id() const { return next_id_; }
  void set_next_id(std::int64_t n) { next_id_ = n; }

 private:
  template <class N, class D, class T, bool D3>  // N, D, T: the evaluators (contact_models.hpp)
  void contact_loop();   // particles/dem_contacts.cpp
  template <class N, class D, class T>
  void walls_3d(double& worst, std::int64_t& worst_id, std::int64_t& worst_other);
  void contact_forces();  // dispatch to the loop of the configured laws
  void index_contacts();  // per-entry force slots and the reverse index, after each contact-list build
  void index_pair_constants();  // pc_, after each build and when a grain becomes fixed
  void magnet_loop(const std::function<void()>& alongside = {});  // alongside: see DipoleSum::add_forces
  void far_kick();  // r-RESPA: v += (k dt / 2) F_far / m with the stored far forces
  void kick_drift_z(double h, double dt);  // 3D: the z / x-y-rotation part of the opening half kick and drift
  bool kick_z(double h);                   // 3D: closing half kick of the same; true if non-finite
  void rebuild_contacts();
  void rebuild_magnets();
  void rebuild_near();  // MTS: the near dipole list
  void stash_history();
  void fix_to_base(std::size_t i);  // the adhesive floor takes grain i (RunError if it went through)
  [[noreturn]] void overlap_blow_up() const;

  DemConfig cfg_;
  Container box_;
  Grains g_;
  HalfList clist_, mlist_, nlist_;  // contacts, dipoles to the cutoff, near dipoles (MTS)
  DipoleSum dsum_, dsum_near_;  // blocks and buffers of the dipole sums, re-cut at each list rebuild
  std::vector<double> xi_;  // static-friction spring per contact-list entry (3 numbers per entry in 3D)
  // Per contact-list entry, the last force call's results (pass 1 of the contact loop), and the
  // entries naming each grain as the second body (CSR: rc[rstart[k] .. rstart[k+1])).
  struct ContactTerms {
    std::vector<double> fx, fy, ti, tj, fn;
    std::vector<std::uint8_t> touch;
    std::vector<std::uint32_t> rstart, rc;
  } cterms_;
  // Per contact-list entry, what depends only on the two grains (index_pair_constants): r*, the
  // damping's pair factor (from m*) and the viscous coefficient.
  struct PairConstants { std::vector<double> rstar, damp, lambda; } pc_;
  // The serial contact loop's first pass: the touching entries of this call and their rows.
  struct TouchingEntries {
    std::vector<std::uint32_t> entry, row;
    std::vector<double> fx, fy, ti, tj, fn, delta;  // 2D: each one's force on j, torques, |F_n|, overlap
  } touching_;
  std::unordered_map<std::uint64_t, std::array<double, 3>> stash_;
  const std::vector<double>* zs() const { return three_d() ? &g_.z : nullptr; }  // z for the lists (3D)
  bool stashed_ = false;
  std::int64_t insert_owed_ = 0;
  bool rebuild_requested_ = false, rebuilt_all_ = false;
  std::mt19937_64 rng_;
  std::int64_t step_ = 0, inserted_ = 0, removed_ = 0, next_id_ = 0, rebuild_every_ = 0;
  double max_overlap_ = 0;
  std::int64_t max_overlap_id_ = -1, max_overlap_other_ = -1;
  std::vector<InsertEvent> inserts_;
  std::vector<std::uint8_t> gone_;
};

}  // namespace magpile::dem
