#include "continuum/feeding.hpp"

#include <cmath>
#include <numbers>
#include <string>

#include <boost/math/tools/roots.hpp>

#include "core/errors.hpp"

namespace magpile::continuum {

FeedGeometry feed_geometry(double H0, double alpha0, double length, double foot) {
  if (!(alpha0 > 0))
    throw InputError("continuum.alpha = " + std::to_string(alpha0 * 180 / std::numbers::pi) +
                     ": feeding needs a sloping column (alpha > 0)");
  if (!(foot >= 0 && foot < H0))
    throw InputError("continuum.foot_height = " + std::to_string(foot) + ": the heap's foot must lie at or above the floor "
                     "and below the column's height " + std::to_string(H0) + " m");
  FeedGeometry g;
  g.foot = foot;
  g.lever = (H0 - foot) / std::tan(alpha0);
  const double xc = length - g.lever;
  if (!(xc > 0))
    throw InputError("container.length = " + std::to_string(length) + ": a fed column of height " + std::to_string(H0) +
                     " m at the initial slope stands " + std::to_string(g.lever) +
                     " m from the heap's foot, outside the container (raise container.length or continuum.alpha, or lower continuum.height)");
  g.upstream = xc * (g.lever + 0.5 * xc) / g.lever;
  return g;
}

FeedFailure feed_failure_point(double mu, double c, double unit_stress, double lever, double foot) {
  const double rhs = c / unit_stress;
  auto f = [&](double a) { return (std::tan(a) - mu) * (foot * std::cos(a) + lever * std::sin(a)) - rhs; };
  const double lo = std::atan(mu), hi = std::numbers::pi / 2 * (1 - 1e-12);
  if (rhs <= 0) return {lo, foot + lever * mu};
  boost::math::tools::eps_tolerance<double> tol(52);
  std::uintmax_t it = 200;
  const auto r = boost::math::tools::toms748_solve(f, lo, hi, tol, it);
  const double a = 0.5 * (r.first + r.second);
  return {a, foot + lever * std::tan(a)};
}

std::vector<Cycle> stick_slip_cycles(const std::vector<Event>& events) {
  std::vector<Cycle> out;
  bool open = false;
  double last_arrest = 0;
  Cycle c;
  for (const auto& e : events) {
    if (!open && e.kind == "failure_onset") {
      c = Cycle{};
      c.t_fail = e.t;
      c.alpha_m = e.alpha;
      c.height_m = e.height;
      c.depth = e.depth;
      c.loading_time = e.t - last_arrest;
      open = true;
    } else if (open && e.kind == "arrest") {
      c.t_arrest = e.t;
      c.alpha_r = e.alpha;
      c.height_r = e.height;
      c.duration = e.t - c.t_fail;
      last_arrest = e.t;
      out.push_back(c);
      open = false;
    }
  }
  return out;
}

}  // namespace magpile::continuum
