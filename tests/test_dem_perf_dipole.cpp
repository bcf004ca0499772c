// [dem][perf] correctness of the fast dipole sum (particles/dipole_sum.hpp): it equals the
// reference pair kernel summed over all pairs inside the cutoff, obeys Newton's third law, and
// gives bit-identical forces and trajectories for any number of OpenMP threads.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "particles/dem.hpp"
#include "particles/dipole_kernel.hpp"
#include "particles/dipole_sum.hpp"
#include "particles/neighbour_list.hpp"
#include "particles/threads.hpp"
#include "test_dem_util.hpp"

using namespace magpile;
using namespace magpile::dem;

namespace {
constexpr double d = 0.8e-3;

using Cloud = testing::DipoleCloud;
// A random 2D cloud with a random 3D field direction (test_dem_util.hpp).
Cloud cloud(unsigned seed, int n) { return testing::random_cloud(seed, n, false, true, d); }

struct Sum { std::vector<double> fx, fy; };

Sum fast(const Cloud& c, double rc, int threads) {
  HalfList l;
  l.build(c.x, c.y, nullptr, rc, 1.0 * d);
  DipoleSum s;
  s.prepare(l, c.x.size());
  Sum f{std::vector<double>(c.x.size(), 0.0), std::vector<double>(c.x.size(), 0.0)};
  set_threads(threads);
  s.add_forces(c.x.data(), c.y.data(), c.m.data(), dipole::prefactor(1.0, 1.0), c.b[0], c.b[1], rc * rc, f.fx.data(),
               f.fy.data());
  set_threads(0);
  return f;
}
// The state after `steps` steps, on `threads` threads, of a simulation of the settings without insertion whose
// grains place(sim, jitter) adds (jitter(): uniform in +-amp, seeded): what the thread-count tests compare; get
// picks the arrays.
template <class Place, class Get>
std::vector<std::vector<double>> run_on_threads(int threads, const std::vector<std::string>& sets, unsigned seed, double amp,
                                               int steps, const Place& place, const Get& get) {
  set_threads(threads);
  const auto cfg = magpile::dem::testing::config(sets);
  Container box;
  box.insertion = false;
  Simulation sim(cfg, box);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-amp, amp);
  place(sim, [&] { return u(rng); });
  sim.refresh();
  for (int s = 0; s < steps; ++s) sim.step();
  set_threads(0);
  return get(sim);
}

}  // namespace

TEST_CASE("fast dipole sum equals the reference pair kernel over all pairs (1e-12 relative)", "[dem][perf]") {
  const double rc = 12.5 * d;
  for (unsigned seed : {1u, 2u, 3u}) {
    const Cloud c = cloud(seed, 700);
    const std::size_t n = c.x.size();
    // Reference: every pair i < j inside the cutoff, the 3D kernel with dz = 0.
    std::vector<double> rx(n, 0.0), ry(n, 0.0), scale(n, 0.0);
    std::size_t inside = 0;
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = i + 1; j < n; ++j) {
        const double dx = c.x[j] - c.x[i], dy = c.y[j] - c.y[i];
        if (dx * dx + dy * dy >= rc * rc) continue;
        ++inside;
        const auto F = dipole::pair_force(dx, dy, 0.0, c.b[0], c.b[1], c.b[2], dipole::prefactor(c.m[i], c.m[j]));
        rx[j] += F.x; ry[j] += F.y; rx[i] -= F.x; ry[i] -= F.y;
        const double a = std::hypot(F.x, F.y);
        scale[i] += a; scale[j] += a;
      }
    REQUIRE(inside > 50000);
    const Sum f = fast(c, rc, 1);
    double sx = 0, sy = 0, stot = 0;
    for (std::size_t k = 0; k < n; ++k) {
      CHECK(std::fabs(f.fx[k] - rx[k]) <= 1e-12 * scale[k]);
      CHECK(std::fabs(f.fy[k] - ry[k]) <= 1e-12 * scale[k]);
      sx += f.fx[k]; sy += f.fy[k]; stot += scale[k];
    }
    // Newton's third law: the internal forces sum to zero.
    CHECK(std::fabs(sx) < 1e-13 * stot);
    CHECK(std::fabs(sy) < 1e-13 * stot);
  }
}

TEST_CASE("pair_force_2d is pair_force in the plane, for any field direction", "[dem][perf]") {
  std::mt19937_64 rng(11);
  std::normal_distribution<double> g(0.0, 1.0);
  for (int k = 0; k < 1000; ++k) {
    const double dx = d * g(rng), dy = d * g(rng), a = g(rng), b = g(rng), z = g(rng);
    const double s = std::sqrt(a * a + b * b + z * z), K = 1e-12 * std::fabs(g(rng));
    const auto F3 = dipole::pair_force(dx, dy, 0.0, a / s, b / s, z / s, K);
    const auto F2 = dipole::pair_force_2d(dx, dy, a / s, b / s, K);
    const double r2 = dx * dx + dy * dy, scale = 8 * K / (r2 * r2);  // bounds each term of the force
    CHECK(std::fabs(F2.x - F3.x) <= 1e-14 * scale);
    CHECK(std::fabs(F2.y - F3.y) <= 1e-14 * scale);
  }
}

