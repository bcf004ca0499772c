// 3D sidewall friction of the continuum column (the continuum counterpart of the 3D DEM walls): front and back walls a
// width W apart, friction mu_w, lateral stress ratio K (Jop, Forterre & Pouliquen, J. Fluid Mech. 541, 167
// (2005) take K = 1). A slab of the column down to depth z between the walls carries the wall friction
// 2 int_0^z mu_w K sigma_n dz' per unit length, so per unit area of the slip plane
//   M(z) = mu sigma_n + c + mu_w K phi rho g cos a z^2 / W - phi rho g z sin a,
//   M(z) / (phi rho g z cos a) = mu + mu_w K z / W + c / (phi rho g z cos a) - tan a.
// Its minimum over z lies at z_m = sqrt(c W / (mu_w K phi rho g cos a)). Closed forms:
//   z_m >= H: failure at the base, tan a_max = mu + mu_w K H / W + c / (phi rho g H cos a_max);
//   z_m <  H: interior failure at z_m(a_max), tan a_max = mu + 2 sqrt(c mu_w K / (W phi rho g cos a_max)).
// In steady flow the walls are mobilised: tan a = mu(I) + mu_w K z / W (Jop et al.'s eq. for heap flows),
// so the flowing layer of the local mu(I) law ends at z_h = W (tan a - mu_s) / (mu_w K).
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>

#include <boost/math/quadrature/gauss_kronrod.hpp>
#include <boost/math/tools/minima.hpp>

#include "continuum/continuum_params.hpp"
#include "continuum/rheology_mui.hpp"
#include "continuum/flow_model.hpp"
#include "core/common_params.hpp"
#include "core/errors.hpp"
#include "core/params.hpp"
#include "test_continuum_util.hpp"

using namespace magpile;
using namespace magpile::continuum;

namespace {
using magpile::continuum::testing::schema;
const slip::MuIConstants kMuI;  // Jop et al.'s glass beads, the mu(I) law's defaults
ColumnSpec column_3d(std::vector<std::string> sets) {
  std::vector<std::string> base{"sim.dimension=3", "walls.model=none"};
  base.insert(base.end(), sets.begin(), sets.end());
  return column_from_params(Params::resolve(schema(), std::nullopt, std::nullopt, base));
}
}  // namespace

TEST_CASE("3D sidewalls, deep cohesive failure plane beyond the base: tan a_max = mu + mu_w H/W + c/(phi rho g H cos a_max)",
          "[continuum][walls3d]") {
  // c0 = 60 Pa, H = 5 mm, W = 8 mm, mu_w = 0.3: z_m ~ 7 mm > H.
  const auto c = column_3d({"container.width=8e-3", "walls.mu=0.3", "continuum.height=5e-3", "continuum.cohesion=affine",
                            "continuum.cohesion_c0=60"});
  REQUIRE(c.wall_lambda() == Approx(2 * 0.3 / 8e-3).epsilon(1e-14));
  const auto lim = max_stable_angle(c);
  const double a = lim.alpha_max, s = c.unit_stress();
  REQUIRE(std::sqrt(60 * 8e-3 / (0.3 * s * std::cos(a))) > c.H);
  CHECK(std::tan(a) == Approx(c.mu + 0.3 * c.H / 8e-3 + 60 / (s * c.H * std::cos(a))).epsilon(1e-6));
  CHECK(lim.failure_depth == Approx(c.H).epsilon(1e-9));
  // The walls raise a_max over the 2D column by exactly the mu_w H / W term.
  const auto c2 = column_3d({"container.width=8e-3", "walls.mu=0", "continuum.height=5e-3", "continuum.cohesion=affine",
                             "continuum.cohesion_c0=60"});
  const double a2 = max_stable_angle(c2).alpha_max;
  CHECK(std::tan(a2) == Approx(c.mu + 60 / (s * c.H * std::cos(a2))).epsilon(1e-6));
  CHECK(a > a2);
}

