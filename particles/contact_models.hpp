// The contact sub-models of thesis §2.3 as small evaluator types, one per law and slot:
//
//   slot        keyword    force                                            source
//   normal      linear     F_n = k delta                                    eq. 2.1
//               hertz      F_n = 4/3 E* sqrt(r*) delta^{3/2}                eqs. 2.3-2.5
//   damping     linear     F_d = -gamma v_n,  gamma = 2 zeta sqrt(m* k)     eq. 2.2
//               nonlinear  F_d = -c sqrt(6 m* E* sqrt(r* delta)) v_n        eq. 2.6 (slip: below)
//   tangential  viscous    F_t = -min(mu |F_n|, lambda |v_t|) sign(v_t)     eq. 2.7
//               static     F_t = -min(mu |F_n|, k_t |xi_t|) sign(xi_t)      eqs. 2.8-2.9
//
// Each evaluator is stateless (the static-friction spring xi is the contact's history, passed in
// and written back) and names its keyword, source and one-line doc in `info`. The registry is the
// three type lists at the end: the parameter choices, the parser and the pair loops read them, and
// `visit_laws` (contact_laws.hpp) instantiates the pair loops once per combination of the lists
// at compile time. Adding a law: docs/dem.md, "Adding a contact law".
//
// What each slot provides (the pair kernels of contact_pair_2d.hpp and contact_pair_3d.hpp call
// these and nothing else):
//   normal:     force(p, delta, rstar) > 0 repulsive; contact_time(p, meff, rstar, v) for the
//               collision integrator's step; time_scale(p, d, m) the stability scale of dt;
//               stiffness_key (its unit, its value: stiffness(p)), the parameter a user raises
//               when grains overlap too far.
//   damping:    pair_factor(p, coef, meff), the part fixed by the pair (a contact list stores it
//               per entry), then eta(coef, pair_factor, rstar, delta) with F_d = -eta v_n. Split so
//               that the stored form gives the same bits as the whole expression.
//   tangential: has_spring; force(xi, vt, p, fn_abs, mu, lambda_eff) along the tangent of a 2D
//               contact; force_vec(xi, vt, n, p, fn_abs, mu, lambda_eff, f) with vector vt in 3D.
#pragma once
#include <cmath>
#include <cstddef>
#include <numbers>
#include <type_traits>

