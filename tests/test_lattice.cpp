// Lattice sums and continuum integrals (thesis §3.4, §3.5.6, §4.2.6): the thesis's numbers.
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>
#include <random>

#include "core/errors.hpp"
#include "particles/lattice_sums.hpp"

using namespace magpile;
using lattice::Layer;

TEST_CASE("hexagonal layers have 3l(l+1)+1 grains", "[lattice]") {
  for (int l = 0; l <= 6; ++l) CHECK(lattice::layer_sites(Layer::Hexagon, l).size() == std::size_t(3 * l * (l + 1) + 1));
  CHECK(lattice::layer_sites(Layer::Square, 3).size() == 49u);
  CHECK(lattice::layer_sites(Layer::Row, 4).size() == 9u);
  CHECK_THROWS_AS(lattice::layer_sites(Layer::Hexagon, -1), InputError);
}

TEST_CASE("a grain resting on a hexagonal layer: -F_v alone, saturating at -0.2746 F_v (Fig 3.17)", "[lattice]") {
  CHECK(lattice::probe_force(Layer::Hexagon, 0, 1.0).y == Approx(-1.0).epsilon(1e-12));
  double prev = -1.0;
  for (int l = 1; l <= 12; ++l) {  // cancellation grows with every ring
    const double f = lattice::probe_force(Layer::Hexagon, l, 1.0).y;
    CHECK(f > prev);
    CHECK(f < 0);
    prev = f;
  }
  const double f50 = lattice::probe_force(Layer::Hexagon, 50, 1.0).y;
  CHECK(f50 == Approx(-0.2746).margin(5e-5));
  CHECK(std::abs(lattice::probe_force(Layer::Hexagon, 100, 1.0).y - f50) < 1e-4);
  // Symmetry: no horizontal force above the centre.
  const Vec3 f = lattice::probe_force(Layer::Hexagon, 50, 1.0);
  CHECK(std::abs(f.x) < 1e-12);
  CHECK(std::abs(f.z) < 1e-12);
}

TEST_CASE("the force above a large hexagon decays to the continuum (sheet) limit with height (Fig 3.18)", "[lattice]") {
  const double f1 = lattice::probe_force(Layer::Hexagon, 50, 1.0).y;
  const double f15 = lattice::probe_force(Layer::Hexagon, 50, 1.5).y;
  const double f2 = lattice::probe_force(Layer::Hexagon, 50, 2.0).y;
  CHECK(std::abs(f15) < 0.05 * std::abs(f1));
  CHECK(std::abs(f2) < 1e-3);
  // The continuum sheet itself: exactly zero (eq. 3.52).
  const auto sheet = lattice::sheet_vertical_force();
  CHECK(std::abs(sheet.value) < 1e-14);
  CHECK(sheet.error < 1e-12);
  // A square layer cancels too: from -F_v alone to a small remainder.
  CHECK(std::abs(lattice::probe_force(Layer::Square, 60, 2.0).y) < 2e-3);
}

TEST_CASE("radial sums: F_6 = 1.5 F_v and F_18 = 1.76 F_v for any hexagon orientation (§4.2.6)", "[lattice]") {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(0, std::numbers::pi);
  for (int k = 0; k < 25; ++k) {
    const double a = u(rng);
    const auto f6 = lattice::hexagon_radial_sum(1, a);
    CHECK(f6.neighbours == 6);
    CHECK(f6.value == Approx(-1.5).epsilon(1e-12));  // negative: net cohesion
    const auto f18 = lattice::hexagon_radial_sum(2, a);
    CHECK(f18.neighbours == 18);
    // Exact: -3/2 - 3/(2*9) - 3/(2*16) = -1.7604...
    CHECK(f18.value == Approx(-1.5 - 1.0 / 6.0 - 3.0 / 32.0).epsilon(1e-12));
    CHECK(f18.value == Approx(-1.76).margin(0.001));
  }
}

TEST_CASE("rod: F_z = -m_s chi B A / (pi h^3), the thesis's -9/32 drops a power of cos (eq. 3.60)", "[lattice]") {
  const auto rod = lattice::rod_vertical_force();
  CHECK(rod.value == Approx(-1.0 / std::numbers::pi).epsilon(1e-10));
  CHECK(rod.error < 1e-9);
  CHECK(std::abs(rod.value - (-9.0 / 32.0)) > 1000 * rod.error);
  // The discrete row of touching grains tends to the rod with A = V/d far away: F/F_v -> -(2/3)(d/h)^3.
  for (double h : {8.0, 16.0}) {
    const double f = lattice::probe_force(Layer::Row, 4000, h).y;
    CHECK(f == Approx(-(2.0 / 3.0) / (h * h * h)).epsilon(2e-3));
  }
  // ... and close to the row, discreteness matters: a touching row gives -1 - 2 * small contributions.
  CHECK(lattice::probe_force(Layer::Row, 0, 1.0).y == Approx(-1.0));
}

TEST_CASE("half-space beside a dipole pulls it in with 1.5 F_v (eq. 3.71, §4.2.11)", "[lattice]") {
  const auto hs = lattice::halfspace_transverse_force();
  CHECK(hs.value == Approx(-1.5).epsilon(1e-10));
  CHECK(hs.error < 1e-8);
}

TEST_CASE("bad lattice input is rejected with the field named", "[lattice]") {
  CHECK_THROWS_AS(lattice::probe_force(Layer::Hexagon, 3, -1.0), InputError);
  CHECK_THROWS_AS(lattice::probe_force(Layer::Hexagon, 3, std::nan("")), InputError);
  CHECK_THROWS_AS(lattice::probe_force(Layer::Hexagon, 3, 1.0, {0, 0, 0}), InputError);
  CHECK_THROWS_AS(lattice::hexagon_radial_sum(0, 0.0), InputError);
}
