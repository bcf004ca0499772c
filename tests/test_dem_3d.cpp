// [dem][3d] the 3D engine (thesis §2.6, §4.3): one code path with the 2D one, so a planar 3D
// configuration must follow the 2D trajectory; the 13-of-26 cell search must find every pair;
// collisions conserve momentum and angular momentum and give the calibrated restitution in any
// direction; the front, back and left walls are contacts (a sliding sphere ends rolling at 5/7
// of its speed, whatever the friction); the magnetic column stands and collapses as in 2D.
#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <random>

#include "core/errors.hpp"
#include "particles/dem.hpp"
#include "particles/dipole_kernel.hpp"
#include "particles/dipole_sum.hpp"
#include "particles/neighbour_list.hpp"
#include "test_dem_util.hpp"

using namespace magpile;
using namespace magpile::dem;
using magpile::dem::testing::params;

namespace {
constexpr double d = 0.8e-3;

DemConfig config3(std::vector<std::string> sets) { return DemConfig::from(params(sets, "3d")); }

Container free_space() {
  Container c;
  c.base = c.left_wall = c.open_edge = c.insertion = c.side_walls = false;
  return c;
}

// A jittered block of grains (x-y lattice), resting on the base, for the planar comparison.
template <class Add>
void block(Add add, int nx, int ny, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-0.03, 0.03);
  for (int i = 0; i < nx; ++i)
    for (int j = 0; j < ny; ++j) add((1.0 + 1.02 * i + u(rng)) * d, (0.6 + 1.02 * j + u(rng)) * d, d * (1.0 + u(rng)));
}
}  // namespace

TEST_CASE("a planar 3D run follows the 2D run (one engine, any law set)", "[dem][3d]") {
  // Same grains, 2D and 3D (all at z = W/2 in a wide box): the z components stay exactly zero
  // and the trajectories agree to rounding, contacts and dipoles (R = 3). The two differ only in
  // the order of the floating-point operations, and the settling block is chaotic: the gap grows
  // from 0 (10 steps) to ~1e-14 d (100) and ~1e-11 d (500) with the bouncy linear law, ~1e-7 d at 1000.
  for (const std::string law : {"linear", "hertz"})
    for (const std::string tang : {"viscous", "static"}) {
      INFO(law << " / " << tang);
      const std::vector<std::string> sets = {"contact.normal=" + law, "contact.damping=" + std::string(law == "linear" ? "linear" : "nonlinear"),
                                             "contact.tangential=" + tang, "magnet.R=3", "container.length=0.03"};
      Container box;
      box.insertion = false;
      Simulation s2(DemConfig::from(params(sets, "2d")), box);
      auto sets3 = sets;
      sets3.push_back("sim.dimension=3");
      sets3.push_back("container.width=0.02");
      Simulation s3(DemConfig::from(params(sets3, "2d")), box);
      block([&](double x, double y, double dd) { s2.add_grain(x, y, dd); }, 8, 6, 7);
      block([&](double x, double y, double dd) { s3.add_grain(x, y, 0.01, dd, false); }, 8, 6, 7);
      s2.refresh();
      s3.refresh();
      for (int k = 0; k < 500; ++k) {
        s2.step();
        s3.step();
      }
      const auto &a = s2.grains(), &b = s3.grains();
      REQUIRE(a.size() == b.size());
      double dev = 0, zmax = 0, moved = 0;
      for (std::size_t i = 0; i < a.size(); ++i) {
        dev = std::max({dev, std::fabs(a.x[i] - b.x[i]), std::fabs(a.y[i] - b.y[i])});
        zmax = std::max({zmax, std::fabs(b.z[i] - 0.01), std::fabs(b.vz[i]), std::fabs(b.wx[i]), std::fabs(b.wy[i])});
        moved = std::max(moved, std::fabs(a.vy[i]));
      }
      CHECK(moved > 1e-4);  // the block does move (it settles)
      CHECK(dev < 1e-9 * d);
      CHECK(zmax == 0.0);
    }
}