TEST_CASE("3D sidewalls with magnetic cohesion in a narrow box: interior failure at z_m", "[continuum][walls3d]") {
  // Table 2.2 box: W = 2.4 mm = 3 d, mu_w = 0.5; R = 5 (c = mu kappa R phi rho g d); H = 16 mm.
  const auto c = column_3d({"container.width=2.4e-3", "walls.mu=0.5", "magnet.R=5", "continuum.janssen_K=1"});
  const auto lim = max_stable_angle(c);
  const double a = lim.alpha_max, s = c.unit_stress(), c0 = c.cohesion.c0;
  const double zm = std::sqrt(c0 * 2.4e-3 / (0.5 * s * std::cos(a)));
  REQUIRE(zm < c.H);
  CHECK(std::tan(a) == Approx(c.mu + 2 * std::sqrt(c0 * 0.5 / (2.4e-3 * s * std::cos(a)))).epsilon(1e-6));
  CHECK(lim.failure_depth == Approx(zm).epsilon(1e-5));
  // Without cohesion the walls add nothing at the surface: a_max = atan mu, failing at the thinnest layer.
  const auto c0col = column_3d({"container.width=2.4e-3", "walls.mu=0.5", "magnet.R=0", "continuum.min_layer=0"});
  CHECK(max_stable_angle(c0col).alpha_max == Approx(std::atan(c0col.mu)).epsilon(1e-8));  // surface limit taken at 1e-9 H
}

TEST_CASE("3D sidewalls: steady mu(I) heap flow confined to z_h = W (tan a - mu_s) / (mu_w K)", "[continuum][walls3d]") {
  FlowSpec s;
  s.rheology = std::make_shared<MuIRheology>(kMuI);
  s.col.dimension = 3;
  s.col.walls.width = 8e-3;
  s.col.walls.mu_w = 0.3;
  s.col.mu = kMuI.mu_s;
  s.col.cohesion = slip::affine_law(0, 0);
  s.alpha0 = 25 * std::numbers::pi / 180;
  s.cells = 400;
  const double W = s.col.walls.width, mw = s.col.walls.mu_w;
  const double zh = W * (std::tan(s.alpha0) - kMuI.mu_s) / mw;
  const auto pr = steady_profile(s, s.alpha0);
  for (int i = 0; i < s.cells; ++i) {
    if (pr.z_cell[i] > zh + s.dz()) CHECK(pr.v[i] == 0.0);
    if (pr.z_cell[i] < zh - s.dz()) CHECK(pr.v[i] > 0.0);
  }
  // Surface speed: int_0^{z_h} gamma_dot dz with mu(z) = tan a - mu_w z / W, gamma_dot = I(mu) sqrt(p / rho) / d.
  auto gd = [&](double z) {
    const double p = s.col.unit_stress() * z * std::cos(s.alpha0);
    return slip::inertial_number(kMuI, std::tan(s.alpha0) - mw * z / W) * std::sqrt(p / s.col.rho) / s.col.d;
  };
  const double v0 = boost::math::quadrature::gauss_kronrod<double, 31>::integrate(gd, 0.0, zh, 10, 1e-12);
  CHECK(pr.v[0] == Approx(v0).epsilon(5e-3));  // midpoint rule on the sqrt(z) surface singularity: O(dz^1.5)
}

// Magnetic wall attraction (thesis §4.3.3-4.3.5): sigma_w = max(0, K sigma_n - s_a), s_a = a_w f_c R phi rho g d.
// Closed forms in column_static.hpp; Table 2.2 box: W = 3 d, mu = mu_w = 0.5, kappa = 0.4, thinnest layer 1 d.
namespace {
constexpr double kD = 0.8e-3;
ColumnSpec box(double W_d, double a_w, double R, std::vector<std::string> more = {}) {
  std::vector<std::string> sets{"container.width=" + std::to_string(W_d * kD), "walls.mu=0.5",
                                "continuum.wall_attraction=" + std::to_string(a_w), "magnet.R=" + std::to_string(R)};
  sets.insert(sets.end(), more.begin(), more.end());
  return column_3d(sets);
}
double amax(const ColumnSpec& c) { return max_stable_angle(c).alpha_max; }
// Thinnest-layer branch, in units of d: F(a) = mu + C/z1 + b (z1 - Z)_+^2 / z1 - tan a.
double thin_residual(const ColumnSpec& c, double R, double a_w, double a) {
  const double z1 = c.min_depth / c.d, w = c.walls.width / c.d, K = c.walls.janssen_K;
  const double b = c.walls.mobilised * c.walls.mu_w * K / w, C = c.mu * 0.4 * R / std::cos(a);
  const double Z = a_w * R / (K * std::cos(a));
  return c.mu + C / z1 + b * std::pow(std::max(0.0, z1 - Z), 2) / z1 - std::tan(a);
}
}  // namespace

