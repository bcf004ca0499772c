// The static, depth-resolved column of a slope (thesis §4.2.7-4.2.10; Restagno, Bocquet & Charlaix,
// EPJE 14, 177 (2004)). Depth z is measured from the free surface down to the base at z = H.
//
// Equations (per unit area of the slip plane, solid volume fraction phi, effective gravity g):
//   overburden  sigma_n(z) = phi rho g z cos a        (Janssen option: phi rho g cos a (1 - e^{-lz}) / l)
//   shear       tau(z)     = phi rho g z sin a
//   walls       W(z) = int_0^z w dz', w = l sigma_n + beta phi rho g   (resistance the walls can supply above z)
//     l = mu_w p D / d for walls.model = fraction: each contact presses p F_n on the front/back walls and the
//         contact forces of a packing sum to D sigma_n / d per unit volume (D = dimension), mirroring the DEM;
//     l += 2 mu_w K / W in 3D between real walls a width W apart (Janssen lateral ratio K);
//     beta phi rho g for walls.model = drag (beta m g per grain).
//   Mohr-Coulomb margin  M(z) = mu sigma_n + c(sigma_n) + W(z) - tau(z); the column holds where M >= 0.
// Closed forms (no walls): constant c fails first at the base, tan a_max = mu + c / (phi rho g H cos a_max);
// at a > atan mu it yields below z* = c / (phi rho g cos a (tan a - mu)); c = k sigma_n gives tan a_max = mu + k
// at every depth, so it fails at the surface.
//
// 3D walls with magnetic wall attraction (thesis §4.3.3-4.3.5, Figs. 4.22, 4.27-4.29). A grain of the
// wall layer is pulled off the wall by the transverse magnetic force F_a = a_w R m g (a_w = F_a/F_v,
// continuum.wall_attraction), and the DEM's static bed shows F_a + F_w ~ constant (Fig. 4.22): the attraction
// takes F_a off each wall contact. Per unit wall area that is n_w F_a, with n_w the wall contacts per unit
// area. Derivation of n_w: the wall layer is one grain layer of thickness d at the bulk volume fraction phi, so
// it holds phi d / V_grain = 6 phi / (pi d^2) grains per unit wall area (area fraction 3 phi / 2, 0.9 at
// phi = 0.6, just under hexagonal 0.907); a fraction f_c of them (continuum.wall_contacts) touches the wall:
//   n_w = 6 f_c phi / (pi d^2),  s_a = n_w F_a = a_w f_c R phi rho g d  (the same layer count as the magnetic c).
// Wall normal stress (walls cannot pull): sigma_w(z) = max(0, K sigma_n(z) - s_a). The wall friction is
// m_w mu_w sigma_w on each wall (m_w = continuum.wall_mobilisation, 1 = fully mobilised at the limit state),
// so w_3D = 2 m_w mu_w sigma_w / W. Without Janssen, with s = phi rho g cos a, b = m_w mu_w K / W and
//   z_0 = s_a / (K s) = a_w f_c R d / (K cos a)          (sigma_w = 0 above z_0: the attraction clears the wall),
//   W_3D(z) = b s (z - z_0)_+^2,   M / (s z) = mu + k + c0 / (s z) + b (z - z_0)_+^2 / z - tan a
// (c = c0 + k sigma_n). Above z_0 M/(sz) falls as c0/(sz); beyond it it is (c0/s + b z_0^2)/z + b z - 2 b z_0,
// unimodal with its minimum at z_m = sqrt(c0 / (s b) + z_0^2). Hence, with z_1 the thinnest layer (min_depth):
//   z_1 < z_m < H: tan a_max = mu + k + 2 b (z_m - z_0)                (interior failure at z_m)
//   z_m <= z_1:    tan a_max = mu + k + c0 / (s z_1) + b (z_1 - z_0)_+^2 / z_1   (thinnest layer)
//   z_m >= H:      tan a_max = mu + k + c0 / (s H) + b (H - z_0)_+^2 / H         (base)
// all implicit in a through s and z_0. For the magnetic law (c0 = mu kappa R phi rho g d, k = 0) and constant
// a_w, in units of d (zeta_1 = z_1/d, w = W/d): the interior branch rises with R for any a_w (d/dR of
// sqrt(C/b + Z^2) - Z with C, Z ~ R is positive), so a dip can only come from the thinnest-layer branch, where
//   dF/dR ~ mu kappa - 2 m_w mu_w a_w f_c (zeta_1 - Z) / w      (F = RHS - tan a at fixed a; K cancels).
// alpha_max(R) therefore first FALLS iff a_w > a_c = mu kappa w / (2 m_w mu_w f_c zeta_1), and then has its
// minimum where Z = z_0/d reaches Z* = zeta_1 (1 - a_c / a_w), i.e. at
//   R* = zeta_1 K cos(a*) (1 - a_c / a_w) / (a_w f_c),
// still on the thinnest-layer branch (there z_m^2 = z_1^2 (1 - (a_c/a_w)^2) < z_1^2), with a depth
//   tan a(0) - tan a(R*) = b zeta_1 d (1 - a_c / a_w)^2 < b z_1 = tan a(0) - mu:
// the dip can at most take away the walls' whole R = 0 contribution. Table 2.2 (mu = mu_w = 0.5, kappa = 0.4,
// m_w = f_c = zeta_1 = 1): a_c = 0.6 at W = 3 d and 2 at W = 10 d, against the DEM's F_a/F_v = 0.08-0.19.
// Negative a_w (F_a pushing grains onto the walls, W >= 6 d at R < 1.5) adds |s_a| to sigma_w at every depth.
// (Thesis slip: §4.3.1 says the container *length* was varied between 3 and 10 d; it is the width W, Table 2.2.)
// Janssen (continuum.janssen): d sigma_n/dz = s - w(z) with the clipped w, solved piecewise in closed form.
#pragma once
#include "core/common_params.hpp"
#include <cmath>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