TEST_CASE("3D cell lists (13 of 26 neighbour cells) hold exactly the pairs within reach", "[dem][3d]") {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const std::size_t n = 700;
  std::vector<double> x(n), y(n), z(n), r(n);
  for (std::size_t i = 0; i < n; ++i) {
    x[i] = 20 * d * u(rng);
    y[i] = 10 * d * u(rng);
    z[i] = 6 * d * u(rng);
    r[i] = 0.5 * d * (0.9 + 0.2 * u(rng));
  }
  for (const bool radii : {false, true}) {
    HalfList l;
    const double cut = radii ? 0.0 : 2.5 * d, skin = 0.3 * d;
    l.build(x, y, &z, radii ? r.data() : nullptr, cut, skin);
    std::size_t brute = 0, listed = 0;
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = i + 1; j < n; ++j) {
        const double lim = cut + skin + (radii ? r[i] + r[j] : 0.0);
        const double dx = x[j] - x[i], dy = y[j] - y[i], dz = z[j] - z[i];
        if (dx * dx + dy * dy + dz * dz < lim * lim) {
          ++brute;
          listed += std::binary_search(l.j.begin() + l.start[i], l.j.begin() + l.start[i + 1], std::uint32_t(j));
        }
      }
    CHECK(brute > 1000);
    CHECK(l.pairs() == brute);
    CHECK(listed == brute);
    for (std::size_t i = 0; i < n; ++i) CHECK(std::is_sorted(l.j.begin() + l.start[i], l.j.begin() + l.start[i + 1]));
  }
}

TEST_CASE("3D dipole sum equals the direct pair sum, and its near and far parts add up to it", "[dem][3d]") {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const std::size_t n = 400;
  std::vector<double> x(n), y(n), z(n), m(n);
  for (std::size_t i = 0; i < n; ++i) {
    x[i] = 30 * d * u(rng);
    y[i] = 12 * d * u(rng);
    z[i] = 8 * d * u(rng);
    m[i] = 1e-6 * (0.8 + 0.4 * u(rng));
  }
  const double b[3] = {0.3, 0.9, std::sqrt(1 - 0.09 - 0.81)};
  const double cut = 12.5 * d, kc = dipole::prefactor(1.0, 1.0);
  HalfList l;
  l.build(x, y, &z, nullptr, cut, d);
  DipoleSum s;
  s.prepare(l, n);
  auto sum = [&](DipoleSplit sp) {
    std::vector<double> fx(n, 0.0), fy(n, 0.0), fz(n, 0.0);
    s.add_forces_3d(x.data(), y.data(), z.data(), m.data(), kc, b, cut * cut, fx.data(), fy.data(), fz.data(), sp);
    return std::array<std::vector<double>, 3>{fx, fy, fz};
  };
  const auto all = sum({});
  double scale = 0, err = 0, px = 0, py = 0, pz = 0;
  for (std::size_t i = 0; i < n; ++i) {
    double f[3] = {0, 0, 0};
    for (std::size_t j = 0; j < n; ++j) {
      const double dx = x[i] - x[j], dy = y[i] - y[j], dz = z[i] - z[j];
      if (j == i || dx * dx + dy * dy + dz * dz >= cut * cut) continue;
      const auto F = dipole::pair_force(dx, dy, dz, b[0], b[1], b[2], kc * m[i] * m[j]);  // on i from j
      f[0] += F.x; f[1] += F.y; f[2] += F.z;
    }
    for (int a = 0; a < 3; ++a) {
      scale = std::max(scale, std::fabs(f[a]));
      err = std::max(err, std::fabs(f[a] - all[std::size_t(a)][i]));
    }
    px += all[0][i]; py += all[1][i]; pz += all[2][i];
  }
  CHECK(err < 1e-12 * scale);
  CHECK(std::fabs(px) + std::fabs(py) + std::fabs(pz) < 1e-12 * scale * double(n));  // Newton's third law
  const auto near = sum({DipolePart::Near, 2.0 * d, 1.0 / d}), far = sum({DipolePart::Far, 2.0 * d, 1.0 / d});
  double split_err = 0;
  for (std::size_t a = 0; a < 3; ++a)
    for (std::size_t i = 0; i < n; ++i) split_err = std::max(split_err, std::fabs(near[a][i] + far[a][i] - all[a][i]));
  CHECK(split_err < 1e-12 * scale);
}