TEST_CASE("the 1/r forms of the pair force (the split parts) agree with pair_force to rounding", "[dem][perf]") {
  std::mt19937_64 rng(12);
  std::normal_distribution<double> g(0.0, 1.0);
  for (int k = 0; k < 1000; ++k) {
    const double dx = d * g(rng), dy = d * g(rng), dz = d * g(rng), a = g(rng), b = g(rng), z = g(rng);
    const double s = std::sqrt(a * a + b * b + z * z), K = 1e-12 * std::fabs(g(rng));
    const double r2 = dx * dx + dy * dy + dz * dz, scale = 8 * K / (r2 * r2);
    const auto F = dipole::pair_force(dx, dy, dz, a / s, b / s, z / s, K);
    const auto Fi = dipole::pair_force_inv_r(dx, dy, dz, 1.0 / std::sqrt(r2), a / s, b / s, z / s, K);
    CHECK(std::fabs(Fi.x - F.x) <= 1e-14 * scale);
    CHECK(std::fabs(Fi.y - F.y) <= 1e-14 * scale);
    CHECK(std::fabs(Fi.z - F.z) <= 1e-14 * scale);
    const double q2 = dx * dx + dy * dy;
    const auto F2 = dipole::pair_force_2d(dx, dy, a / s, b / s, K);
    const auto F2i = dipole::pair_force_2d_inv_r(dx, dy, 1.0 / std::sqrt(q2), a / s, b / s, K);
    CHECK(std::fabs(F2i.x - F2.x) <= 1e-14 * 8 * K / (q2 * q2));
    CHECK(std::fabs(F2i.y - F2.y) <= 1e-14 * 8 * K / (q2 * q2));
  }
}

TEST_CASE("a list is valid until some grain has moved more than half its skin, wherever it sits (2D and 3D)", "[dem][perf]") {
  // The skin rule of neighbour_list.hpp: a grain anywhere in the arrays (the check runs in stretches
  // of 256) moving 0.499 skin keeps the list, 0.501 skin asks for a rebuild; an anchored list
  // (positions and reach only, as the dipole sums use) follows the same rule.
  const Cloud c = cloud(5, 700);
  const std::vector<double>&x = c.x, &y = c.y;
  std::vector<double> z(x.size());
  for (std::size_t k = 0; k < z.size(); ++k) z[k] = 10 * d * double(k % 97) / 97.0;  // a slab 10 d thick in 3D
  const double skin = 0.25 * d;
  for (const bool d3 : {false, true}) {
    const std::vector<double>* zp = d3 ? &z : nullptr;
    HalfList built, anchored;
    built.build(x, y, zp, nullptr, 3 * d, skin);
    anchored.anchor(x, y, zp, 3 * d, skin);
    CHECK(anchored.pairs() == 0);
    CHECK(built.pairs() > 0);
    for (const std::size_t i : {std::size_t(0), std::size_t(255), std::size_t(256), std::size_t(511), std::size_t(699)})
      for (const double f : {0.499, 0.501}) {
        // Displaced by f skin along a diagonal of the plane (or of space in 3D).
        const double step = f * skin / std::sqrt(d3 ? 3.0 : 2.0);
        auto mx = x, my = y, mz = z;
        mx[i] += step;
        my[i] -= step;
        mz[i] += step;
        const std::vector<double>* mzp = d3 ? &mz : nullptr;
        INFO("grain " << i << ", moved " << f << " skin, 3D " << d3);
        CHECK(built.needs_rebuild(mx, my, mzp) == (f > 0.5));
        CHECK(anchored.needs_rebuild(mx, my, mzp) == (f > 0.5));
      }
  }
}

TEST_CASE("fast dipole sum is bit-identical for 1, 2 and 3 threads", "[dem][perf]") {
  const Cloud c = cloud(5, 900);
  const Sum a = fast(c, 12.5 * d, 1), b = fast(c, 12.5 * d, 2), e = fast(c, 12.5 * d, 3);
  CHECK(a.fx == b.fx);
  CHECK(a.fy == b.fy);
  CHECK(a.fx == e.fx);
  CHECK(a.fy == e.fy);
}

