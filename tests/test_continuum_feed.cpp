// Feeding the continuum column (continuum/feeding.hpp): mass added on top raises H (and the heap's slope)
// until the static Mohr-Coulomb margin fails; the avalanche's flux out lowers H until the column arrests;
// the feed rebuilds the lost height: stick-slip cycles. Closed forms: the first failure at H* with
// tan a* = mu + c / (phi rho g H* cos a*), H* = lever tan a*, at t* = (H* - H0) / feed_rate; each later
// cycle loads for (H_m - H_r) / feed_rate; alpha_m > alpha_r. Tolerances: the elastic stress of the
// column follows the load with the lag of a damped oscillator driven by a ramp, 2 zeta / w_1 = t_d (event
// times carry 3 t_d, the allowance of the tilt test in test_continuum_flow.cpp); and the column's elastic
// shear, u(z) = phi rho g sin a (H^2 - z^2) / (2 G), carries the volume int u dz = phi rho g sin a H^3 / (3 G)
// out of the column while it loads, which lowers H by that over the upstream area (at most
// elastic_export(H*)) and delays the failure by elastic_export / feed_rate.
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>

#include "continuum/continuum_params.hpp"
#include "continuum/feeding.hpp"
#include "core/common_params.hpp"
#include "core/errors.hpp"
#include "core/params.hpp"
#include "test_continuum_util.hpp"

using namespace magpile;
using namespace magpile::continuum;

namespace {
using magpile::continuum::testing::schema;
Params params(std::vector<std::string> sets) {
  std::vector<std::string> base{"magnet.R=2", "continuum.alpha=20", "continuum.height=10e-3", "continuum.feed_rate=2e-4",
                                "continuum.static_hold=true", "continuum.cells=30"};
  base.insert(base.end(), sets.begin(), sets.end());
  return Params::resolve(schema(), std::nullopt, std::nullopt, base);
}
double elastic_export(const FlowSpec& s, double H) {
  return s.col.unit_stress() * std::sin(s.alpha_at(0, H)) * H * H * H / (3 * s.modulus * s.feed_upstream);
}
SolverOptions options(double t_end) {
  SolverOptions o;
  o.t_end = t_end;
  o.outputs = 2;
  return o;
}
}  // namespace

TEST_CASE("feed geometry: the column stands H0 / tan a0 from the foot, upstream area per unit height", "[continuum]") {
  const auto g = feed_geometry(10e-3, 20 * std::numbers::pi / 180, 40e-3);
  CHECK(g.lever == Approx(10e-3 / std::tan(20 * std::numbers::pi / 180)).epsilon(1e-14));
  const double xc = 40e-3 - g.lever;  // area tan a (L xc - xc^2/2) over H = lever tan a
  CHECK(g.upstream * g.lever == Approx(40e-3 * xc - 0.5 * xc * xc).epsilon(1e-12));
  CHECK_THROWS_WITH(feed_geometry(30e-3, 20 * std::numbers::pi / 180, 40e-3), Catch::Contains("container.length"));
  CHECK_THROWS_WITH(flow_from_params(params({"continuum.tilt_rate=1"})), Catch::Contains("continuum.tilt_rate"));
  CHECK_THROWS_WITH(flow_from_params(params({"continuum.height=20e-3"})), Catch::Contains("container.length"));
  CHECK_THROWS_AS(params({"continuum.feed_rate=-1e-3"}), InputError);
}

TEST_CASE("a fed column fails first at the closed-form height H*, at the base", "[continuum]") {
  const auto spec = flow_from_params(params({}));
  const double c = spec.hold.cohesion.c0, mu = spec.hold.mu;  // friction.mu = 0.5 and its magnetic cohesion
  const auto star = feed_failure_point(mu, c, spec.hold.unit_stress(), spec.feed_lever);
  CHECK(std::tan(star.alpha) == Approx(mu + c / (spec.hold.unit_stress() * star.height * std::cos(star.alpha))).epsilon(1e-12));
  const double t_star = (star.height - spec.col.H) / spec.feed_rate;
  const double td = spec.at_height(star.height).damping_time(), dH = elastic_export(spec, star.height);
  const auto r = run_flow(spec, options(t_star + 0.05));
  REQUIRE(!r.events.empty());
  const Event& e = r.events.front();
  CHECK(e.kind == "failure_onset");
  CHECK(e.t == Approx(t_star).margin(3 * td + dH / spec.feed_rate));
  CHECK(e.height == Approx(star.height).margin(3 * td * spec.feed_rate + dH));
  CHECK(e.alpha == Approx(star.alpha).margin((3 * td * spec.feed_rate + dH) / spec.feed_lever));
  CHECK(std::fabs(e.depth - e.height) < 1e-12 * e.height);  // load-independent cohesion: failure at the base
  // While loading nothing flows: H rose at the feed rate, less the elastic export.
  CHECK(r.height[1] <= spec.col.H + spec.feed_rate * r.times[1]);
  CHECK(r.height[1] == Approx(spec.col.H + spec.feed_rate * r.times[1]).margin(elastic_export(spec, r.height[1])));
}

