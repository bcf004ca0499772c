// The guide of docs/continuum.md, "Adding a rheology or an integrator", kept honest: a flow law defined
// here only (not in continuum/ nor its registry) runs through every registered integrator and reproduces
// its closed-form steady profile; and the sweep slope of continuum/procedures.hpp is slipmodel's line fit,
// equal to the normal-equation slope to rounding.
#include <catch2/catch.hpp>

#include <cmath>
#include <memory>
#include <numbers>

#include <mpi.h>

#include "continuum/flow_solver.hpp"
#include "continuum/integrator.hpp"
#include "continuum/procedures.hpp"
#include "continuum/rheology.hpp"

using namespace magpile;
using namespace magpile::continuum;

namespace {

// Pressure-dependent Bingham plastic (Drucker-Prager yield with a constant plastic viscosity eta; the
// viscoplastic limit of e.g. Ancey, J. Non-Newton. Fluid Mech. 142, 4 (2007)):
//   gamma_dot = max(0, |tau| - mu_y p) / eta,   so   g = gamma_dot / mu = max(0, mu - mu_y) p / (eta mu).
// A local law: the LocalRheology base supplies the fluidity residual (g = g_loc) and the grid solve.
class BinghamRheology final : public LocalRheology {
 public:
  BinghamRheology(double mu_y, double eta) : mu_y_(mu_y), eta_(eta) {}
  std::string name() const override { return "bingham"; }
  double mu_s() const override { return mu_y_; }
  double local_fluidity(double mu, double p, double, double) const override {
    return mu > mu_y_ ? (mu - mu_y_) * p / (eta_ * mu) : 0.0;
  }
  RheologyPtr with_mu_s(double mu_s) const override { return std::make_shared<BinghamRheology>(mu_s, eta_); }

 private:
  double mu_y_, eta_;  // 1, Pa s
};

}  // namespace

// Closed form, no walls and no cohesion (p = sigma_n = k z cos a, tau = k z sin a, k = phi rho g, no slip at
// z = H): gamma_dot = C z with C = k (sin a - mu_y cos a) / eta, so v(z) = C (H^2 - z^2) / 2. On the grid the
// face shear rates are exact (g is linear in z) and the cell-to-cell sums are midpoint rules of a linear
// function, also exact, except the base half-cell's one-sided rule v_{N-1} = gamma_dot(H) dz / 2, which
// lowers every v_i by C dz^2 / 8 = v(0) / (4 N^2). Tolerance: 1e-6 v(0) about that discrete profile (the
// solver tolerances; the transient is gone), and 1 / (4 N^2) + 1e-6 of v(0) about the continuum closed form.
TEST_CASE("a rheology defined outside continuum/ reproduces its closed-form steady flow", "[continuum][extend]") {
  const double mu_y = 0.3, eta = 100.0;
  FlowSpec s;
  s.rheology = std::make_shared<BinghamRheology>(mu_y, eta);
  s.col.mu = mu_y;
  s.alpha0 = 25 * std::numbers::pi / 180;
  s.cells = 50;
  const double H = s.col.H, dz = s.dz(), a = s.alpha0;
  const double C = s.col.unit_stress() * (std::sin(a) - mu_y * std::cos(a)) / eta;
  const double v0 = C * H * H / 2;
  REQUIRE(v0 > 1e-3);  // it flows: tan a > mu_y
  for (const auto& integ : integrators()) {
    SolverOptions o;
    o.integrator = integ.name;
    o.t_end = 0.1;  // the slowest mode decays at (pi/2)^2 eta / (phi rho H^2) ~ 230 /s: e^-23 left
    o.outputs = 1;
    o.events = false;
    const auto r = run_flow(s, o);
    int rank = 0;
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    if (rank != 0) continue;
    INFO("integrator " << integ.name);
    const auto& v = r.v.back();
    for (int i = 0; i < s.cells; ++i) {
      const double z = s.z_cell(i), exact = C * (H * H - z * z) / 2;
      CHECK(std::fabs(v[i] - (exact - C * dz * dz / 8)) < 1e-6 * v0);
      CHECK(std::fabs(v[i] - exact) < (1.0 / (4.0 * s.cells * s.cells) + 1e-6) * v0);
    }
  }
  // The steady profile the CLI reports uses the same law.
  const auto st = steady_profile(s, a);
  for (int i = 0; i < s.cells; ++i) CHECK(st.v[i] == Approx(C * (H * H - st.z_cell[i] * st.z_cell[i]) / 2 - C * dz * dz / 8).epsilon(1e-12));
}

// The sweep's slope moved from its own normal-equation formula to slip::fit_line (QR); the two agree to
// rounding, a few units in the last place on d alpha/dR.
TEST_CASE("sweep slope: slipmodel's line fit, the normal-equation slope to rounding", "[continuum][extend]") {
  const std::vector<double> R{0, 2, 4, 6}, a{26.56505117707799, 27.59004391083508, 28.615364861107, 29.7};
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  const double n = static_cast<double>(R.size());
  for (std::size_t i = 0; i < R.size(); ++i) { sx += R[i]; sy += a[i]; sxx += R[i] * R[i]; sxy += R[i] * a[i]; }
  const double normal = (sxy - sx * sy / n) / (sxx - sx * sx / n);
  CHECK(sweep_slope(R, a) == Approx(normal).epsilon(1e-13));
  CHECK(sweep_slope({0, 2}, {26.5, 27.5}) == 0.5);   // two points: the secant
  CHECK(sweep_slope({1}, {26.5}) == 0.0);            // one point: no slope
  CHECK(std::isnan(sweep_slope({0, 2, 4}, {26.5, std::nan(""), 27.5})));  // an alpha_r that did not arrest
}
