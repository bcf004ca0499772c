// Contact laws of thesis §2.3 as stateless inline kernels, selected by keyword through one table.
//
//   normal     linear     F_n = k delta                                    (eq. 2.1)
//              hertz      F_n = 4/3 E* sqrt(r*) delta^{3/2}                (eqs. 2.3-2.5)
//   damping    linear     F_d = -gamma v_n,  gamma = 2 zeta sqrt(m* k)     (eq. 2.2)
//              nonlinear  F_d = -c sqrt(6 m* E* sqrt(r* delta)) v_n        (eq. 2.6, see slip below)
//   tangential viscous    F_t = -min(mu |F_n|, lambda |v_t|) sign(v_t)     (eq. 2.7)
//              static     F_t = -min(mu |F_n|, k_t |xi_t|) sign(xi_t)      (eqs. 2.8-2.9)
//
// Slip in eq. 2.6: the typeset text has (6 M* E* sqrt(r* delta))^{-1/2}. With that exponent c
// would need units of kg^2 s^-2 x (kg/s)... and the damping would diverge as delta -> 0. With
// exponent +1/2 the bracket has units (kg/s)^2, c is dimensionless, the force vanishes at first
// touch (the point of §2.4's Zhang-Whiten discussion) and, with the Hertz spring, the restitution
// is independent of impact speed (Tsuji et al. 1992). We use +1/2.
//
// E* for a pair of the same material is E / (2 (1 - nu^2)) (eq. 2.4); a flat wall of the same
// material has the same E* and r* = r (sphere on a half-space).
//
// Restitution calibration (the thesis sets e, Fig 4.8): `calibrate_damping` returns the damping
// coefficient (zeta for linear damping, c for non-linear) that gives a head-on collision of two
// mean grains the requested e, where e is the ratio of normal separation to approach speed at
// the instant the overlap returns to zero (the normal force is not clipped at zero, as in LAMMPS).
//   * linear spring + linear damping: closed form zeta = -ln e / sqrt(pi^2 + ln^2 e), exact for
//     every pair because gamma scales with sqrt(m*).
//   * Hertz + non-linear damping: the collision ODE reduces to x'' = -x^{3/2} - sqrt(4.5) c x^{1/4} x'
//     (delta scaled by (m* v^2 / K)^{2/5}), so e depends on c alone; c is found by root-finding
//     on a numerically integrated (RK4, 4000 steps per contact) collision.
//   * the mixed combinations are calibrated the same numerical way at the reference impact speed
//     contact.e_velocity (their e depends on speed, as §2.4 notes for real grains).
#pragma once
#include <cmath>
#include <string>
#include <vector>

