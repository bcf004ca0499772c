// The guide "Adding a contact law" (docs/dem.md) kept honest: a normal law and a damping law that
// exist only in this file run through the library's stateless pair kernels (2D and 3D) and its
// collision integrator, and meet their closed forms.
//
// Toy normal law: a quadratic spring F = q delta^2 (q in N/m^2). A head-on collision at speed v
// (no damping) is elastic, e = 1, and lasts, from energy conservation m* u^2 / 2 + q delta^3 / 3 =
// m* v^2 / 2,
//   T = 2 delta_max / v  int_0^1 dx / sqrt(1 - x^3) = 2 delta_max / v  Gamma(1/3) Gamma(1/2) / (3 Gamma(5/6)),
//   delta_max = (3 m* v^2 / (2 q))^{1/3}.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>
#include <numbers>
#include <vector>

#include "particles/contact_laws.hpp"
#include "particles/contact_pair_2d.hpp"
#include "particles/contact_pair_3d.hpp"

using namespace magpile::dem;

namespace {
constexpr double kQ = 2.0e6;  // N/m^2

struct QuadraticSpring {
  static constexpr LawInfo info{"normal", "quadratic", "this test", "quadratic spring F = q delta^2"};
  static constexpr const char* stiffness_key = "contact.k";
  static constexpr const char* stiffness_unit = "N/m";
  static double stiffness(const ContactParams& p) { return p.k; }
  static double force(const ContactParams& /*p*/, double delta, double /*rstar*/) { return kQ * delta * delta; }
  static double contact_time(const ContactParams& /*p*/, double meff, double /*rstar*/, double v) {
    const double dmax = std::cbrt(1.5 * meff * v * v / kQ);
    return 2.0 * dmax / v * std::tgamma(1.0 / 3) * std::sqrt(std::numbers::pi) / (3.0 * std::tgamma(5.0 / 6));
  }
  static TimeScale time_scale(const ContactParams& p, double d, double m) {
    return {contact_time(p, 0.5 * m, 0.25 * d, 0.1), "the contact time at 0.1 m/s"};
  }
};

struct NoDamping {
  static constexpr LawInfo info{"damping", "none", "this test", "no damping"};
  static double pair_factor(const ContactParams& /*p*/, double /*coef*/, double /*meff*/) { return 0.0; }
  static double eta(double /*coef*/, double /*pair_factor*/, double /*rstar*/, double /*delta*/) { return 0.0; }
};

const ContactParams kParams{9425, 8e6, 0.0, 0.5, 9425, 5e-6, 0.25, 1.5e7, 2500};
}  // namespace

TEST_CASE("a contact law defined outside the library meets its closed-form collision", "[dem][extend]") {
  const double meff = 2e-7, rstar = 2.5e-4, v = 0.1;
  const CollisionResult r = collide<QuadraticSpring, NoDamping>(kParams, 0.0, meff, rstar, v);
  CHECK(r.e == Approx(1.0).margin(1e-6));  // elastic
  CHECK(r.duration == Approx(QuadraticSpring::contact_time(kParams, meff, rstar, v)).epsilon(1e-5));
  // And with the library's damping the same integrator loses energy.
  const CollisionResult damped = collide<QuadraticSpring, LinearDamping>(kParams, 0.05, meff, rstar, v);
  CHECK(damped.e < 0.99);
}

TEST_CASE("a contact law defined outside the library runs in the 2D and 3D pair kernels", "[dem][extend]") {
  // Two grains of radius 0.5 mm at rest, overlapping by delta along n = (3, 4, 0) / 5.
  const double r0 = 5e-4, delta = 2e-5, sep = 2 * r0 - delta;
  const double nx = 0.6, ny = 0.8;
  std::vector<double> x{0, sep * nx}, y{0, sep * ny}, z{0, 0}, zero{0, 0}, rad{r0, r0};
  std::vector<std::uint32_t> j{1};
  std::vector<double> rstar{0.5 * r0}, damp{0}, lambda{5}, xi(3, 0.0);
  const ContactArrays2D a2{x.data(), y.data(), zero.data(), zero.data(), zero.data(), rad.data(), j.data(),
                           rstar.data(), damp.data(), lambda.data(), xi.data(), kParams};
  PairTerms t2{};
  contact_terms_2d<QuadraticSpring, NoDamping, ViscousFriction>(a2, 0, 0, t2.fx, t2.fy, t2.ti, t2.tj, t2.fn, t2.delta);
  const double f = kQ * delta * delta;  // on j, along +n (repulsive)
  CHECK(t2.delta == Approx(delta).epsilon(1e-9));
  CHECK(t2.fx == Approx(f * nx).epsilon(1e-8));
  CHECK(t2.fy == Approx(f * ny).epsilon(1e-8));
  CHECK(t2.fn == Approx(f).epsilon(1e-8));
  CHECK(t2.ti == 0.0);  // no slip, no friction torque
  const ContactArrays3D a3{x.data(), y.data(), z.data(), zero.data(), zero.data(), zero.data(), zero.data(),
                           zero.data(), zero.data(), rad.data(), j.data(), rstar.data(), damp.data(), lambda.data(),
                           xi.data(), kParams};
  PairTerms t3{};
  contact_terms_3d<QuadraticSpring, NoDamping, StaticFriction>(a3, 0, 0, t3);
  CHECK(t3.fx == Approx(t2.fx).epsilon(1e-12));
  CHECK(t3.fy == Approx(t2.fy).epsilon(1e-12));
  CHECK(t3.fz == 0.0);
}

TEST_CASE("the registry is the evaluators' type lists", "[dem][extend]") {
  CHECK(law_keywords("normal") == std::vector<std::string>{LinearSpring::info.keyword, HertzSpring::info.keyword});
  CHECK(law_value("tangential", "static") == index_in<StaticFriction, TangentialModels>);
  CHECK(index_in<QuadraticSpring, NormalModels> == -1);  // not registered: the library's runs never see it
  ContactLaws laws;
  laws.normal = law_value("normal", "linear");
  CHECK(laws.uses<LinearSpring>());
  CHECK_FALSE(laws.uses<HertzSpring>());
}
