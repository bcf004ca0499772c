// [dem] pile-level tests: statistics and the angle fit, reproducibility, a fast heap regression,
// checkpoint/resume bit identity, the magnetic column of §4.2.3, and bad input.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>

#include "core/errors.hpp"
#include "core/h5.hpp"
#include "particles/dem.hpp"
#include "particles/dem_io.hpp"
#include "particles/driver.hpp"
#include "particles/observables.hpp"
#include "particles/statistics.hpp"
#include "test_dem_util.hpp"

using namespace magpile;
using namespace magpile::dem;
using magpile::dem::testing::config;
using magpile::dem::testing::params;

namespace {
constexpr double d = 0.8e-3;
std::string tmp(const std::string& name) { return "/tmp/magpile-test-dem-" + std::to_string(::getpid()) + "-" + name; }
}  // namespace

TEST_CASE("mean_sem of an AR(1) series matches its known integrated autocorrelation time", "[dem]") {
  // x_k = phi x_{k-1} + noise: tau_int = (1 + phi) / (2 (1 - phi)) = 9.5 for phi = 0.9.
  std::mt19937_64 rng(3);
  std::normal_distribution<double> n(0, 1);
  std::vector<double> x(200000);
  double v = 0;
  for (auto& e : x) e = v = 0.9 * v + n(rng);
  const auto r = mean_sem(x);
  CHECK(r.tau_int == Approx(9.5).epsilon(0.1));
  const double var = 1.0 / (1 - 0.81);
  CHECK(r.sem == Approx(std::sqrt(var * 2 * 9.5 / double(x.size()))).epsilon(0.1));
  CHECK(std::fabs(r.mean) < 4 * r.sem);
}

TEST_CASE("angle-of-repose fit recovers the angle of a synthetic surface", "[dem]") {
  const auto cfg = config({});
  for (double a : {0.0, 12.5, 25.0, 40.0}) {
    std::vector<double> x, y;
    const double tn = std::tan(a * std::numbers::pi / 180);
    for (int i = 0; i < 50; ++i) {
      const double xi = (i + 0.5) * d;
      const double top = 50 * d - tn * xi;
      for (int k = 0; k < 5; ++k) {  // a column of grains below each surface grain
        x.push_back(xi);
        y.push_back(top - k * d + (i % 2 ? 0.2 : -0.2) * d);  // +-0.2 d zigzag: roughness 0.2 cos(a)
      }
    }
    const auto s = fit_surface(x, y, cfg);
    CHECK(s.alpha_deg == Approx(a).margin(0.2));
    CHECK(s.roughness_d == Approx(0.2 * std::cos(a * std::numbers::pi / 180)).epsilon(0.05));
    CHECK(s.xs.size() == 43);  // 50 d minus 5 d (insertion zone) and 2 d (edge)
  }
}

TEST_CASE("the thesis's whole-container fit includes the insertion zone: a tower under the release point steepens it", "[dem]") {
  const auto cfg = config({});  // L = 50 d, skip_left 5 d, skip_right 2 d
  const double a = 20.0, tn = std::tan(a * std::numbers::pi / 180);
  std::vector<double> x, y;
  for (int i = 0; i < 50; ++i) {
    const double xi = (i + 0.5) * d;
    x.push_back(xi);
    y.push_back(40 * d - tn * xi + (i < 3 ? 6.0 * d : 0.0));  // a 6 d tower over the first 3 bins
  }
  const auto ours = fit_surface(x, y, cfg);
  const auto full = fit_surface_span(x, y, cfg, 0.0, cfg.length);
  CHECK(ours.alpha_deg == Approx(a).margin(1e-9));  // the tower lies in the insertion zone, left out
  CHECK(full.xs.size() == 50);
  // Least squares over x_i = i + 1/2 (i < 50) with 6 d added to the first 3 bins: slope change
  // 6 sum_{i<3} (x_i - xbar) / sum (x_i - xbar)^2 = 6 (-70.5) / 10412.5 = -0.0406 (steeper).
  const double slope = -tn + 6.0 * (-70.5) / 10412.5;
  CHECK(full.alpha_deg == Approx(-std::atan(slope) * 180 / std::numbers::pi).margin(1e-9));
  CHECK(full.alpha_deg > a + 1.5);
}

