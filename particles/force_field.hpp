// The DEM's force field (thesis §2.3, §2.5.3, §2.5.5, §2.6): gravity, the contacts of the
// configured laws between grains and with the container's walls, the induced-dipole sum and the
// 2D front/back wall models, with the neighbour lists and per-contact history they need.
// It owns no grains: a Simulation passes its state in, steps it (the integrator) and changes the
// grain set (the pile procedure), then tells the force field to rebuild what depends on it.
//
//  * contacts: a half Verlet list within the contact skin, with per-entry pair constants (r*, the
//    damping's pair factor, the viscous coefficient) and the static-friction springs xi, which
//    survive a rebuild by grain-id pairs (stash_history before the grain set changes);
//  * dipoles: sorted-window sums to the cutoff (DipoleSum), and with multiple time stepping a near
//    sum to magnet.mts_split every step and a far sum every mts_every steps (split_of);
//  * a step's deepest overlap, for the blow-up check the Simulation makes.
#pragma once
#include <array>
#include <cstdint>
#include <functional>
#include <unordered_map>
#include <vector>

#include "particles/dem_params.hpp"
#include "particles/dipole_sum.hpp"
#include "particles/grains.hpp"
#include "particles/neighbour_list.hpp"

namespace magpile::dem {

// Container switches (not user parameters: tests turn the container off for free collisions).
// side_walls: the 3D front and back walls.
struct Container { bool base = true, left_wall = true, open_edge = true, insertion = true, side_walls = true; };

// The part of the dipole sum a call adds, with the configuration's r-RESPA switch (magnet.mts_split,
// magnet.mts_switch): what the force field passes to DipoleSum::add_forces.
DipoleSplit split_of(const EngineConfig& c, DipolePart part);

// Static-friction springs by grain-id pair, as a checkpoint stores them: xi holds stride numbers
// per pair (the scalar spring in 2D, the spring vector in 3D).
struct ContactHistory { std::vector<std::int64_t> a, b; std::vector<double> xi; };

// Where the deepest overlap of the last force call was: grain ids (other = -1: a wall), in d_mean.
struct DeepestOverlap { double depth_d = 0; std::int64_t id = -1, other = -1; };

class ForceField {
 public:
  // The 3D contact pass's fixed chunks (force_field_contacts.cpp): rows per selection chunk, touching entries
  // per terms chunk (a multiple of every SIMD target's width).
  static constexpr std::size_t kContactRowChunk = 256, kContactTermChunk = 512;
  explicit ForceField(const EngineConfig& cfg) : cfg_(cfg) {}

  bool multiple_time_stepping() const { return cfg_.mts_every > 1 && cfg_.R > 0; }
  std::size_t history_stride() const { return cfg_.dim == 3 ? 3 : 1; }

  // Forces at the current positions into g.fx/fy(/fz), torques, |F_n| sums and contact counts:
  // gravity, contacts, walls, dipoles (the near part with MTS), front/back wall models. The lists
  // must be valid for g.
  void compute(Grains& g, const Container& box);
  // MTS: the far dipole part at the current positions into g.ffx/ffy/ffz.
  void compute_far(Grains& g);
  // The whole dipole force on each grain, into (fx, fy, fz) sized to the grains (fz untouched in 2D).
  void magnetic_forces(Grains& g, std::vector<double>& fx, std::vector<double>& fy, std::vector<double>& fz);
  const DeepestOverlap& deepest_overlap() const { return deepest_; }

  // List maintenance. After a change of the grain set (insertion, removal) rebuild everything, with
  // stash_history() called before the change; a grain fixed to the base changes only its pairs'
  // constants (pair_constants_changed).
  void stash_history(const Grains& g);
  void rebuild_contacts(const Grains& g);
  void rebuild_magnets(const Grains& g);
  void rebuild_near(const Grains& g);
  void pair_constants_changed(const Grains& g) { index_pair_constants(g); }
  bool contacts_stale(const Grains& g) const { return clist_.needs_rebuild(g.x, g.y, zs(g)); }
  bool magnets_stale(const Grains& g) const { return mlist_.needs_rebuild(g.x, g.y, zs(g)); }
  bool near_stale(const Grains& g) const { return nlist_.needs_rebuild(g.x, g.y, zs(g)); }

  const HalfList& contact_list() const { return clist_; }
  const HalfList& magnet_list() const { return mlist_; }
  const HalfList& near_list() const { return nlist_; }
  HalfList magnet_pair_list(const Grains& g) const;  // pairs within cutoff + skin at the current positions

  ContactHistory history(const Grains& g) const;
  // Takes a checkpoint's springs; the next rebuild_contacts puts them on their pairs.
  void restore_history(const ContactHistory& h);

 private:
  template <class N, class D, class T, bool D3>  // N, D, T: the evaluators (contact_models.hpp)
  void contact_loop(Grains& g, const Container& box);  // particles/force_field_contacts.cpp
  template <class N, class D, class T>
  void walls_3d(Grains& g, const Container& box, double& worst, std::int64_t& worst_id, std::int64_t& worst_other);
  template <class N, class D, class T>
  void left_wall_2d(Grains& g, double& worst, std::int64_t& worst_id, std::int64_t& worst_other);
  void contact_forces(Grains& g, const Container& box);  // dispatch to the loop of the configured laws
  void index_contacts(const Grains& g);  // per-entry force slots and the reverse index, after each build
  void index_pair_constants(const Grains& g);  // pc_, after each build and when a grain becomes fixed
  void magnet_loop(Grains& g, const std::function<void()>& alongside = {});  // alongside: see DipoleSum::add_forces
  const std::vector<double>* zs(const Grains& g) const { return cfg_.dim == 3 ? &g.z : nullptr; }  // z for the lists

  EngineConfig cfg_;
  HalfList clist_, mlist_, nlist_;  // contacts, dipoles to the cutoff, near dipoles (MTS)
  DipoleSum dsum_, dsum_near_;  // blocks and buffers of the dipole sums, re-cut at each list rebuild
  std::vector<double> xi_;  // static-friction spring per contact-list entry (3 numbers per entry in 3D)
  // Per contact-list entry, the last force call's results (pass 1 of the threaded contact loop), and
  // the entries naming each grain as the second body (CSR: rc[rstart[k] .. rstart[k+1])).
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
    std::vector<double> fx, fy, ti, tj, fn, delta;  // each one's force on j, torques, |F_n|, overlap
    std::vector<double> fz, tix, tiy, tjx, tjy;     // 3D: the rest of its force and torques
    std::vector<std::size_t> chunk_count;          // 3D: touching entries per chunk of kContactRowChunk rows
  } touching_;
  // The grains that can reach a wall before the contact list's next build (x - r, in 3D also z - r or
  // W - z - r, within the contact skin when it was built; none moves half a skin before a rebuild), so that
  // the wall pass visits them instead of the pile. Valid while the pile has `wall_grains` grains.
  std::vector<std::uint32_t> near_walls_;
  std::size_t wall_grains_ = SIZE_MAX;
  std::unordered_map<std::uint64_t, std::array<double, 3>> stash_;
  bool stashed_ = false;
  DeepestOverlap deepest_;
};

}  // namespace magpile::dem
