// [dem][obs3d] the 3D observables (thesis §4.3.3-4.3.7, particles/observables_3d.hpp) and the
// static bed (particles/static_bed.hpp): the sphere-slab volume against its closed form, the
// volume fraction of a hand-built simple cubic lattice (pi/6, and the cap volumes of thinner
// bins), the sign convention of F_a on hand-made configurations with the closed-form dipole
// force, F_w of a grain pressed on a wall by gravity, a tiny static bed at R = 0, and the 3D
// observer state through a checkpoint.
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>
#include <string>
#include <unistd.h>

#include "core/errors.hpp"
#include "core/h5.hpp"
#include "particles/dem.hpp"
#include "particles/dem_io.hpp"
#include "particles/driver.hpp"
#include "particles/observables_3d.hpp"
#include "particles/static_bed.hpp"
#include "test_dem_util.hpp"

using namespace magpile;
using namespace magpile::dem;
using magpile::dem::testing::params;

namespace {
constexpr double d = 0.8e-3;
constexpr double pi = std::numbers::pi;

Container walls_only() {
  Container c;
  c.base = c.left_wall = c.open_edge = c.insertion = false;
  c.side_walls = true;
  return c;
}

std::vector<std::string> mono(std::vector<std::string> sets) {
  sets.push_back("grain.diameter_sigma=0");
  return sets;
}
}  // namespace

TEST_CASE("sphere-slab volume: whole sphere, half, caps, partition", "[dem][obs3d]") {
  const double r = 0.5 * d, V = pi * d * d * d / 6.0;
  CHECK(sphere_slab_volume(0.0, r, -d, d) == Approx(V).epsilon(1e-14));
  CHECK(sphere_slab_volume(0.3 * d, r, 0.3 * d, 5 * d) == Approx(0.5 * V).epsilon(1e-14));
  CHECK(sphere_slab_volume(0.0, r, 2 * d, 3 * d) == 0.0);
  // Cap of height h: pi h^2 (3 r - h) / 3.
  const double h = 0.2 * d;
  CHECK(sphere_slab_volume(0.0, r, r - h, r + 1e-3) == Approx(pi * h * h * (3 * r - h) / 3).epsilon(1e-13));
  // Slabs of any thickness partition the sphere.
  double sum = 0;
  for (int k = -8; k < 8; ++k) sum += sphere_slab_volume(0.013 * d, r, k * 0.0731 * d, (k + 1) * 0.0731 * d);
  CHECK(sum == Approx(V).epsilon(1e-13));
}

TEST_CASE("volume fraction of a simple cubic lattice across the width", "[dem][obs3d]") {
  // Pitch d, spheres of diameter d: phi = pi/6 in every 0.5 d bin; in 0.25 d bins the outer and
  // inner quarters of each sphere hold caps 5 pi d^3/192 and 11 pi d^3/192 (bin volume 2d 2d d/4,
  // 4 grains per bin row): phi = 5 pi/48 and 11 pi/48.
  for (const double bin : {0.5, 0.25}) {
    INFO("width_bin " << bin);
    const auto p = params(mono({"container.width=3.2e-3", "observables.width_bin=" + std::to_string(bin)}), "3d");
    Simulation sim(DemConfig::from(p), walls_only());
    const double xc = 0.25 * sim.config().length;
    for (int i : {-1, 0, 1, 2})       // x = xc - 1.5 d .. xc + 1.5 d: the column (halfwidth d) takes two
      for (int j = 0; j < 10; ++j)    // y = 0.5 d .. 9.5 d
        for (int k = 0; k < 4; ++k)   // z = 0.5 d .. 3.5 d (W = 4 d)
          sim.add_grain(xc + (i - 0.5) * d, (j + 0.5) * d, (k + 0.5) * d, d, false);
    Observer3d obs(sim.config());
    // Surface line at 10 d: surface layer [8.5 d, 10.5 d), bulk layer [4 d, 6 d): two rows each.
    obs.sample_profiles(sim, 10 * d, 0.0);
    const std::string path = "/tmp/magpile_obs3d_lattice_" + std::to_string(getpid()) + ".h5";
    {
      H5Writer w(path, "test", &p);
      obs.write(w);
      w.commit();
    }
    H5Reader rd(path);
    for (const char* layer : {"surface", "bulk"}) {
      const auto phi = rd.doubles(std::string("/profile3d/volume_fraction_") + layer);
      REQUIRE(phi.size() == std::size_t(std::lround(4.0 / bin)));
      for (std::size_t k = 0; k < phi.size(); ++k) {
        const bool outer = k % 4 == 0 || k % 4 == 3;  // 0.25 d bins: outer, inner, inner, outer quarter
        const double expect = bin == 0.5 ? pi / 6 : (outer ? 5 * pi / 48 : 11 * pi / 48);
        INFO(layer << " bin " << k);
        CHECK(phi[k] == Approx(expect).epsilon(1e-12));
      }
    }
    std::remove(path.c_str());
  }
}