#include "slipmodel/cohesion_laws.hpp"

namespace magpile {
class Params;
}

namespace magpile::continuum {


struct WallSpec {
  WallModel kind = WallModel::None;
  double mu_w = 0.5, p = 0, beta = 0;
  double width = 0;  // 3D: front/back wall separation W (0: none)
  double janssen_K = 1;
  bool janssen = false;  // saturate sigma_n with depth (wall friction carrying weight)
  double mobilised = 1;  // 3D: m_w, fraction of mu_w sigma_w the static walls supply (continuum.wall_mobilisation)
  double suction = 0;    // 3D: s_a = n_w F_a [Pa], the magnetic pull of the wall layer off each wall (> 0: off)
};

// s_a = n_w F_a [Pa]: n_w = 6 f_c phi / (pi d^2) wall contacts per unit area, each pulled off the wall by
// F_a = a_w R m g (m = rho pi d^3 / 6); the product is a_w f_c R phi rho g d.
inline double wall_suction_stress(double a_w, double f_c, double R, double phi, double rho, double g, double d) {
  const double n_w = 6.0 * f_c * phi / (std::numbers::pi * d * d);
  const double F_a = a_w * R * rho * std::numbers::pi * d * d * d / 6.0 * g;
  return n_w * F_a;
}

struct ColumnSpec {
  double phi = 0.55, rho = 7500, g = 9.81, d = 0.8e-3, H = 16e-3, mu = 0.5;
  double min_depth = 0;  // thinnest layer that can slide [m] (continuum.min_layer grain diameters)
  int dimension = 2;
  WallSpec walls;
  slip::CohesionLaw cohesion;

  double unit_stress() const { return phi * rho * g; }  // Pa per metre of depth
  double wall_lambda() const;                           // l above [1/m] (3D part with s_a = 0)
  double sigma_n(double z, double alpha) const;
  bool real_walls() const { return dimension == 3 && walls.width > 0; }
  // 3D: front/back wall normal stress sigma_w = max(0, K sigma_n - s_a) [Pa] (0 without real walls).
  double wall_normal_stress(double z, double alpha) const;
  // 3D: depth z_0 where sigma_w reaches 0 (0 when s_a <= 0; infinite when K = 0 and s_a > 0).
  double wall_clear_depth(double alpha) const;
  double shear(double z, double alpha) const { return unit_stress() * z * std::sin(alpha); }
  double wall_density(double z, double alpha) const;  // w(z) [Pa/m]
  double wall_stress(double z, double alpha) const;   // W(z) [Pa]
  double margin(double z, double alpha) const;
  // margin per unit depth, M(z)/z: same sign as M and finite at the surface (load-proportional cohesion).
  double margin_rate(double z, double alpha) const;
};

// The typed values a column is built from, as the parameters state them (the continuum's own keys and the
// shared grain, gravity, walls and container keys): the DEM coupling fills it from calibrated values.
struct ColumnInputs {
  PilePhysics physics;  // the grains, gravity, R, container and wall model the DEM reads too
  double phi = 0.55, H = 16e-3, mu = 0.5;  // mu: friction.mu
  double janssen_K = 1;
  bool janssen = false;
  double wall_mobilisation = 1, wall_attraction = 0, wall_contacts = 1;  // 3D
  slip::CohesionInputs cohesion;  // its R is ignored: physics.R is the cohesion strength (and the 3D wall suction's)
  double min_layer = 1;           // thinnest sliding layer in grain diameters
};
ColumnInputs column_inputs_from_params(const Params& p);
// The cohesion law's inputs with the one R (physics.R) filled in; every cohesion_law call goes through it.
slip::CohesionInputs cohesion_inputs(const ColumnInputs& in);
// Validates the column (InputError naming the parameter) and builds it.
ColumnSpec column_from_inputs(const ColumnInputs& in);
ColumnSpec column_from_params(const Params& p);  // column_from_inputs(column_inputs_from_params(p))
void validate(const ColumnSpec& c);

struct MarginProfile {
  std::vector<double> z, sigma_n, tau, cohesion, wall, margin;
};
MarginProfile margin_profile(const ColumnSpec& c, double alpha, int n);

// Failure is sought over min_depth <= z <= H (min_depth = 0: down to the surface limit z -> 0+).
// Depth of first failure: the smallest depth where M < 0 (0: the surface yields); nullopt if the column holds.
std::optional<double> first_failure_depth(const ColumnSpec& c, double alpha);

struct StabilityLimit {
  double alpha_max;       // rad; pi/2 if the column holds at every tilt
  double failure_depth;   // where M first reaches zero at alpha_max [m]
  bool holds_everywhere;  // cohesion alone holds it up to 90 degrees
};
StabilityLimit max_stable_angle(const ColumnSpec& c);

}  // namespace magpile::continuum