namespace magpile::dem {

// A registry entry's text: the keyword users write and what it is.
struct LawInfo {
  const char* family;  // "normal", "damping", "tangential"
  const char* keyword;
  const char* source;  // thesis equation
  const char* doc;
};

// The numbers of the laws a kernel reads on every call (SI: N/m, Pa, -, -, N/m, s).
struct ContactParams {
  double k;     // linear spring constant
  double Es;    // effective modulus E* = E / (2 (1 - nu^2)) (eq. 2.4)
  double coef;  // calibrated damping coefficient: zeta (linear) or c (non-linear)
  double mu;    // particle-particle friction
  double kt;    // static-friction tangential spring
  double dt;    // time step
  double nu;    // Poisson's ratio (the Rayleigh time)
  double E;     // Young's modulus (the Rayleigh time)
  double density;  // grain density (the Rayleigh time)
  double mu_roll = 0;   // rolling friction coefficient (3D; 0: no rolling resistance)
  double eta_roll = 0;  // rolling viscous coefficient [N m s] of the rolling law's low-speed branch
};

// The stability scale of dt and the words that say what it is.
struct TimeScale {
  double seconds;
  const char* what;  // "the Rayleigh time (eq. 2.13)" or "the contact time pi sqrt(m*/k)"
};

// Hertz elastic collision time 2.87 (m*^2 / (r* E*^2 v))^{1/5} (Landau-Lifshitz; Johnson §11).
inline double hertz_contact_time(double meff, double rstar, double Estar, double v) {
  return 2.87 * std::pow(meff * meff / (rstar * Estar * Estar * v), 0.2);
}

// Rayleigh time, the stability bound on dt of §2.5.2: T_R = pi r sqrt(rho / G) / (0.1631 nu + 0.8766),
// G = E / (2 (1 + nu)) (Li et al.; thesis ref. [45, 54]). Slip in eq. 2.13: it prints the diameter d where
// the radius belongs; with the radius Table 2.1 gives the quoted T_R = 4.84e-5 s (with d: 9.7e-5 s).
inline double rayleigh_time(double radius, double nu, double rho, double E) {
  const double G = E / (2.0 * (1.0 + nu));
  return std::numbers::pi * radius * std::sqrt(rho / G) / (0.1631 * nu + 0.8766);
}

// ---- normal: the elastic force ----

// Linear spring (eq. 2.1).
struct LinearSpring {
  static constexpr LawInfo info{"normal", "linear", "eq. 2.1", "linear spring F = k delta"};
  static constexpr const char* stiffness_key = "contact.k";
  static constexpr const char* stiffness_unit = "N/m";
  static double stiffness(const ContactParams& p) { return p.k; }
  static double force(const ContactParams& p, double delta, double /*rstar*/) { return p.k * delta; }
  static double contact_time(const ContactParams& p, double meff, double /*rstar*/, double /*v*/) {
    return std::numbers::pi * std::sqrt(meff / p.k);
  }
  // Half the contact time of two grains of diameter d and mass m (m* = m / 2).
  static TimeScale time_scale(const ContactParams& p, double /*d*/, double m) {
    return {std::numbers::pi * std::sqrt(0.5 * m / p.k), "the contact time pi sqrt(m*/k)"};
  }
};

// Hertz (eqs. 2.3-2.5): E* for a pair of the same material is E / (2 (1 - nu^2)) (eq. 2.4); a flat
// wall of the same material has the same E* and r* = r (sphere on a half-space).
struct HertzSpring {
  static constexpr LawInfo info{"normal", "hertz", "eqs. 2.3-2.5", "Hertz F = 4/3 E* sqrt(r*) delta^1.5"};
  static constexpr const char* stiffness_key = "contact.E";
  static constexpr const char* stiffness_unit = "Pa";
  static double stiffness(const ContactParams& p) { return p.E; }
  static double force(const ContactParams& p, double delta, double rstar) {
    return (4.0 / 3.0) * p.Es * std::sqrt(rstar * delta) * delta;
  }
  static double contact_time(const ContactParams& p, double meff, double rstar, double v) {
    return hertz_contact_time(meff, rstar, p.Es, v);
  }
  static TimeScale time_scale(const ContactParams& p, double d, double /*m*/) {
    return {rayleigh_time(0.5 * d, p.nu, p.density, p.E), "the Rayleigh time (eq. 2.13)"};
  }
};

// ---- damping: F_d = -eta v_n ----

// Linear viscous damping (eq. 2.2), gamma = 2 zeta sqrt(m* k): with the linear spring the
// restitution is exp(-pi zeta / sqrt(1 - zeta^2)) for every pair (gamma scales with sqrt(m*)).
struct LinearDamping {
  static constexpr LawInfo info{"damping", "linear", "eq. 2.2", "linear viscous F = -gamma v_n"};
  static double pair_factor(const ContactParams& p, double coef, double meff) { return 2.0 * coef * std::sqrt(meff * p.k); }
  static double eta(double /*coef*/, double pair_factor, double /*rstar*/, double /*delta*/) { return pair_factor; }
};

// Non-linear damping (eq. 2.6, Tsuji et al. 1992). Slip in eq. 2.6: the typeset text has
// (6 M* E* sqrt(r* delta))^{-1/2}. With that exponent c would carry units and the damping would
// diverge as delta -> 0. With exponent +1/2 the bracket has units (kg/s)^2, c is dimensionless,
// the force vanishes at first touch (the point of §2.4's Zhang-Whiten discussion) and, with the
// Hertz spring, the restitution is independent of impact speed. We use +1/2.
struct NonlinearDamping {
  static constexpr LawInfo info{"damping", "nonlinear", "eq. 2.6", "F = -c sqrt(6 m* E* sqrt(r* delta)) v_n"};
  static double pair_factor(const ContactParams& p, double /*coef*/, double meff) { return 6.0 * meff * p.Es; }
  static double eta(double coef, double pair_factor, double rstar, double delta) {
    return coef * std::sqrt(pair_factor * std::sqrt(rstar * delta));
  }
};

// ---- tangential: friction ----

// Viscous friction (eq. 2.7), opposing v_t. The caller passes `lambda_eff`, lambda or its
// backward-Euler form lambda / (1 + lambda dt / m_t) (viscous_lambda_eff, contact_laws.hpp):
// Table 2.1's lambda = 10 kg/s gives lambda dt / m_t ~ 80 at dt = 5 us, where the explicit update
// overshoots and feeds energy into the contact until the Coulomb cap limits it.
struct ViscousFriction {
  static constexpr LawInfo info{"tangential", "viscous", "eq. 2.7", "viscous friction capped at Coulomb"};
  static constexpr bool has_spring = false;
  static double force(double& /*xi*/, double vt, const ContactParams& /*p*/, double fn_abs, double mu, double lambda_eff) {
    const double cap = mu * fn_abs, visc = lambda_eff * std::fabs(vt);
    const double f = visc < cap ? visc : cap;  // a select: std::fmin is a library call (NaN rules)
    return -std::copysign(f, vt);
  }
  // 3D (§2.6): magnitude min(mu |F_n|, lambda |vt|) against the vector slip velocity vt; in the
  // plane of a 2D run this is the scalar law above.
  static void force_vec(double* /*xi*/, const double vt[3], const double* /*n*/, const ContactParams& /*p*/,
                        double fn_abs, double mu, double lambda_eff, double f[3]) {
    const double v = std::sqrt(vt[0] * vt[0] + vt[1] * vt[1] + vt[2] * vt[2]);
    const double cap = mu * fn_abs, visc = lambda_eff * v;
    const double mag = visc < cap ? visc : cap;
    // -mag / v, and 0 at v = 0 (where mag = 0 too), with no branch a division could sit in: the divisor is
    // v, or 1 where v = 0, by arithmetic on the comparison. A select (of the quotient, or of the divisor,
    // which GCC turns back into a conditional division) leaves a division that may trap in one branch, and
    // GCC then keeps the 3D terms' loop scalar on every target without masked division (AVX2, SSE4).
    const double s = -mag / (v + static_cast<double>(v == 0.0));
    for (int a = 0; a < 3; ++a) f[a] = s * vt[a];
  }
};

// Static friction (eqs. 2.8-2.9): the spring xi (tangential displacement since first touch, kept
// as a scalar along the current tangent, so it stays tangent as the contact rotates) grows with
// v_t dt; when k_t |xi| exceeds mu |F_n| the contact slips and xi is reset onto the Coulomb cone.
struct StaticFriction {
  static constexpr LawInfo info{"tangential", "static", "eqs. 2.8-2.9", "tangential spring capped at Coulomb"};
  static constexpr bool has_spring = true;
  static double force(double& xi, double vt, const ContactParams& p, double fn_abs, double mu, double /*lambda_eff*/) {
    xi += vt * p.dt;
    const double cap = mu * fn_abs;
    double f = -p.kt * xi;
    if (std::fabs(f) > cap) {
      f = -std::copysign(cap, xi);
      xi = -f / p.kt;
    }
    return f;
  }
  // The vector spring in 3D (as in Cundall & Strack 1979 and LAMMPS' granular "mindlin" /
  // "linear_history"): with the contact normal n given, xi is first turned into the current
  // tangent plane keeping its length (the contact rotates; a flat wall passes n = nullptr, its
  // plane never turns), then grows by vt dt; past the Coulomb cap it is set back onto the cone.
  static void force_vec(double* xi, const double vt[3], const double* n, const ContactParams& p, double fn_abs,
                        double mu, double /*lambda_eff*/, double f[3]) {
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
      xi[a] += vt[a] * p.dt;
      f[a] = -p.kt * xi[a];
    }
    const double fm = std::sqrt(f[0] * f[0] + f[1] * f[1] + f[2] * f[2]), cap = mu * fn_abs;
    if (fm > cap) {
      const double s = cap / fm;
      for (int a = 0; a < 3; ++a) {
        f[a] *= s;
        xi[a] = -f[a] / p.kt;
      }
    }
  }
};

