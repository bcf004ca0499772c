// The dynamic column: a depth-resolved shear flow down a slope at tilt a(t) = a0 + w t.
//
// Equations (z = depth from the free surface, v = downslope velocity, gamma_dot = -dv/dz):
//   momentum      phi rho dv/dt = -d(tau + t_d dtau/dt)/dz + phi rho g sin a - w(z) v / sqrt(v^2 + v_reg^2)
//   stress        (1/G) dtau/dt = gamma_dot - g tau / p                (elasto-viscoplastic, Maxwell form)
//   fluidity      F(g; mu, p) = 0 of the rheology (continuum/rheology.hpp),  mu = |tau| / p; e.g.
//                 nonlocal: A^2 d^2 d2g/dz2 = |mu - mu_s| (g - g_loc(mu, p)); local mu(I): g = gamma_dot(mu) / mu
//   p = sigma_n + c(sigma_n)/mu_s (cohesion added to the yield stress), sigma_n and the wall resistance
//   density w(z) as in column_static.hpp.
// Why the elastic stress: with tau algebraic (G -> oo) a column at rest has no consistent state once it is
// over-stressed (g tau = p gamma_dot = 0 forces g = 0 or tau = 0), so flow could never start; Henann & Kamrin
// likewise carry an elastic stress. In steady flow dtau/dt = 0 and the solution does not depend on G or t_d.
// t_d is stiffness-proportional damping of the elastic waves: t_d = 2 zeta / w_1, w_1 = pi sqrt(G/(phi rho)) / (2H),
// zeta the damping ratio of the slowest mode.
// Boundary conditions: free surface tau = 0 at z = 0; no slip v = 0 at the base z = H; dg/dz = 0 at both ends.
// The walls resist motion only (regularised Coulomb friction), so they shape the flow but not its onset.
// In 3D the sliding walls are fully mobilised (col.walls.mobilised = 1; the static fraction stays in `hold`) and
// the magnetic wall attraction clips their normal stress, sigma_w = max(0, K sigma_n - n_w F_a) (column_static.hpp).
//
// Discretisation: N finite volumes of width dz = H/N. Cell i holds v_i and g_i at its centre
// z_i = (i + 1/2) dz and tau_i on its lower face z = (i + 1) dz (a staggered grid): momentum is the exact
// flux balance of the cell; the stress law uses the face gradient (v_i - v_{i+1})/dz (base: v_{N-1}/(dz/2))
// and the face fluidity (g_i + g_{i+1})/2; the fluidity Laplacian is the 3-point one. Everything is
// second-order in dz where the fields are smooth; the steady velocity is then a midpoint-rule integral of
// gamma_dot, O(dz^2) (O(dz^1.5) for cohesionless Bagnold flow, whose gamma_dot ~ sqrt(z) is singular at the surface).
// DAE form (IDA): v, tau differential, g algebraic. ODE form (CVODE, ARKODE): the fluidity relaxes,
// t_g dg/dt = F (nonlocal: A^2 d^2 g'' - |mu - mu_s| (g - g_loc); local law: g_loc - g).
#pragma once
#include <cmath>
#include <string>
#include <vector>

#include "continuum/column_static.hpp"
#include "continuum/rheology.hpp"

namespace magpile::continuum {

struct FlowSpec {
  ColumnSpec col;  // col.mu is the rheology's mu_s, and the cohesion law is built with it
  // Static hold (continuum.static_hold): at rest the column is held rigid (no plastic flow) until the static
  // Mohr-Coulomb margin of `hold` (friction.mu, its cohesion law, the walls' static resistance: column_static)
  // fails, and it is held again at each arrest. friction.mu > mu_s is the static/dynamic friction hysteresis
  // (mu_start > mu_stop, Pouliquen) that turns a slow drive into stick-slip cycles between alpha_m and alpha_r.
  ColumnSpec hold;
  bool static_hold = false;
  RheologyPtr rheology = default_rheology();  // the flow law, with its constants
  double alpha0 = 0.5;     // rad
  double tilt_rate = 0.0;  // rad/s
  int cells = 100;
  double v_reg = 1e-5;           // m/s
  double modulus = 1e6;          // G, Pa
  double damping_ratio = 1.0;    // zeta of the slowest elastic mode
  double t_g = 1e-3;             // s, ODE-form fluidity relaxation time
  // Feeding (continuum/feeding.hpp): H is then an unknown, raised at feed_rate and lowered by the flux out,
  // and the slope follows it, alpha = atan((H - feed_foot) / feed_lever). 0: off (fixed H, tilt driving).
  double feed_rate = 0;      // m/s
  double feed_lever = 0;     // m, distance of the column from the heap's foot
  double feed_upstream = 0;  // m, heap area upstream of the column per unit height
  double feed_foot = 0;      // m, height of the heap's foot at the open edge