TEST_CASE("fast heap: a released block settles to a sensible angle, reproducibly", "[dem]") {
  const std::vector<std::string> sets{"container.length=16e-3", "settle.n=150", "settle.width=6", "settle.time=0.8",
                                      "observables.skip_left=1", "observables.skip_right=1", "observables.min_height=1"};
  const auto j = settle_block(params(sets), "", false);
  INFO(j.dump());
  const double a = j["alpha_final_deg"];
  CHECK(a > 8.0);
  CHECK(a < 35.0);
  // at rest: kinetic energy per grain below that of a grain (2e-6 kg) moving at 1 mm/s
  CHECK(double(j["kinetic_energy_J"]) / double(j["grains"]) < 0.5 * 2e-6 * 1e-6);
  // reproducible from the seed; a different seed gives a different heap
  const auto j2 = settle_block(params(sets), "", false);
  CHECK(double(j2["alpha_final_deg"]) == a);
  auto s3 = sets;
  s3.push_back("sim.seed=99");
  CHECK(double(settle_block(params(s3), "", false)["alpha_final_deg"]) != a);
}

TEST_CASE("checkpoint and resume give a bit-identical trajectory", "[dem]") {
  // Also with multiple time stepping, whose far forces the checkpoint carries.
  const std::string mts = GENERATE(as<std::string>{}, "magnet.mts_every=1", "magnet.mts_every=4");
  INFO(mts);
  const std::vector<std::string> sets{"container.length=8e-3", "insert.interval=150", "time.duration=0.03",
                                      "checkpoint.every=3000", "magnet.R=2", "contact.tangential=static",
                                      "observables.every=100", "observables.skip_left=1", "observables.skip_right=1",
                                      "observables.wait_for_outflow=false", mts};
  const Params p = params(sets);
  RunOptions a;
  a.output = tmp("a.h5");
  a.checkpoint = tmp("a.ckpt.h5");
  a.progress = false;
  run_pile(p, a);
  RunOptions b = a;
  b.output = tmp("b.h5");
  b.checkpoint = tmp("b.ckpt.h5");
  b.max_steps = 3000;  // "killed" after the first checkpoint
  run_pile(p, b);
  RunOptions c = b;
  c.max_steps = -1;
  c.resume = b.checkpoint;
  run_pile(params_from_file(H5Reader(b.checkpoint), magpile::dem::testing::schema()), c);
  H5Reader ra(a.output), rb(b.output);
  for (const char* k : {"/final/x", "/final/y", "/final/vx", "/final/omega", "/series/alpha_deg", "/series/kinetic_energy"}) {
    INFO(k);
    const auto va = ra.doubles(k), vb = rb.doubles(k);
    REQUIRE(va.size() == vb.size());
    REQUIRE(va.size() > 0);
    bool same = true;
    for (std::size_t i = 0; i < va.size(); ++i) same &= (va[i] == vb[i]) || (std::isnan(va[i]) && std::isnan(vb[i]));
    CHECK(same);
  }
  CHECK(ra.ints("/final/id") == rb.ints("/final/id"));
  // The resumed run's file names both processes that stepped it, back to back; the whole run one.
  const auto whole = nlohmann::json::parse(ra.attr_string("/summary", "segments"));
  const auto parts = nlohmann::json::parse(rb.attr_string("/summary", "segments"));
  REQUIRE(whole.size() == 1);
  REQUIRE(parts.size() == 2);
  CHECK(parts[0]["from_step"] == 0);
  CHECK(parts[0]["to_step"] == 3000);
  CHECK(parts[1]["from_step"] == 3000);
  CHECK(parts[1]["to_step"] == whole[0]["to_step"]);
  CHECK(parts[1]["git_commit"] == whole[0]["git_commit"]);
  for (const auto& f : {a.output, a.checkpoint, b.output, b.checkpoint}) std::remove(f.c_str());
}

