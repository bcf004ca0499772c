#include "particles/dem_params.hpp"

#include <cmath>
#include <sstream>

#include "core/errors.hpp"
#include "core/format.hpp"
#include "core/magnetism.hpp"

namespace magpile::dem {

void declare_dem_parameters(ParamSchema& s) {
  const double inf = std::numeric_limits<double>::infinity();
  s.choice("contact.normal", "hertz", law_keywords("normal"), "normal contact law", "§2.3.1, §2.3.3, §2.5")
      .choice("contact.damping", "nonlinear", law_keywords("damping"), "normal damping law", "§2.3.2, §2.3.4, §2.5")
      .choice("contact.tangential", "viscous", law_keywords("tangential"), "tangential (friction) law", "§2.3.6-2.3.7, §4.2.5")
      .real("contact.k", 9425, "N m^-1", 0, inf, "spring constant of the linear normal law", "Table 2.1", true)
      .real("contact.kt", 9425, "N m^-1", 0, inf, "tangential spring of the static friction law (eq. 2.8 uses k)", "eq. 2.8", true)
      .real("contact.E", 1.5e7, "Pa", 0, inf, "Young's modulus E of the grains (Hertz law)", "Table 2.1", true)
      .real("contact.nu", 0.25, "1", -1, 0.5, "Poisson's ratio nu", "Table 2.1")
      .real("contact.e", 0.95, "1", 0, 1, "coefficient of restitution; the damping coefficient is calibrated from it", "Table 2.1, Fig 4.8", true)
      .real("contact.e_velocity", 0.1, "m s^-1", 0, 100, "impact speed at which speed-dependent law combinations are calibrated to e", "§2.5.2", true)
      .real("contact.lambda", 10, "kg s^-1", 0, inf, "viscous friction coefficient lambda", "Table 2.1")
      .boolean("contact.viscous_implicit", true,
               "treat the viscous friction backward-Euler (lambda/(1 + lambda dt/m_t)); Table 2.1's lambda is stiff at dt = 5 us",
               "eq. 2.7")
      .real("contact.mu_roll", 0, "1", 0, 1,
            "rolling friction coefficient mu_r of the 3D contacts' rolling resistance (torque mu_r r* |F_n| against "
            "the relative rolling; 0: none, as in the thesis); it lets the surface grains of a magnetic bed come to rest",
            "Ai et al. 2011 (model A); contact_models.hpp")
      .real("contact.eta_roll", 0, "N m s", 0, inf,
            "viscous coefficient of the rolling resistance below its cap (0: 0.2 I/dt of the mean grain, which "
            "relaxes a relative rolling in a few steps and is stable)", "contact_models.hpp")
      .real("time.dt", 5e-6, "s", 0, 1, "integration time step", "Table 2.1", true)
      .real("time.duration", 180, "s", 0, 1e6, "simulated time of `dem run`", "§4.2.4", true)
      .real("time.max_overlap", 0.1, "1", 0, 1, "blow-up threshold: largest allowed overlap, fraction of d", "", true)
      .integer("time.progress_every", 20000, 1, 1e12, "steps between progress lines on stderr")
      .integer("insert.interval", 3000, 0, 1e12, "steps between insertions (0: none)", "§2.5.4")
      .real("insert.x_range", 0.5, "d", 0, 1e4,
            "inserted grains are released at a seeded random x in [r, r + x_range d] (one fixed x builds a vertical column)", "§2.5.4")
      .real("insert.gap", 0.1, "d", 0, 100, "release height above the highest grain's top", "§2.5.4")
      .boolean("insert.catch_up", false,
               "a grain whose release point still holds the previous one is released just above it (and an insertion "
               "delayed anyway is made up), so the pile is fed at one grain per insert.interval whatever R (false: "
               "the insertion waits for the point to clear, and an interval that passes meanwhile is lost)")
      .real("magnet.cutoff", 12.5, "d", 0, 1e3, "cut-off distance of the dipole interaction", "§2.5.1", true)
      .integer("magnet.mts_every", 1, 1, 1000,
               "multiple time stepping (impulse r-RESPA): the far dipole forces are evaluated every this many steps (1: off)",
               "Tuckerman, Berne & Martyna, J. Chem. Phys. 97, 1990 (1992)")
      .real("magnet.mts_split", 3.0, "d", 1, 1e3, "r-RESPA split: pairs closer than this are near (every step)", "docs/dem.md", true)
      .real("magnet.mts_switch", 1.0, "d", 0, 1e3,
            "width of the smooth near-to-far switch ending at magnet.mts_split", "docs/dem.md", true)
      .real("neighbour.contact_skin", 0.1, "d", 0, 10, "Verlet skin of the contact list", "§2.5.1", true)
      .real("neighbour.magnet_skin", 1.0, "d", 0, 100, "Verlet skin of the magnetic list", "§2.5.1", true)
      .real("neighbour.near_skin", 0.25, "d", 0, 100, "Verlet skin of the near dipole list (multiple time stepping)", "docs/benchmarks.md", true)
      .integer("observables.every", 200, 1, 1e12, "steps between samples of alpha, energy, counts and the avalanche signal")
      .integer("observables.profile_every", 2000, 1, 1e12,
               "steps between samples of the velocity profile and magnetic forces (a multiple of observables.every)")
      .integer("observables.snapshot_every", 0, 0, 1e12,
               "steps between snapshots (positions, velocities, spins, radii, fixed, F_net), written as taken to <output>.snap/ (HDF5 + LAMMPS dump) with the index <output>.snap.xmf (0: none)",
               "Fig 4.11")
      .real("observables.bin_width", 1.0, "d", 0, 1e3, "width of the surface bins for the angle of repose", "§2.5.4", true)
      .real("observables.skip_left", 5.0, "d", 0, 1e4, "bins closer than this to the left wall (insertion zone) are left out", "§2.5.4")
      .real("observables.skip_right", 2.0, "d", 0, 1e4, "bins closer than this to the open edge are left out", "§2.5.4")
      .real("observables.min_height", 1.5, "d", 0, 1e4, "bins whose highest grain is lower than this (bare floor) are left out")
      .real("observables.profile_x", 0.25, "1", 0, 1, "position of the velocity-profile column, fraction of L", "Fig 4.13")
      .real("observables.profile_halfwidth", 1.0, "d", 0, 100, "half width of the profile column", "Fig 4.13", true)
      .real("observables.depth_bin", 1.0, "d", 0, 100, "depth bin of the velocity profile", "Fig 4.13", true)
      .real("observables.max_depth", 40, "d", 0, 1e4, "deepest depth bin", "Fig 4.13", true)
      .integer("observables.height_bins", 20, 1, 10000, "bins of normalised height (0 base, 1 surface)", "Figs 4.10, 4.12, 4.13")
      .integer("observables.profile_blocks", 20, 4, 1000,
               "contiguous blocks of the averaging window in which the depth profile is also written (/profile/blocks), "
               "for the block bootstrap of a run's decay length (slipmodel/decay_bootstrap.hpp)")
      .real("observables.average_from", 0.0, "s", 0, 1e7, "time averages start after this time", "§4.2.4")
      .boolean("observables.wait_for_outflow", true, "time averages start only once grains leave at the open edge (pile spans L)")
      .real("observables.avalanche_on", 3.0, "m g d", 0, 1e6,
            "avalanche starts when the kinetic energy of the moving grains (per m g d of a mean grain) exceeds this", "§4.2.7", true)
      .real("observables.avalanche_off", 1.0, "m g d", 0, 1e6,
            "avalanche stops when the kinetic energy of the moving grains falls below this", "§4.2.7", true)
      .real("observables.avalanche_moving", 0.05, "sqrt(g d)", 0, 1e3,
            "a grain in contact, on the fitted slope (skip_left to L - skip_right), faster than this is moving (signal, depth, mass)", "§4.2.7", true)
      .real("observables.avalanche_min_duration", 0.01, "s", 0, 1e3,
            "a threshold crossing must hold this long before an avalanche starts or stops (shorter blips are dropped)", "§4.2.7")
      .real("observables.avalanche_displacement", 0.5, "d", 0, 1e3,
            "a grain displaced more than this between an avalanche's start and stop (or gone) moved: mass moved and depth", "§4.2.7")
      // 3D observables (§4.3.3-4.3.7; particles/observables_3d.hpp).
      .real("observables.wall_layer", 1.0, "d", 0, 1e3,
            "3D: grains whose centre is closer than this to the front or back wall form the near-wall layer of F_a", "§4.3.5", true)
      .real("observables.width_bin", 0.5, "d", 0, 1e3,
            "3D: bin width across the box (z) of the volume-fraction and transverse velocity profiles", "Figs 4.31-4.32, 4.35-4.36", true)
      .real("observables.layer_thickness", 2.0, "d", 0, 1e3,
            "3D: thickness of the surface layer (top half a grain above the surface line) and of the bulk layer "
            "(centred halfway between base and surface) of the transverse profiles", "Fig 4.30b", true)
      .real("observables.center_halfwidth", 0.5, "d", 0, 1e3,
            "3D: the vertical velocity profile takes grains with |z - W/2| up to this", "Fig 4.30a", true)
      // Static bed (`dem bed`, §4.3.3; particles/static_bed.hpp).
      .integer("bed.layers", 8, 1, 1e5, "`dem bed`: layers of the grid the grains start on", "§4.3.3")
      .real("bed.pitch", 1.1, "1", 1, 10, "`dem bed`: grid pitch, in largest grain diameters", "§4.3.3")
      .real("bed.jitter", 0.05, "d", 0, 0.5, "`dem bed`: seeded random offset of each grid point in x and z, up to this", "§4.3.3")
      .real("bed.ke_threshold", 1e-6, "m g d", 0, 1e6,
            "`dem bed`: settled once the kinetic energy per mobile grain falls below this (per m g d of a mean grain)", "§4.3.3", true)
      .real("bed.max_time", 2.0, "s", 0, 1e5, "`dem bed`: give up waiting for the threshold after this simulated time", "", true)
      .real("bed.window", 0.05, "s", 0, 1e5, "`dem bed`: F_a and F_w are averaged over this time after settling", "§4.3.3", true)
      .boolean("bed.right_wall", true,
               "`dem bed`: close the open right edge with a wall of fixed grains (the box has no right wall)")
      .integer("checkpoint.every", 1000000, 0, 1e12, "steps between checkpoints (0: none)")
      .integer("settle.n", 300, 1, 1e7, "`dem settle`: grains released as a block against the left wall")
      .real("settle.width", 10, "d", 1, 1e4, "`dem settle`: width of the released block", "", true)
      .real("settle.time", 0.3, "s", 0, 1e4, "`dem settle`: simulated time", "", true);
  // Table 2.2 (3D runs): linear contacts, linear damping, viscous friction (§2.3, §2.6).
  s.preset("3d", "", {{"contact.normal", "linear"}, {"contact.damping", "linear"}, {"contact.tangential", "viscous"}});
}

double EngineConfig::mass_of(double d) const { return density * magnetism::sphere_volume(d); }

namespace {
std::string seconds(double s) { return format_number(s, 3) + " s"; }
}  // namespace

TimeStepLimit time_step_limit(const DemConfig& c) {
  const double d = c.smallest_diameter();
  std::ostringstream what;
  what.precision(4);
  TimeScale scale{};
  const ContactParams p = c.laws.params(c.dt, c.density);
  visit_laws(c.laws, [&]<class N, class, class>() {
    scale = N::time_scale(p, d, c.mass_of(d));
    what << scale.what << " of the smallest grains (d = " << d << " m, " << N::stiffness_key << " = " << N::stiffness(p)
         << " " << N::stiffness_unit << ")";
  });
  return {kMaxStepFraction * scale.seconds, scale.seconds, what.str()};
}

void require_stable_time_step(const DemConfig& c) {
  const TimeStepLimit lim = time_step_limit(c);
  if (c.dt <= lim.limit_s) return;
  std::ostringstream os;
  os.precision(3);
  os << "time.dt = " << c.dt << " s is above the stable limit " << seconds(lim.limit_s) << ": " << kMaxStepFraction
     << " of " << lim.scale << ", " << seconds(lim.scale_s) << "; grains would pass through each other and the floor."
     << " Use time.dt <= " << seconds(lim.limit_s) << " (Table 2.1: 5e-06 s)";
  throw InputError(os.str());
}

DemConfig DemConfig::from(const Params& p) {
  DemConfig c;
  static_cast<PilePhysics&>(c) = PilePhysics::from(p);
  c.d_sigma = p.real("grain.diameter_sigma");
  c.d_cut = p.real("grain.diameter_cut");
  if (c.d_mean - c.d_cut * c.d_sigma <= 0)
    throw InputError("grain.diameter_sigma = " + p.value_string("grain.diameter_sigma") +
                     ": the truncated distribution reaches non-positive diameters");
  auto& L = c.laws;
  L.normal = law_value("normal", p.choice("contact.normal"));
  L.damping = law_value("damping", p.choice("contact.damping"));
  L.tangential = law_value("tangential", p.choice("contact.tangential"));
  L.k = p.real("contact.k");
  L.kt = p.real("contact.kt");
  L.E = p.real("contact.E");
  L.nu = p.real("contact.nu");
  L.e = p.real("contact.e");
  L.e_velocity = p.real("contact.e_velocity");
  L.mu = p.real("friction.mu");
  L.mu_wall = p.real("walls.mu");
  L.lambda = p.real("contact.lambda");
  L.viscous_implicit = p.boolean("contact.viscous_implicit");
  L.mu_roll = p.real("contact.mu_roll");
  if (L.mu_roll > 0 && p.integer("sim.dimension") != 3)
    throw InputError("contact.mu_roll = " + p.value_string("contact.mu_roll") +
                     ": rolling resistance is a 3D law (sim.dimension = 3); a disc's rolling is not resisted in 2D");
  // I = m d^2 / 10 of the mean sphere; 0.2 I / dt damps a relative rolling over ~5 steps (the pair's
  // reduced inertia is I / 2, so eta dt / (I / 2) = 0.4 < 2: stable as an explicit step).
  L.eta_roll = p.real("contact.eta_roll") > 0 ? p.real("contact.eta_roll")
                                               : 0.2 * 0.1 * c.mass_of(c.d_mean) * c.d_mean * c.d_mean / p.real("time.dt");
  // Calibrated on a pair of mean grains (m* = m/2, r* = d/4).
  L.damping_coef = calibrate_damping(L, 0.5 * c.mass_of(c.d_mean), 0.25 * c.d_mean);

  const Vec3 b = p.vector3("magnet.field_direction");
  if (norm(b) == 0) throw InputError("magnet.field_direction = (0, 0, 0): the field needs a direction");
  c.field_dir = normalized(b);
  c.magnetisation = magnetism::magnetisation_for_R(c.R, c.d_mean, c.density, c.g);
  c.cutoff = p.real("magnet.cutoff") * c.d_mean;
  c.Fv = c.R * c.mass_of(c.d_mean) * c.g;
  c.mts_every = p.integer("magnet.mts_every");
  c.mts_split = p.real("magnet.mts_split") * c.d_mean;
  c.mts_switch = p.real("magnet.mts_switch") * c.d_mean;
  if (c.mts_every > 1) {
    if (c.mts_split >= c.cutoff)
      throw InputError("magnet.mts_split = " + p.value_string("magnet.mts_split") + " d is not below magnet.cutoff = " +
                       p.value_string("magnet.cutoff") + " d (nothing would be left for the far part)");
    if (c.mts_switch > c.mts_split - c.d_mean)
      throw InputError("magnet.mts_switch = " + p.value_string("magnet.mts_switch") +
                       " d: the switch must end at magnet.mts_split and start beyond one diameter (touching pairs are near), "
                       "so it may be at most mts_split - 1 = " + std::to_string(p.real("magnet.mts_split") - 1.0) + " d");
  }

  const double dmax = c.d_mean + c.d_cut * c.d_sigma;
  if (c.length < dmax)
    throw InputError("container.length = " + p.value_string("container.length") + " m is shorter than a grain (" +
                     std::to_string(dmax) + " m)");
  const std::string wm = p.choice("walls.model");
  if (c.dim == 3) {
    // §2.6: the front and back walls are contacts; the §2.5.5 models stand in for them in 2D only.
    if (c.walls != WallModel::None)
      throw InputError("walls.model = " + wm + ": the front/back wall models of §2.5.5 are for 2D runs; in 3D "
                       "(sim.dimension = 3) the walls are contacts a container.width apart (use walls.model = none)");
    if (c.width < dmax)
      throw InputError("container.width = " + p.value_string("container.width") + " m: a 3D box must be wider than the "
                       "largest grain (" + std::to_string(dmax) + " m)");
  } else if (c.width != 0) {
    throw InputError("container.width = " + p.value_string("container.width") +
                     " m: a 2D run has no width (set sim.dimension = 3 for front and back walls)");
  }

  c.dt = p.real("time.dt");
  c.run.steps = std::llround(p.real("time.duration") / c.dt);
  c.max_overlap = p.real("time.max_overlap");
  c.run.progress_every = p.integer("time.progress_every");
  c.insert.interval = p.integer("insert.interval");
  c.insert.x_range = p.real("insert.x_range");
  c.insert.gap = p.real("insert.gap");
  c.insert.catch_up = p.boolean("insert.catch_up");
  c.contact_skin = p.real("neighbour.contact_skin");
  c.magnet_skin = p.real("neighbour.magnet_skin");
  c.near_skin = p.real("neighbour.near_skin");
  c.observe.every = p.integer("observables.every");
  c.observe.profile_every = p.integer("observables.profile_every");
  c.observe.snapshot_every = p.integer("observables.snapshot_every");
  if (c.observe.snapshot_every % c.observe.every != 0)
    throw InputError("observables.snapshot_every = " + p.value_string("observables.snapshot_every") +
                     " is not a multiple of observables.every = " + p.value_string("observables.every"));
  if (c.observe.profile_every % c.observe.every != 0)
    throw InputError("observables.profile_every = " + p.value_string("observables.profile_every") +
                     " is not a multiple of observables.every = " + p.value_string("observables.every"));
  c.observe.bin_width = p.real("observables.bin_width");
  c.observe.skip_left = p.real("observables.skip_left");
  c.observe.skip_right = p.real("observables.skip_right");
  c.observe.min_height = p.real("observables.min_height");
  c.observe.profile_x = p.real("observables.profile_x");
  c.observe.profile_halfwidth = p.real("observables.profile_halfwidth");
  c.observe.depth_bin = p.real("observables.depth_bin");
  c.observe.max_depth = p.real("observables.max_depth");
  c.observe.height_bins = p.integer("observables.height_bins");
  c.observe.profile_blocks = p.integer("observables.profile_blocks");
  c.observe.wall_layer = p.real("observables.wall_layer");
  c.observe.width_bin = p.real("observables.width_bin");
  c.observe.layer_thickness = p.real("observables.layer_thickness");
  c.observe.center_halfwidth = p.real("observables.center_halfwidth");
  c.observe.average_from = p.real("observables.average_from");
  c.observe.wait_for_outflow = p.boolean("observables.wait_for_outflow");
  c.observe.avalanche.on = p.real("observables.avalanche_on");
  c.observe.avalanche.off = p.real("observables.avalanche_off");
  c.observe.avalanche.moving = p.real("observables.avalanche_moving");
  c.observe.avalanche.min_duration = p.real("observables.avalanche_min_duration");
  c.observe.avalanche.displacement = p.real("observables.avalanche_displacement");
  if (c.observe.avalanche.off > c.observe.avalanche.on)
    throw InputError("observables.avalanche_off = " + p.value_string("observables.avalanche_off") +
                     " exceeds observables.avalanche_on = " + p.value_string("observables.avalanche_on") +
                     " (the hysteresis needs off <= on)");
  if ((c.observe.skip_left + c.observe.skip_right) * c.d_mean >= c.length)
    throw InputError("observables.skip_left + observables.skip_right leave no surface bins in container.length = " +
                     p.value_string("container.length"));
  c.run.checkpoint_every = p.integer("checkpoint.every");
  // A resumed r-RESPA run restarts with the stored far forces, which are those of a far evaluation
  // only at multiples of magnet.mts_every.
  if (c.mts_every > 1 && c.run.checkpoint_every % c.mts_every != 0)
    throw InputError("checkpoint.every = " + p.value_string("checkpoint.every") + " is not a multiple of magnet.mts_every = " +
                     p.value_string("magnet.mts_every"));
  c.settle.n = p.integer("settle.n");
  c.settle.width = p.real("settle.width");
  c.settle.time = p.real("settle.time");
  c.seed = std::uint64_t(p.integer("sim.seed"));
  return c;
}

}  // namespace magpile::dem
