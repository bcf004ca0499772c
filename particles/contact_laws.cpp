#include "particles/contact_laws.hpp"

#include <boost/math/tools/roots.hpp>
#include <cmath>
#include <numbers>

#include "core/errors.hpp"

namespace magpile::dem {

namespace {
template <class... Ms>
void add_entries(std::vector<LawEntry>& t, ModelList<Ms...>) {
  int i = 0;
  (t.push_back({Ms::info, i++}), ...);
}
}  // namespace

const std::vector<LawEntry>& law_table() {
  static const std::vector<LawEntry> t = [] {
    std::vector<LawEntry> v;
    add_entries(v, NormalModels{});
    add_entries(v, DampingModels{});
    add_entries(v, TangentialModels{});
    return v;
  }();
  return t;
}

std::vector<std::string> law_keywords(const std::string& family) {
  std::vector<std::string> k;
  for (const auto& e : law_table())
    if (family == e.info.family) k.emplace_back(e.info.keyword);
  return k;
}

int law_value(const std::string& family, const std::string& keyword) {
  for (const auto& e : law_table())
    if (family == e.info.family && keyword == e.info.keyword) return e.value;
  std::string valid;
  for (const auto& k : law_keywords(family)) valid += (valid.empty() ? "" : ", ") + k;
  throw InputError("contact." + family + ": unknown law '" + keyword + "'; valid: " + valid);
}

CollisionResult collide_ode(const ContactLaws& laws, double coef, double meff, double rstar, double v) {
  CollisionResult r{};
  const ContactParams p = laws.params(0.0, 0.0);
  visit_laws(laws, [&]<class N, class D, class>() { r = collide<N, D>(p, coef, meff, rstar, v); });
  return r;
}

double calibrate_damping(const ContactLaws& laws, double meff, double rstar) {
  if (laws.e >= 1.0) return 0.0;
  if (laws.uses<LinearSpring>() && laws.uses<LinearDamping>()) {
    const double le = std::log(laws.e);
    return -le / std::sqrt(std::numbers::pi * std::numbers::pi + le * le);
  }
  const double v = laws.e_velocity;
  auto f = [&](double c) { return collide_ode(laws, c, meff, rstar, v).e - laws.e; };
  double hi = 0.05;
  while (f(hi) > 0 && hi < 1e3) hi *= 2;
  if (f(hi) > 0) throw InputError("contact.e = " + std::to_string(laws.e) + " cannot be reached by the damping law");
  boost::uintmax_t it = 200;
  const auto r = boost::math::tools::toms748_solve(f, 0.0, hi, f(0.0), f(hi),
                                                   boost::math::tools::eps_tolerance<double>(40), it);
  return 0.5 * (r.first + r.second);
}

}  // namespace magpile::dem
