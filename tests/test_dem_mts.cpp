// [dem][mts] multiple time stepping (impulse r-RESPA; particles/dem.hpp): the near and
// far parts of the dipole sum add up to the whole, the switch is smooth, the far kicks conserve
// momentum exactly (Newton's third law holds in each part), and the trajectory converges to the
// single-step one at second order in the outer step k dt, as r-RESPA must.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>
#include <vector>

#include "particles/dem.hpp"
#include "particles/dipole_kernel.hpp"
#include "particles/dipole_sum.hpp"
#include "test_dem_util.hpp"

using namespace magpile;
using namespace magpile::dem;

namespace {
constexpr double d = 0.8e-3;
}

TEST_CASE("near_weight is a C1 step from 1 at r_in to 0 at r_in + width", "[dem][mts]") {
  const double r_in = 2 * d, w = d, iw = 1 / w;
  CHECK(dipole::near_weight(0.5 * d, r_in, iw) == 1.0);
  CHECK(dipole::near_weight(r_in, r_in, iw) == 1.0);
  CHECK(dipole::near_weight(r_in + 0.5 * w, r_in, iw) == Approx(0.5).margin(1e-15));
  CHECK(dipole::near_weight(r_in + w, r_in, iw) == 0.0);
  CHECK(dipole::near_weight(10 * d, r_in, iw) == 0.0);
  // Zero slope at both ends (central differences over 1e-6 of the width).
  const double h = 1e-6 * w;
  for (double r : {r_in, r_in + w})
    CHECK((dipole::near_weight(r + h, r_in, iw) - dipole::near_weight(r - h, r_in, iw)) / (2 * h) * w ==
          Approx(0).margin(1e-5));
}

TEST_CASE("near part (short list) plus far part (full list) equals the whole dipole sum", "[dem][mts]") {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<double> x, y, m;
  for (int k = 0; k < 700; ++k) {
    x.push_back(40 * d * u(rng));
    y.push_back(20 * d * u(rng));
    m.push_back(1e-6 * (0.5 + u(rng)));
  }
  const double rc = 12.5 * d, split = 3 * d, sw = d, bx = 0.28, by = std::sqrt(1 - 0.28 * 0.28);
  const std::size_t n = x.size();
  auto sum = [&](double cut, DipoleSplit s) {
    HalfList l;
    l.build(x, y, nullptr, cut, d);
    DipoleSum ds;
    ds.prepare(l, n);
    std::vector<double> fx(n, 0.0), fy(n, 0.0);
    ds.add_forces(x.data(), y.data(), m.data(), dipole::prefactor(1.0, 1.0), bx, by, cut * cut, fx.data(), fy.data(), s);
    return std::pair{fx, fy};
  };
  const auto all = sum(rc, {});
  const auto nr = sum(split, {DipolePart::Near, split - sw, 1 / sw});
  const auto fr = sum(rc, {DipolePart::Far, split - sw, 1 / sw});
  double worst = 0, scale = 0, far_share = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const double s = std::hypot(all.first[k], all.second[k]);
    scale = std::max(scale, s);
    worst = std::max(worst, std::hypot(nr.first[k] + fr.first[k] - all.first[k], nr.second[k] + fr.second[k] - all.second[k]));
    far_share += std::hypot(fr.first[k], fr.second[k]) / double(n);
  }
  CHECK(worst <= 1e-12 * scale);
  CHECK(far_share > 0);  // the far part is not empty: the split is real
  // Newton's third law in each part: the net far force vanishes.
  double sx = 0, sy = 0;
  for (std::size_t k = 0; k < n; ++k) { sx += fr.first[k]; sy += fr.second[k]; }
  CHECK(std::hypot(sx, sy) <= 1e-12 * scale * double(n));
}

namespace {
// A sparse gas of strongly magnetic grains, 2.6 d apart (nobody touches within the run), in no
// container and without gravity: only dipole forces act, so the trajectory error is the
// integrator's alone. Returns x, y, vx, vy, mass after `steps` steps.
std::vector<std::vector<double>> gas_run(int k, int steps) {
  auto cfg = magpile::dem::testing::config({"magnet.R=10", "magnet.mts_every=" + std::to_string(k),
                                            "magnet.mts_split=3", "magnet.mts_switch=1", "insert.interval=0"});
  cfg.g = 0;
  Container box{false, false, false, false};
  Simulation sim(cfg, box);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-0.15, 0.15);
  for (int i = 0; i < 14; ++i)
    for (int j = 0; j < 8; ++j) sim.add_grain((2.6 * i + u(rng)) * d, (2.6 * j + u(rng)) * d, sim.sample_diameter());
  sim.refresh();
  for (int t = 0; t < steps; ++t) sim.step();
  const Grains& g = sim.grains();
  return {g.x, g.y, g.vx, g.vy, g.mass};
}
}  // namespace

TEST_CASE("r-RESPA conserves momentum and converges at second order in the outer step", "[dem][mts]") {
  const int steps = 2400;  // 12 ms
  const auto ref = gas_run(1, steps), a = gas_run(4, steps), b = gas_run(8, steps), c = gas_run(16, steps);
  const std::size_t n = ref[0].size();
  auto err = [&](const std::vector<std::vector<double>>& s) {
    double e = 0;
    for (std::size_t i = 0; i < n; ++i) e += std::hypot(s[0][i] - ref[0][i], s[1][i] - ref[1][i]);
    return e / double(n);
  };
  double moved = 0, px = 0, py = 0, pscale = 0;
  for (std::size_t i = 0; i < n; ++i) {
    moved += std::hypot(c[2][i], c[3][i]) * 12e-3 / double(n);
    px += c[4][i] * c[2][i];
    py += c[4][i] * c[3][i];
    pscale += c[4][i] * std::hypot(c[2][i], c[3][i]);
  }
  INFO("mean displacement scale " << moved / d << " d; errors " << err(a) / d << " " << err(b) / d << " " << err(c) / d << " d");
  CHECK(moved > 0.05 * d);
  CHECK(std::hypot(px, py) <= 1e-12 * pscale);
  CHECK(err(c) < 1e-3 * d);  // small against a grain
  // Doubling k quadruples the error (second order): allow 3 to 5.
  CHECK(err(b) / err(a) == Approx(4).margin(1.0));
  CHECK(err(c) / err(b) == Approx(4).margin(1.0));
}
