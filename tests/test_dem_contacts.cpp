// [dem] contact laws: restitution calibration, Hertz contact time, elastic energy conservation,
// Coulomb cap, Newton's third law, dipole contact force, a grain resting on a fixed grain, the
// vectorised contact kernel against the per-pair one.
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>
#include <random>
#include <type_traits>

#include "core/errors.hpp"
#include "core/magnetism.hpp"
#include "core/simd.hpp"
#include "particles/contact_pair_2d.hpp"
#include "particles/contact_pair_3d.hpp"
#include "particles/dem.hpp"
#include "particles/static_bed.hpp"
#include "test_dem_util.hpp"

using namespace magpile;
using namespace magpile::dem;
using magpile::dem::testing::config;

namespace {
// gravity.g must be > 0 as a parameter; free-space tests switch it off on the resolved config.
DemConfig weightless(std::vector<std::string> sets) {
  auto c = config(sets);
  c.g = 0;
  return c;
}
}  // namespace

namespace {
constexpr double d = 0.8e-3;

Container free_space() {
  Container c;
  c.base = c.left_wall = c.open_edge = c.insertion = false;
  return c;
}

// Two equal grains approaching head-on at relative speed v; returns (e, contact duration, KE ratio).
struct Outcome { double e, duration, energy_ratio; };
Outcome collide(const DemConfig& cfg, double v) {
  Simulation sim(cfg, free_space());
  sim.add_grain(0.0, 0.0, d);
  sim.add_grain(d * 1.001, 0.0, d);
  auto& g = sim.grains();
  g.vx[0] = 0.5 * v;
  g.vx[1] = -0.5 * v;
  sim.refresh();
  const double ke0 = sim.kinetic_energy();
  int touching = 0;
  bool was = false;
  for (int s = 0; s < 2000000; ++s) {
    sim.step();
    const bool now = g.x[1] - g.x[0] < d;
    touching += now;
    if (was && !now) break;
    was = was || now;
  }
  return {(g.vx[1] - g.vx[0]) / v, touching * cfg.dt, sim.kinetic_energy() / ke0};
}
}  // namespace

TEST_CASE("linear-spring calibration: closed form agrees with the integrated collision", "[dem]") {
  for (double e : {0.1, 0.5, 0.95}) {
    auto cfg = config({"contact.normal=linear", "contact.damping=linear", "contact.e=" + std::to_string(e)});
    const double m = cfg.mass_of(d);
    const auto r = collide_ode(cfg.laws, cfg.laws.damping_coef, 0.5 * m, 0.25 * d, 0.1);
    CHECK(r.e == Approx(e).epsilon(1e-4));
  }
}

TEST_CASE("binary collision reproduces the requested restitution for both damping laws (2 %)", "[dem]") {
  // Hertz + non-linear damping at the thesis's dt; linear + linear at a finer dt because its
  // contact lasts only pi sqrt(m*/k) = 32 us (6 steps of 5 us).
  // At e = 0.3 the 5 us step misses e by 2.4 %; 2 us is inside 2 %.
  for (double e : {0.3, 0.7, 0.95}) {
    const std::string es = "contact.e=" + std::to_string(e);
    const auto hz = weightless({"friction.mu=0", es, e < 0.5 ? "time.dt=2e-6" : "time.dt=5e-6"});
    CHECK(collide(hz, 0.1).e == Approx(e).epsilon(0.02));
    CHECK(collide(hz, 0.01).e == Approx(e).epsilon(0.02));  // speed-independent, as derived
    const auto li = weightless({"friction.mu=0", "contact.normal=linear", "contact.damping=linear",
                            "time.dt=2e-7", es});
    CHECK(collide(li, 0.1).e == Approx(e).epsilon(0.02));
  }
}

