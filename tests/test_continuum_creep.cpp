// The creep column beneath an agitated surface (continuum/creep_column.hpp) and the prediction built on it
// (coupling/predict.hpp). Closed form without cohesion, below yield at every depth:
//   g = g_s cosh((H - z)/xi) / cosh(H/xi),  v = mu g_s xi sinh((H - z)/xi) / cosh(H/xi),
//   q = mu g_s xi^2 (1 - 1/cosh(H/xi)),  xi = A d / sqrt(mu_s - mu).
// The finite-volume solution is second order in dz. The calibration recovers the parameters of profiles made
// by the column itself: mu_s and A together from two zero-field tilts, mu_s alone (A fixed) from one, and one
// tilt cannot tell A from mu_s (the same xi_0 and chi^2 for two A). With side walls (Jop et al. 2005) and
// no cohesion mu(z) = tan a - mu_w K z / W exactly, 0 where the walls carry the whole weight.
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>
#include <vector>

#include "continuum/creep_column.hpp"
#include "core/errors.hpp"
#include "coupling/predict.hpp"

using namespace magpile;

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

continuum::CreepColumn column(double alpha_deg, double mu_s, double A, int cells) {
  continuum::CreepColumn c;
  c.phi = 0.55;
  c.rho = 7500;
  c.g = 9.81;
  c.d = 0.8e-3;
  c.H = 18 * c.d;
  c.alpha = alpha_deg * kDeg;
  c.k.mu_s = mu_s;
  c.k.A = A;
  c.surface_fluidity = 15.0;
  c.cells = cells;
  return c;
}

struct Closed {
  double xi, mu;
  double v(const continuum::CreepColumn& c, double z) const {
    return mu * c.surface_fluidity * xi * std::sinh((c.H - z) / xi) / std::cosh(c.H / xi);
  }
  double q(const continuum::CreepColumn& c) const {
    return mu * c.surface_fluidity * xi * xi * (1 - 1 / std::cosh(c.H / xi));
  }
};

Closed closed_form(const continuum::CreepColumn& c) {
  const double mu = std::tan(c.alpha);
  return {c.k.A * c.d / std::sqrt(slip::yield_distance(c.k, mu)), mu};
}

double max_rel_error(const continuum::CreepColumn& c) {
  const auto p = continuum::creep_profile(c);
  const auto cf = closed_form(c);
  double e = 0;
  for (std::size_t i = 0; i < p.z.size(); ++i) e = std::max(e, std::fabs(p.v[i] - cf.v(c, p.z[i])) / cf.v(c, 0));
  return e;
}

// A DEM-like ensemble point made by the column itself: speed in 1 d bins with 2 % errors; walls (gap W [d],
// friction mu_w, K = 1) when W > 0.
coupling::EnsemblePoint synthetic(double alpha_deg, double mu_s, double A, double W = 0, double mu_w = 0) {
  auto c = column(alpha_deg, mu_s, A, 400);
  c.wall_gap = W * c.d;
  c.wall_friction = mu_w;
  const auto p = continuum::creep_profile(c);
  coupling::EnsemblePoint e;
  e.R = 0;
  e.n = 4;
  e.alpha_deg = alpha_deg;
  e.alpha_err = 0.2;
  e.H_d = c.H / c.d;
  e.phi = c.phi;
  for (int k = 0; k < 16; ++k) {
    const double z = (k + 0.5) * c.d;
    double v = 0;
    for (std::size_t i = 1; i < p.z.size(); ++i)
      if (p.z[i] >= z) {
        v = p.v[i - 1] + (z - p.z[i - 1]) / (p.z[i] - p.z[i - 1]) * (p.v[i] - p.v[i - 1]);
        break;
      }
    e.depth_d.push_back(k + 0.5);
    e.speed.push_back(v);
    e.speed_err.push_back(0.02 * v);
  }
  e.wall_gap_d = W;
  e.wall_friction = mu_w;
  e.lambda_d = W > 0 ? 2.0 : closed_form(c).xi / c.d;
  e.lambda_err = 0.1;
  e.failure_d = 2.3 * e.lambda_d;
  e.failure_err = 0.5;
  return e;
}

}  // namespace

TEST_CASE("creep column without cohesion is the closed-form cosh profile, second order in dz", "[continuum][creep]") {
  auto c = column(18.0, 0.36, 0.8, 100);
  const double e100 = max_rel_error(c);
  c.cells = 200;
  const double e200 = max_rel_error(c);
  CHECK(e200 < 2e-4);
  CHECK(e100 / e200 == Approx(4.0).margin(0.6));
  const auto p = continuum::creep_profile(c);
  CHECK(p.flux == Approx(closed_form(c).q(c)).epsilon(1e-3));
}

