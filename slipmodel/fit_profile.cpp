#include "slipmodel/fit_profile.hpp"

// GCC 12 reports false "may be used uninitialized" warnings inside its own avx512fintrin.h when
// Eigen vectorises with AVX-512 (GCC bug 105593); they are not in this code.
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <algorithm>
#include <cmath>

#include <Eigen/Dense>

#include "core/errors.hpp"

namespace magpile::slip {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Weighted polynomial regression of ln v on z (degree 1 or 2) over the points with v > 0 and
// z >= z_from: the linearised problems whose solutions start the non-linear fits. The weights
// (v/sigma)^2 are those of ln v when v carries the error sigma. Returns {} if under-determined.
std::vector<double> log_poly(const Profile& p, int degree, double z_from = -std::numeric_limits<double>::infinity()) {
  std::vector<std::size_t> use;
  for (std::size_t i = 0; i < p.depth.size(); ++i)
    if (p.speed[i] > 0 && p.depth[i] >= z_from) use.push_back(i);
  if (use.size() < static_cast<std::size_t>(degree + 1)) return {};
  Eigen::MatrixXd A(static_cast<Eigen::Index>(use.size()), degree + 1);
  Eigen::VectorXd b(static_cast<Eigen::Index>(use.size()));
  for (std::size_t r = 0; r < use.size(); ++r) {
    const std::size_t i = use[r];
    const double w = p.sem.empty() ? p.speed[i] : p.speed[i] / p.sem[i];
    const auto row = static_cast<Eigen::Index>(r);
    for (int c = 0; c <= degree; ++c) A(row, c) = w * std::pow(p.depth[i], c);
    b(row) = w * std::log(p.speed[i]);
  }
  const Eigen::VectorXd c = A.colPivHouseholderQr().solve(b);
  if (!c.allFinite()) return {};
  return {c.data(), c.data() + c.size()};
}

std::vector<std::vector<double>> starts_for(const ProfileModel& m, const Profile& p) {
  const auto [zmin_it, zmax_it] = std::minmax_element(p.depth.begin(), p.depth.end());
  const double zmin = *zmin_it, span = std::max(*zmax_it - zmin, 1e-6);
  const double vmax = std::max(*std::max_element(p.speed.begin(), p.speed.end()), 1e-30);
  // Exponential start: from ln v regression if it decays, else a generic decay over the range.
  double v0 = vmax, lam = span / 3;
  if (const auto c = log_poly(p, 1); !c.empty() && c[1] < 0) {
    v0 = std::exp(c[0]);
    lam = -1.0 / c[1];
  }
  std::vector<std::vector<double>> s;
  // The bulk below a trial kink z_k: decay length and log-intercept of a ln v regression over z > z_k
  // (the data-wide estimates if that regression fails or does not decay).
  auto bulk_below = [&](double zk, double& l, double& a) {
    l = lam;
    a = std::log(v0);
    if (const auto c = log_poly(p, 1, zk); !c.empty() && c[1] < 0) {
      l = -1.0 / c[1];
      a = c[0];
    }
  };
  if (m.name == "exp") {
    s = {{v0, lam}, {vmax, span / 3}};
  } else if (m.name == "linexp") {
    for (double frac : {0.1, 0.25, 0.4, 0.6}) {
      const double zk = std::max(zmin + frac * span, 0.05 * span);
      double l = 0, a = 0;
      bulk_below(zk, l, a);
      const double vk = std::exp(a - zk / l);
      s.push_back({vk * (l + zk) / l, zk, l});
    }
  } else if (m.name == "linexp4") {
    // v_s from the shallowest point; the bulk from a ln v regression below each trial kink
    const auto first = static_cast<std::size_t>(std::min_element(p.depth.begin(), p.depth.end()) - p.depth.begin());
    const double vs = std::max(p.speed[first], 1e-30);
    for (double frac : {0.1, 0.25, 0.4, 0.6}) {
      const double zk = std::max(zmin + frac * span, 0.05 * span);
      double l = 0, a = 0;
      bulk_below(zk, l, a);
      s.push_back({vs, std::exp(a - zk / l), zk, l});
    }
  } else {  // expgauss
    if (const auto c = log_poly(p, 2); !c.empty() && c[2] < 0)
      s.push_back({std::exp(c[0]), c[1] < 0 ? -1.0 / c[1] : 10 * span, std::sqrt(-1.0 / (2 * c[2]))});
    s.push_back({v0, lam, 2 * span});
    s.push_back({v0, 2 * lam, span / 2});
  }
  return s;
}

// Standard error of g(p) by the delta method, the gradient by central differences.
template <class G>
double propagate(const LsqResult& r, G g) {
  if (!r.covariance_ok) return kNaN;
  std::vector<double> grad(static_cast<std::size_t>(r.k));
  for (int j = 0; j < r.k; ++j) {
    std::vector<double> a = r.p, b = r.p;
    const auto u = static_cast<std::size_t>(j);
    const double h = 1e-6 * (std::abs(r.p[u]) > 0 ? std::abs(r.p[u]) : 1.0);
    a[u] += h;
    b[u] -= h;
    grad[u] = (g(a.data()) - g(b.data())) / (2 * h);
  }
  double var = 0;
  for (int i = 0; i < r.k; ++i)
    for (int j = 0; j < r.k; ++j) var += grad[static_cast<std::size_t>(i)] * r.cov_at(i, j) * grad[static_cast<std::size_t>(j)];
  return std::sqrt(std::max(var, 0.0));
}

}  // namespace

