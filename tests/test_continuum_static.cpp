// Static continuum column (continuum/column_static.hpp, slipmodel/cohesion_laws.hpp): the closed forms of
// the failure criterion to 1e-6, the sliding block of eqs. 4.5-4.6, wall closed forms, and bad input.
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>

#include "continuum/column_static.hpp"
#include "continuum/continuum_params.hpp"
#include "core/common_params.hpp"
#include "core/errors.hpp"
#include "core/params.hpp"
#include "test_continuum_util.hpp"

using namespace magpile;
using namespace magpile::continuum;

namespace {
using magpile::continuum::testing::schema;
Params params(const std::vector<std::string>& sets) { return Params::resolve(schema(), std::nullopt, std::nullopt, sets); }

ColumnSpec magnetic_column(double R) {
  ColumnSpec c;
  c.cohesion = slip::magnetic_law(c.mu, R, 0.4, c.phi, c.rho, c.g, c.d);
  return c;
}
}  // namespace

TEST_CASE("constant cohesion, no walls: fails at the base with tan a_max = mu + c/(phi rho g H cos a_max)", "[continuum]") {
  for (double R : {0.5, 2.0, 5.0, 10.0}) {
    const ColumnSpec c = magnetic_column(R);
    const auto lim = max_stable_angle(c);
    const double a = lim.alpha_max;
    const double rhs = c.mu + c.cohesion.c0 / (c.unit_stress() * c.H * std::cos(a));
    CHECK(std::tan(a) == Approx(rhs).epsilon(1e-6));
    CHECK(lim.failure_depth == Approx(c.H).epsilon(1e-12));
    // Independent solution of the closed form by fixed-point iteration.
    double x = std::atan(c.mu);
    for (int i = 0; i < 200; ++i) x = std::atan(c.mu + c.cohesion.c0 / (c.unit_stress() * c.H * std::cos(x)));
    CHECK(a == Approx(x).epsilon(1e-9));
  }
}

TEST_CASE("yield onset depth z* = c / (phi rho g cos a (tan a - mu))", "[continuum]") {
  const ColumnSpec c = magnetic_column(4.0);
  for (double deg : {28.0, 30.0, 35.0, 45.0}) {
    const double a = deg * std::numbers::pi / 180;
    const double expect = c.cohesion.c0 / (c.unit_stress() * std::cos(a) * (std::tan(a) - c.mu));
    const auto z = first_failure_depth(c, a);
    if (expect < c.H) {
      REQUIRE(z);
      CHECK(*z == Approx(expect).epsilon(1e-6));
    } else {
      CHECK(!z);
    }
  }
  CHECK(!first_failure_depth(c, 20 * std::numbers::pi / 180));  // below atan mu nothing yields
}

TEST_CASE("load-proportional cohesion c = k sigma_n: tan a_max = mu + k, failure at the surface", "[continuum]") {
  for (double k : {0.05, 0.2, 0.8}) {
    ColumnSpec c;
    c.cohesion = slip::liquid_bridge_law(k);
    const auto lim = max_stable_angle(c);
    CHECK(std::tan(lim.alpha_max) == Approx(c.mu + k).epsilon(1e-6));
    CHECK(lim.failure_depth == 0.0);
    // Just above a_max every depth yields; the first is the surface.
    const auto z = first_failure_depth(c, lim.alpha_max + 1e-4);
    REQUIRE(z);
    CHECK(*z == 0.0);
    // The margin is proportional to depth, so it vanishes at every depth at a_max.
    for (double zz : {0.1 * c.H, 0.5 * c.H, c.H}) CHECK(std::fabs(c.margin(zz, lim.alpha_max)) < 1e-6 * c.unit_stress() * zz);
  }
}

TEST_CASE("affine cohesion c0 + k sigma_n: tan a_max = mu + k + c0/(phi rho g H cos a_max)", "[continuum]") {
  ColumnSpec c;
  c.cohesion = slip::affine_law(5.0, 0.1);
  const auto lim = max_stable_angle(c);
  const double a = lim.alpha_max;
  CHECK(std::tan(a) == Approx(c.mu + 0.1 + 5.0 / (c.unit_stress() * c.H * std::cos(a))).epsilon(1e-6));
  CHECK(lim.failure_depth == Approx(c.H));
}