TEST_CASE("cohesion slows the creep at a fixed tilt, and a steeper tilt speeds it", "[continuum][creep]") {
  auto c = column(20.0, 0.37, 1.0, 200);
  const double q0 = continuum::creep_profile(c).flux;
  c.cohesion_depth = {0.0, c.H};
  c.cohesion_stress = {0.5 * 5 * c.phi * c.rho * c.g * c.d, 0.5 * 5 * c.phi * c.rho * c.g * c.d};  // kappa 0.5, R = 5
  const double q5 = continuum::creep_profile(c).flux;
  CHECK(q5 < 0.5 * q0);
  c.alpha = 21.0 * kDeg;
  CHECK(continuum::creep_profile(c).flux > q5);
}

TEST_CASE("a repulsive cohesion (kappa < 0) speeds the creep, and where it cancels the weight p is held positive", "[continuum][creep]") {
  auto c = column(20.0, 0.37, 1.0, 200);
  const double q0 = continuum::creep_profile(c).flux;
  const double unit = c.phi * c.rho * c.g;
  // kappa = -0.4 at R = 1.5: sigma_c = -0.6 phi rho g d, which cancels the weight down to z = 0.6 d / cos(20 deg).
  c.cohesion_depth = {0.0, c.H};
  c.cohesion_stress = {-0.6 * unit * c.d, -0.6 * unit * c.d};
  const auto p = continuum::creep_profile(c);
  CHECK(p.flux > q0);
  const double z_cancel = 0.6 * c.d / std::cos(c.alpha);
  for (std::size_t i = 0; i < p.z.size(); ++i) {
    CHECK(p.p[i] > 0);
    CHECK(std::isfinite(p.v[i]));
    if (p.z[i] < z_cancel) CHECK(p.p[i] == Approx(1e-3 * unit * c.d));
    else CHECK(p.p[i] == Approx(unit * p.z[i] * std::cos(c.alpha) - 0.6 * unit * c.d));
  }
}

TEST_CASE("creep column rejects non-physical inputs, naming the field", "[continuum][creep]") {
  auto c = column(18.0, 0.36, 0.8, 100);
  c.H = 0;
  CHECK_THROWS_WITH(continuum::creep_profile(c), Catch::Contains("H = 0"));
  c = column(18.0, 0.36, 0.8, 100);
  c.cohesion_depth = {0.0, 1e-3};
  c.cohesion_stress = {1.0};
  CHECK_THROWS_AS(continuum::creep_profile(c), InputError);
}

TEST_CASE("two zero-field tilts determine mu_s and A, one tilt determines xi_0 only", "[coupling][predict]") {
  const double mu_s = 0.38, A = 1.0;
  const auto a = synthetic(18.0, mu_s, A), b = synthetic(19.5, mu_s, A);
  auto cohesive = a;  // a sweep needs a point to predict; the calibration does not see it
  cohesive.R = 2;
  cohesive.height_norm = {0.5};
  cohesive.kappa = {0.5};
  const coupling::Grains gr;
  coupling::PredictOptions o;
  o.A = 0.6;  // the fit's start
  const auto two = coupling::predict({a, cohesive}, gr, o, {b}, {"steeper"});
  REQUIRE(two.cal.A_fitted);
  CHECK(two.cal.A == Approx(A).epsilon(2e-3));
  CHECK(two.cal.mu_s == Approx(mu_s).margin(2e-4));
  CHECK(two.cal.reduced_chi2 < 1e-2);

  o.fit_A = false;
  o.A = A;
  const auto one = coupling::predict({a, cohesive}, gr, o);
  CHECK(one.cal.mu_s == Approx(mu_s).margin(2e-4));
  o.A = 0.5;
  const auto other = coupling::predict({a, cohesive}, gr, o);
  CHECK(other.cal.xi0_d == Approx(one.cal.xi0_d).epsilon(2e-3));
  CHECK(other.cal.mu_s < one.cal.mu_s - 0.01);
  CHECK(other.cal.reduced_chi2 < 1e-2);
}