TEST_CASE("a magnetic DEM trajectory is bit-identical at 1 and 2 threads", "[dem][perf]") {
  // With two threads the contact loop runs on one thread while the other starts on the dipole
  // blocks (force_field.cpp, ForceField::compute): k = 1, the near part of multiple time stepping, and 3D.
  const std::vector<std::vector<std::string>> cases{
      {}, {"magnet.mts_every=5", "magnet.mts_split=2.5", "magnet.mts_switch=1"}, {"sim.dimension=3", "container.width=0.004"}};
  for (const auto& extra : cases) {
    const bool d3 = extra.size() == 2;
    INFO((extra.empty() ? std::string("k = 1") : extra.front()));
    auto trajectory = [&](int threads) {
      std::vector<std::string> sets{"magnet.R=5", "magnet.field_direction=0.3,1,0.2"};
      sets.insert(sets.end(), extra.begin(), extra.end());
      auto place = [d3](Simulation& sim, const auto& jitter) {
        for (int i = 0; i < 20; ++i)
          for (int j = 0; j < 12; ++j) {
            const double x = (i + 0.6 + jitter()) * 1.15 * d, y = (j + 0.6 + jitter()) * 1.15 * d;
            if (d3) sim.add_grain(x, y, (2.5 + 40 * jitter()) * d, sim.sample_diameter(), false);
            else sim.add_grain(x, y, sim.sample_diameter());
          }
      };
      return run_on_threads(threads, sets, 3, 0.02, 400, place, [](Simulation& sim) {
        REQUIRE(sim.magnet_pair_list().pairs() > 5000);
        return std::vector<std::vector<double>>{sim.grains().x, sim.grains().y, sim.grains().z, sim.grains().vx, sim.grains().vy};
      });
    };
    const auto one = trajectory(1), two = trajectory(2);
    CHECK(one == two);
    // The run moved (2 ms of fall and dipole attraction), so this compares a dynamic state.
    double vmax = 0;
    for (double v : one[4]) vmax = std::max(vmax, std::fabs(v));
    CHECK(vmax > 1e-3);
  }
}

TEST_CASE("the 3D contact pass at R = 0, its selection and terms shared by threads, is bit-identical at 1, 2 and 3 threads", "[dem][perf]") {
  // More rows than one selection chunk and more touching entries than one terms chunk, with static friction
  // (its springs are kept or reset by the selection), pressed between the walls and settling.
  auto trajectory = [](int threads) {
    // Equal grains on a cubic lattice 1 % closer than a diameter, the outer layers pressed on the walls.
    auto place = [](Simulation& sim, const auto& jitter) {
      for (int i = 0; i < 24; ++i)
        for (int j = 0; j < 14; ++j)
          for (int k = 0; k < 4; ++k) {
            const double x = (i + 0.6 + jitter()) * 0.99 * d, y = (j + 0.6 + jitter()) * 0.99 * d;
            sim.add_grain(x, y, (k + 0.5 + jitter()) * 0.99 * d, sim.sample_diameter(), false);
          }
    };
    return run_on_threads(threads, {"sim.dimension=3", "container.width=0.0032", "magnet.R=0", "contact.tangential=static",
                                    "grain.diameter_sigma=0"},
                          11, 0.005, 300, place, [](Simulation& sim) {
                            REQUIRE(sim.grains().size() > 2 * ForceField::kContactRowChunk);
                            const auto& g = sim.grains();
                            std::int64_t touching = 0;  // each grain-grain contact counted at both grains
                            for (auto c : g.contacts) touching += c;
                            INFO("contacts counted " << touching);
                            REQUIRE(touching > std::int64_t(4 * ForceField::kContactTermChunk));
                            return std::vector<std::vector<double>>{g.x, g.y, g.z, g.vx, g.wx};
                          });
  };
  const auto one = trajectory(1);
  CHECK(one == trajectory(2));
  CHECK(one == trajectory(3));
  double wmax = 0;
  for (double w : one[4]) wmax = std::max(wmax, std::fabs(w));
  CHECK(wmax > 0);  // frictional contacts acted
}

TEST_CASE("the threaded contact loop and kicks (above kParallelGrains) are bit-identical at 1 and 2 threads", "[dem][perf]") {
  // A 150 x 150 block of pressed grains on the base: all contact and kick loops run
  // their parallel branch (22 500 grains > kParallelGrains).
  REQUIRE(150 * 150 > int(kParallelGrains));
  auto trajectory = [](int threads) {
    // Equal grains on a square lattice 0.5 % closer than a diameter: every neighbour in contact.
    auto place = [](Simulation& sim, const auto& jitter) {
      for (int i = 0; i < 150; ++i)
        for (int j = 0; j < 150; ++j) {
          const double x = (i + 0.6 + jitter()) * 0.995 * d, y = (j + 0.6 + jitter()) * 0.995 * d;
          sim.add_grain(x, y, sim.sample_diameter());
        }
    };
    return run_on_threads(threads, {"contact.tangential=static", "container.length=0.2", "grain.diameter_sigma=0"}, 5, 0.01, 60,
                          place, [](Simulation& sim) {
                            const auto& g = sim.grains();
                            return std::vector<std::vector<double>>{g.x, g.y, g.vx, g.w, g.fx};
                          });
  };
  const auto one = trajectory(1), two = trajectory(2);
  CHECK(one == two);
  double wmax = 0;
  for (double w : one[3]) wmax = std::max(wmax, std::fabs(w));
  CHECK(wmax > 0);  // contacts with friction acted
}
