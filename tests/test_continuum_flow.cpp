// Dynamic continuum column (continuum/flow_*.hpp): steady Bagnold flow of the local mu(I) law, grid
// convergence at the documented order, the nonlocal creep decay length xi = A d / sqrt(mu_s - mu),
// SUNDIALS integrators relaxing to the steady state (counters in ranges), root-found event times
// against the closed form, and the same answer on any number of MPI ranks ("[mpi]", also run on 2 ranks
// by CTest).
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>
#include <string>

#include <boost/math/quadrature/gauss_kronrod.hpp>
#include <mpi.h>

#include "continuum/flow_solver.hpp"
#include "continuum/rheology_mui.hpp"
#include "continuum/rheology_nonlocal.hpp"
#include "core/errors.hpp"
#include "core/units.hpp"

using namespace magpile;
using namespace magpile::continuum;

namespace {
const slip::MuIConstants kMuI;             // Jop et al.'s glass beads, the mu(I) law's defaults
const slip::FluidityConstants kFluidity;  // Henann & Kamrin's, the default FlowSpec's law

FlowSpec mui_column(double H_d, int cells, double c0 = 0) {
  FlowSpec s;
  s.rheology = std::make_shared<MuIRheology>(kMuI);
  s.col.H = H_d * s.col.d;
  s.col.mu = kMuI.mu_s;
  s.col.cohesion = slip::affine_law(c0, 0.0);
  s.alpha0 = 25 * kRadPerDeg;
  s.cells = cells;
  return s;
}

// Steady v(z) = int_z^H gamma_dot, gamma_dot = I(mu) sqrt(p / rho) / d, by Gauss-Kronrod quadrature
// between consecutive cell centres (split at the yield depth, where gamma_dot has a kink), summed up from the base.
std::vector<double> reference_velocity(const FlowSpec& s, const std::vector<double>& z) {
  auto gd = [&](double x) {
    const double p = s.pressure(x, s.alpha0);
    const double mu = s.col.shear(x, s.alpha0) / p;
    return slip::inertial_number(kMuI, mu) * std::sqrt(p / s.col.rho) / s.col.d;
  };
  const double k = s.col.unit_stress(), c = s.col.cohesion.c0 / kMuI.mu_s;
  const double zy = c / (k * (std::sin(s.alpha0) - kMuI.mu_s * std::cos(s.alpha0)));
  using GK = boost::math::quadrature::gauss_kronrod<double, 31>;
  auto integral = [&](double a, double b) {
    if (zy > a && zy < b) return GK::integrate(gd, a, zy, 10, 1e-14) + GK::integrate(gd, zy, b, 10, 1e-14);
    return GK::integrate(gd, a, b, 10, 1e-14);
  };
  std::vector<double> v(z.size());
  double above = s.col.H;
  double acc = 0;
  for (std::size_t i = z.size(); i-- > 0;) {
    acc += integral(z[i], above);
    above = z[i];
    v[i] = acc;
  }
  return v;
}

double max_rel_error(const FlowSpec& s) {
  const auto pr = steady_profile(s, s.alpha0);
  std::vector<double> z = pr.z_cell;
  z.insert(z.begin(), 0.0);
  const auto ref = reference_velocity(s, z);
  double e = 0;
  for (int i = 0; i < s.cells; ++i) e = std::max(e, std::fabs(pr.v[i] - ref[i + 1]) / ref[0]);
  return e;
}
}  // namespace

TEST_CASE("steady mu(I) flow on an incline is the Bagnold profile", "[continuum]") {
  const FlowSpec s = mui_column(10, 400);
  const auto pr = steady_profile(s, s.alpha0);
  const double I = slip::inertial_number(kMuI, std::tan(s.alpha0));
  const double k = 2.0 / 3.0 * I / s.col.d * std::sqrt(s.col.phi * s.col.g * std::cos(s.alpha0));
  for (int i = 0; i < s.cells; i += 37) {
    const double z = pr.z_cell[i];
    CHECK(pr.v[i] == Approx(k * (std::pow(s.col.H, 1.5) - std::pow(z, 1.5))).epsilon(2e-3));
  }
  // I is uniform: mu = tan(alpha) at every depth.
  CHECK(slip::mu_of_I(kMuI, I) == Approx(std::tan(s.alpha0)).epsilon(1e-12));
}

TEST_CASE("grid convergence: O(dz^2) with cohesion, O(dz^1.5) for cohesionless Bagnold flow", "[continuum]") {
  auto order = [](double c0) {
    const double e1 = max_rel_error(mui_column(10, 40, c0));
    const double e2 = max_rel_error(mui_column(10, 80, c0));
    const double e3 = max_rel_error(mui_column(10, 160, c0));
    return std::make_pair(std::log2(e1 / e2), std::log2(e2 / e3));
  };
  const auto [p1, p2] = order(20.0);
  CHECK(p1 > 1.8);
  CHECK(p2 > 1.8);
  CHECK(p2 < 2.3);
  const auto [b1, b2] = order(0.0);
  CHECK(b2 > 1.35);
  CHECK(b2 < 1.7);
  (void)b1;
}