namespace magpile::dem {

enum class NormalLaw { Linear, Hertz };
enum class DampingLaw { Linear, Nonlinear };
enum class TangentialLaw { Viscous, Static };

// The one registry of law keywords: parameter choices and the parser both read it.
struct LawEntry {
  const char* family;  // "normal", "damping", "tangential"
  const char* keyword;
  int value;           // the enum value
  const char* source;  // thesis equation
  const char* doc;
};
const std::vector<LawEntry>& law_table();
std::vector<std::string> law_keywords(const std::string& family);
int law_value(const std::string& family, const std::string& keyword);  // InputError if unknown

struct ContactLaws {
  NormalLaw normal = NormalLaw::Hertz;
  DampingLaw damping = DampingLaw::Nonlinear;
  TangentialLaw tangential = TangentialLaw::Viscous;
  double k = 9425;          // linear spring constant (N/m), Table 2.1
  double kt = 9425;         // static-friction tangential spring (N/m), eq. 2.8 uses k
  double E = 1.5e7;         // Young's modulus (Pa), Table 2.1
  double nu = 0.25;         // Poisson's ratio
  double e = 0.95;          // requested restitution
  double e_velocity = 0.1;  // reference impact speed for the speed-dependent combinations (m/s)
  double mu = 0.5;          // particle-particle friction
  double mu_wall = 0.5;     // particle-left-wall friction
  double lambda = 10;       // viscous friction coefficient (kg/s), Table 2.1
  bool viscous_implicit = true;
  double damping_coef = 0;  // calibrated zeta (linear) or c (non-linear)
  double Estar() const { return E / (2.0 * (1.0 - nu * nu)); }
};

// ---- stateless kernels (a unit test calls them directly) ----

// Elastic normal force magnitude (repulsive > 0) at overlap delta > 0.
inline double normal_elastic(NormalLaw law, double delta, double k, double Estar, double rstar) {
  return law == NormalLaw::Linear ? k * delta : (4.0 / 3.0) * Estar * std::sqrt(rstar * delta) * delta;
}

// Damping coefficient eta (kg/s) so that F_d = -eta v_n, in two factors: the part fixed by the
// pair (a contact list stores it per entry), then eta from it at overlap delta. Split so that the
// stored form gives the same bits as the whole expression.
inline double damping_pair_factor(DampingLaw law, double coef, double meff, double k, double Estar) {
  return law == DampingLaw::Linear ? 2.0 * coef * std::sqrt(meff * k) : 6.0 * meff * Estar;
}
inline double damping_eta_at(DampingLaw law, double coef, double pair_factor, double rstar, double delta) {
  return law == DampingLaw::Linear ? pair_factor : coef * std::sqrt(pair_factor * std::sqrt(rstar * delta));
}
inline double damping_eta(DampingLaw law, double coef, double meff, double k, double Estar, double rstar, double delta) {
  return damping_eta_at(law, coef, damping_pair_factor(law, coef, meff, k, Estar), rstar, delta);
}

// Viscous friction (eq. 2.7), signed along the tangent, opposing v_t. With `lambda_eff` the
// caller may pass the backward-Euler coefficient lambda / (1 + lambda dt / m_t): Table 2.1's
// lambda = 10 kg/s gives lambda dt / m_t ~ 80 at dt = 5 us, where the explicit update overshoots
// and feeds energy into the contact until the Coulomb cap limits it.
inline double viscous_friction(double vt, double fn_abs, double mu, double lambda_eff) {
  const double cap = mu * fn_abs, visc = lambda_eff * std::fabs(vt);
  const double f = visc < cap ? visc : cap;  // a select: std::fmin is a library call (NaN rules)
  return -std::copysign(f, vt);
}

// The viscous coefficient a contact uses: lambda, or its backward-Euler form with the effective
// tangential mass of a sphere contact with rolling, 1/m_t = sum (1/m + r^2/I) = 3.5 sum 1/m.
inline double viscous_lambda_eff(const ContactLaws& L, double inv_m_sum, double dt) {
  return L.viscous_implicit ? L.lambda / (1.0 + L.lambda * dt * 3.5 * inv_m_sum) : L.lambda;
}

// Static friction (eqs. 2.8-2.9): the spring xi (tangential displacement since first touch, kept
// as a scalar along the current tangent, so it stays tangent as the contact rotates) grows with
// v_t dt; when k_t |xi| exceeds mu |F_n| the contact slips and xi is reset onto the Coulomb cone.
inline double static_friction(double& xi, double vt, double dt, double fn_abs, double mu, double kt) {
  xi += vt * dt;
  const double cap = mu * fn_abs;
  double f = -kt * xi;
  if (std::fabs(f) > cap) {
    f = -std::copysign(cap, xi);
    xi = -f / kt;
  }
  return f;
}

// The 3D forms (thesis §2.6): the tangential relative velocity vt is a vector in the contact
// plane. Viscous friction opposes it with magnitude min(mu |F_n|, lambda |vt|) (eq. 2.7 per
// direction of slip); in the plane of a 2D run this is the scalar law above.
inline void viscous_friction_vec(const double vt[3], double fn_abs, double mu, double lambda_eff, double f[3]) {
  const double v = std::sqrt(vt[0] * vt[0] + vt[1] * vt[1] + vt[2] * vt[2]);
  const double cap = mu * fn_abs, visc = lambda_eff * v;
  const double mag = visc < cap ? visc : cap;
  const double s = v > 0.0 ? -mag / v : 0.0;
  for (int a = 0; a < 3; ++a) f[a] = s * vt[a];
}

// Static friction with a vector spring xi (eqs. 2.8-2.9 in 3D, as in Cundall & Strack 1979 and
// LAMMPS' granular "mindlin"/"linear_history" models): with the contact normal n given, xi is
// first turned into the current tangent plane keeping its length (the contact rotates; a flat
// wall passes n = nullptr, its plane never turns), then grows by vt dt; past the Coulomb cap
// mu |F_n| the contact slips and xi is set back onto the cone.
inline void static_friction_vec(double xi[3], const double vt[3], const double* n, double dt, double fn_abs, double mu,
                                double kt, double f[3]) {
  if (n) {
    const double len2 = xi[0] * xi[0] + xi[1] * xi[1] + xi[2] * xi[2];
    const double xn = xi[0] * n[0] + xi[1] * n[1] + xi[2] * n[2];
    for (int a = 0; a < 3; ++a) xi[a] -= xn * n[a];
    const double p2 = xi[0] * xi[0] + xi[1] * xi[1] + xi[2] * xi[2];
    if (p2 > 0.0) {
      const double scale = std::sqrt(len2 / p2);
      for (int a = 0; a < 3; ++a) xi[a] *= scale;
    }
  }
  for (int a = 0; a < 3; ++a) {
    xi[a] += vt[a] * dt;
    f[a] = -kt * xi[a];
  }
  const double fm = std::sqrt(f[0] * f[0] + f[1] * f[1] + f[2] * f[2]), cap = mu * fn_abs;
  if (fm > cap) {
    const double s = cap / fm;
    for (int a = 0; a < 3; ++a) {
      f[a] *= s;
      xi[a] = -f[a] / kt;
    }
  }
}

// Head-on collision of a pair (reduced mass meff, reduced radius rstar) at approach speed v,
// integrated accurately: restitution e and contact duration.
struct CollisionResult { double e, duration; };
CollisionResult collide_ode(const ContactLaws& laws, double coef, double meff, double rstar, double v);
// Damping coefficient giving laws.e for the pair (meff, rstar) at laws.e_velocity.
double calibrate_damping(const ContactLaws& laws, double meff, double rstar);

// Hertz elastic collision time 2.87 (m*^2 / (r* E*^2 v))^{1/5} (Landau-Lifshitz; Johnson §11).
inline double hertz_contact_time(double meff, double rstar, double Estar, double v) {
  return 2.87 * std::pow(meff * meff / (rstar * Estar * Estar * v), 0.2);
}

// Rayleigh time, the stability bound on dt of §2.5.2: T_R = pi r sqrt(rho / G) / (0.1631 nu + 0.8766),
// G = E / (2 (1 + nu)) (Li et al.; thesis ref. [45, 54]). Slip in eq. 2.13: it prints the diameter d where
// the radius belongs; with the radius Table 2.1 gives the quoted T_R = 4.84e-5 s (with d: 9.7e-5 s).
inline double rayleigh_time(double radius, double nu, double rho, double E) {
  const double G = E / (2.0 * (1.0 + nu));
  return 3.14159265358979323846 * radius * std::sqrt(rho / G) / (0.1631 * nu + 0.8766);
}

}  // namespace magpile::dem