TEST_CASE("the flux balance steepens a cohesive heap, more with larger R", "[coupling][predict]") {
  auto z = synthetic(18.0, 0.38, 1.0);
  std::vector<coupling::EnsemblePoint> sweep{z};
  for (double R : {2.0, 5.0, 10.0}) {
    auto p = z;
    p.R = R;
    p.height_norm = {0.1, 0.5, 0.9};
    p.kappa = {0.4, 0.5, 0.6};
    sweep.push_back(p);
  }
  coupling::PredictOptions o;
  o.A = 1.0;
  o.fit_A = false;
  const auto pr = coupling::predict(sweep, coupling::Grains{}, o);
  REQUIRE(pr.points.size() == 4);
  CHECK(pr.points[1].alpha_deg > 18.0);
  CHECK(pr.points[2].alpha_deg > pr.points[1].alpha_deg);
  CHECK(pr.points[3].alpha_deg > pr.points[2].alpha_deg);
  CHECK(pr.slope > 0);
  CHECK_THROWS_AS(coupling::predict({sweep[1]}, coupling::Grains{}, o), InputError);  // no R = 0 point
}

TEST_CASE("zero-field conditions at one angle leave A unidentified: the calibration fixes it and says why", "[coupling][predict]") {
  const auto a = synthetic(18.0, 0.38, 1.0), b = synthetic(18.0, 0.38, 1.0);
  auto cohesive = a;
  cohesive.R = 2;
  cohesive.height_norm = {0.5};
  cohesive.kappa = {0.5};
  coupling::PredictOptions o;
  o.A = 0.7;
  const auto p = coupling::predict({a, cohesive}, coupling::Grains{}, o, {b}, {"same angle"});
  CHECK_FALSE(p.cal.A_fitted);
  CHECK(p.cal.A == 0.7);
  CHECK_THAT(p.cal.A_note, Catch::Contains("unidentified"));
}

TEST_CASE("zero-field conditions whose lambda falls as the angle rises are outside the column, whatever A", "[coupling][predict]") {
  // The column's xi = A d / sqrt(mu_s - tan alpha) rises with alpha for every A: a DEM lambda of 6.5, 4.2, 3.6 d at
  // 16.6, 18.2, 18.7 deg (fig4_15_16's zero-field piles at L = 70, 50, 40 d) cannot be fitted by any A.
  std::vector<coupling::EnsemblePoint> c(3);
  const double alpha[] = {16.6, 18.2, 18.7}, lambda[] = {6.5, 4.2, 3.6};
  std::vector<const coupling::EnsemblePoint*> conds;
  for (int i = 0; i < 3; ++i) {
    c[i].alpha_deg = alpha[i];
    c[i].lambda_d = lambda[i];
    c[i].lambda_err = 0.1;
    conds.push_back(&c[i]);
  }
  CHECK_THAT(coupling::why_A_unidentified(conds), Catch::Contains("falls as alpha_r(0) rises"));
  // The same angles with lambda rising as the column's does: only the leverage can be short.
  c[0].lambda_d = 3.6;
  c[2].lambda_d = 6.5;
  CHECK_THAT(coupling::why_A_unidentified(conds), Catch::Contains("differ too little"));
  // Two conditions give no trend to read.
  conds.pop_back();
  CHECK_THAT(coupling::why_A_unidentified(conds), Catch::Contains("differ too little"));
}

TEST_CASE("side walls take mu_w K z / W off the stress ratio, and the magnetic pull lifts it off the top layer", "[continuum][creep]") {
  auto c = column(28.0, 0.30, 0.8, 100);
  c.wall_gap = 3 * c.d;
  c.wall_friction = 0.5;
  c.wall_ratio = 1.0;
  const auto p = continuum::creep_profile(c);
  const double t = std::tan(c.alpha);
  int clamped = 0;
  for (std::size_t i = 0; i < p.z.size(); ++i) {
    const double expect = std::max(t - 0.5 * 1.0 * p.z[i] / c.wall_gap, 0.0);
    CHECK(p.mu[i] == Approx(expect).margin(1e-12));
    clamped += p.mu[i] == 0.0;
  }
  CHECK(clamped > 0);  // below W tan a / (mu_w K) = 3.19 d the walls carry the layers' weight
  // A pull of K sigma_n(2 d) leaves the top 2 d without wall stress; below, (z - 2 d)^2 / 2 of it.
  const double unit = c.phi * c.rho * c.g, cs = std::cos(c.alpha), sn = std::sin(c.alpha);
  c.wall_pull = 1.0 * unit * cs * 2 * c.d;
  CHECK(continuum::shear_stress(c, 1.5 * c.d) == Approx(unit * 1.5 * c.d * sn).epsilon(1e-14));
  const double z = 2.5 * c.d;
  CHECK(continuum::shear_stress(c, z) == Approx(unit * z * sn - 2 * 0.5 * 0.5 * unit * cs * 0.25 * c.d * c.d / c.wall_gap).epsilon(1e-12));
  c.wall_gap = -1e-3;
  CHECK_THROWS_WITH(continuum::creep_profile(c), Catch::Contains("wall_gap = -0.001"));
}

