// Straight-line fits y = a + b x by (weighted) linear least squares, for the repose angle against
// cohesion strength, alpha_r(R): the slope b is d alpha_r / dR in degrees per unit R when alpha is
// given in degrees (thesis Fig 4.5: 0.50 deg; §4.2.4 notes the dependence is linear only above
// R = 2, hence the fitted x range is an option, not fixed).
//  * sigma given and absolute: C = (X^T W X)^-1;  sigma absent or relative: C scaled by the reduced
//    chi^2 (the residual scatter sets the error, s^2 = RSS/(n-2) for unit weights);
//  * the 95% interval of the slope uses Student's t with n-2 dof when C is scaled, the normal
//    quantile when the sigmas are absolute.
#pragma once
#include <cmath>
#include <cstddef>
#include <limits>
#include <vector>

namespace magpile::slip {

struct LineFitOptions {
  double x_min = -std::numeric_limits<double>::infinity();  // inclusive window on x
  double x_max = std::numeric_limits<double>::infinity();
  bool absolute_sigma = true;
};

struct LineFit {
  double intercept = 0, intercept_err = 0;
  double slope = 0, slope_err = 0;
  double cov_intercept_slope = 0;
  double slope_ci95_low = 0, slope_ci95_high = 0;
  std::size_t n = 0;  // points inside the window
  double dof = 0, chi2 = 0, reduced_chi2 = 0, r2 = 0;
  double p_value = std::numeric_limits<double>::quiet_NaN();  // absolute sigma only
  bool weighted = false, cov_scaled = false;
  std::vector<std::size_t> used;  // indices of the points inside the window
};

// The slope error to quote next to a time-averaged sweep: the fit's, times the Birge ratio
// sqrt(chi^2 / dof) where that exceeds 1 (absolute sigmas that the points scatter beyond: e.g. one
// pile per R, whose run-to-run spread the time averages' errors do not contain; the scale factor of
// the Particle Data Group's averages). Unchanged where the errors were already scaled by the scatter
// or the points lie within their errors.
inline double slope_err_with_scatter(const LineFit& f) {
  return f.cov_scaled || !(f.reduced_chi2 > 1.0) ? f.slope_err : f.slope_err * std::sqrt(f.reduced_chi2);
}

// InputError if the arrays differ in length, a sigma is not positive, fewer than 3 points lie in
// the window (a line through 2 points has no error estimate), or all x in the window are equal.
LineFit fit_line(const std::vector<double>& x, const std::vector<double>& y, const std::vector<double>& sigma = {},
                 const LineFitOptions& opt = {});

// One-parameter weighted fit y = A f(x) with absolute sigmas (a law's scale: f = 1 a constant, f = 1/x the
// continuum's 1/H law of d alpha/dR against the pile's size, thesis Fig 4.16): A = sum(f y / s^2) /
// sum(f^2 / s^2), its error 1 / sqrt(sum(f^2 / s^2)), chi^2 about the law with n - 1 dof and its p value
// (the probability of a chi^2 this large were the law right). InputError for fewer than 2 points, a sigma
// that is not positive or an f that is zero everywhere.
struct ScaleFit {
  double scale = 0, scale_err = 0;
  std::size_t n = 0;
  double dof = 0, chi2 = 0, reduced_chi2 = 0;
  double p_value = std::numeric_limits<double>::quiet_NaN();
};
ScaleFit fit_scale(const std::vector<double>& f, const std::vector<double>& y, const std::vector<double>& sigma);

}  // namespace magpile::slip