TEST_CASE("Hertz elastic contact time matches 2.87 (m*^2/(r* E*^2 v))^(1/5) and §2.5.2", "[dem]") {
  const auto cfg = weightless({"friction.mu=0", "contact.e=1", "time.dt=5e-7"});
  const double m = cfg.mass_of(d), Es = cfg.laws.Estar();
  for (double v : {0.01, 0.1, 1.0}) {
    const double tc = hertz_contact_time(0.5 * m, 0.25 * d, Es, v);
    CHECK(collide(cfg, v).duration == Approx(tc).epsilon(0.05));
  }
  // §2.5.2 quotes 6e-4 s at 0.1 mm/s and 1.55e-4 s at 100 mm/s (e = 0.95). Read as relative
  // speeds they are 15 % short (6.9e-4 s, 1.74e-4 s here); read as each grain's speed towards
  // the other (relative speed twice it) the model gives 6.01e-4 s and 1.51e-4 s: the first as
  // quoted, the second 2.5 % short, inside the 4 % margin below.
  const auto th = weightless({"friction.mu=0", "contact.e=0.95"});
  const double t_slow = collide_ode(th.laws, th.laws.damping_coef, 0.5 * m, 0.25 * d, 2e-4).duration;
  const double t_fast = collide_ode(th.laws, th.laws.damping_coef, 0.5 * m, 0.25 * d, 0.2).duration;
  CHECK(t_slow == Approx(6e-4).margin(0.5e-4));
  CHECK(t_fast == Approx(1.55e-4).margin(0.06e-4));
}

TEST_CASE("elastic collision conserves energy, with error falling as dt^2", "[dem]") {
  const auto a = weightless({"friction.mu=0", "contact.e=1"});
  const auto b = weightless({"friction.mu=0", "contact.e=1", "time.dt=2.5e-6"});
  const double ea = std::fabs(collide(a, 0.1).energy_ratio - 1.0);
  const double eb = std::fabs(collide(b, 0.1).energy_ratio - 1.0);
  CHECK(ea < 1e-3);
  CHECK(eb < ea / 2.5);  // second order: ideally / 4
}

TEST_CASE("friction kernels are capped at the Coulomb limit", "[dem]") {
  // viscous: lambda |v_t| below the cap, mu F_n above it, always opposing v_t
  ContactParams p{};
  p.kt = 9425;
  p.dt = 1e-5;
  double none = 0;
  CHECK(ViscousFriction::force(none, 1e-7, p, 1e-3, 0.5, 10) == Approx(-1e-6));
  CHECK(ViscousFriction::force(none, -1.0, p, 1e-3, 0.5, 10) == Approx(5e-4));
  CHECK(ViscousFriction::force(none, 1.0, p, 1e-3, 0.5, 10) == Approx(-5e-4));
  // static: elastic until k xi exceeds mu F_n, then slips and stays on the cone
  double xi = 0;
  CHECK(StaticFriction::force(xi, 1e-3, p, 1e-3, 0.5, 0) == Approx(-9425 * 1e-8));
  double f = 0;
  for (int s = 0; s < 1000; ++s) f = StaticFriction::force(xi, 1e-3, p, 1e-3, 0.5, 0);
  CHECK(f == Approx(-5e-4));
  CHECK(xi == Approx(5e-4 / 9425));
  // reversing the motion unloads the spring elastically
  CHECK(StaticFriction::force(xi, -1e-3, p, 1e-3, 0.5, 0) == Approx(-5e-4 + 9425 * 1e-8));
}