TEST_CASE("3D collisions: restitution along any direction, momentum and angular momentum conserved", "[dem][3d]") {
  // Linear spring + linear damping (the 3D default): e is exact in closed form at every speed.
  // dt = 2e-7 s resolves the 32 us contact (the 5 us of Table 2.2 gives 6 steps per contact).
  auto cfg = config3({"time.dt=2e-7", "container.width=0.05", "friction.mu=0.5"});
  cfg.g = 0;
  const double nd[3] = {1 / std::sqrt(3.0), 1 / std::sqrt(3.0), 1 / std::sqrt(3.0)};
  SECTION("head-on along (1, 1, 1)") {
    Simulation sim(cfg, free_space());
    sim.add_grain(0, 0, 0, d, false);
    sim.add_grain(1.001 * d * nd[0], 1.001 * d * nd[1], 1.001 * d * nd[2], d, false);
    auto& g = sim.grains();
    const double v = 0.1;
    for (int a = 0; a < 3; ++a) {
      double* v0 = a == 0 ? &g.vx[0] : a == 1 ? &g.vy[0] : &g.vz[0];
      double* v1 = a == 0 ? &g.vx[1] : a == 1 ? &g.vy[1] : &g.vz[1];
      *v0 = 0.5 * v * nd[a];
      *v1 = -0.5 * v * nd[a];
    }
    sim.refresh();
    for (int s = 0; s < 2000; ++s) sim.step();
    const double vn = (g.vx[1] - g.vx[0]) * nd[0] + (g.vy[1] - g.vy[0]) * nd[1] + (g.vz[1] - g.vz[0]) * nd[2];
    CHECK(vn / v == Approx(cfg.laws.e).epsilon(0.01));
  }
  SECTION("oblique, spinning, with friction") {
    Simulation sim(cfg, free_space());
    sim.add_grain(0, 0, 0, d, false);
    sim.add_grain(0.3 * d, 0.9 * d, 0.5 * d, 1.1 * d, false);
    auto& g = sim.grains();
    g.vx[0] = 0.05; g.vy[0] = 0.08; g.vz[0] = 0.02; g.wx[0] = 50; g.w[0] = -30;
    g.vx[1] = -0.04; g.vy[1] = -0.06; g.vz[1] = 0.01; g.wy[1] = 80;
    sim.refresh();
    auto momenta = [&] {
      std::array<double, 6> p{};
      for (std::size_t i = 0; i < 2; ++i) {
        const double m = g.mass[i], I = g.inertia[i];
        p[0] += m * g.vx[i]; p[1] += m * g.vy[i]; p[2] += m * g.vz[i];
        p[3] += m * (g.y[i] * g.vz[i] - g.z[i] * g.vy[i]) + I * g.wx[i];
        p[4] += m * (g.z[i] * g.vx[i] - g.x[i] * g.vz[i]) + I * g.wy[i];
        p[5] += m * (g.x[i] * g.vy[i] - g.y[i] * g.vx[i]) + I * g.w[i];
      }
      return p;
    };
    const auto p0 = momenta();
    bool touched = false;
    for (int s = 0; s < 3000; ++s) {
      sim.step();
      touched |= g.contacts[0] > 0;
    }
    REQUIRE(touched);
    const auto p1 = momenta();
    const double ps = g.mass[0] * 0.1, ls = ps * d;
    for (int a = 0; a < 3; ++a) CHECK(std::fabs(p1[std::size_t(a)] - p0[std::size_t(a)]) < 1e-12 * ps);
    for (int a = 3; a < 6; ++a) CHECK(std::fabs(p1[std::size_t(a)] - p0[std::size_t(a)]) < 1e-12 * ls);
  }
}