  double mu_yield() const { return rheology->mu_s(); }
  double alpha(double t) const { return alpha0 + tilt_rate * t; }
  bool feeding() const { return feed_rate > 0; }
  double alpha_at(double t, double H) const { return feeding() ? std::atan((H - feed_foot) / feed_lever) : alpha(t); }
  // The column of height H at the angle of the fed heap (grid stretched to H, no tilt).
  FlowSpec at_height(double H) const;
  double dz() const { return col.H / cells; }
  double z_cell(int i) const { return (i + 0.5) * dz(); }
  double z_face(int i) const { return (i + 1.0) * dz(); }
  double pressure(double z, double alpha) const;  // p = sigma_n + c / mu_s
  double damping_time() const;                    // t_d
  double velocity_scale() const;                  // sqrt(g d)
  double fluidity_scale() const;                  // sqrt(g / d)
};

// The typed values a flow spec is built from, as the parameters state them (angles in degrees): the DEM
// coupling fills it from calibrated values.
struct FlowInputs {
  ColumnInputs column;  // column.mu is the static friction of the held column (friction.mu)
  RheologyPtr rheology = default_rheology();
  bool static_hold = false;
  double alpha_deg = 25, tilt_rate_deg = 0;  // deg, deg/s
  int cells = 200;
  double v_reg = 1e-5, modulus = 1e6, damping_ratio = 1, relax_time = 1e-3;
  double feed_rate = 0;           // m/s
  double foot_height = 0;         // m, the fed heap's foot at the open edge (continuum.foot_height)
};
FlowInputs flow_inputs_from_params(const Params& p);
// Validates (InputError naming the parameter) and builds the spec.
FlowSpec flow_from_inputs(const FlowInputs& in);
FlowSpec flow_from_params(const Params& p);  // flow_from_inputs(flow_inputs_from_params(p))
void validate(const FlowSpec& s);

inline constexpr int kDof = 3;  // v, tau, g per cell
enum Dof { kV = 0, kTau = 1, kG = 2 };

// M dy/dt = f(t, y). y is a ghosted local array: cell j's values at y[kDof (j - gs) + q]. f is written for the
// owned cells xs .. xs + xm - 1 at f[kDof (i - xs) + q]. The damping term uses the Maxwell rate of tau.
// Hdot != 0 (feeding): the grid is stretched with H(t), so the material derivatives of v and tau gain the
// advection u d/dz, u = (1 - z/H) dH/dt (central differences; ghosts v = v_0 above the surface, -v at the base).
// held: the column is held (static hold), the local fluidity is 0 so the stress stays elastic.
void flow_rhs(const FlowSpec& s, double t, const double* y, long gs, long xs, long xm, double* f, double Hdot = 0,
              bool held = false);
// Diagonal of M for the owned cells; dae: the fluidity row has M = 0.
void flow_mass(const FlowSpec& s, long xs, long xm, bool dae, double* m);

// The steady flow on the same grid at tilt alpha (walls fully mobilised where the column moves):
// tau from the flux balance, g from the rheology, v by integrating gamma_dot up from the base.
struct Profile {
  std::vector<double> z_cell, v, g, z_face, tau, gamma_dot;
};
Profile steady_profile(const FlowSpec& s, double alpha);
// Initial state at rest: v = 0, tau the static stress, g its fluidity (as a flat kDof-interleaved vector).
std::vector<double> rest_state(const FlowSpec& s, double alpha);

// Exponential decay length of v(z) in its creep tail: a least-squares line through ln v over the points
// with lo v_max < v < hi v_max that lie below the depth where v first drops below hi v_max and above
// z_max (keep it a few grains above the no-slip base, where v bends to zero).
struct DecayFit {
  bool ok = false;
  double lambda = 0, z_from = 0, z_to = 0, r2 = 0;
  int points = 0;
};
DecayFit fit_decay_length(const std::vector<double>& z, const std::vector<double>& v, double z_max, double lo = 1e-6,
                          double hi = 0.1);

}  // namespace magpile::continuum