TEST_CASE("sliding block eq. 4.6 and its continuum limit", "[continuum]") {
  const double mu = 0.5;
  CHECK(slip::layered_block_angle(mu, 0.0) == Approx(std::atan(mu)).epsilon(1e-14));
  for (double f : {0.1, 0.5, 1.0}) {
    const double a = slip::layered_block_angle(mu, f);
    CHECK(mu * (std::cos(a) + f) == Approx(std::sin(a)).epsilon(1e-12));  // eq. 4.6
  }
  CHECK(slip::layered_block_angle(mu, 100.0) == Approx(std::numbers::pi / 2));
  // The continuum's magnetic cohesion is the block's F_c = kappa F_v per grain of a layer: layer j's angle
  // equals the angle at which the column's margin vanishes at depth z = j d.
  const ColumnSpec c = magnetic_column(3.0);
  for (int j : {2, 5, 10}) {
    const double a = slip::layered_block_angle(c.mu, 0.4 * 3.0 / j);
    CHECK(std::fabs(c.margin(j * c.d, a)) < 1e-9 * c.unit_stress() * c.d);
  }
}

TEST_CASE("wall models: drag and depth-dependent fraction closed forms", "[continuum]") {
  SECTION("constant drag beta: sin a - mu cos a = beta at every depth") {
    ColumnSpec c;
    c.walls.kind = WallModel::Drag;
    c.walls.beta = 0.1;
    const auto lim = max_stable_angle(c);
    CHECK(lim.alpha_max == Approx(std::atan(c.mu) + std::asin(0.1 / std::sqrt(1 + c.mu * c.mu))).epsilon(1e-8));
  }
  SECTION("fraction p with cohesion: interior failure at z_m = sqrt(2 c / (phi rho g cos a l))") {
    ColumnSpec c = magnetic_column(2.0);
    c.H = 0.1;
    c.walls.kind = WallModel::Fraction;
    c.walls.p = 0.02;
    const double l = c.wall_lambda();
    CHECK(l == Approx(c.walls.mu_w * c.walls.p * 2 / c.d));
    const auto lim = max_stable_angle(c);
    const double a = lim.alpha_max, k = c.unit_stress() * std::cos(a);
    // min_z [c/z + k (mu - tan a + l z / 2)] = 0 at z_m: tan a - mu = sqrt(2 c l / k).
    CHECK(std::tan(a) - c.mu == Approx(std::sqrt(2 * c.cohesion.c0 * l / k)).epsilon(1e-6));
    CHECK(lim.failure_depth == Approx(std::sqrt(2 * c.cohesion.c0 / (k * l))).epsilon(1e-4));
  }
  SECTION("Janssen saturation of the overburden") {
    ColumnSpec c;
    c.walls.kind = WallModel::Fraction;
    c.walls.p = 0.1;
    c.walls.janssen = true;
    const double l = c.wall_lambda();
    CHECK(c.sigma_n(50 / l, 0.3) == Approx(c.unit_stress() * std::cos(0.3) / l).epsilon(1e-12));
    CHECK(c.sigma_n(1e-6 / l, 0.3) == Approx(c.unit_stress() * std::cos(0.3) * 1e-6 / l).epsilon(1e-6));
  }
}

TEST_CASE("parameters: magnetic cohesion from R and kappa, shared keys, thinnest layer", "[continuum]") {
  const auto p = params({"magnet.R=5", "continuum.kappa=0.4", "continuum.min_layer=0"});
  const auto c = column_from_params(p);
  CHECK(c.cohesion.kind == slip::CohesionKind::Magnetic);
  CHECK(c.cohesion.c0 == Approx(0.5 * 0.4 * 5 * 0.55 * 7500 * 9.81 * 0.8e-3).epsilon(1e-12));
  // Fraction walls with no cohesion: the thinnest layer z = d sets tan a_max = mu + l d / 2.
  const auto w = column_from_params(params({"magnet.R=0", "walls.model=fraction", "walls.p=0.05"}));
  CHECK(std::tan(max_stable_angle(w).alpha_max) == Approx(0.5 + 0.5 * 0.05 * 2 / 2).epsilon(1e-6));
}

TEST_CASE("bad input is an InputError naming the field", "[continuum]") {
  ColumnSpec c;
  c.H = -1;
  CHECK_THROWS_WITH(validate(c), Catch::Contains("continuum.height"));
  CHECK_THROWS_AS(params({"continuum.height=-0.01"}), InputError);
  CHECK_THROWS_WITH(params({"continuum.alpha=90"}), Catch::Contains("continuum.alpha"));
  CHECK_THROWS_AS(params({"continuum.cells=0"}), InputError);
  CHECK_THROWS_AS(params({"continuum.rtol=0"}), InputError);
  CHECK_THROWS_AS(params({"continuum.atol=-1"}), InputError);
  CHECK_THROWS_AS(params({"continuum.cohesion=glue"}), InputError);
}