TEST_CASE("walls: a sphere sliding along the front, back or left wall ends rolling at 5/7 of its speed", "[dem][3d]") {
  // Gravity presses the sphere onto the wall; friction (capped at mu_w F_n) spins it up until the
  // contact point is at rest. Angular momentum about the contact line is conserved throughout, so
  // v_final = v0 / (1 + I / (m l^2)) = 5/7 v0 for I = 2/5 m r^2 (l = r - delta/2 ~ r), for any mu_w.
  struct Case { const char* name; Vec3 g; int axis_v; };
  for (const Case c : {Case{"front", {0, 0, -1}, 0}, Case{"back", {0, 0, 1}, 1}, Case{"left", {-1, 0, 0}, 2}}) {
    for (const double mu : {0.2, 0.5}) {
      INFO(c.name << " wall, mu_w = " << mu);
      auto cfg = config3({"walls.mu=" + std::to_string(mu), "grain.diameter_sigma=0"});
      cfg.g_dir = c.g;
      Container box = free_space();
      box.left_wall = box.side_walls = true;
      Simulation sim(cfg, box);
      const double W = cfg.width, r = 0.5 * d;
      // At rest on its wall, 1 mm from any other wall.
      const double z = c.g.z < 0 ? r : c.g.z > 0 ? W - r : 0.5 * W;
      sim.add_grain(c.g.x < 0 ? r : 5 * d, 5 * d, z, d, false);
      auto& g = sim.grains();
      const double v0 = 0.05;
      // Slide along the wall: x for the side walls (the back wall along y), y for the left wall.
      double& v = c.axis_v == 0 ? g.vx[0] : g.vy[0];
      v = v0;
      sim.refresh();
      for (int s = 0; s < 20000; ++s) sim.step();  // 0.1 s: the slip ends after v0 (2/7) / (mu g) < 0.04 s
      CHECK(v / v0 == Approx(5.0 / 7.0).epsilon(2e-3));
      // Rolling: the contact point is at rest, so |w| r = v.
      const double w = std::sqrt(g.wx[0] * g.wx[0] + g.wy[0] * g.wy[0] + g.w[0] * g.w[0]);
      CHECK(w * r == Approx(v).epsilon(2e-3));
    }
  }
}

TEST_CASE("3D magnetic column (§4.2.3): stands below R grains above the fixed one, collapses above", "[dem][3d]") {
  // The 2D test's column in the middle of a wide 3D box, tilted 0.02 d out of line in x and z.
  auto column = [](double R, int N, double seconds) {
    auto cfg = config3({"magnet.R=" + std::to_string(R), "grain.diameter_sigma=0", "container.length=0.1",
                        "container.width=0.02", "contact.normal=hertz", "contact.damping=nonlinear"});
    Container box;
    box.insertion = false;
    Simulation sim(cfg, box);
    const double x0 = 0.05, z0 = 0.01;
    sim.add_grain(x0, 0.5 * d, z0, d, true);
    for (int k = 1; k <= N; ++k) sim.add_grain(x0 + 0.02 * d, 0.5 * d + k * d * 1.0001, z0 + 0.02 * d, d, false);
    sim.refresh();
    const auto steps = std::llround(seconds / cfg.dt);
    for (long long s = 0; s < steps; ++s) {
      sim.step();
      const auto& g = sim.grains();
      if (std::hypot(g.x.back() - x0, g.z.back() - z0) > 0.5 * d || g.y.back() < N * d) return true;
    }
    return false;
  };
  const double R = 4.0;
  CHECK_FALSE(column(R, int(R) - 1, 0.6));
  CHECK(column(R, int(R) + 1, 0.6));
}

TEST_CASE("3D parameters: the box must be wider than a grain, the 2D wall models are refused", "[dem][3d]") {
  CHECK_THROWS_WITH(config3({"container.width=0.5e-3"}), Catch::Contains("container.width"));
  CHECK_THROWS_WITH(config3({"walls.model=drag"}), Catch::Contains("walls.model"));
  CHECK_THROWS_WITH(DemConfig::from(params({"container.width=1e-3"}, "2d")), Catch::Contains("container.width"));
}
