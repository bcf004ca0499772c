// Observables of the 3D box (thesis §4.3.3-4.3.7), owned by the Observer and sampled only when
// sim.dimension = 3, and by the static-bed mode (particles/static_bed.hpp):
//  * F_a (§4.3.5): the transverse magnetic force on the grains of the near-wall layers (centre
//    within observables.wall_layer of the front wall z = 0 or the back wall z = W), signed positive
//    towards the bulk (+F_z at the front, -F_z at the back), in F_v units;
//  * F_w (§4.3.3): the normal force a wall-touching grain exerts on the front/back wall
//    (Grains::f_wall), per touching grain, in m g (and F_v) units;
//    both as one number per sample (the bulk of the pile: x in [skip_left, L - skip_right], as the
//    surface fit) and per cell of observables.bin_width along x, time averaged with standard errors;
//  * volume fraction across the width (Figs 4.31-4.32) at x = profile_x L in a surface layer (top
//    half a grain above the surface line) and a bulk layer (centred halfway between the base and
//    the surface line), both observables.layer_thickness thick, in z bins of observables.width_bin:
//    grains are picked by their centre in x-y and contribute the exact volume of their sphere inside
//    each z slab, over the bin's volume;
//  * velocity profiles: speed against normalised height (0 base, 1 surface line) in the central
//    strip |z - W/2| <= observables.center_halfwidth of the column (Figs 4.33-4.34), and against
//    normalised transverse position (0 touching the front wall, 1 touching the back wall) in the
//    surface and bulk layers (Figs 4.35-4.36).
// Thesis slips noted here: §4.3.1 says the container "length" was varied from 3 to 10 d (it is the
// width, §4.3.4); §4.3.1 averages over 150 s, §4.3.5 over 180 s; §4.3.5 quotes "F_a = 0.08 F_v at
// R = 0", where F_v = 0. At R = 0 we report F_a/F_v as its R -> 0 limit at the same configuration
// (the force per F_v that grains of this arrangement would feel in a vanishing field; F_a/F_v of a
// configuration does not depend on R), summed directly from the dipole kernel, and F_a/(m g) = 0.
#pragma once
#include <algorithm>
#include <cstddef>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "particles/dem.hpp"
#include "particles/statistics.hpp"

namespace magpile {
class H5Writer;
}

namespace magpile::dem {

// Exact volume of a sphere (centre height zc, radius r) between the planes z0 < z1:
// the integral of pi (r^2 - u^2) du over the overlap of [z0 - zc, z1 - zc] with [-r, r].
inline double sphere_slab_volume(double zc, double r, double z0, double z1) {
  constexpr double pi = 3.14159265358979323846;
  const double lo = std::max(z0 - zc, -r), hi = std::min(z1 - zc, r);
  if (!(hi > lo)) return 0.0;
  auto F = [r](double u) { return r * r * u - u * u * u / 3.0; };
  return pi * (F(hi) - F(lo));
}

// Which near-wall layer a centre at z lies in: +1 front (z = 0), -1 back (z = W), 0 neither. The
// sign turns F_z into F_a (positive towards the bulk). In a box narrower than two layers a
// centre belongs to the nearer wall.
inline int wall_side(double z, double W, double layer) {
  if (z <= 0.5 * W) return z < layer ? 1 : 0;
  return W - z < layer ? -1 : 0;
}

// Means and standard errors per bin from (bin, value) pairs in sampling order (one pair per
// sample and occupied bin); count: the samples each bin holds.
void per_bin(const std::vector<double>& bin, const std::vector<double>& val, std::size_t nb, std::vector<double>& mean,
             std::vector<double>& sem, std::vector<double>& count);
// per_bin's means written as `path` (described by `what`), their standard errors as `path`_sem and, if
// `samples` is given, the per-bin sample counts as that dataset (what: `samples_what`).
void write_binned(H5Writer& w, const std::string& path, const std::vector<double>& bin, const std::vector<double>& val,
                  std::size_t nb, const std::string& unit, const std::string& what, const std::string& samples = "",
                  const std::string& samples_what = "");

// Time averages of the wall forces (one number each, over the bulk of the box).
struct WallForces {
  MeanSem fa_Fv, fa_mg;        // F_a / F_v (R = 0: the R -> 0 limit) and F_a / (m g)
  MeanSem fw_mg, fw_Fv;        // F_w / (m g) and / F_v (NaN at R = 0)
  MeanSem sum_mg, sum_Fv;      // F_a + F_w per sample
  MeanSem n_layer, n_touch;    // grains in the near-wall layers, grains touching a wall
};

// One configuration's wall forces, per grain (indices into the grains; mobile grains only: a grain
// stuck to the base feels no force that matters and the engine gives it no wall contact).
struct WallSample {
  std::vector<std::size_t> layer;       // grains in a near-wall layer
  std::vector<double> fa_Fv, fa_mg;     // their F_a / F_v (R = 0: the R -> 0 limit) and F_a / (m g)
  std::vector<std::size_t> touch;       // grains touching the front or back wall
  std::vector<double> fw_mg;            // their F_w / (m g)
};

class Observer3d {
 public:
  explicit Observer3d(const DemConfig& c);
  WallSample wall_sample(Simulation& sim) const;  // one extra dipole sum (R > 0)
  bool in_bulk(double x) const { return x >= x_lo_ && x <= x_hi_; }
  // F_a and F_w of this configuration (one extra dipole sum), recorded; returns the per-grain values.
  WallSample sample_walls(Simulation& sim);
  // Volume-fraction and velocity profiles at x = profile_x L, against the surface line
  // y = a + b x of the centres of the surface grains (fit_surface).
  void sample_profiles(const Simulation& sim, double line_a, double line_b);
  void write(H5Writer& w) const;
  WallForces wall_forces() const;
  nlohmann::json summary() const;  // keys F_a_Fv, F_a_Fv_sem, F_w_mg, ... (docs/dem3d.md)
  std::size_t wall_samples() const { return t_.size(); }
  // Every piece of state, by name, for checkpoints.
  std::vector<std::pair<std::string, std::vector<double>*>> fields();

 private:
  double transverse_limit(const Grains& g, std::size_t i) const;  // R = 0: F_z / F_v in the R -> 0 limit
  std::size_t cells() const;

  DemConfig c_;
  double x_lo_, x_hi_;  // the bulk of the box along x (as the surface fit)
  std::size_t nz_, nzn_, nh_;  // z bins (volume fraction), normalised-z bins, normalised-height bins
  // wall forces per sample (bulk): time, F_a/F_v, F_a/(m g), F_w/(m g), front/back F_a/F_v, counts
  std::vector<double> t_, fa_, fa_mg_, fw_mg_, fa_front_, fa_back_, n_layer_, n_touch_;
  // per-cell means per sample as (cell, value) pairs
  std::vector<double> ca_bin_, ca_val_, cw_bin_, cw_val_;
  // profiles per sample: volume fraction per z bin (surface, bulk; every bin each sample), speed
  // per normalised-z bin (surface, bulk) and per normalised-height bin, as (bin, value) pairs
  std::vector<double> vs_bin_, vs_val_, vb_bin_, vb_val_;
  std::vector<double> us_bin_, us_val_, ub_bin_, ub_val_, uh_bin_, uh_val_, uh_vx_;
};

}  // namespace magpile::dem
