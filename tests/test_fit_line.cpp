// alpha_r(R) line fits (slipmodel/fit_line): against the closed-form ordinary and weighted least
// squares formulas (e.g. Bevington & Robinson ch. 6; Numerical Recipes §15.2), the R window that
// excludes the non-linear part below R = 2 (thesis §4.2.4), and the slope's Monte Carlo spread.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>
#include <vector>

#include "core/errors.hpp"
#include "slipmodel/fit_line.hpp"

using namespace magpile;
using namespace magpile::slip;

TEST_CASE("unweighted line fit equals the closed-form OLS formulas", "[fit]") {
  const std::vector<double> x{2, 3, 4, 5, 6, 7, 8, 9, 10};
  const std::vector<double> y{24.9, 25.6, 25.9, 26.6, 27.0, 27.4, 28.1, 28.4, 29.0};
  const auto f = fit_line(x, y);
  const double n = static_cast<double>(x.size());
  double sx = 0, sy = 0;
  for (std::size_t i = 0; i < x.size(); ++i) { sx += x[i]; sy += y[i]; }
  const double xb = sx / n, yb = sy / n;
  double sxx = 0, sxy = 0;
  for (std::size_t i = 0; i < x.size(); ++i) { sxx += (x[i] - xb) * (x[i] - xb); sxy += (x[i] - xb) * (y[i] - yb); }
  const double b = sxy / sxx, a = yb - b * xb;
  double rss = 0, sst = 0;
  for (std::size_t i = 0; i < x.size(); ++i) { rss += std::pow(y[i] - a - b * x[i], 2); sst += std::pow(y[i] - yb, 2); }
  const double s2 = rss / (n - 2);
  CHECK(f.slope == Approx(b).epsilon(1e-12));
  CHECK(f.intercept == Approx(a).epsilon(1e-12));
  CHECK(f.slope_err == Approx(std::sqrt(s2 / sxx)).epsilon(1e-10));
  CHECK(f.intercept_err == Approx(std::sqrt(s2 * (1 / n + xb * xb / sxx))).epsilon(1e-10));
  CHECK(f.cov_intercept_slope == Approx(-xb * s2 / sxx).epsilon(1e-10));
  CHECK(f.r2 == Approx(1 - rss / sst).epsilon(1e-12));
  CHECK(f.dof == n - 2);
  CHECK(f.cov_scaled);
  // 95% interval with Student's t, 7 dof: t = 2.364624
  CHECK(f.slope_ci95_high - f.slope == Approx(2.364624 * f.slope_err).epsilon(1e-6));
}

TEST_CASE("weighted line fit equals the closed-form weighted formulas", "[fit]") {
  const std::vector<double> x{2, 4, 6, 8, 10}, y{25.1, 26.0, 27.2, 27.9, 29.1}, s{0.3, 0.2, 0.4, 0.25, 0.5};
  double S = 0, Sx = 0, Sy = 0, Sxx = 0, Sxy = 0, chi = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double w = 1 / (s[i] * s[i]);
    S += w; Sx += w * x[i]; Sy += w * y[i]; Sxx += w * x[i] * x[i]; Sxy += w * x[i] * y[i];
  }
  const double D = S * Sxx - Sx * Sx;
  const double a = (Sxx * Sy - Sx * Sxy) / D, b = (S * Sxy - Sx * Sy) / D;
  for (std::size_t i = 0; i < x.size(); ++i) chi += std::pow((y[i] - a - b * x[i]) / s[i], 2);
  const auto f = fit_line(x, y, s);
  CHECK(f.slope == Approx(b).epsilon(1e-12));
  CHECK(f.intercept == Approx(a).epsilon(1e-12));
  CHECK(f.slope_err == Approx(std::sqrt(S / D)).epsilon(1e-10));
  CHECK(f.intercept_err == Approx(std::sqrt(Sxx / D)).epsilon(1e-10));
  CHECK(f.cov_intercept_slope == Approx(-Sx / D).epsilon(1e-10));
  CHECK(f.chi2 == Approx(chi).epsilon(1e-10));
  CHECK_FALSE(f.cov_scaled);
  CHECK(f.p_value > 0);
  CHECK(f.p_value < 1);
  // relative weights: the same line, the covariance scaled by chi^2/dof
  const auto g = fit_line(x, y, s, {-1e300, 1e300, false});
  CHECK(g.slope == Approx(b).epsilon(1e-12));
  CHECK(g.slope_err == Approx(std::sqrt(S / D * chi / 3)).epsilon(1e-10));
}

