// The time-averaged column of a fed heap: nonlocal creep beneath an agitated surface (the continuum side
// of the DEM's time-averaged v(z) at x = L/4, thesis §4.2.7, Fig 4.13).
//
// Why this model. The DEM's heap flows intermittently (avalanches, §1.4) and its time-averaged speed decays
// exponentially with depth below the surface (lambda(0) = 3.8 d in the thesis). A 1D column under the
// hydrostatic stress of an infinite slope has one stress ratio mu = tan a at every depth, so a local law
// either flows over the whole depth or not at all, and the nonlocal fluidity without a boundary source
// gives g = 0 below yield: neither has a creep tail (the steady plug of continuum/flow_model.hpp, whose
// lambda exceeds the column). In the nonlocal fluidity model a below-yield region next to a flowing one
// creeps with g ~ exp(-z / xi), xi = A d / sqrt(mu_s - mu) (Kamrin & Koval, PRL 108, 178301 (2012);
// Bouzid et al., PRL 111, 238301 (2013): the exponential creep beneath surface flows; Kamrin & Henann,
// Soft Matter 11, 179 (2015): flows down inclines). Here the agitated surface is that flowing region: its
// time-averaged fluidity enters as the boundary value g(0) = g_s, and the column below creeps.
//
// Equations (z = depth from the free surface, 0 <= z <= H; stresses of a slope at tilt a, solid fraction phi):
//   sigma_n = phi rho g z cos a,   tau = phi rho g z sin a,
//   p = sigma_n + sigma_c(z)                 (sigma_c: the magnetic cohesive normal stress, depth-resolved,
//                                             kappa(z) R phi rho g d with kappa(z) = -F_net(z) / F_v measured
//                                             by the DEM; slipmodel/cohesion_laws.hpp: c = mu_s sigma_c)
//   mu(z) = tau / p,
//   A^2 d^2 g'' = |mu - mu_s| (g - g_loc(mu, p))      (continuum/rheology_nonlocal.hpp)
//   g(0) = g_s,  g'(H) = 0,  gamma_dot = g mu,  v(z) = int_z^H gamma_dot dz'  (no slip at the base),
//   q = int_0^H v dz, the bulk volume flux per unit width through the column.
// A negative sigma_c (net repulsion at the contacts) raises mu instead; where it cancels the weight p is held
// at 1e-3 phi rho g d (contacts without normal stress).
// Cohesion lowers mu near the surface (sigma_c dominates where sigma_n is small) and so shortens xi there;
// deeper, mu climbs back towards tan a, xi grows and the creep reaches further down.
// Side walls (3D piles between front and back walls a gap W apart, thesis §4.3; Jop, Forterre & Pouliquen,
// J. Fluid Mech. 541, 167 (2005): sidewall friction sets the angle of heap flows in narrow channels):
// averaged across the gap, each wall resists the motion with mu_w sigma_w per unit area, so the shear stress
// carried at depth z loses (2 mu_w / W) of the wall stress integrated over the layers above,
//   tau(z) = phi rho g z sin a - (2 mu_w / W) int_0^z sigma_w dz',   sigma_w = max(0, K sigma_n - sigma_a),
// with K the wall's normal stress per overburden (Janssen's ratio) and sigma_a the magnetic pull of the wall
// layer towards the bulk (thesis §4.3.5's F_a, which lowers the wall's normal force). Closed form: with
// z_a = sigma_a / (K phi rho g cos a), int_0^z sigma_w = K phi rho g cos a (z - z_a)^2 / 2 for z > z_a, else 0.
// Below the depth where the walls carry the layer's whole weight tau is 0 (the walls' friction is mobilised
// only as far as it is needed). Without cohesion or pull, mu(z) = tan a - mu_w K z / W: the flowing layer
// of a heap is h = W (tan a - mu_s) / (mu_w K) deep, Jop et al.'s tan a = mu_s + mu_w K h / W.
// Expected answer (tests/test_continuum_creep.cpp): without cohesion and below yield everywhere,
//   g = g_s cosh((H - z)/xi) / cosh(H/xi),   v = mu g_s xi sinh((H - z)/xi) / cosh(H/xi),
//   q = mu g_s xi^2 (1 - 1/cosh(H/xi)),
// which the finite-volume solution reproduces to O(dz^2).
#pragma once
#include <vector>

#include "slipmodel/rheology_fluidity.hpp"

namespace magpile::continuum {

struct CreepColumn {
  double phi = 0.55, rho = 7500, g = 9.81, d = 0.8e-3;  // solid fraction, grain density [kg/m^3], [m/s^2], [m]
  double H = 16e-3;                                     // column height [m]
  double alpha = 0.35;                                  // tilt [rad]
  // sigma_c(z): the cohesive normal stress [Pa] at depths depth[i] [m], interpolated linearly and held
  // constant beyond the first and last depth; empty: no cohesion.
  std::vector<double> cohesion_depth, cohesion_stress;
  slip::FluidityConstants k;   // mu_s, b, A of the nonlocal fluidity
  double surface_fluidity = 0; // g_s [1/s]
  double wall_gap = 0;         // W [m], the distance between the side walls; 0: none (2D, or a wide channel)
  double wall_friction = 0;    // mu_w of the grain-wall contacts
  double wall_ratio = 1.0;     // K = sigma_w / sigma_n (Jop et al.'s sidewall term takes 1)
  double wall_pull = 0;        // sigma_a [Pa]: the wall layer's magnetic pull towards the bulk
  // c_w(z): the fraction of the walls' contacts left at depth z (the DEM's wall-layer packing against the
  // zero-field pile's, docs/results.md "wall layer"), multiplying sigma_w; interpolated linearly between the
  // depths [m] and held beyond them; empty: 1 (every contact), and tau keeps its closed form.
  std::vector<double> wall_contact_depth, wall_contact_fraction;
  int cells = 200;
};

struct CreepProfile {
  std::vector<double> z, mu, p, g, gamma_dot, v;  // cell centres [m], 1, [Pa], [1/s], [1/s], [m/s]
  double flux = 0;                                 // q [m^2/s]
};

// InputError naming the field for a non-physical column (H, d, phi, rho, g <= 0, cells < 4, g_s < 0,
// mismatched or unsorted cohesion or wall-contact table, a negative wall gap, wall friction, wall ratio or
// wall-contact fraction).
void validate(const CreepColumn& c);
double cohesive_stress(const CreepColumn& c, double z);  // sigma_c(z) [Pa]
double shear_stress(const CreepColumn& c, double z);     // tau(z) [Pa], the side walls' share taken off
double wall_contact(const CreepColumn& c, double z);     // c_w(z) (1 without a table)
CreepProfile creep_profile(const CreepColumn& c);

}  // namespace magpile::continuum
