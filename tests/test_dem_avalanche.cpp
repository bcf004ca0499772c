// [dem][avalanche] The avalanche detector of particles/observables.cpp (§4.2.7) on real grain
// dynamics: a heap at rest gives no event; the same heap made steeper than its angle of repose
// (gravity tilted towards the open edge) fails, and the event that follows lowers the slope and
// reaches below the surface.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <unistd.h>

#include "core/h5.hpp"
#include "particles/dem.hpp"
#include "particles/dem_io.hpp"
#include "particles/driver.hpp"
#include "particles/observables.hpp"
#include "test_dem_util.hpp"

using namespace magpile;
using namespace magpile::dem;
using magpile::dem::testing::config;
using magpile::dem::testing::params;

namespace {

const std::vector<std::string> kSets{"container.length=16e-3", "settle.n=150", "settle.width=6", "settle.time=0.8",
                                     "observables.skip_left=1", "observables.skip_right=1", "observables.min_height=1"};

// A 150-grain heap settled once for both tests (the expensive part), removed at exit.
struct Heap {
  std::string path = "/tmp/magpile-test-aval-" + std::to_string(::getpid()) + "-heap.h5";
  Heap() { settle_block(params(kSets), path, false); }
  ~Heap() { std::remove(path.c_str()); }
};
const std::string& settled_heap() {
  static const Heap heap;
  return heap.path;
}

struct Outcome {
  std::vector<Event> events;
  double alpha0, alpha1, peak_signal = 0;
};

// Continue the settled heap for `seconds` with gravity tilted by `tilt_deg` towards +x (the open
// edge), sampling the observer as run_pile does.
Outcome continue_heap(double tilt_deg, double seconds) {
  auto cfg = config(kSets);
  const double a = tilt_deg * std::numbers::pi / 180;
  cfg.g_dir = {std::sin(a), -std::cos(a), 0};
  Container box;
  box.insertion = false;
  Simulation sim(cfg, box);
  read_configuration(H5Reader(settled_heap()), "/final", sim);
  sim.refresh();
  Observer obs(cfg);
  Outcome o;
  o.alpha0 = fit_surface(sim.grains().x, sim.grains().y, cfg).alpha_deg;
  const auto steps = std::llround(seconds / cfg.dt);
  for (long long s = 1; s <= steps; ++s) {
    sim.step();
    if (s % cfg.observe.every == 0) obs.sample(sim);
  }
  o.alpha1 = fit_surface(sim.grains().x, sim.grains().y, cfg).alpha_deg;
  for (double e : obs.aval_signal) o.peak_signal = std::max(o.peak_signal, e);
  o.events = obs.events();
  return o;
}

}  // namespace

TEST_CASE("a settled heap at rest gives no avalanche", "[dem][avalanche]") {
  const auto o = continue_heap(0.0, 0.3);
  INFO("alpha " << o.alpha0 << " -> " << o.alpha1 << ", peak signal " << o.peak_signal << " m g d");
  CHECK(o.alpha0 > 8.0);
  CHECK(o.events.empty());  // no insertion here, so no event of any kind
  CHECK(o.peak_signal < config(kSets).observe.avalanche.off);
}

TEST_CASE("a heap steeper than repose avalanches: alpha falls, motion reaches below the surface", "[dem][avalanche]") {
  // Tilting gravity by 25 deg towards the open edge makes the heap (~20 deg) ~45 deg steep
  // relative to gravity, well above its angle of repose.
  const auto o = continue_heap(25.0, 0.6);
  INFO("alpha " << o.alpha0 << " -> " << o.alpha1 << ", peak signal " << o.peak_signal << " m g d, " << o.events.size()
                << " events");
  int starts = 0, stops = 0;
  double drop_of_largest = 0, depth_of_largest = 0, mass_largest = 0;
  for (const Event& e : o.events) {
    if (std::holds_alternative<AvalancheStart>(e)) ++starts;
    if (const auto* s = std::get_if<AvalancheStop>(&e)) {
      ++stops;
      INFO("stop at " << s->time << " s: alpha " << s->alpha_before_deg << " -> " << s->alpha_after_deg << ", depth "
                      << s->depth_d << " d, mass " << s->mass_kg << " kg");
      CHECK(s->mass_kg > 0);
      if (s->mass_kg > mass_largest) {
        mass_largest = s->mass_kg;
        drop_of_largest = s->alpha_before_deg - s->alpha_after_deg;
        depth_of_largest = s->depth_d;
      }
    }
  }
  REQUIRE(starts >= 1);
  REQUIRE(stops >= 1);
  CHECK(starts - stops <= 1);  // alternating; at most the last one still running
  CHECK(drop_of_largest > 2.0);  // degrees: the failure lowered the slope
  CHECK(depth_of_largest > 1.0); // diameters: more than the surface grains moved
  const double m_grain = config(kSets).mass_of(config(kSets).d_mean);
  CHECK(mass_largest > 10 * m_grain);
  CHECK(o.alpha1 < o.alpha0);
}