TEST_CASE("the R window removes the non-linear part below R = 2 and recovers d alpha/dR", "[fit]") {
  // Thesis-like alpha_r(R): 0.50 deg per unit R above R = 2 (Fig 4.5), a steeper rise below it.
  std::mt19937_64 rng(11);
  std::normal_distribution<double> g(0.0, 0.2);
  std::vector<double> R, alpha, sig;
  for (int i = 0; i <= 20; ++i) {
    const double r = 0.5 * i;
    const double base = r >= 2 ? 23.0 + 0.5 * r : 21.0 + 1.5 * r;
    R.push_back(r);
    alpha.push_back(base + g(rng));
    sig.push_back(0.2);
  }
  const auto all = fit_line(R, alpha, sig);
  const auto win = fit_line(R, alpha, sig, {2.0, 10.0, true});
  CHECK(win.n == 17);
  CHECK(std::abs(win.slope - 0.5) < 3 * win.slope_err);
  CHECK(win.p_value > 1e-3);
  CHECK(std::abs(all.slope - 0.5) > 3 * all.slope_err);  // the kink biases an unwindowed fit
  CHECK(all.p_value < 1e-3);
}

TEST_CASE("the slope error matches the Monte Carlo spread", "[fit]") {
  std::mt19937_64 rng(5);
  std::normal_distribution<double> g(0.0, 0.3);
  std::vector<double> slopes, errs;
  for (int rep = 0; rep < 2000; ++rep) {
    std::vector<double> R, a;
    for (int r = 2; r <= 10; ++r) { R.push_back(r); a.push_back(23 + 0.5 * r + g(rng)); }
    const auto f = fit_line(R, a);
    slopes.push_back(f.slope);
    errs.push_back(f.slope_err * f.slope_err);
  }
  double m = 0, v = 0, e = 0;
  for (double s : slopes) m += s;
  m /= 2000;
  for (double s : slopes) v += (s - m) * (s - m);
  v /= 1999;
  for (double s : errs) e += s;
  e /= 2000;  // mean of s^2/Sxx is unbiased for the slope variance
  CHECK(std::sqrt(v) == Approx(std::sqrt(e)).epsilon(0.05));
  CHECK(std::sqrt(v) == Approx(0.3 / std::sqrt(60.0)).epsilon(0.05));  // sigma/sqrt(Sxx), Sxx = 60 for R = 2..10
}

TEST_CASE("line fits reject unusable input", "[fit]") {
  CHECK_THROWS_WITH(fit_line({1, 2, 3}, {1, 2}), Catch::Contains("y has 2"));
  CHECK_THROWS_WITH(fit_line({0, 1, 3}, {1, 2, 3}, {}, {2.0, 10.0, true}), Catch::Contains("need at least 3"));
  CHECK_THROWS_WITH(fit_line({2, 2, 2}, {1, 2, 3}), Catch::Contains("equal"));
  CHECK_THROWS_WITH(fit_line({1, 2, 3}, {1, 2, 3}, {1, -1, 1}), Catch::Contains("not positive"));
}

TEST_CASE("the quoted slope error grows by the Birge ratio when the points scatter beyond their errors", "[fit]") {
  // Three points with sigma 0.1 that a line cannot pass within their errors (dof 1).
  const std::vector<double> x{0, 1, 2}, y{0, 3, 4}, s{0.1, 0.1, 0.1};
  const auto f = slip::fit_line(x, y, s);
  REQUIRE(f.reduced_chi2 > 1);
  CHECK(slip::slope_err_with_scatter(f) == Approx(f.slope_err * std::sqrt(f.chi2 / f.dof)).epsilon(1e-12));
  // Closed form: the unweighted residuals of y = 1/3 + 2 x are (-1/3, 2/3, -1/3): chi^2 = 100 (1/9 + 4/9 + 1/9).
  CHECK(f.chi2 == Approx(100.0 * 6.0 / 9.0).epsilon(1e-12));
  // Points within their errors: unchanged.
  const auto g = slip::fit_line(x, {0.0, 2.05, 3.98}, {0.5, 0.5, 0.5});
  REQUIRE(g.reduced_chi2 < 1);
  CHECK(slip::slope_err_with_scatter(g) == g.slope_err);
  // Errors already scaled by the scatter (relative sigmas): unchanged.
  slip::LineFitOptions rel;
  rel.absolute_sigma = false;
  const auto h = slip::fit_line(x, y, s, rel);
  CHECK(slip::slope_err_with_scatter(h) == h.slope_err);
}
