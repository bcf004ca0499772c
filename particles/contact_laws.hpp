// Contact laws of thesis §2.3: the parameter block, the run-time selection among the evaluators of
// contact_models.hpp, the keyword registry built from their type lists, and the restitution
// calibration.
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
//   * every other combination is calibrated the same numerical way at the reference impact speed
//     contact.e_velocity (their e depends on speed, as §2.4 notes for real grains).
#pragma once
#include <stdexcept>
#include <string>
#include <vector>

#include "particles/contact_models.hpp"

namespace magpile::dem {

// The registry: one entry per evaluator of the three lists, in list order.
struct LawEntry {
  LawInfo info;
  int value;  // the evaluator's position in its list: ContactLaws::normal / damping / tangential
};
const std::vector<LawEntry>& law_table();
std::vector<std::string> law_keywords(const std::string& family);
int law_value(const std::string& family, const std::string& keyword);  // InputError if unknown

struct ContactLaws {
  // The selected evaluators, as positions in NormalModels, DampingModels, TangentialModels.
  int normal = index_in<HertzSpring, NormalModels>;
  int damping = index_in<NonlinearDamping, DampingModels>;
  int tangential = index_in<ViscousFriction, TangentialModels>;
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
  double mu_roll = 0;       // rolling friction coefficient (3D; 0: none), contact_models.hpp
  double eta_roll = 0;      // its viscous low-speed coefficient [N m s]
  double Estar() const { return E / (2.0 * (1.0 - nu * nu)); }
  // Whether evaluator M is the one selected in its slot.
  template <class M>
  bool uses() const {
    if constexpr (index_in<M, NormalModels> >= 0) return normal == index_in<M, NormalModels>;
    else if constexpr (index_in<M, DampingModels> >= 0) return damping == index_in<M, DampingModels>;
    else return tangential == index_in<M, TangentialModels>;
  }
  // The numbers the kernels read (dt: the run's step; density: the grains', for the Rayleigh time).
  ContactParams params(double dt, double density) const {
    return {k, Estar(), damping_coef, mu, kt, dt, nu, E, density, mu_roll, eta_roll};
  }
};

namespace detail {
template <class List>
struct Pick;
template <class... Ms>
struct Pick<ModelList<Ms...>> {
  // f.template operator()<M>() for the M at position `index`.
  template <class F>
  static void call(int index, F&& f) {
    int i = 0;
    const bool found = ((i++ == index ? (f.template operator()<Ms>(), true) : false) || ...);
    if (!found) throw std::invalid_argument("contact law index out of range");
  }
};
}  // namespace detail

// Calls f.template operator()<N, D, T>() with the evaluators `laws` selects: every combination of
// the lists is compiled where this is called, so a new list entry joins every pair loop.
template <class F>
void visit_laws(const ContactLaws& laws, F&& f) {
  detail::Pick<NormalModels>::call(laws.normal, [&]<class N>() {
    detail::Pick<DampingModels>::call(laws.damping, [&]<class D>() {
      detail::Pick<TangentialModels>::call(laws.tangential, [&]<class T>() { f.template operator()<N, D, T>(); });
    });
  });
}

// Every combination of the lists, each once (tests, instantiation).
template <class F>
void for_each_law_combination(F&& f) {
  ContactLaws s;
  for (s.normal = 0; s.normal < int(NormalModels::size); ++s.normal)
    for (s.damping = 0; s.damping < int(DampingModels::size); ++s.damping)
      for (s.tangential = 0; s.tangential < int(TangentialModels::size); ++s.tangential) visit_laws(s, f);
}

// The viscous coefficient a contact uses: lambda, or its backward-Euler form with the effective
// tangential mass of a sphere contact with rolling, 1/m_t = sum (1/m + r^2/I) = 3.5 sum 1/m.
inline double viscous_lambda_eff(const ContactLaws& L, double inv_m_sum, double dt) {
  return L.viscous_implicit ? L.lambda / (1.0 + L.lambda * dt * 3.5 * inv_m_sum) : L.lambda;
}

// Head-on collision of a pair (reduced mass meff, reduced radius rstar) at approach speed v under
// normal law N and damping D, integrated accurately (RK4, ~4000 steps per contact time of N):
// restitution e and contact duration. A test can call it with a law of its own.
struct CollisionResult { double e, duration; };
template <class N, class D>
CollisionResult collide(const ContactParams& p, double coef, double meff, double rstar, double v) {
  auto accel = [&](double delta, double u) {
    const double dl = delta > 0 ? delta : 0.0;
    const double f = N::force(p, dl, rstar) + D::eta(coef, D::pair_factor(p, coef, meff), rstar, dl) * u;
    return -f / meff;
  };
  const double h = N::contact_time(p, meff, rstar, v) / 4000.0;
  double delta = 0, u = v, t = 0;
  for (int n = 0; n < 400000; ++n) {
    const double k1d = u, k1u = accel(delta, u);
    const double k2d = u + 0.5 * h * k1u, k2u = accel(delta + 0.5 * h * k1d, u + 0.5 * h * k1u);
    const double k3d = u + 0.5 * h * k2u, k3u = accel(delta + 0.5 * h * k2d, u + 0.5 * h * k2u);
    const double k4d = u + h * k3u, k4u = accel(delta + h * k3d, u + h * k3u);
    const double dn = delta + h / 6 * (k1d + 2 * k2d + 2 * k3d + k4d);
    const double un = u + h / 6 * (k1u + 2 * k2u + 2 * k3u + k4u);
    if (n > 0 && dn <= 0) {
      // Linear interpolation to delta = 0 for the exit speed and time.
      const double s = delta / (delta - dn);
      return {-(u + s * (un - u)) / v, t + s * h};
    }
    delta = dn;
    u = un;
    t += h;
  }
  return {0.0, t};  // overdamped: the overlap only creeps back to zero
}
// The same with the laws `laws` selects.
CollisionResult collide_ode(const ContactLaws& laws, double coef, double meff, double rstar, double v);
// Damping coefficient giving laws.e for the pair (meff, rstar) at laws.e_velocity.
double calibrate_damping(const ContactLaws& laws, double meff, double rstar);

}  // namespace magpile::dem