TEST_CASE("a foot above the floor: lever (H0 - h_f) / tan a0, the same upstream area per height, the first failure at its H*", "[continuum]") {
  const double a0 = 20 * std::numbers::pi / 180, foot = 3e-3;
  const auto g = feed_geometry(10e-3, a0, 40e-3, foot);
  CHECK(g.lever == Approx(7e-3 / std::tan(a0)).epsilon(1e-14));
  const double xc = 40e-3 - g.lever;  // d/dH of h_f xc + tan a (L xc - xc^2/2), tan a = (H - h_f) / lever
  CHECK(g.upstream * g.lever == Approx(40e-3 * xc - 0.5 * xc * xc).epsilon(1e-12));
  CHECK_THROWS_WITH(feed_geometry(10e-3, a0, 40e-3, 10e-3), Catch::Contains("continuum.foot_height"));
  // Without cohesion the margin fails at tan a = mu whatever the foot: H* = h_f + lever mu.
  const auto flat = feed_failure_point(0.5, 0.0, 4e4, g.lever, foot);
  CHECK(flat.height == Approx(foot + 0.5 * g.lever).epsilon(1e-14));
  // With the foot the heap grows less per degree (H = h_f + lever tan a against H0 tan a / tan a0 from the floor):
  // at each steeper angle it is shorter, its cohesion counts for more, and it fails steeper.
  const auto spec = flow_from_params(params({"continuum.foot_height=3e-3"}));
  REQUIRE(spec.feed_foot == foot);
  CHECK(spec.alpha_at(0, spec.col.H) == Approx(a0).epsilon(1e-12));
  const double c = spec.hold.cohesion.c0, mu = spec.hold.mu;
  const auto star = feed_failure_point(mu, c, spec.hold.unit_stress(), spec.feed_lever, foot);
  CHECK(std::tan(star.alpha) == Approx(mu + c / (spec.hold.unit_stress() * star.height * std::cos(star.alpha))).epsilon(1e-12));
  CHECK(star.height == Approx(foot + spec.feed_lever * std::tan(star.alpha)).epsilon(1e-14));
  const auto no_foot = feed_failure_point(mu, c, spec.hold.unit_stress(), spec.feed_lever + foot / std::tan(a0));
  CHECK(star.alpha > no_foot.alpha);
  const double t_star = (star.height - spec.col.H) / spec.feed_rate;
  const double td = spec.at_height(star.height).damping_time(), dH = elastic_export(spec, star.height);
  const auto r = run_flow(spec, options(t_star + 0.05));
  REQUIRE(!r.events.empty());
  CHECK(r.events.front().kind == "failure_onset");
  CHECK(r.events.front().t == Approx(t_star).margin(3 * td + dH / spec.feed_rate));
  CHECK(r.events.front().height == Approx(star.height).margin(3 * td * spec.feed_rate + dH));
}

TEST_CASE("stick-slip cycles: alpha_m > alpha_r, loading time = rebuilt height / feed rate", "[continuum]") {
  const auto spec = flow_from_params(params({}));
  const auto star = feed_failure_point(spec.hold.mu, spec.hold.cohesion.c0, spec.hold.unit_stress(), spec.feed_lever);
  const double td = spec.at_height(star.height).damping_time(), dH = elastic_export(spec, star.height);
  const auto r = run_flow(spec, options(46.0));
  const auto cycles = stick_slip_cycles(r.events);
  REQUIRE(cycles.size() >= 2);
  for (std::size_t k = 0; k < cycles.size(); ++k) {
    const auto& cy = cycles[k];
    INFO("cycle " << k);
    CHECK(cy.alpha_m > cy.alpha_r + 1 * std::numbers::pi / 180);  // the mu = 0.5 / mu_s = 0.38 hysteresis
    CHECK(cy.height_m > cy.height_r);
    CHECK(cy.duration > 0);
    // Every cycle fails at the same point: it depends on the heap's geometry only.
    CHECK(cy.height_m == Approx(star.height).margin(3 * td * spec.feed_rate + dH));
    if (k > 0)
      CHECK(cy.loading_time == Approx((cy.height_m - cycles[k - 1].height_r) / spec.feed_rate).margin(3 * td + dH / spec.feed_rate));
  }
}

TEST_CASE("a fed column: the same first cycle on every number of MPI ranks", "[continuum][mpi]") {
  // Checked against the closed form, so 1 and 2 ranks (CTest continuum_mpi2) meet the same tolerance.
  const auto spec = flow_from_params(params({}));
  const auto star = feed_failure_point(spec.hold.mu, spec.hold.cohesion.c0, spec.hold.unit_stress(), spec.feed_lever);
  const double td = spec.at_height(star.height).damping_time(), dH = elastic_export(spec, star.height);
  const double t_star = (star.height - spec.col.H) / spec.feed_rate;
  const auto r = run_flow(spec, options(t_star + 0.5));
  const auto cycles = stick_slip_cycles(r.events);
  REQUIRE(cycles.size() == 1);
  CHECK(cycles[0].t_fail == Approx(t_star).margin(3 * td + dH / spec.feed_rate));
  CHECK(cycles[0].alpha_r < cycles[0].alpha_m);
}
