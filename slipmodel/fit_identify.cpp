#include "slipmodel/fit_identify.hpp"

// GCC 12 reports false "may be used uninitialized" warnings inside its own avx512fintrin.h when
// Eigen vectorises with AVX-512 (GCC bug 105593); they are not in this code.
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <algorithm>
#include <cmath>
#include <sstream>

#include <Eigen/Dense>

#include "core/format.hpp"

namespace magpile::slip {
namespace {

std::string num(double v) { return format_number(v, 3); }

Identification fail(std::string why) { return {false, std::move(why)}; }

// Rule 2: C finite, symmetric positive definite (LLT is the test; a zero or negative variance fails it).
bool positive_definite(const LsqResult& r) {
  Eigen::MatrixXd C(r.k, r.k);
  for (int i = 0; i < r.k; ++i)
    for (int j = 0; j < r.k; ++j) C(i, j) = r.cov_at(i, j);
  if (!C.allFinite()) return false;
  const Eigen::LLT<Eigen::MatrixXd> llt(0.5 * (C + C.transpose()));
  return llt.info() == Eigen::Success;
}

}  // namespace

Identification identify(const ProfileModel& m, const LsqResult& r, const std::vector<double>& depth,
                        double length_bound, double max_relative_error) {
  if (!r.converged) return fail("not converged: " + r.status_text);
  if (!r.covariance_ok) return fail("covariance not finite (singular Jacobian, condition number " + num(r.condition) + ")");
  if (!positive_definite(r)) return fail("covariance not positive definite");
  const auto [lo, hi] = std::minmax_element(depth.begin(), depth.end());
  const double zmin = *lo, zmax = *hi;
  const double bound = length_bound > 0 ? length_bound : kLengthBoundDepths * zmax;
  const std::string bound_text = length_bound > 0 ? "the pile depth " + num(bound) + " d"
                                                  : num(kLengthBoundDepths) + " x the deepest fitted depth (" + num(bound) + " d)";
  // Bounds before errors: a parameter past its bound usually has a huge error too, and the bound is
  // the more telling reason.
  for (int j = 0; j < m.n_params(); ++j) {
    const auto u = static_cast<std::size_t>(j);
    const double p = r.p[u];
    const std::string& name = m.param_names[u];
    if (j == m.kink_index) {
      if (!(p > zmin && p < zmax))
        return fail("kink depth " + name + " = " + num(p) + " d outside the fitted depths (" + num(zmin) + ", " +
                    num(zmax) + ") d");
    } else if (m.param_units[u] == "d") {
      if (!(p > 0)) return fail(name + " = " + num(p) + " d is not positive");
      if (p > bound) return fail(name + " = " + num(p) + " d beyond " + bound_text);
    } else if (!(p > 0)) {
      return fail(name + " = " + num(p) + " " + m.param_units[u] + " is not positive");
    }
  }
  for (int j = 0; j < m.n_params(); ++j) {
    const auto u = static_cast<std::size_t>(j);
    const double rel = r.err[u] / std::abs(r.p[u]);
    if (!(rel <= max_relative_error))
      return fail("relative error of " + m.param_names[u] + " " + num(100 * rel) + " % above the limit " +
                  num(100 * max_relative_error) + " %");
  }
  return {true, ""};
}

}  // namespace magpile::slip