TEST_CASE("internal forces obey Newton's third law on a random packing", "[dem]") {
  // Forces sum to zero with dipoles on; angular momentum is checked without them, because the
  // dipole pair force is not central (it has a part along b): the field exerts a torque.
  for (const char* tang : {"viscous", "static"})
  for (double R : {0.0, 5.0}) {
    const auto cfg = weightless({"magnet.R=" + std::to_string(R), "time.max_overlap=0.5", std::string("contact.tangential=") + tang,
                             "magnet.field_direction=0.3,1,0"});
    Simulation sim(cfg, free_space());
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> u(-0.2, 0.2);
    for (int i = 0; i < 15; ++i)
      for (int j = 0; j < 15; ++j) sim.add_grain((i + u(rng)) * 0.95 * d, (j + u(rng)) * 0.95 * d, sim.sample_diameter());
    auto& g = sim.grains();
    for (std::size_t k = 0; k < g.size(); ++k) { g.vx[k] = 0.01 * u(rng); g.vy[k] = 0.01 * u(rng); g.w[k] = 10 * u(rng); }
    sim.refresh();
    for (int s = 0; s < 5; ++s) sim.step();  // static springs loaded
    double fx = 0, fy = 0, fabs_sum = 0, L = 0, tabs = 0;
    for (std::size_t k = 0; k < g.size(); ++k) {
      fx += g.fx[k]; fy += g.fy[k]; fabs_sum += std::hypot(g.fx[k], g.fy[k]);
      L += g.x[k] * g.fy[k] - g.y[k] * g.fx[k] + g.torque[k];  // total angular momentum change
      tabs += std::fabs(g.torque[k]) + std::hypot(g.x[k], g.y[k]) * std::hypot(g.fx[k], g.fy[k]);
    }
    CHECK(std::fabs(fx) < 1e-12 * fabs_sum);
    CHECK(std::fabs(fy) < 1e-12 * fabs_sum);
    if (R == 0) CHECK(std::fabs(L) < 1e-12 * tabs);
  }
}

TEST_CASE("two touching dipoles: attraction F_v = R m g along the field, F_v/2 repulsion across", "[dem]") {
  for (double R : {1.0, 5.0}) {
    const auto cfg = config({"magnet.R=" + std::to_string(R), "grain.diameter_sigma=0"});
    const double mg = cfg.mass_of(d) * cfg.g;
    Simulation sim(cfg, free_space());
    sim.add_grain(0, 0, d);
    sim.add_grain(0, d, d);          // above: along the field
    sim.add_grain(20 * d, 0, d);
    sim.add_grain(21 * d, 0, d);     // side by side
    sim.refresh();
    const auto& g = sim.grains();
    // gravity is in fy: remove it
    CHECK(g.fy[1] + mg == Approx(-R * mg).epsilon(1e-9));
    CHECK(g.fy[0] + mg == Approx(R * mg).epsilon(1e-9));
    CHECK(g.fx[3] == Approx(0.5 * R * mg).epsilon(1e-9));
  }
  // a horizontal field turns the vertical pair repulsive
  const auto h = config({"magnet.R=2", "grain.diameter_sigma=0", "magnet.field_direction=1,0,0"});
  Simulation sim(h, free_space());
  sim.add_grain(0, 0, d);
  sim.add_grain(0, d, d);
  sim.refresh();
  const double mg = h.mass_of(d) * h.g;
  CHECK(sim.grains().fy[1] + mg == Approx(0.5 * 2 * mg).epsilon(1e-9));
}

TEST_CASE("a grain touching the base sticks, one resting on it settles at the static overlap", "[dem]") {
  for (const char* law : {"linear", "hertz"}) {
    const bool lin = std::string(law) == "linear";
    const auto cfg = config({"grain.diameter_sigma=0", std::string("contact.normal=") + law,
                             lin ? "contact.damping=linear" : "contact.damping=nonlinear", "contact.e=0.3"});
    Container box;
    box.insertion = false;
    Simulation sim(cfg, box);
    sim.add_grain(10 * d, 2 * d, d);
    sim.add_grain(10 * d, 3.2 * d, d);
    sim.refresh();
    for (int s = 0; s < 60000; ++s) sim.step();  // 0.3 s
    const auto& g = sim.grains();
    REQUIRE(g.fixed[0] == 1);
    CHECK(g.fixed[1] == 0);
    CHECK(g.y[0] - 0.5 * d <= 0.0);
    const double mg = cfg.mass_of(d) * cfg.g;
    const double Es = cfg.laws.Estar(), rs = 0.25 * d;
    const double delta = lin ? mg / cfg.laws.k : std::pow(3.0 * mg / (4.0 * Es * std::sqrt(rs)), 2.0 / 3.0);
    CHECK((g.y[1] - g.y[0]) == Approx(d - delta).epsilon(1e-6));
    CHECK(std::fabs(g.x[1] - g.x[0]) < 1e-9);
    CHECK(sim.kinetic_energy() < 1e-12 * mg * d);
  }
}

