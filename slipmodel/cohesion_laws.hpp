// Cohesion laws for the Mohr-Coulomb yield |tau| <= mu sigma_n + c(sigma_n) of a granular column,
// each a stateless inline kernel (thesis §4.2.6-4.2.8; Restagno, Bocquet & Charlaix, EPJE 14, 177 (2004)).
//
//  magnetic:      c = mu sigma_c, sigma_c = kappa R phi rho g d. Derivation: a slip plane is crossed by the
//                 bonds of one grain layer, n_s = phi d / V_grain grains per unit area, each pulled onto the
//                 layer below by the net cohesive force kappa F_v = kappa R m g (F_v = R m g, eq. 2.15;
//                 kappa = F_net/F_v ~ 0.4 measured in §4.2.6). That cohesive normal stress adds to the
//                 overburden exactly as F_c does in the sliding block, eq. 4.5: mu (sigma_n + sigma_c). It is
//                 independent of sigma_n and of dimension (phi is the solid volume fraction; a 2D monolayer
//                 of spheres of area fraction phi_A has phi = 2 phi_A / 3). kappa is the net cohesive
//                 force per grain across the plane in units of F_v; the default 0.4 is the bulk F_net/F_v of
//                 §4.2.6 (the 2D piles of the results ledger measure ~0.49). Counting instead the ~2 contacts per grain that cross a plane of a hexagonal packing,
//                 each at 60 degrees with F_net = 0.4 F_v, would give kappa ~ 0.7.
//  liquid bridge: c = k sigma_n  (cohesion proportional to the normal load, Restagno et al.).
//  affine:        c = c0 + k sigma_n.
//  layered block: eqs. 4.5-4.6 for the layer j grains below the surface, each bond carrying F_c = kappa F_v:
//                 mu (cos a + F_c / (j m g)) = sin a  =>  a_j = atan mu + asin(mu f / sqrt(1 + mu^2)), f = F_c/(j m g)
//                 (from sin a - mu cos a = sqrt(1 + mu^2) sin(a - atan mu)).
#pragma once
#include <cmath>
#include <numbers>
#include <string>

namespace magpile::slip {

enum class CohesionKind { None, Magnetic, LiquidBridge, Affine };

// c(sigma_n) = c0 + k sigma_n, the form every law above takes.
struct CohesionLaw {
  CohesionKind kind = CohesionKind::None;
  double c0 = 0;  // Pa, load-independent part
  double k = 0;   // 1, load-proportional part
  double operator()(double sigma_n) const { return c0 + k * sigma_n; }
};

// Cohesive normal stress of a magnetic packing: kappa R phi rho g d [Pa].
inline double magnetic_cohesive_stress(double R, double kappa, double phi, double rho, double g, double d) {
  return kappa * R * phi * rho * g * d;
}
inline CohesionLaw magnetic_law(double mu, double R, double kappa, double phi, double rho, double g, double d) {
  return {CohesionKind::Magnetic, mu * magnetic_cohesive_stress(R, kappa, phi, rho, g, d), 0.0};
}
inline CohesionLaw liquid_bridge_law(double k) { return {CohesionKind::LiquidBridge, 0.0, k}; }
inline CohesionLaw affine_law(double c0, double k) { return {CohesionKind::Affine, c0, k}; }

// Critical angle of layer j of the sliding-block model (eq. 4.6) with cohesive force ratio f = F_c/(j m g).
// Returns pi/2 when cohesion alone holds the layer at any tilt.
inline double layered_block_angle(double mu, double f) {
  const double s = mu * f / std::sqrt(1.0 + mu * mu);
  const double a = std::atan(mu) + std::asin(std::fmin(s, 1.0));
  return std::fmin(a, std::numbers::pi / 2);
}

// What selects and sizes a law; the continuum's parameter layer fills it from its continuum.* keys
// (continuum/column_static.cpp), the coupling from calibrated DEM values.
struct CohesionInputs {
  CohesionKind kind = CohesionKind::None;
  double R = 0;      // magnetic: cohesion strength F_v / (m g)
  double kappa = 0;  // magnetic: cancellation factor F_net / F_v
  double k = 0;      // liquid_bridge, affine: load-proportional part
  double c0 = 0;     // affine: load-independent part [Pa]
};
// The law `in` selects, combined with the static friction mu, for a packing of solid fraction phi of grains
// of density rho and diameter d under gravity g.
CohesionLaw cohesion_law(const CohesionInputs& in, double mu, double phi, double rho, double g, double d);
const char* to_string(CohesionKind k);
// The kind a name of to_string() denotes; InputError naming `key` otherwise.
CohesionKind cohesion_kind(const std::string& name, const std::string& key);

}  // namespace magpile::slip