TEST_CASE("F_a: sign towards the bulk and the closed-form dipole force", "[dem][obs3d]") {
  // Field along y. Two touching grains side by side in z (perpendicular to the field) repel
  // with F_v/2: the one at the front wall is pushed onto it, F_a = -1/2. A row of three across
  // W = 3 d adds the far grain at 2 d: F_a = -(1/2 + 1/32) = -17/32 at both walls (the middle
  // grain is outside the layers, here 0.75 d). A grain at 30 deg from the field direction attracts:
  // F_a = sin(theta) (5 cos^2(theta) - 1) / 2 = +0.6875.
  for (const double R : {0.0, 2.0}) {
    INFO("R = " << R);
    struct Case { double W; std::vector<std::array<double, 2>> yz; double fa; std::size_t layer; };
    const double c30 = std::cos(pi / 6), s30 = std::sin(pi / 6);
    const Case cases[] = {{4 * d, {{5 * d, 0.5 * d}, {5 * d, 1.5 * d}}, -0.5, 1},
                          {3 * d, {{5 * d, 0.5 * d}, {5 * d, 1.5 * d}, {5 * d, 2.5 * d}}, -17.0 / 32.0, 2},
                          {4 * d, {{5 * d, 0.5 * d}, {(5 + c30) * d, (0.5 + s30) * d}}, 0.6875, 1}};
    for (const Case& cs : cases) {
      const auto cfg = DemConfig::from(params(mono({"container.width=" + std::to_string(cs.W), "magnet.R=" + std::to_string(R),
                                                   "observables.wall_layer=0.75"}), "3d"));
      Simulation sim(cfg, walls_only());
      for (const auto& p : cs.yz) sim.add_grain(0.5 * cfg.length, p[0], p[1], d, false);
      Observer3d obs(cfg);
      const WallSample w = obs.wall_sample(sim);
      REQUIRE(w.layer.size() == cs.layer);
      for (std::size_t k = 0; k < w.layer.size(); ++k) {
        CHECK(w.fa_Fv[k] == Approx(cs.fa).epsilon(1e-12));  // R = 0: the R -> 0 limit, the same number
        CHECK(w.fa_mg[k] == Approx(R * cs.fa).epsilon(1e-12).margin(1e-15));  // F_v = R m g
      }
    }
  }
}

TEST_CASE("F_w of a grain pressed on the front wall by gravity is m g", "[dem][obs3d]") {
  // Gravity along -z: the grain settles on the front wall (linear spring, linear damping) and its
  // wall normal force is its weight once the bounce has decayed (damping time ~ 200 steps).
  auto cfg = DemConfig::from(params(mono({"container.width=2.4e-3"}), "3d"));
  cfg.g_dir = {0, 0, -1};
  Simulation sim(cfg, walls_only());
  sim.add_grain(0.5 * cfg.length, 5 * d, 0.5 * d, d, false);
  sim.refresh();
  for (int s = 0; s < 20000; ++s) sim.step();
  Observer3d obs(cfg);
  const WallSample w = obs.wall_sample(sim);
  REQUIRE(w.touch.size() == 1);
  CHECK(w.fw_mg[0] == Approx(1.0).epsilon(1e-6));
  CHECK(obs.sample_walls(sim).layer.size() == 1);
  CHECK(obs.summary()["F_w_mg"].get<double>() == Approx(1.0).epsilon(1e-6));
}