// ---- rolling resistance (3D): a fourth slot, off unless contact.mu_roll > 0 ----
//
// A sphere rolling on others dissipates nothing through the laws above (its contact point does not slide),
// so a bed whose surface grains are nudged by the non-central dipole forces never comes to rest: they roll.
// Rolling resistance models the contact's finite size (Ai, Chen, Rotter & Ooi, Powder Technol. 206, 269
// (2011), their model A with a viscous low-speed branch; Zhou et al., Physica A 269, 536 (1999)): a torque
// against the relative angular velocity w_r = w_i - w_j,
//   M_r = -min(eta_r |w_r|, mu_r r* |F_n|) w_r / |w_r|   on i, and -M_r on j,
// capped at the rolling friction mu_r r* |F_n| as Coulomb friction caps F_t, and viscous below
// |w_r| = mu_r r* |F_n| / eta_r so that it relaxes to rest instead of chattering. It resists the twist
// about n as well as the rolling (one law for both, where LAMMPS's granular pair style has a rolling and a
// twisting slot): without the twist part a surface grain on one support keeps spinning about the vertical
// (a W = 3 d bed at R = 2 kept one grain at 79 rad/s, the rest of it at rest).
struct NoRolling {
  static constexpr bool enabled = false;
};
struct RollingResistance {
  static constexpr bool enabled = true;
  // wr: w_i - w_j; M: the torque on i.
  static void torque(const double wr[3], double rstar, double fn_abs, const ContactParams& p, double M[3]) {
    const double w = std::sqrt(wr[0] * wr[0] + wr[1] * wr[1] + wr[2] * wr[2]);
    const double cap = p.mu_roll * rstar * fn_abs;
    // min(eta |w|, cap) / |w| without dividing by zero: eta where eta |w| <= cap.
    const double s = p.eta_roll * w <= cap ? p.eta_roll : cap / w;
    for (int k = 0; k < 3; ++k) M[k] = -s * wr[k];
  }
};

// ---- the registry ----

template <class... Models>
struct ModelList {
  static constexpr std::size_t size = sizeof...(Models);
};

using NormalModels = ModelList<LinearSpring, HertzSpring>;
using DampingModels = ModelList<LinearDamping, NonlinearDamping>;
using TangentialModels = ModelList<ViscousFriction, StaticFriction>;

// The position of model M in a list (its run-time selection value); -1 if absent.
template <class M, class List>
struct IndexIn;
template <class M, class... Ms>
struct IndexIn<M, ModelList<Ms...>> {
  static constexpr int value = [] {
    int i = 0, found = -1;
    ((std::is_same_v<M, Ms> ? (found = found < 0 ? i : found, ++i) : ++i), ...);
    return found;
  }();
};
template <class M, class List>
inline constexpr int index_in = IndexIn<M, List>::value;

}  // namespace magpile::dem
