// DEM parameter block (contact.*, time.*, insert.*, magnet.cutoff, neighbour.*, observables.*,
// checkpoint.*, settle.*) and the immutable configuration a simulation is built from.
// Declared here, registered with the CLI schema by app/cmd_dem.cpp; tests build their own schema
// from declare_common_parameters + declare_dem_parameters.
#pragma once
#include <cstdint>
#include <string>

#include "core/common_params.hpp"
#include "core/params.hpp"
#include "core/vec3.hpp"
#include "particles/contact_laws.hpp"

namespace magpile::dem {

void declare_dem_parameters(ParamSchema& s);

// The configuration a run is built from, resolved once from Params (SI units, derived constants),
// in four blocks: the engine (grains, laws, fields, container, integration: what a Simulation
// needs to step), the pile procedure (insertion, settling), the observers (sampling, averaging
// windows, avalanche thresholds) and run control (length, checkpoints, progress). Each block
// mirrors its parameter keys.
// The shared physical block (core/common_params.hpp: dim, d_mean, density, g, R, length, width,
// walls, walls_mu/p/beta) and what only the DEM needs.
struct EngineConfig : PilePhysics {
  // grains
  double d_sigma = 0.03e-3, d_cut = 3.35;
  Vec3 g_dir{0, -1, 0};  // not a parameter (the thesis's gravity is vertical); tests tilt it
  // contact laws (immutable; per-contact history lives in the contact list)
  ContactLaws laws;
  // magnetism
  Vec3 field_dir{0, 1, 0};       // unit vector
  double magnetisation = 0;      // M = m/V (A/m) giving R at d_mean
  double cutoff = 12.5 * 0.8e-3; // m
  double Fv = 0;                 // R m g at d_mean (N)
  // multiple time stepping (impulse r-RESPA): far dipole part every mts_every steps
  std::int64_t mts_every = 1;
  double mts_split = 3 * 0.8e-3, mts_switch = 0.8e-3;  // m
  // time step
  double dt = 5e-6;
  double max_overlap = 0.1;  // blow-up threshold, fraction of d_mean
  // neighbour lists
  double contact_skin = 0.1, magnet_skin = 1.0, near_skin = 0.5;  // in d_mean
  std::uint64_t seed = 12345;

  double mass_of(double d) const;
  double smallest_diameter() const { return d_mean - d_cut * d_sigma; }
};

// insert.*: one grain every `interval` steps above the pile (§2.5.4).
struct InsertionConfig {
  std::int64_t interval = 3000;
  double x_range = 0.5, gap = 0.1;  // release x range and gap, in d_mean
  bool catch_up = false;            // release above a grain in the way, and make up delayed insertions
};

// settle.*: the settled bed of `dem bed`.
struct SettleConfig {
  std::int64_t n = 300;
  double width = 10.0, time = 0.3;  // d_mean; s
};

// observables.avalanche_*: the avalanche detector's thresholds (particles/observables.hpp).
struct AvalancheThresholds {
  double on = 3.0, off = 1.0;   // moving-grain kinetic energy, in m g d of a mean grain
  double moving = 0.05;         // in sqrt(g d)
  double min_duration = 0.01;   // s
  double displacement = 0.5;    // d
};

// observables.*: what is sampled, how often, and over which windows.
struct ObserverConfig {
  std::int64_t every = 200, profile_every = 2000, snapshot_every = 0;
  double bin_width = 1.0, skip_left = 5.0, skip_right = 2.0, min_height = 1.5;  // in d_mean
  double profile_x = 0.25, profile_halfwidth = 1.0;  // fraction of L; d_mean
  double depth_bin = 1.0, max_depth = 40.0;          // d_mean
  std::int64_t height_bins = 20;
  std::int64_t profile_blocks = 20;  // blocks of the averaging window for /profile/blocks
  // 3D observables (particles/observables_3d.hpp), in d_mean
  double wall_layer = 1.0, width_bin = 0.5, layer_thickness = 2.0, center_halfwidth = 0.5;
  double average_from = 0;  // s
  bool wait_for_outflow = true;
  AvalancheThresholds avalanche;
};

// time.duration, checkpoint.every, time.progress_every.
struct RunControl {
  std::int64_t steps = 0;
  std::int64_t checkpoint_every = 0;
  std::int64_t progress_every = 20000;
};

struct DemConfig : EngineConfig {
  InsertionConfig insert;
  SettleConfig settle;
  ObserverConfig observe;
  RunControl run;

  static DemConfig from(const Params& p);  // InputError on inconsistent combinations
};

// The longest time step a run may take: kMaxStepFraction of the shortest time scale of a normal
// contact between the smallest grains. For Hertz contacts that is the Rayleigh time T_R of eq. 2.13
// (the thesis's stability bound, §2.5.2); for linear springs the contact time pi sqrt(m*/k) of two
// of them (§2.3.1). §4.2.5 measured the edge of stability at 0.8-1.0 T_R (Hertz) and 0.4 of the
// mean pair's pi sqrt(m*/k) (linear); Table 2.1's 5 us is 0.12 T_R and 0.19 pi sqrt(m*/k) of the
// smallest grains, so 0.4 leaves the thesis's settings room and refuses steps near the edge.
inline constexpr double kMaxStepFraction = 0.4;
struct TimeStepLimit {
  double limit_s;      // kMaxStepFraction * scale_s
  double scale_s;      // the contact time scale
  std::string scale;   // what scale_s is, for messages
};
TimeStepLimit time_step_limit(const DemConfig& c);
// InputError naming time.dt, its value and the limit when dt exceeds it. The drivers call it before a
// run starts; a Simulation built by hand (tests of the blow-up check) may take any step.
void require_stable_time_step(const DemConfig& c);

}  // namespace magpile::dem
