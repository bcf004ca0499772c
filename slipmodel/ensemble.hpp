// Statistics over independent realisations (separately grown piles) and the three-valued verdict every
// comparison of magpile reports (docs/results.md).
//
// A time average from one pile carries a within-run error (its autocorrelation-corrected sem); separately
// grown piles of the same parameters scatter about each other by more than that (thesis-length 2D piles:
// ~1 deg against ~0.2 deg). The error of an ensemble mean is the realisations' own sem, sd/sqrt(n), which
// contains both; the within-run part is reported beside it to say which dominates. With few realisations
// their sd can come out small by chance (two 10 s piles 0.06 deg apart, each with a within-run error of
// 0.3 deg), so the error of the mean is never taken below what the within-run errors alone give.
#pragma once
#include <cstddef>
#include <limits>
#include <string>
#include <vector>

namespace magpile::slip {

inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct EnsembleStat {
  std::size_t n = 0;         // realisations with a finite value
  double mean = kNaN;
  double sd = kNaN;          // sample standard deviation between realisations (n - 1 in the denominator)
  double sem = kNaN;         // error of the mean: max(sd / sqrt(n), within_sem); for n = 1 the run's within-run error
  double sem_between = kNaN; // sd / sqrt(n) alone
  double within_sem = kNaN;  // what the within-run errors alone give: sqrt(sum sem_i^2) / n
  std::string dominant;      // "realisations", "within-run", or "within-run (one realisation)"
};

// values[i] with within-run errors sems[i] (sems may be empty). Non-finite values are left out.
EnsembleStat ensemble(const std::vector<double>& values, const std::vector<double>& sems = {});

// The three outcomes of a comparison with a reference value and a tolerance band [expected - tol,
// expected + tol]: "agrees" when the whole 2 sigma interval of the value lies inside the band, "differs"
// when the 2 sigma interval lies wholly outside it, "inconclusive" otherwise (the interval straddles an
// edge of the band: too wide to tell). A non-finite value or error is "no data". An error that is large
// can therefore never make a comparison agree.
std::string verdict(double value, double err, double expected, double tolerance);
// A claimed sign without a value (sign = -1: negative, +1: positive): "agrees" when the whole 2 sigma interval
// has that sign, "differs" when it has the other, "inconclusive" when it contains 0, "no data" without a value
// or an error.
std::string sign_verdict(double value, double err, int sign);

// Welch's two-sample t test of equal means (unequal variances): t, the Welch-Satterthwaite degrees of
// freedom, the two-sided p value; and the difference in units of the combined sem.
struct TwoSample {
  double difference = kNaN, combined_sem = kNaN, z = kNaN;  // mean_a - mean_b, sqrt(sem_a^2 + sem_b^2), their ratio
  double t = kNaN, dof = kNaN, p_value = kNaN;
  std::size_t n_a = 0, n_b = 0;
};
TwoSample welch_test(const std::vector<double>& a, const std::vector<double>& b);

// Two-sided p value of Student's t with dof degrees of freedom (boost.math).
double student_t_two_sided_p(double t, double dof);

// MSER truncation (White 1997, "An effective truncation heuristic for bias reduction in simulation
// output"; MSER-m of White, Cobb & Spratt 2000): the end of the initial transient of a time series is the
// d that minimises sum_{i >= d} (y_i - mean_d)^2 / (n - d)^2, searched over batch means of m samples and
// d <= n/2 (a minimum on that edge means the series has not settled within its first half). Returns the
// index of the first kept sample, and whether the minimum lay inside the first half.
struct Truncation {
  std::size_t first = 0;  // index into the series
  bool settled = false;   // the MSER minimum lay at d < n/2
};
Truncation mser_truncation(const std::vector<double>& y, std::size_t batch = 5);

}  // namespace magpile::slip
