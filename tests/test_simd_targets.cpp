// [simd] The dipole block kernel (particles/dipole_block.cpp) on every SIMD target this binary has and
// this CPU runs (core/simd.hpp), each against the reference pair kernel (dipole::pair_force weighted by
// dipole::near_weight, summed over all pairs inside the cutoff): the whole sum and both parts of the
// multiple-time-stepping split, 2D and 3D, to 1e-12 of each grain's force scale; and each target
// deterministic (the same bits twice, and at 1 and 2 threads). The integrator's kick and drift on every target
// against the scalar update (fixed grains unmoved, a mobile grain's non-finite state flagged).
#include <catch2/catch.hpp>

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "core/errors.hpp"
#include "core/simd.hpp"
#include "particles/dipole_kernel.hpp"
#include "particles/dipole_sum.hpp"
#include "particles/grains.hpp"
#include "particles/integrator.hpp"
#include "particles/neighbour_list.hpp"
#include "particles/threads.hpp"
#include "test_dem_util.hpp"

using namespace magpile;
using namespace magpile::dem;

namespace {
constexpr double d = 0.8e-3;

// A random cloud (test_dem_util.hpp), its field in the plane in 2D.
using Cloud = testing::DipoleCloud;
Cloud cloud(unsigned seed, int n, bool d3) { return testing::random_cloud(seed, n, d3, false, d); }

using Forces = std::vector<std::vector<double>>;

Forces fast(const Cloud& c, double rc, DipoleSplit split, int threads) {
  const bool d3 = !c.z.empty();
  const std::size_t n = c.x.size();
  HalfList l;
  l.build(c.x, c.y, d3 ? &c.z : nullptr, nullptr, rc, 1.0 * d);
  DipoleSum s;
  s.prepare(l, n);
  Forces f(3, std::vector<double>(n, 0.0));
  set_threads(threads);
  const double kc = dipole::prefactor(1.0, 1.0);
  if (d3)
    s.add_forces_3d(c.x.data(), c.y.data(), c.z.data(), c.m.data(), kc, c.b, rc * rc, f[0].data(), f[1].data(), f[2].data(),
                    split);
  else
    s.add_forces(c.x.data(), c.y.data(), c.m.data(), kc, c.b[0], c.b[1], rc * rc, f[0].data(), f[1].data(), split);
  set_threads(0);
  return f;
}

// Every pair i < j inside the cutoff, the 3D kernel (dz = 0 in 2D), weighted by the split's part;
// scale[k] sums |F| over grain k's pairs.
Forces reference(const Cloud& c, double rc, DipoleSplit split, std::vector<double>& scale) {
  const bool d3 = !c.z.empty();
  const std::size_t n = c.x.size();
  Forces f(3, std::vector<double>(n, 0.0));
  scale.assign(n, 0.0);
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j) {
      const double dx = c.x[j] - c.x[i], dy = c.y[j] - c.y[i], dz = d3 ? c.z[j] - c.z[i] : 0.0;
      const double r2 = dx * dx + dy * dy + dz * dz;
      if (r2 >= rc * rc) continue;
      double w = 1;
      if (split.part != DipolePart::All) {
        const double S = dipole::near_weight(std::sqrt(r2), split.r_in, split.inv_width);
        w = split.part == DipolePart::Near ? S : 1 - S;
      }
      const auto F = dipole::pair_force(dx, dy, dz, c.b[0], c.b[1], c.b[2], w * dipole::prefactor(c.m[i], c.m[j]));
      const double Fk[3] = {F.x, F.y, F.z};
      for (int a = 0; a < 3; ++a) {
        f[std::size_t(a)][j] += Fk[a];
        f[std::size_t(a)][i] -= Fk[a];
      }
      const double mag = std::sqrt(F.x * F.x + F.y * F.y + F.z * F.z);
      scale[i] += mag;
      scale[j] += mag;
    }
  return f;
}

// The largest error over grains and components, in units of the grain's force scale.
double worst_error(const Forces& f, const Forces& ref, const std::vector<double>& scale) {
  double worst = 0;
  for (std::size_t k = 0; k < scale.size(); ++k)
    for (std::size_t a = 0; a < 3; ++a)
      if (scale[k] > 0) worst = std::max(worst, std::fabs(f[a][k] - ref[a][k]) / scale[k]);
  return worst;
}

struct Restore {  // back to the CPU's best target whatever a check does
  ~Restore() { simd::restrict_to(""); }
};
}  // namespace

TEST_CASE("every SIMD target's dipole block equals the reference pair kernel (2D, 3D, whole and split, 1e-12)", "[simd]") {
  Restore restore;
  const auto targets = simd::available_targets();
  REQUIRE(!targets.empty());
  const double rc = 12.5 * d;
  const DipoleSplit parts[] = {{}, {DipolePart::Near, 2 * d, 1 / d}, {DipolePart::Far, 2 * d, 1 / d}};
  for (const bool d3 : {false, true}) {
    const Cloud c = cloud(d3 ? 5u : 4u, d3 ? 500 : 700, d3);
    for (const DipoleSplit& split : parts) {
      std::vector<double> scale;
      const Forces ref = reference(c, rc, split, scale);
      for (const auto& t : targets) {
        simd::restrict_to(t);
        INFO("target " << t << (d3 ? ", 3D" : ", 2D") << ", part " << int(split.part));
        CHECK(simd::target() == t);
        const Forces f = fast(c, rc, split, 1);
        CHECK(worst_error(f, ref, scale) < 1e-12);
        CHECK(fast(c, rc, split, 1) == f);  // deterministic
        CHECK(fast(c, rc, split, 2) == f);  // at any thread count
      }
    }
  }
}

