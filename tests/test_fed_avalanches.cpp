// The fed column against the DEM's avalanches (coupling/fed_avalanches.hpp). Closed forms: the bulk area the
// inserted grains add per second, grains/s x (pi d^2 / 4) / (3/2 phi) (phi: spheres in a slab one diameter
// thick, so the discs' area fraction is 3/2 phi); the column's feed, that over the upstream area per height of
// continuum/feeding.hpp; the DEM's share of the feed its avalanches shed, rate x Delta(tan alpha) x L^2 / 2
// over the area fed per second. Mass balance: a column that only sticks and slips sheds, over its cycles, all
// the height it is fed (share -> 1); one fed faster than its critical feed flows steadily (no cycle).
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>

#include "core/errors.hpp"
#include "coupling/fed_avalanches.hpp"
#include "test_continuum_util.hpp"

using namespace magpile;
using namespace magpile::coupling;

namespace {

constexpr double kDeg = std::numbers::pi / 180;

// The L = 40 d zero-field heap of fig4_15_16 (its ledger's realisation means, rounded).
FedPilePoint heap(double grains_per_s) {
  FedPilePoint p;
  p.R = 0;
  p.n = 2;
  p.length = 0.032;
  p.d = 8e-4;
  p.rho = 7500;
  p.height = 13.0e-3;
  p.phi = 0.533;
  p.alpha_r_deg = 18.7;
  p.grains_per_s = grains_per_s;
  p.rate_hz = {2.0, 0.25};
  p.drop_deg = {0.72, 0.2};
  p.duration_s = {0.24, 0.02};
  p.depth_d = {6.5, 0.5};
  return p;
}

Params base() { return Params::resolve(continuum::testing::schema(), std::nullopt, std::nullopt, {}); }

}  // namespace

TEST_CASE("fed avalanches: the feed and the DEM's share of it in closed form", "[coupling][fed]") {
  const FedPilePoint p = heap(1.0 / (3000 * 5e-6));
  const double area = p.grains_per_s * std::numbers::pi * p.d * p.d / 4 / (1.5 * p.phi);
  CHECK(fed_area_rate(p) == Approx(area).epsilon(1e-14));
  // The column at L/4 under the plane through the open edge: lever = 3 L / 4, upstream x_c (lever + x_c / 2) / lever.
  const double lever = 0.75 * p.length, xc = 0.25 * p.length;
  CHECK(column_feed_rate(p) == Approx(area / (xc * (lever + 0.5 * xc) / lever)).epsilon(1e-12));
  const double dtan = std::tan((18.7 + 0.36) * kDeg) - std::tan((18.7 - 0.36) * kDeg);
  CHECK(dem_avalanche_share(p) == Approx(2.0 * dtan * 0.5 * p.length * p.length / area).epsilon(1e-12));
  FedPilePoint none = p;
  none.rate_hz = {0, 0};
  CHECK(std::isnan(dem_avalanche_share(none)));
}

TEST_CASE("fed avalanches: a slowly fed column sheds its feed in cycles, a fast one flows", "[coupling][fed]") {
  // 4.45 mm/s of column height (the DEM's feed) and a tenth of it.
  const FedPilePoint fast = heap(1.0 / (3000 * 5e-6));
  FedPilePoint slow = fast;
  slow.grains_per_s /= 10;
  slow.label = "slow";
  FedOptions o;
  o.t_end = 12;
  o.t_skip = 0.5;
  o.cells = 40;
  o.bisections = 3;
  const auto rep = fed_avalanche_report({fast, slow}, base(), o);
  REQUIRE(rep["groups"].size() == 2);
  const auto& f = rep["groups"][0]["rows"][0];
  const auto& s = rep["groups"][1]["rows"][0];
  CHECK(rep["groups"][0]["mu_s"].get<double>() == Approx(std::tan(18.7 * kDeg)));
  CHECK(rep["groups"][0]["mu_start"].get<double>() == Approx(std::tan((18.7 + 0.72) * kDeg)));
  // Fast: steady flow (no cycle), between the two frictions' angles; the DEM's avalanches then differ.
  CHECK(f["column"]["cycles"] == 0);
  CHECK(f["rate_verdict"] == "differs");
  CHECK(f["column"]["alpha_end_deg"].get<double>() > 18.7);
  CHECK(f["column"]["alpha_end_deg"].get<double>() < 18.7 + 0.72);
  // Slow: several cycles that shed the height fed (mass balance over whole cycles: one cycle's loading of
  // slack at each end of the window, so within 1.5 cycles' worth).
  const int n = s["column"]["cycles"].get<int>();
  REQUIRE(n >= 3);
  CHECK(s["column"]["share"].get<double>() == Approx(1.0).margin(1.5 / n));
  CHECK(s["column"]["drop_deg"].get<double>() > 0);
  // The critical feed lies between the two.
  const double qc = f["critical_feed_m_s"].get<double>();
  CHECK(qc > s["feed_rate_m_s"].get<double>());
  CHECK(qc < f["feed_rate_m_s"].get<double>());
}

TEST_CASE("fed avalanches: a group without an R = 0 point says so", "[coupling][fed]") {
  FedPilePoint p = heap(60);
  p.R = 2;
  p.kappa = 0.3;
  const auto rep = fed_avalanche_report({p}, base());
  REQUIRE(rep["groups"].size() == 1);
  CHECK(rep["groups"][0]["error"] == "no R = 0 point to calibrate at");
  // Bursts that do not lower the angle at R = 0 leave no hysteresis to calibrate with.
  FedPilePoint flat = heap(60);
  flat.drop_deg = {-0.15, 0.15};
  const auto none = fed_avalanche_report({flat}, base());
  CHECK_THAT(none["groups"][0]["error"].get<std::string>(), Catch::Contains("is not positive"));
  FedOptions bad;
  bad.t_skip = bad.t_end;
  CHECK_THROWS_AS(fed_avalanche_report({p}, base(), bad), InputError);
}
