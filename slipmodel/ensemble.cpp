#include "slipmodel/ensemble.hpp"

#include <cmath>

#include <boost/math/distributions/students_t.hpp>

namespace magpile::slip {

EnsembleStat ensemble(const std::vector<double>& values, const std::vector<double>& sems) {
  EnsembleStat e;
  double s = 0, w = 0;
  std::size_t nw = 0;
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (!std::isfinite(values[i])) continue;
    s += values[i];
    ++e.n;
    if (i < sems.size() && std::isfinite(sems[i])) {
      w += sems[i] * sems[i];
      ++nw;
    }
  }
  if (e.n == 0) return e;
  e.mean = s / double(e.n);
  if (nw == e.n) e.within_sem = std::sqrt(w) / double(e.n);
  if (e.n == 1) {
    e.sem = e.within_sem;
    e.dominant = "within-run (one realisation)";
    return e;
  }
  double ss = 0;
  for (double v : values)
    if (std::isfinite(v)) ss += (v - e.mean) * (v - e.mean);
  e.sd = std::sqrt(ss / double(e.n - 1));
  e.sem_between = e.sd / std::sqrt(double(e.n));
  const bool within_dominates = std::isfinite(e.within_sem) && e.within_sem > e.sem_between;
  e.sem = within_dominates ? e.within_sem : e.sem_between;
  e.dominant = within_dominates ? "within-run" : "realisations";
  return e;
}

std::string verdict(double value, double err, double expected, double tolerance) {
  if (!std::isfinite(value) || !std::isfinite(err) || !std::isfinite(expected) || !(tolerance >= 0)) return "no data";
  const double lo = value - 2 * std::abs(err), hi = value + 2 * std::abs(err);
  const double band_lo = expected - tolerance, band_hi = expected + tolerance;
  if (lo >= band_lo && hi <= band_hi) return "agrees";
  if (hi < band_lo || lo > band_hi) return "differs";
  return "inconclusive";
}

std::string sign_verdict(double value, double err, int sign) {
  if (!std::isfinite(value) || !std::isfinite(err)) return "no data";
  const double s = sign < 0 ? -1.0 : 1.0;
  if (s * value - 2 * std::abs(err) > 0) return "agrees";
  if (s * value + 2 * std::abs(err) < 0) return "differs";
  return "inconclusive";
}

TwoSample welch_test(const std::vector<double>& a, const std::vector<double>& b) {
  TwoSample r;
  const auto ea = ensemble(a), eb = ensemble(b);
  r.n_a = ea.n;
  r.n_b = eb.n;
  if (ea.n < 2 || eb.n < 2) return r;
  const double va = ea.sd * ea.sd / double(ea.n), vb = eb.sd * eb.sd / double(eb.n);
  r.difference = ea.mean - eb.mean;
  r.combined_sem = std::sqrt(va + vb);
  if (!(r.combined_sem > 0)) return r;
  r.z = r.difference / r.combined_sem;
  r.t = r.z;
  r.dof = (va + vb) * (va + vb) / (va * va / double(ea.n - 1) + vb * vb / double(eb.n - 1));
  r.p_value = student_t_two_sided_p(r.t, r.dof);
  return r;
}

double student_t_two_sided_p(double t, double dof) {
  if (!std::isfinite(t) || !(dof > 0)) return kNaN;
  const boost::math::students_t dist(dof);
  return 2 * boost::math::cdf(boost::math::complement(dist, std::abs(t)));
}

Truncation mser_truncation(const std::vector<double>& y, std::size_t batch) {
  Truncation tr;
  if (batch < 1) batch = 1;
  std::vector<double> b;  // batch means of the finite samples, with the index each batch starts at
  std::vector<std::size_t> start;
  double s = 0;
  std::size_t k = 0, first = 0;
  for (std::size_t i = 0; i < y.size(); ++i) {
    if (!std::isfinite(y[i])) continue;
    if (k == 0) first = i;
    s += y[i];
    if (++k == batch) {
      b.push_back(s / double(batch));
      start.push_back(first);
      s = 0;
      k = 0;
    }
  }
  const std::size_t n = b.size();
  if (n < 4) return tr;
  // Suffix sums give every d's statistic in one pass from the end.
  std::vector<double> suf(n + 1, 0.0), suf2(n + 1, 0.0);
  for (std::size_t i = n; i-- > 0;) {
    suf[i] = suf[i + 1] + b[i];
    suf2[i] = suf2[i + 1] + b[i] * b[i];
  }
  double best = std::numeric_limits<double>::infinity();
  std::size_t best_d = 0;
  // Searched over the first half only: near the end of the series the statistic rests on a few batches and
  // is small by chance. A minimum on the half's edge means the series is still settling there.
  for (std::size_t d = 0; d <= n / 2; ++d) {
    const double m = double(n - d);
    const double ssd = suf2[d] - suf[d] * suf[d] / m;
    const double stat = ssd / (m * m);
    if (stat < best) {
      best = stat;
      best_d = d;
    }
  }
  tr.settled = best_d < n / 2;
  tr.first = start[best_d];
  return tr;
}

}  // namespace magpile::slip