TEST_CASE("front/back wall drag beta m g slows a falling grain to g (1 - beta), it cannot reverse motion", "[dem]") {
  auto cfg = config({"walls.model=drag", "walls.beta=0.3", "grain.diameter_sigma=0"});
  Simulation sim(cfg, free_space());
  sim.add_grain(0, 0, d);
  sim.refresh();
  for (int s = 0; s < 2000; ++s) sim.step();
  const double t = 2000 * cfg.dt;
  // the first half kick has no drag yet (v = 0): an extra 0.3 g dt/2
  CHECK(sim.grains().vy[0] == Approx(-cfg.g * (0.7 * t + 0.3 * 0.5 * cfg.dt)).epsilon(1e-9));
  // beta > 1: the drag exceeds the weight, the grain stays at rest instead of oscillating
  auto strong = config({"walls.model=drag", "walls.beta=2", "grain.diameter_sigma=0"});
  Simulation s2(strong, free_space());
  s2.add_grain(0, 0, d);
  s2.grains().vx[0] = 1e-3;
  s2.refresh();
  for (int s = 0; s < 2000; ++s) s2.step();
  // horizontal motion is stopped (drag 2 m g > 0) and gravity cannot start a fall (2 m g > m g)
  CHECK(std::fabs(s2.grains().vx[0]) < 1e-3 * 1e-3);
  CHECK(std::fabs(s2.grains().vy[0]) < cfg.g * cfg.dt);
}

TEST_CASE("a sphere on an incline rolls at 5/7 g sin(theta) below tan(theta) = 3.5 mu, slips above", "[dem]") {
  // The left wall is the plane; gravity is tilted by theta from the wall normal. Rolling without
  // slipping needs a friction (2/7) m g sin(theta) <= mu m g cos(theta); beyond it the grain
  // slides with a = g (sin - mu cos). Both tangential laws, walls.mu = 0.5 (threshold 60.3 deg).
  for (const char* law : {"viscous", "static"})
    for (double deg : {30.0, 70.0}) {
      INFO(law << " at " << deg << " deg");
      auto cfg = config({"grain.diameter_sigma=0", "contact.e=0.3", std::string("contact.tangential=") + law});
      const double th = deg * std::numbers::pi / 180;
      cfg.g_dir = {-std::cos(th), -std::sin(th), 0};
      Container box;
      box.base = box.open_edge = box.insertion = false;
      Simulation sim(cfg, box);
      sim.add_grain(0.5 * d, 0, d);
      sim.refresh();
      for (int s = 0; s < 4000; ++s) sim.step();  // 20 ms: the normal contact has settled
      const double v1 = sim.grains().vy[0];
      for (int s = 0; s < 4000; ++s) sim.step();
      const double a = -(sim.grains().vy[0] - v1) / (4000 * cfg.dt);
      const double expect = std::tan(th) < 3.5 * 0.5 ? 5.0 / 7.0 * cfg.g * std::sin(th)
                                                     : cfg.g * (std::sin(th) - 0.5 * std::cos(th));
      CHECK(a == Approx(expect).epsilon(0.01));
    }
}

