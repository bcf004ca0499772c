#include "slipmodel/fit_line.hpp"

// GCC 12 reports false "may be used uninitialized" warnings inside its own avx512fintrin.h when
// Eigen vectorises with AVX-512 (GCC bug 105593); they are not in this code.
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <cmath>
#include <string>

#include <Eigen/Dense>
#include <boost/math/distributions/chi_squared.hpp>
#include <boost/math/distributions/normal.hpp>
#include <boost/math/distributions/students_t.hpp>

#include "core/errors.hpp"

namespace magpile::slip {

LineFit fit_line(const std::vector<double>& x, const std::vector<double>& y, const std::vector<double>& sigma,
                 const LineFitOptions& opt) {
  if (x.size() != y.size())
    throw InputError("line fit: x has " + std::to_string(x.size()) + " points but y has " + std::to_string(y.size()));
  if (!sigma.empty() && sigma.size() != y.size())
    throw InputError("line fit: sigma has " + std::to_string(sigma.size()) + " points but y has " + std::to_string(y.size()));
  if (!(opt.x_min <= opt.x_max))
    throw InputError("line fit: x window is empty (" + std::to_string(opt.x_min) + " > " + std::to_string(opt.x_max) + ")");
  LineFit out;
  out.weighted = !sigma.empty();
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (!std::isfinite(x[i]) || !std::isfinite(y[i])) throw InputError("line fit: point " + std::to_string(i) + " is not finite");
    if (out.weighted && !(sigma[i] > 0 && std::isfinite(sigma[i])))
      throw InputError("line fit: sigma " + std::to_string(i) + " is not positive (" + std::to_string(sigma[i]) + ")");
    if (x[i] >= opt.x_min && x[i] <= opt.x_max) out.used.push_back(i);
  }
  out.n = out.used.size();
  if (out.n < 3)
    throw InputError("line fit: " + std::to_string(out.n) + " points in the window [" + std::to_string(opt.x_min) +
                     ", " + std::to_string(opt.x_max) + "]; need at least 3");
  const auto n = static_cast<Eigen::Index>(out.n);
  Eigen::MatrixXd A(n, 2);
  Eigen::VectorXd b(n);
  for (Eigen::Index r = 0; r < n; ++r) {
    const std::size_t i = out.used[static_cast<std::size_t>(r)];
    const double w = out.weighted ? 1.0 / sigma[i] : 1.0;
    A(r, 0) = w;
    A(r, 1) = w * x[i];
    b(r) = w * y[i];
  }
  Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(A);
  if (qr.rank() < 2) throw InputError("line fit: all x values in the window are equal; the slope is undetermined");
  const Eigen::Vector2d c = qr.solve(b);
  const Eigen::VectorXd res = b - A * c;
  out.intercept = c(0);
  out.slope = c(1);
  out.chi2 = res.squaredNorm();
  out.dof = static_cast<double>(out.n) - 2;
  out.reduced_chi2 = out.chi2 / out.dof;
  const Eigen::VectorXd wts = A.col(0).cwiseAbs2();
  const double ybar = (wts.array() * (b.array() / A.col(0).array())).sum() / wts.sum();
  const double sst = (wts.array() * (b.array() / A.col(0).array() - ybar).square()).sum();
  out.r2 = sst > 0 ? 1.0 - out.chi2 / sst : 1.0;

  Eigen::Matrix2d C = (A.transpose() * A).inverse();
  const bool absolute = out.weighted && opt.absolute_sigma;
  out.cov_scaled = !absolute;
  if (out.cov_scaled) C *= out.reduced_chi2;
  out.intercept_err = std::sqrt(C(0, 0));
  out.slope_err = std::sqrt(C(1, 1));
  out.cov_intercept_slope = C(0, 1);
  double q;
  if (absolute) {
    q = boost::math::quantile(boost::math::normal_distribution<double>(), 0.975);
    out.p_value = boost::math::cdf(boost::math::complement(boost::math::chi_squared_distribution<double>(out.dof), out.chi2));
  } else {
    q = boost::math::quantile(boost::math::students_t_distribution<double>(out.dof), 0.975);
  }
  out.slope_ci95_low = out.slope - q * out.slope_err;
  out.slope_ci95_high = out.slope + q * out.slope_err;
  return out;
}

ScaleFit fit_scale(const std::vector<double>& f, const std::vector<double>& y, const std::vector<double>& sigma) {
  if (f.size() != y.size() || sigma.size() != y.size())
    throw InputError("scale fit: f, y and sigma have " + std::to_string(f.size()) + ", " + std::to_string(y.size()) + " and " +
                     std::to_string(sigma.size()) + " points");
  if (y.size() < 2) throw InputError("scale fit: " + std::to_string(y.size()) + " point(s); need at least 2");
  double sff = 0, sfy = 0;
  for (std::size_t i = 0; i < y.size(); ++i) {
    if (!(sigma[i] > 0 && std::isfinite(sigma[i])))
      throw InputError("scale fit: sigma " + std::to_string(i) + " is not positive (" + std::to_string(sigma[i]) + ")");
    if (!std::isfinite(f[i]) || !std::isfinite(y[i])) throw InputError("scale fit: point " + std::to_string(i) + " is not finite");
    const double w = 1.0 / (sigma[i] * sigma[i]);
    sff += w * f[i] * f[i];
    sfy += w * f[i] * y[i];
  }
  if (!(sff > 0)) throw InputError("scale fit: the law is zero at every point; its scale is undetermined");
  ScaleFit out;
  out.n = y.size();
  out.scale = sfy / sff;
  out.scale_err = 1.0 / std::sqrt(sff);
  for (std::size_t i = 0; i < y.size(); ++i) out.chi2 += std::pow((y[i] - out.scale * f[i]) / sigma[i], 2);
  out.dof = static_cast<double>(out.n) - 1;
  out.reduced_chi2 = out.chi2 / out.dof;
  out.p_value = boost::math::cdf(boost::math::complement(boost::math::chi_squared_distribution<double>(out.dof), out.chi2));
  return out;
}

}  // namespace magpile::slip