TEST_CASE("bad input names the field and value", "[dem]") {
  CHECK_THROWS_AS(params({"contact.normal=spring"}), InputError);
  CHECK_THROWS_AS(params({"walls.p=1.5"}), InputError);
  CHECK_THROWS_AS(params({"time.dt=0"}), InputError);
  CHECK_THROWS_AS(config({"container.length=0.5e-3"}), InputError);
  CHECK_THROWS_AS(config({"observables.avalanche_off=5"}), InputError);  // above avalanche_on = 3
  CHECK_THROWS_WITH(config({"magnet.mts_every=4", "magnet.mts_split=12.5"}), Catch::Contains("magnet.mts_split"));
  CHECK_THROWS_WITH(config({"magnet.mts_every=4", "magnet.mts_split=2", "magnet.mts_switch=1.5"}),
                    Catch::Contains("magnet.mts_switch"));
  CHECK_THROWS_WITH(config({"magnet.mts_every=3", "checkpoint.every=1000"}), Catch::Contains("checkpoint.every"));
  CHECK_THROWS_WITH(law_value("normal", "spring"), Catch::Contains("spring") && Catch::Contains("hertz"));
  CHECK_THROWS_WITH(config({"container.length=0.5e-3"}), Catch::Contains("container.length"));
}

TEST_CASE("blow-up aborts naming the step and the grain", "[dem]") {
  // A 50x too long step on a Hertz contact: the overlap runs away.
  auto cfg = config({"time.dt=2.5e-4", "grain.diameter_sigma=0"});
  Container box;
  box.insertion = false;
  Simulation sim(cfg, box);
  sim.add_grain(10 * d, 0.4 * d, d, true);
  sim.add_grain(10 * d, 1.5 * d, d);
  sim.grains().vy[1] = -1.0;
  sim.refresh();
  CHECK_THROWS_WITH([&] { for (int s = 0; s < 100; ++s) sim.step(); }(), Catch::Contains("step") && Catch::Contains("grain id 0 and grain id 1"));
}

TEST_CASE("magnetic column (§4.2.3): collapses once the grains above the fixed one reach R", "[dem]") {
  // A fixed grain with N grains stacked on it, offset sideways by 0.02 d. The thesis finds the
  // critical height R + 1 grains, fixed one included (F_v = (N_total - 1) m g, eq. 4.1-4.2):
  // measured here, N = R - 1 stands and N = R collapses (after 0.2-0.35 s: marginal), N = R + 1 quickly.
  auto column = [](double R, int N, double seconds) {
    auto cfg = config({"magnet.R=" + std::to_string(R), "grain.diameter_sigma=0", "container.length=0.1"});
    Container box;
    box.insertion = false;
    Simulation sim(cfg, box);
    const double x0 = 0.05;
    sim.add_grain(x0, 0.5 * d, d, true);
    for (int k = 1; k <= N; ++k) sim.add_grain(x0 + 0.02 * d, 0.5 * d + k * d * 1.0001, d);
    sim.refresh();
    const auto steps = std::llround(seconds / cfg.dt);
    for (long long s = 0; s < steps; ++s) {
      sim.step();
      const auto& g = sim.grains();
      if (std::fabs(g.x.back() - x0) > 0.5 * d || g.y.back() < (N + 0.0) * d) return true;  // top grain fell
    }
    return false;
  };
  for (double R : {4.0, 8.0}) {
    INFO("R = " << R);
    CHECK_FALSE(column(R, int(R) - 1, 0.6));
    CHECK(column(R, int(R), 1.0));
    CHECK(column(R, int(R) + 1, 0.6));
  }
}
