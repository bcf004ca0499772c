// 3D sidewall friction of the continuum column (issue 7, continuum counterpart): front and back walls a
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

#include "continuum/continuum_params.hpp"
#include "continuum/flow_model.hpp"
#include "core/common_params.hpp"
#include "core/params.hpp"
#include "test_continuum_util.hpp"

using namespace magpile;
using namespace magpile::continuum;

namespace {
using magpile::continuum::testing::schema;
ColumnSpec column_3d(std::vector<std::string> sets) {
  std::vector<std::string> base{"sim.dimension=3", "walls.model=none"};
  base.insert(base.end(), sets.begin(), sets.end());
  return column_from_params(Params::resolve(schema(), std::nullopt, std::nullopt, base));
}
}  // namespace

TEST_CASE("3D sidewalls, deep cohesive failure plane beyond the base: tan a_max = mu + mu_w H/W + c/(phi rho g H cos a_max)",
          "[continuum]") {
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

TEST_CASE("3D sidewalls with magnetic cohesion in a narrow box: interior failure at z_m", "[continuum]") {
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

TEST_CASE("3D sidewalls: steady mu(I) heap flow confined to z_h = W (tan a - mu_s) / (mu_w K)", "[continuum]") {
  FlowSpec s;
  s.rheology = Rheology::MuI;
  s.col.dimension = 3;
  s.col.walls.width = 8e-3;
  s.col.walls.mu_w = 0.3;
  s.col.mu = s.mi.mu_s;
  s.col.cohesion = slip::affine_law(0, 0);
  s.alpha0 = 25 * std::numbers::pi / 180;
  s.cells = 400;
  const double W = s.col.walls.width, mw = s.col.walls.mu_w;
  const double zh = W * (std::tan(s.alpha0) - s.mi.mu_s) / mw;
  const auto pr = steady_profile(s, s.alpha0);
  for (int i = 0; i < s.cells; ++i) {
    if (pr.z_cell[i] > zh + s.dz()) CHECK(pr.v[i] == 0.0);
    if (pr.z_cell[i] < zh - s.dz()) CHECK(pr.v[i] > 0.0);
  }
  // Surface speed: int_0^{z_h} gamma_dot dz with mu(z) = tan a - mu_w z / W, gamma_dot = I(mu) sqrt(p / rho) / d.
  auto gd = [&](double z) {
    const double p = s.col.unit_stress() * z * std::cos(s.alpha0);
    return slip::inertial_number(s.mi, std::tan(s.alpha0) - mw * z / W) * std::sqrt(p / s.col.rho) / s.col.d;
  };
  const double v0 = boost::math::quadrature::gauss_kronrod<double, 31>::integrate(gd, 0.0, zh, 10, 1e-12);
  CHECK(pr.v[0] == Approx(v0).epsilon(5e-3));  // midpoint rule on the sqrt(z) surface singularity: O(dz^1.5)
}