TEST_CASE("nonlocal creep decays over xi = A d / sqrt(mu_s - mu)", "[continuum]") {
  const slip::FluidityConstants k;
  const double d = 1e-3, dz = d / 10;
  const int n = 400;  // 40 d
  const double mu2 = k.mu_s - std::pow(k.A / 1.5, 2);  // xi = 1.5 d below the flowing layer
  std::vector<double> mu(n), p(n, 100.0), z(n);
  for (int i = 0; i < n; ++i) {
    z[i] = (i + 0.5) * dz;
    mu[i] = z[i] < 5 * d ? 0.5 : mu2;
  }
  const auto g = solve_fluidity(k, d, 2500, dz, mu, p);
  std::vector<double> zz, lg;
  for (int i = 0; i < n; ++i)
    if (z[i] > 10 * d && z[i] < 25 * d) { zz.push_back(z[i]); lg.push_back(g[i]); }
  const auto fit = fit_decay_length(zz, lg, 1.0);
  REQUIRE(fit.ok);
  CHECK(fit.lambda == Approx(slip::cooperativity_length(k, mu2, d)).epsilon(1e-3));
  CHECK(fit.lambda == Approx(1.5 * d).epsilon(1e-3));
  CHECK(fit.r2 > 0.999999);
}

TEST_CASE("SUNDIALS integrators relax to the steady profile", "[continuum]") {
  const FlowSpec s = mui_column(8, 32);
  const auto st = steady_profile(s, s.alpha0);
  for (const char* integ : {"ida", "cvode", "arkode"}) {
    SolverOptions o;
    o.integrator = integ;
    o.t_end = 3.0;
    o.outputs = 2;
    o.events = false;
    const auto r = run_flow(s, o);
    int rank = 0;
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    if (rank == 0) {
      INFO(integ);
      const auto& v = r.v.back();
      for (int i = 0; i < s.cells; i += 5) CHECK(v[i] == Approx(st.v[i]).epsilon(1e-3).margin(1e-6));
      const auto& k = r.stats;
      CHECK(k.steps > 20);
      CHECK(k.steps < 20000);
      // Newton iterations per step: ~1-2 for the multistep methods, ~2 per stage for the 4-stage ESDIRK.
      const long stages = std::string(integ) == "arkode" ? 4 : 1;
      CHECK(k.nonlin_iters >= k.steps);
      CHECK(k.nonlin_iters < 6 * stages * k.steps);
      // Krylov iterations per Newton iteration: ~1 with a fresh exact preconditioner (one rank); a few
      // when the integrator reuses it for several steps.
      CHECK(k.lin_iters <= 4 * k.nonlin_iters);
      CHECK(k.err_test_fails < k.steps / 5);
      CHECK(k.prec_evals >= 1);
      CHECK(k.prec_evals <= k.steps);
    }
  }
}

TEST_CASE("failure onset under a slow tilt at the closed-form time and depth", "[continuum]") {
  FlowSpec s;  // nonlocal fluidity, magnetic cohesion R = 2
  s.col.mu = kFluidity.mu_s;
  s.col.cohesion = slip::magnetic_law(kFluidity.mu_s, 2.0, 0.4, s.col.phi, s.col.rho, s.col.g, s.col.d);
  s.cells = 40;
  s.alpha0 = 20 * kRadPerDeg;
  s.tilt_rate = 10 * kRadPerDeg;
  ColumnSpec yield = s.col;  // min_depth = 0: the dynamic margin is tested on every face
  const double ay = max_stable_angle(yield).alpha_max;
  const double t_star = (ay - s.alpha0) / s.tilt_rate;
  SolverOptions o;
  o.t_end = t_star + 0.05;
  o.outputs = 2;
  const auto r = run_flow(s, o);
  const Event* onset = nullptr;
  const Event* front = nullptr;
  for (const auto& e : r.events) {
    if (e.kind == "failure_onset" && !onset) onset = &e;
    if (e.kind == "front_yield" && !front) front = &e;
  }
  REQUIRE(onset);
  CHECK(onset->t == Approx(t_star).margin(3 * s.damping_time() + 1e-3 * t_star));
  CHECK(onset->depth == Approx(s.col.H));  // load-independent cohesion: failure at the base
  CHECK(onset->alpha == Approx(ay).epsilon(1e-3));
  // The failure front then rises: the deepest layer boundary z = 19 d yields when z*(alpha) = 19 d.
  REQUIRE(front);
  const double zk = 19 * s.col.d;
  CHECK(front->depth == Approx(zk));
  double a = ay;
  for (int i = 0; i < 100; ++i) a = std::atan(kFluidity.mu_s + s.col.cohesion.c0 / (s.col.unit_stress() * std::cos(a) * zk));
  CHECK(front->alpha == Approx(a).epsilon(5e-3));
}

TEST_CASE("the same answer on every number of MPI ranks", "[continuum][mpi]") {
  // Compared with the serial steady profile, so 1 and 2 ranks agree to the same tolerance.
  const FlowSpec s = mui_column(8, 32);
  const auto st = steady_profile(s, s.alpha0);
  SolverOptions o;
  o.t_end = 3.0;
  o.outputs = 1;
  o.rtol = 1e-7;
  const auto r = run_flow(s, o);
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  if (rank == 0)
    for (int i = 0; i < s.cells; ++i) CHECK(r.v.back()[i] == Approx(st.v[i]).epsilon(2e-4).margin(1e-7));
}

TEST_CASE("flow: bad input is an InputError naming the field", "[continuum]") {
  FlowSpec s = mui_column(8, 1);
  CHECK_THROWS_WITH(validate(s), Catch::Contains("continuum.cells"));
  s = mui_column(8, 32);
  s.alpha0 = 90 * kRadPerDeg;
  CHECK_THROWS_WITH(validate(s), Catch::Contains("continuum.alpha"));
  SolverOptions o;
  o.rtol = 0;
  CHECK_THROWS_WITH(validate(o), Catch::Contains("continuum.rtol"));
  o.rtol = 1e-6;
  o.atol = -1;
  CHECK_THROWS_WITH(validate(o), Catch::Contains("continuum.atol"));
  o.atol = 1e-8;
  o.integrator = "euler";
  CHECK_THROWS_AS(validate(o), InputError);
}