Profile depth_window(const Profile& p, double min_depth, double max_depth, std::size_t* dropped) {
  if (p.speed.size() != p.depth.size())
    throw InputError("profile: speed has " + std::to_string(p.speed.size()) + " points but depth has " +
                     std::to_string(p.depth.size()));
  if (!p.sem.empty() && p.sem.size() != p.depth.size())
    throw InputError("profile: speed_sem has " + std::to_string(p.sem.size()) + " points but depth has " +
                     std::to_string(p.depth.size()));
  if (!(min_depth <= max_depth))
    throw InputError("depth window is empty: min depth " + std::to_string(min_depth) + " > max depth " +
                     std::to_string(max_depth));
  Profile out;
  std::size_t n_drop = 0;
  for (std::size_t i = 0; i < p.depth.size(); ++i) {
    const bool usable = std::isfinite(p.depth[i]) && std::isfinite(p.speed[i]) &&
                        (p.sem.empty() || (std::isfinite(p.sem[i]) && p.sem[i] > 0));
    if (!usable) {
      ++n_drop;
      continue;
    }
    if (!(p.depth[i] >= min_depth && p.depth[i] <= max_depth)) continue;
    out.depth.push_back(p.depth[i]);
    out.speed.push_back(p.speed[i]);
    if (!p.sem.empty()) out.sem.push_back(p.sem[i]);
  }
  if (dropped) *dropped = n_drop;
  return out;
}