TEST_CASE("a grain bouncing off the left wall keeps the requested restitution", "[dem]") {
  // Hertz + non-linear damping: e is independent of m* and r*, so the wall (m* = m, r* = r)
  // gives the calibrated e too. (A sign slip in the wall damping once made it 1/e.)
  for (double e : {0.5, 0.95}) {
    auto cfg = config({"grain.diameter_sigma=0", "friction.mu=0", "contact.e=" + std::to_string(e)});
    cfg.g = 0;
    Container box;
    box.base = box.open_edge = box.insertion = false;
    Simulation sim(cfg, box);
    sim.add_grain(0.6 * d, d, d);
    sim.grains().vx[0] = -0.1;
    sim.refresh();
    for (int s = 0; s < 4000; ++s) sim.step();
    CHECK(sim.grains().vx[0] / 0.1 == Approx(e).epsilon(0.02));
  }
}

namespace {
// The contact list of a chain of grains, each touching the next (entry c: grain c with c + 1), with the
// per-entry constants of damping law D.
struct ChainList {
  std::vector<std::uint32_t> j, row, entry;
  std::vector<double> rstar, damp, lambda;
};
template <class D>
ChainList chain_list(const std::vector<double>& rad, std::size_t count) {
  ChainList l{std::vector<std::uint32_t>(count), std::vector<std::uint32_t>(count), std::vector<std::uint32_t>(count),
              std::vector<double>(count), std::vector<double>(count), std::vector<double>(count, 5.0)};
  for (std::size_t c = 0; c < count; ++c) {
    l.j[c] = std::uint32_t(c + 1);
    l.row[c] = l.entry[c] = std::uint32_t(c);
    l.rstar[c] = rad[c] * rad[c + 1] / (rad[c] + rad[c + 1]);
    l.damp[c] = std::is_same_v<D, LinearDamping> ? 2.0 * 0.2 * std::sqrt(2e-7 * 9425) : 6.0 * 2e-7 * 8e6;
  }
  return l;
}

// The run-time selection of the evaluators N, D, T.
template <class N, class D, class T>
ContactLaws laws_of() {
  ContactLaws l;
  l.normal = index_in<N, NormalModels>;
  l.damping = index_in<D, DampingModels>;
  l.tangential = index_in<T, TangentialModels>;
  return l;
}

// The contact kernel over many touching pairs (vectorised) against one call per pair, for one law
// combination: the same numbers to rounding. They differ in the last bit where GCC fused a
// multiply and an add differently in the two loops, nowhere more.
template <class N, class D, class T>
void many_matches_single(std::size_t count) {
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const std::size_t n = count + 1;
  std::vector<double> x(n), y(n), vx(n), vy(n), w(n), rad(n);
  for (std::size_t i = 0; i < n; ++i) {
    rad[i] = 0.5 * d * (1 + 0.01 * u(rng));
    x[i] = double(i) * 0.97 * d + 1e-6 * u(rng);  // each grain overlaps the next by ~3 % of d
    y[i] = 1e-5 * u(rng);
    vx[i] = 0.1 * u(rng);
    vy[i] = 0.1 * u(rng);
    w[i] = 50 * u(rng);
  }
  auto [j, row, entry, rstar, damp, lambda] = chain_list<D>(rad, count);
  std::vector<double> xi(count);
  for (auto& v : xi) v = 2e-6 * u(rng);
  std::vector<double> xi_many = xi;
  const ContactArrays2D one{x.data(), y.data(), vx.data(), vy.data(), w.data(), rad.data(), j.data(),
                            rstar.data(), damp.data(), lambda.data(), xi.data(),
                            ContactParams{9425, 8e6, 0.02, 0.5, 9425, 5e-6, 0.25, 1.5e7, 2500}};
  ContactArrays2D many = one;
  many.xi = xi_many.data();
  std::vector<double> f[6];
  for (auto& v : f) v.assign(count, 0.0);
  ContactLaws laws = laws_of<N, D, T>();
  contact_terms_2d_many(laws, many, row.data(), entry.data(), count,
                        {f[0].data(), f[1].data(), f[2].data(), f[3].data(), f[4].data(), f[5].data()});
  for (std::size_t q = 0; q < count; ++q) {
    double g[6];
    contact_terms_2d<N, D, T>(one, row[q], entry[q], g[0], g[1], g[2], g[3], g[4], g[5]);
    REQUIRE(g[5] > 0);  // touching
    for (int k = 0; k < 6; ++k) CHECK(f[k][q] == Approx(g[k]).epsilon(1e-13).margin(1e-300));
    CHECK(xi_many[q] == Approx(xi[q]).epsilon(1e-13).margin(1e-300));
  }
}
}  // namespace