TEST_CASE("MAGPILE_SIMD names a target this CPU runs, or the error lists those it does", "[simd]") {
  Restore restore;
  const auto targets = simd::available_targets();
  REQUIRE(!targets.empty());
  CHECK_THROWS_AS(simd::restrict_to("avx9000"), InputError);
  CHECK_THROWS_WITH(simd::restrict_to("avx9000"), Catch::Contains("MAGPILE_SIMD") && Catch::Contains("avx9000") &&
                                                      Catch::Contains(targets.front()));
  // Restricting to the worst target runs it; lifting the restriction returns to the best.
  simd::restrict_to(targets.back());
  CHECK(simd::target() == targets.back());
  simd::restrict_to("");
  CHECK(simd::target() == targets.front());
}

TEST_CASE("every SIMD target's kick and drift equal the scalar update, fixed grains unmoved (1e-15)", "[simd]") {
  // 37 grains: whole vectors and a tail on every target; every fifth grain fixed (stuck to the base).
  Restore restore;
  Grains g0;
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int k = 0; k < 37; ++k) {
    g0.add(k, 0.01 + 1e-3 * u(rng), 0.02 + 1e-3 * u(rng), 0.0, d, 7500, 0.0);
    const auto i = g0.size() - 1;
    g0.vx[i] = 0.1 * u(rng); g0.vy[i] = 0.1 * u(rng); g0.w[i] = 10 * u(rng);
    g0.fx[i] = 1e-5 * u(rng); g0.fy[i] = 1e-5 * u(rng); g0.torque[i] = 1e-9 * u(rng);
    g0.fixed[i] = k % 5 == 0 ? 1 : 0;
  }
  const double h = 2.5e-6, dt = 5e-6;
  auto close = [](double a, double b) { return std::fabs(a - b) <= 1e-15 * std::max(std::fabs(b), 1e-300); };
  for (const auto& t : simd::available_targets()) {
    simd::restrict_to(t);
    INFO("target " << t);
    Grains g = g0;
    half_kick_and_drift(g, h, dt);
    CHECK_FALSE(half_kick(g, h));
    for (std::size_t i = 0; i < g.size(); ++i) {
      INFO("grain " << i);
      if (g0.fixed[i]) {
        CHECK((g.x[i] == g0.x[i] && g.y[i] == g0.y[i] && g.vx[i] == g0.vx[i] && g.vy[i] == g0.vy[i] && g.w[i] == g0.w[i] &&
               g.phi[i] == g0.phi[i]));
        continue;
      }
      const double vx = g0.vx[i] + h * g0.fx[i] * g0.inv_mass[i], vy = g0.vy[i] + h * g0.fy[i] * g0.inv_mass[i];
      const double w = g0.w[i] + h * g0.torque[i] * g0.inv_inertia[i];
      CHECK(close(g.x[i], g0.x[i] + dt * vx));
      CHECK(close(g.y[i], g0.y[i] + dt * vy));
      CHECK(close(g.phi[i], g0.phi[i] + dt * w));
      CHECK(close(g.vx[i], vx + h * g0.fx[i] * g0.inv_mass[i]));
      CHECK(close(g.w[i], w + h * g0.torque[i] * g0.inv_inertia[i]));
    }
    // 3D: the third axis and the two other rotations alike.
    Grains g3 = g0;
    g3.dim = 3;
    for (std::size_t i = 0; i < g3.size(); ++i) {
      g3.vz[i] = 0.1 * u(rng); g3.wx[i] = 10 * u(rng); g3.wy[i] = 10 * u(rng);
      g3.fz[i] = 1e-5 * u(rng); g3.tqx[i] = 1e-9 * u(rng); g3.tqy[i] = 1e-9 * u(rng);
    }
    const Grains g30 = g3;
    half_kick_and_drift(g3, h, dt);
    CHECK_FALSE(half_kick(g3, h));
    for (std::size_t i = 0; i < g3.size(); ++i) {
      INFO("3D grain " << i);
      if (g30.fixed[i]) {
        CHECK((g3.z[i] == g30.z[i] && g3.vz[i] == g30.vz[i] && g3.wx[i] == g30.wx[i] && g3.wy[i] == g30.wy[i]));
        continue;
      }
      const double vz = g30.vz[i] + h * g30.fz[i] * g30.inv_mass[i], wx = g30.wx[i] + h * g30.tqx[i] * g30.inv_inertia[i];
      CHECK(close(g3.z[i], g30.z[i] + dt * vz));
      CHECK(close(g3.vz[i], vz + h * g30.fz[i] * g30.inv_mass[i]));
      CHECK(close(g3.wx[i], wx + h * g30.tqx[i] * g30.inv_inertia[i]));
    }
    Grains bad3 = g30;
    bad3.fz[7] = NAN;
    CHECK(half_kick(bad3, h));
    // A mobile grain's non-finite force is flagged; a fixed grain's is not (it does not move).
    Grains bad = g0;
    bad.fx[3] = NAN;
    CHECK(half_kick(bad, h));
    Grains held = g0;
    held.fx[5] = NAN;
    CHECK_FALSE(half_kick(held, h));
    CHECK(held.vx[5] == g0.vx[5]);
  }
}
