// The engine's parts on their own, as the split of particles/dem.hpp promises: a ForceField on
// grains it does not own (a Hertz contact against its closed form, Newton's third law), and the
// velocity-Verlet halves of particles/integrator.hpp (exact for a constant force).
#include <catch2/catch.hpp>

#include <cmath>

#include "particles/force_field.hpp"
#include "particles/integrator.hpp"

using namespace magpile::dem;

TEST_CASE("a force field on grains it does not own gives the Hertz force and Newton's third law", "[dem][engine]") {
  EngineConfig cfg;
  cfg.g = 0;  // contacts alone
  const double d = cfg.d_mean, delta = 1e-3 * d;
  Grains g;
  g.add(0, 5 * d, 5 * d, 0, d, cfg.density, 0);
  g.add(1, 6 * d - delta, 5 * d, 0, d, cfg.density, 0);
  Container box;
  box.base = box.left_wall = box.open_edge = box.insertion = false;
  ForceField ff(cfg);
  ff.rebuild_contacts(g);
  ff.compute(g, box);
  // At rest only the spring acts: F = 4/3 E* sqrt(r* delta) delta, r* = d / 4 (eqs. 2.3-2.5).
  const double f = 4.0 / 3.0 * cfg.laws.Estar() * std::sqrt(0.25 * d * delta) * delta;
  CHECK(g.fx[1] == Approx(f).epsilon(1e-9));
  CHECK(g.fx[0] == Approx(-f).epsilon(1e-9));
  CHECK(g.fy[0] + g.fy[1] == Approx(0.0).margin(1e-20));
  CHECK(g.contacts[0] == 1);
  CHECK(ff.deepest_overlap().depth_d == Approx(1e-3).epsilon(1e-6));
  CHECK(ff.deepest_overlap().id == 0);
  CHECK(ff.deepest_overlap().other == 1);
}

TEST_CASE("velocity Verlet halves are exact for a constant force", "[dem][engine]") {
  Grains g;
  g.add(0, 0.0, 1.0, 0.0, 1e-3, 7500, 0);
  const double a = -9.81, dt = 1e-4, h = 0.5 * dt;
  g.fy[0] = g.mass[0] * a;
  for (int s = 0; s < 1000; ++s) {
    half_kick_and_drift(g, h, dt);
    REQUIRE_FALSE(half_kick(g, h));  // the force does not change: no recomputation needed
  }
  const double t = 1000 * dt;
  CHECK(g.y[0] == Approx(1.0 + 0.5 * a * t * t).epsilon(1e-12));
  CHECK(g.vy[0] == Approx(a * t).epsilon(1e-12));
  g.fixed[0] = 1;  // a grain stuck to the base does not move
  const double y = g.y[0];
  half_kick_and_drift(g, h, dt);
  CHECK(g.y[0] == y);
}