TEST_CASE("wall attraction: suction stress, clearing depth z_0, bad input", "[continuum][walls3d]") {
  const auto c = box(3, 0.1, 2);
  const double sa = 0.1 * 2 * c.unit_stress() * c.d;  // a_w f_c R phi rho g d, f_c = 1
  CHECK(c.walls.suction == Approx(sa).epsilon(1e-13));
  // n_w F_a from its parts: 6 phi/(pi d^2) contacts per m^2, F_a = a_w R m g.
  const double m = c.rho * std::numbers::pi * std::pow(c.d, 3) / 6;
  CHECK(wall_suction_stress(0.1, 1, 2, c.phi, c.rho, c.g, c.d) == Approx(6 * c.phi / (std::numbers::pi * c.d * c.d) * 0.1 * 2 * m * c.g));
  const double a = 0.5, z0 = 0.1 * 2 * c.d / (c.walls.janssen_K * std::cos(a));
  CHECK(c.wall_clear_depth(a) == Approx(z0).epsilon(1e-13));
  CHECK(c.wall_normal_stress(z0 * (1 - 1e-9), a) == 0.0);
  CHECK(c.wall_normal_stress(3 * z0, a) == Approx(2 * sa).epsilon(1e-12));  // K s (3 z0) - s_a
  // Wall resistance b s (z - z0)^2 below z0, nothing above.
  const double b = c.walls.mu_w * c.walls.janssen_K / c.walls.width, s = c.unit_stress() * std::cos(a);
  CHECK(c.wall_stress(0.9 * z0, a) == 0.0);
  CHECK(c.wall_stress(5 * z0, a) == Approx(b * s * 16 * z0 * z0).epsilon(1e-12));
  // In 2D there are no real walls to clear.
  CHECK(column_from_params(Params::resolve(schema(), std::nullopt, std::nullopt, {"continuum.wall_attraction=0.5", "magnet.R=2"}))
            .walls.suction == 0.0);
  // Out of range a_w: the error names the key.
  auto bad = [](const std::string& v) {
    return Params::resolve(schema(), std::nullopt, std::nullopt, {"continuum.wall_attraction=" + v});
  };
  CHECK_THROWS_AS(bad("1.5"), InputError);
  CHECK_THROWS_WITH(bad("-2"), Catch::Contains("continuum.wall_attraction"));
  CHECK_THROWS_WITH(bad("1.5"), Catch::Contains("continuum.wall_attraction"));
}

TEST_CASE("wall attraction: R = 0 or a_w = 0 is bit-identical to the unclipped walls", "[continuum][walls3d]") {
  const auto ref = box(3, 0.0, 0);
  for (double a_w : {-0.7, 0.1, 1.0}) {
    const auto c = box(3, a_w, 0);
    CHECK(amax(c) == amax(ref));
    CHECK(max_stable_angle(c).failure_depth == max_stable_angle(ref).failure_depth);
  }
  // R = 0, W = 3 d: the thinnest layer's wall term, tan a = mu + mu_w K z_1 / W = 0.5 + 0.5/3 (33.69 deg).
  CHECK(std::tan(amax(ref)) == Approx(0.5 + 0.5 / 3).epsilon(1e-12));
  const auto j0 = box(3, 0.0, 1.5, {"continuum.janssen=true"}), j1 = box(3, 0.0, 1.5, {"continuum.janssen=true"});
  CHECK(j0.sigma_n(5e-3, 0.4) == j1.sigma_n(5e-3, 0.4));
}

TEST_CASE("wall attraction: alpha_max(R) closed forms on the thinnest-layer and interior branches", "[continuum][walls3d]") {
  SECTION("thinnest layer (z_m <= z_1): tan a = mu + C/z1 + b (z1 - Z)^2 / z1") {
    const double R = 0.3, a_w = 0.8;
    const auto c = box(3, a_w, R);
    const auto lim = max_stable_angle(c);
    CHECK(thin_residual(c, R, a_w, lim.alpha_max) == Approx(0.0).margin(1e-12));
    CHECK(lim.failure_depth == Approx(c.min_depth).epsilon(1e-12));
  }
  SECTION("interior (z_1 < z_m < H): tan a = mu + 2 b (z_m - z_0), failure at z_m = sqrt(c0/(s b) + z_0^2)") {
    const double R = 5, a_w = 0.3;
    const auto c = box(3, a_w, R);
    const auto lim = max_stable_angle(c);
    const double a = lim.alpha_max, s = c.unit_stress() * std::cos(a);
    const double b = c.walls.mu_w * c.walls.janssen_K / c.walls.width, z0 = c.wall_clear_depth(a);
    const double zm = std::sqrt(c.cohesion.c0 / (s * b) + z0 * z0);
    REQUIRE(zm > c.min_depth);
    REQUIRE(zm < c.H);
    CHECK(std::tan(a) == Approx(c.mu + 2 * b * (zm - z0)).epsilon(1e-8));
    CHECK(lim.failure_depth == Approx(zm).epsilon(1e-5));
    CHECK(a < amax(box(3, 0.0, R)));  // the attraction lowers alpha_max at every R > 0
  }
  SECTION("negative a_w pushes grains onto the walls: W_3D = l3 (K s z^2/2 + |s_a| z), alpha_max rises") {
    const auto c = box(10, -0.5, 1), ref = box(10, 0.0, 1);
    const double a = 0.5, s = c.unit_stress() * std::cos(a), l3 = 2 * c.walls.mu_w / c.walls.width;
    CHECK(c.wall_stress(2e-3, a) == Approx(l3 * (0.5 * s * 4e-6 - c.walls.suction * 2e-3)).epsilon(1e-12));
    CHECK(amax(c) > amax(ref));
  }
}