ProfileFit fit_profile(const ProfileModel& m, const Profile& prof, const ProfileFitOptions& opt) {
  if (!(opt.failure_fraction > 0 && opt.failure_fraction < 1))
    throw InputError("failure fraction must lie in (0, 1), got " + std::to_string(opt.failure_fraction));
  if (prof.depth.size() != prof.speed.size() || (!prof.sem.empty() && prof.sem.size() != prof.depth.size()))
    throw InputError("profile: depth, speed and speed_sem differ in length");
  if (prof.depth.size() <= static_cast<std::size_t>(m.n_params()))
    throw InputError("too few profile points for model '" + m.name + "': " + std::to_string(prof.depth.size()) +
                     " points for " + std::to_string(m.n_params()) + " parameters (need at least " +
                     std::to_string(m.n_params() + 1) + ")");
  LsqProblem pr;
  pr.x = prof.depth;
  pr.y = prof.speed;
  pr.sigma = prof.sem;
  pr.absolute_sigma = opt.absolute_sigma;
  pr.n_params = m.n_params();
  pr.f = m.value;
  pr.df = m.gradient;

  ProfileFit out;
  out.model = &m;
  bool have = false;
  for (const auto& p0 : starts_for(m, prof)) {
    ++out.starts;
    LsqResult r = least_squares(pr, p0);
    const bool better = !have || (r.converged && !out.lsq.converged) ||
                        (r.converged == out.lsq.converged && r.chi2 < out.lsq.chi2);
    if (better) {
      out.lsq = std::move(r);
      have = true;
    }
  }
  LsqResult& r = out.lsq;
  if (m.name == "expgauss" && r.p[2] < 0) {  // v depends on w^2: report |w|, flipping its covariances
    r.p[2] = -r.p[2];
    for (int j = 0; j < r.k; ++j)
      if (j != 2) {
        r.cov[static_cast<std::size_t>(2 * r.k + j)] *= -1;
        r.cov[static_cast<std::size_t>(j * r.k + 2)] *= -1;
      }
  }
  const auto err = [&](int i) { return r.err[static_cast<std::size_t>(i)]; };
  out.surface_speed = m.value(r.p.data(), 0.0);
  out.surface_speed_err = propagate(r, [&](const double* p) { return m.value(p, 0.0); });
  out.lambda = r.p[static_cast<std::size_t>(m.lambda_index)];
  out.lambda_err = err(m.lambda_index);
  const double f = opt.failure_fraction;
  out.failure_depth = m.depth_at_fraction(r.p.data(), f);
  out.failure_depth_err = propagate(r, [&](const double* p) { return m.depth_at_fraction(p, f); });
  if (m.kink_index >= 0) {
    out.kink_depth = r.p[static_cast<std::size_t>(m.kink_index)];
    out.kink_depth_err = err(m.kink_index);
    const auto [lo, hi] = std::minmax_element(prof.depth.begin(), prof.depth.end());
    out.kink_resolved = r.converged && r.covariance_ok && out.kink_depth > *lo && out.kink_depth < *hi;
  }
  const auto id = identify(m, r, prof.depth, opt.length_bound, opt.max_relative_error);
  out.identified = id.identified;
  out.reason = id.reason;
  for (std::size_t i = 0; i < prof.depth.size(); ++i) {
    out.fitted.push_back(m.value(r.p.data(), prof.depth[i]));
    out.residual.push_back(prof.speed[i] - out.fitted.back());
  }
  return out;
}

ModelSelection select_profile_model(const Profile& prof, const std::vector<std::string>& models,
                                    const ProfileFitOptions& opt) {
  ModelSelection s;
  for (const auto& name : models) s.fits.push_back(fit_profile(profile_model(name), prof, opt));
  double amin = std::numeric_limits<double>::infinity(), bmin = amin;
  for (std::size_t i = 0; i < s.fits.size(); ++i) {
    if (!s.fits[i].identified) continue;
    const auto& r = s.fits[i].lsq;
    if (r.aic < amin) { amin = r.aic; s.best_aic = static_cast<int>(i); }
    if (r.bic < bmin) { bmin = r.bic; s.best_bic = static_cast<int>(i); }
  }
  double wsum = 0;
  for (const auto& fit : s.fits) {
    const bool ok = fit.identified;
    s.delta_aic.push_back(ok ? fit.lsq.aic - amin : kNaN);
    s.delta_bic.push_back(ok ? fit.lsq.bic - bmin : kNaN);
    s.akaike_weight.push_back(ok ? std::exp(-0.5 * s.delta_aic.back()) : 0.0);
    wsum += s.akaike_weight.back();
  }
  for (auto& w : s.akaike_weight) w = wsum > 0 ? w / wsum : kNaN;
  return s;
}

}  // namespace magpile::slip