TEST_CASE("the walls' contact fraction scales their stress: closed forms for a constant and a two-step table", "[continuum][creep]") {
  auto c = column(28.0, 0.30, 0.8, 100);
  c.wall_gap = 3 * c.d;
  c.wall_friction = 0.5;
  c.wall_ratio = 1.0;
  const double unit = c.phi * c.rho * c.g, cs = std::cos(c.alpha), sn = std::sin(c.alpha);
  const double z = 2.5 * c.d, k = 2 * 0.5 / c.wall_gap;  // 2 mu_w / W
  // A constant fraction f: (2 mu_w / W) f K phi rho g cos a z^2 / 2.
  c.wall_contact_depth = {1e-3};
  c.wall_contact_fraction = {0.4};
  CHECK(continuum::shear_stress(c, z) == Approx(unit * z * sn - k * 0.4 * 0.5 * unit * cs * z * z).epsilon(1e-12));
  // A fraction rising linearly from 0 at the surface to 1 at depth D, held beyond: int_0^z (z'/D) s z' dz' = s z^3 / (3 D)
  // for z <= D.
  const double D = 4 * c.d;
  c.wall_contact_depth = {0.0, D};
  c.wall_contact_fraction = {0.0, 1.0};
  CHECK(continuum::shear_stress(c, z) == Approx(unit * z * sn - k * unit * cs * z * z * z / (3 * D)).epsilon(1e-5));
  CHECK(continuum::wall_contact(c, 0.5 * D) == Approx(0.5));
  c.wall_contact_fraction = {0.0, -1.0};
  CHECK_THROWS_WITH(continuum::creep_profile(c), Catch::Contains("wall_contact_fraction = -1"));
}

TEST_CASE("with side walls the calibration recovers mu_s, the pull lowers the predicted angle and the dip is reported", "[coupling][predict]") {
  const double mu_s = 0.40, A = 0.8;
  const auto z = synthetic(25.0, mu_s, A, 6.0, 0.3);
  std::vector<coupling::EnsemblePoint> sweep{z};
  for (double R : {1.5, 5.0}) {
    auto p = z;
    p.R = R;
    p.alpha_deg = R == 1.5 ? 23.0 : 27.0;  // a DEM with a dip at R = 1.5
    p.height_norm = {0.1, 0.5, 0.9};
    p.kappa = {0.4, 0.5, 0.6};
    p.wall_pull_Fv = 0.2;
    sweep.push_back(p);
  }
  coupling::PredictOptions o;
  o.A = A;
  o.fit_A = false;
  const auto with = coupling::predict(sweep, coupling::Grains{}, o);
  CHECK(with.cal.walls);
  CHECK(with.cal.mu_s == Approx(mu_s).margin(2e-3));
  CHECK(with.cal.reduced_chi2 < 1e-2);
  o.wall_pull = false;
  const auto without = coupling::predict(sweep, coupling::Grains{}, o);
  CHECK(with.points[1].alpha_deg < without.points[1].alpha_deg - 0.05);  // less wall stress, less wall friction
  CHECK(with.dip_R == 1.5);
  CHECK(with.dem_dip == Approx(2.0));
  CHECK(with.dip == Approx(25.0 - with.points[1].alpha_deg));
  CHECK((with.dip_verdict == "agrees" || with.dip_verdict == "differs" || with.dip_verdict == "inconclusive"));
  // The DEM's dip taken per base pile, where the studies layer paired the runs: that value and error.
  auto paired = sweep;
  paired[1].drop_from_zero_deg = 2.3;
  paired[1].drop_from_zero_err = 0.05;
  const auto pd = coupling::predict(paired, coupling::Grains{}, o);
  CHECK(pd.dem_dip == Approx(2.3));
  CHECK(pd.dem_dip_err == Approx(0.05));
  // A 2D sweep has no dip to report.
  auto flat = sweep;
  for (auto& p : flat) p.wall_gap_d = 0;
  CHECK(std::isnan(coupling::predict(flat, coupling::Grains{}, o).dip));
}