TEST_CASE("wall attraction: the dip of alpha_max(R) exists iff a_w > a_c, its minimum at R* (closed form)", "[continuum][walls3d]") {
  // a_c = mu kappa w / (2 m_w mu_w f_c zeta_1) = 0.5 * 0.4 * 3 / (2 * 0.5) = 0.6 at W = 3 d.
  const double a_c = 0.6;
  SECTION("a_w = 1 > a_c: minimum at Z* = 1 - a_c/a_w, R* = K cos(a*) (1 - a_c/a_w) / a_w, depth b (1 - a_c/a_w)^2") {
    const double a_w = 1.0, r = a_c / a_w;
    auto f = [&](double R) { return amax(box(3, a_w, R)); };
    const auto m = boost::math::tools::brent_find_minima(f, 0.0, 1.5, 40);
    const double Rstar = std::cos(m.second) * (1 - r) / a_w;
    CHECK(m.first == Approx(Rstar).epsilon(1e-5));
    const double b = 0.5 / 3;
    CHECK(std::tan(f(0)) - std::tan(m.second) == Approx(b * (1 - r) * (1 - r)).epsilon(1e-8));
    CHECK(f(3.0) > f(0.0));  // cohesion wins again
  }
  SECTION("a_w just above a_c falls; below it, and a_w = 0.1 (the DEM's F_a/F_v at W = 3 d), rises from R = 0") {
    CHECK(amax(box(3, 0.65, 0.02)) < amax(box(3, 0.65, 0)));
    for (double a_w : {0.1, 0.55}) {
      double prev = amax(box(3, a_w, 0));
      for (double R = 0.05; R <= 3.0; R += 0.05) {
        const double a = amax(box(3, a_w, R));
        CHECK(a > prev);
        prev = a;
      }
    }
  }
  SECTION("mu_w = 0: no walls to clear, alpha_max rises monotonically even at a_w = 1") {
    double prev = 0;
    for (double R = 0; R <= 3.0; R += 0.25) {
      const double a = amax(box(3, 1.0, R, {"walls.mu=0"}));
      CHECK(a > prev);
      prev = a;
    }
  }
}

TEST_CASE("wall attraction with Janssen: d sigma_n/dz = s - w(z), continuous at z_0, mobilisation", "[continuum][walls3d]") {
  const auto c = box(3, 0.8, 4, {"continuum.janssen=true"});
  const double a = 0.4, s = c.unit_stress() * std::cos(a), z0 = c.wall_clear_depth(a);
  REQUIRE(z0 == Approx(0.8 * 4 * c.d / std::cos(a)).epsilon(1e-12));  // region 1 is hydrostatic (no fraction walls)
  CHECK(c.sigma_n(z0, a) == Approx(s * z0).epsilon(1e-12));
  for (double z : {0.5 * z0, 1.5 * z0, 4 * z0, 10e-3}) {
    const double h = 1e-7;
    const double dsdz = (c.sigma_n(z + h, a) - c.sigma_n(z - h, a)) / (2 * h);
    CHECK(dsdz == Approx(s - c.wall_density(z, a)).epsilon(1e-6));
    CHECK(c.wall_stress(z, a) == Approx(s * z - c.sigma_n(z, a)).epsilon(1e-12));
  }
  // m_w scales the static wall friction: tan a_max(R = 0) = mu + m_w mu_w K z_1 / W.
  const auto h = box(3, 0.0, 0, {"continuum.wall_mobilisation=0.4"});
  CHECK(std::tan(amax(h)) == Approx(0.5 + 0.4 * 0.5 / 3).epsilon(1e-12));
  // Flowing walls slide: the flow column keeps the full mu_w, the held column the static fraction.
  const auto fs = flow_from_params(Params::resolve(schema(), std::nullopt, std::nullopt,
                                                   {"sim.dimension=3", "container.width=2.4e-3", "continuum.wall_mobilisation=0.4"}));
  CHECK(fs.col.walls.mobilised == 1.0);
  CHECK(fs.hold.walls.mobilised == 0.4);
}