namespace {
// The same for the 3D kernel: a chain of grains along a tilted line, spinning about all three axes
// (Rl: with or without the rolling resistance).
template <class N, class D, class T, class Rl = NoRolling>
void many_matches_single_3d(std::size_t count) {
  std::mt19937_64 rng(23);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const std::size_t n = count + 1;
  std::vector<double> x(n), y(n), z(n), vx(n), vy(n), vz(n), wx(n), wy(n), wz(n), rad(n);
  for (std::size_t i = 0; i < n; ++i) {
    rad[i] = 0.5 * d * (1 + 0.01 * u(rng));
    x[i] = double(i) * 0.8 * d + 1e-6 * u(rng);  // |r_i+1 - r_i| ~ 0.97 d: ~3 % overlaps
    y[i] = 1e-5 * u(rng);
    z[i] = double(i) * 0.5657 * d + 1e-6 * u(rng);
    vx[i] = 0.1 * u(rng); vy[i] = 0.1 * u(rng); vz[i] = 0.1 * u(rng);
    wx[i] = 50 * u(rng); wy[i] = 50 * u(rng); wz[i] = 50 * u(rng);
  }
  auto [j, row, entry, rstar, damp, lambda] = chain_list<D>(rad, count);
  std::vector<double> xi(3 * count);
  for (auto& v : xi) v = 2e-6 * u(rng);
  std::vector<double> xi_many = xi;
  const ContactArrays3D one{x.data(), y.data(), z.data(), vx.data(), vy.data(), vz.data(), wx.data(), wy.data(),
                            wz.data(), rad.data(), j.data(), rstar.data(), damp.data(), lambda.data(), xi.data(),
                            ContactParams{9425, 8e6, 0.02, 0.5, 9425, 5e-6, 0.25, 1.5e7, 2500,
                                          Rl::enabled ? 0.1 : 0.0, Rl::enabled ? 5e-9 : 0.0}};
  ContactArrays3D many = one;
  many.xi = xi_many.data();
  std::vector<double> f[11];
  for (auto& v : f) v.assign(count, 0.0);
  ContactLaws laws = laws_of<N, D, T>();
  laws.mu_roll = one.p.mu_roll;
  contact_terms_3d_many(laws, many, row.data(), entry.data(), count,
                        {f[0].data(), f[1].data(), f[2].data(), f[3].data(), f[4].data(), f[5].data(), f[6].data(),
                         f[7].data(), f[8].data(), f[9].data(), f[10].data()});
  for (std::size_t q = 0; q < count; ++q) {
    PairTerms o;
    contact_terms_3d<N, D, T, Rl>(one, row[q], entry[q], o);
    REQUIRE(o.delta > 0);  // touching
    const double g[11] = {o.fx, o.fy, o.ti, o.tj, o.fn, o.delta, o.fz, o.tix, o.tiy, o.tjx, o.tjy};
    // A term is a difference of larger products: 1e-13 of the pair's largest term of its kind.
    const double force = std::max({std::fabs(o.fx), std::fabs(o.fy), std::fabs(o.fz), o.fn});
    const double torque = std::max({std::fabs(o.ti), std::fabs(o.tj), std::fabs(o.tix), std::fabs(o.tiy),
                                    std::fabs(o.tjx), std::fabs(o.tjy)});
    for (int k = 0; k < 11; ++k) {
      const bool is_torque = k == 2 || k == 3 || k >= 7;
      CHECK(f[k][q] == Approx(g[k]).margin(1e-13 * (k == 5 ? o.delta : is_torque ? torque : force)));
    }
  }
  for (std::size_t c = 0; c < 3 * count; ++c) CHECK(xi_many[c] == Approx(xi[c]).epsilon(1e-13).margin(1e-300));
}
}  // namespace