TEST_CASE("a tiny static bed at R = 0: no F_a, the walls carry load", "[dem][obs3d]") {
  const auto p = params({"container.length=6.4e-3", "observables.skip_left=1", "observables.skip_right=1.5",
                         "bed.layers=3", "bed.max_time=0.25", "bed.window=0.005", "bed.ke_threshold=1e-5"},
                        "3d");
  const auto j = run_static_bed(p, "", false);
  CHECK(j["wall_samples"].get<std::size_t>() > 5);
  CHECK(j["F_a_mg"].get<double>() == 0.0);
  CHECK(j["F_w_mg"].get<double>() > 0.0);
  CHECK(j["F_w_Fv"].is_null());  // F_v = 0
  CHECK(std::isfinite(j["F_a_Fv"].get<double>()));  // the R -> 0 limit of F_a / F_v
  CHECK(j["settled"].get<bool>());
}

TEST_CASE("bad 3D observable and bed input names the key", "[dem][obs3d]") {
  auto message = [](auto f) {
    try {
      f();
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  CHECK_THAT(message([] { params({"observables.wall_layer=0"}, "3d"); }), Catch::Contains("observables.wall_layer"));
  CHECK_THAT(message([] { params({"bed.pitch=0.9"}, "3d"); }), Catch::Contains("bed.pitch"));
  CHECK_THAT(message([] { run_static_bed(params({"bed.jitter=0.4"}, "3d"), "", false); }), Catch::Contains("bed.jitter"));
  CHECK_THAT(message([] { run_static_bed(params({}, "2d"), "", false); }), Catch::Contains("sim.dimension"));
}

TEST_CASE("3D pile: the wall forces and profiles survive checkpoint and resume bit for bit", "[dem][obs3d]") {
  // The Observer carries the Observer3d state in its checkpoint fields: a run killed after the
  // first checkpoint and resumed writes the same /walls and /profile3d as the uninterrupted run.
  const std::vector<std::string> sets{"container.length=8e-3", "insert.interval=150", "time.duration=0.1",
                                      "checkpoint.every=10000", "magnet.R=2", "observables.every=100",
                                      "observables.profile_every=100", "observables.skip_left=1",
                                      "observables.skip_right=1", "observables.min_height=0.5",
                                      "observables.wait_for_outflow=false"};
  const Params p = params(sets, "3d");
  const std::string base = "/tmp/magpile_obs3d_pile_" + std::to_string(getpid());
  RunOptions a;
  a.output = base + "_a.h5";
  a.checkpoint = base + "_a.ckpt.h5";
  a.progress = false;
  const auto ja = run_pile(p, a);
  RunOptions b = a;
  b.output = base + "_b.h5";
  b.checkpoint = base + "_b.ckpt.h5";
  b.max_steps = 10000;
  run_pile(p, b);
  RunOptions c = b;
  c.max_steps = -1;
  c.resume = b.checkpoint;
  const auto jc = run_pile(params_from_file(H5Reader(b.checkpoint), magpile::dem::testing::schema()), c);
  CHECK(ja["wall_samples"].get<std::size_t>() > 10);
  CHECK(jc["F_a_Fv"] == ja["F_a_Fv"]);
  H5Reader ra(a.output), rb(b.output);
  for (const char* k : {"/walls/series/F_a", "/walls/series/F_w_mg", "/walls/F_a", "/profile3d/volume_fraction_bulk",
                        "/profile3d/speed_vs_z_surface", "/profile3d/speed_vs_height"}) {
    INFO(k);
    const auto va = ra.doubles(k), vb = rb.doubles(k);
    REQUIRE(va.size() == vb.size());
    bool same = true;
    for (std::size_t i = 0; i < va.size(); ++i) same &= (va[i] == vb[i]) || (std::isnan(va[i]) && std::isnan(vb[i]));
    CHECK(same);
  }
  for (const auto& f : {a.output, a.checkpoint, b.output, b.checkpoint}) std::remove(f.c_str());
}