TEST_CASE("the vectorised contact kernels give the per-pair kernels' numbers for every law, on every SIMD target", "[dem]") {
  struct Restore {
    ~Restore() { simd::restrict_to(""); }
  } restore;
  for (const auto& target : simd::available_targets()) {
    simd::restrict_to(target);
    INFO("SIMD target " << target);
    for (std::size_t count : {1u, 7u, 8u, 9u, 61u}) {
      int combinations = 0;
      for_each_law_combination([&]<class N, class D, class T>() {
        many_matches_single<N, D, T>(count);
        many_matches_single_3d<N, D, T>(count);
        many_matches_single_3d<N, D, T, RollingResistance>(count);
        ++combinations;
      });
      CHECK(combinations == 8);
    }
  }
}

TEST_CASE("rolling resistance: capped at mu_r r* |F_n| against the relative rotation, viscous below, equal and opposite", "[dem]") {
  ContactParams p{9425, 8e6, 0.02, 0.5, 9425, 5e-6, 0.25, 1.5e7, 2500, 0.1, 1e-8};
  const double rstar = 2e-4, fn = 1e-4, cap = 0.1 * rstar * fn;  // 2e-9 N m
  double M[3];
  // Fast relative rotation: the cap, against w_r.
  const double fast[3] = {30.0, -40.0, 0.0};  // |w_r| = 50 rad/s: eta |w_r| = 5e-7 > cap
  RollingResistance::torque(fast, rstar, fn, p, M);
  CHECK(std::hypot(M[0], M[1], M[2]) == Approx(cap).epsilon(1e-12));
  CHECK(M[0] == Approx(-cap * 0.6).epsilon(1e-12));
  CHECK(M[1] == Approx(cap * 0.8).epsilon(1e-12));
  // Slow: viscous, -eta w_r (|w_r| = 0.05 rad/s: eta |w_r| = 5e-10 < cap).
  const double slow[3] = {0.0, 0.03, 0.04};
  RollingResistance::torque(slow, rstar, fn, p, M);
  CHECK(M[1] == Approx(-1e-8 * 0.03).epsilon(1e-12));
  CHECK(M[2] == Approx(-1e-8 * 0.04).epsilon(1e-12));
  // At rest: no torque (and no division by zero).
  const double rest[3] = {0, 0, 0};
  RollingResistance::torque(rest, rstar, fn, p, M);
  CHECK((M[0] == 0 && M[1] == 0 && M[2] == 0));
}

TEST_CASE("a magnetic 3D bed comes to rest with rolling resistance (its surface grains would roll on without)", "[dem][bed]") {
  // W = 3 d, 4 layers, R = 2: without rolling resistance the surface grains of such a bed roll (v = w r) for
  // seconds; with mu_r = 0.1 the whole bed rests below bed.ke_threshold well within a second.
  const auto p = dem::testing::params({"magnet.R=2", "contact.mu_roll=0.1", "bed.layers=4", "bed.max_time=1.0",
                                       "container.length=8e-3"}, "3d");
  const auto j = run_static_bed(p, "", false);
  CHECK(j["settled"].get<bool>());
  CHECK(j["ke_per_grain_mgd"].get<double>() < 1e-6);
}

TEST_CASE("rolling resistance is refused in 2D, naming the key", "[dem]") {
  CHECK_THROWS_WITH(config({"contact.mu_roll=0.1"}), Catch::Contains("contact.mu_roll = 0.1"));
}
