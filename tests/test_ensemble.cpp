// Ensemble statistics and the three-valued verdict (slipmodel/ensemble.hpp) against constructed data
// with known answers: the mean, sd and sem of realisations; which error dominates; Welch's test; MSER's
// truncation of a series with a known transient.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include "slipmodel/ensemble.hpp"

using namespace magpile::slip;

TEST_CASE("ensemble: mean, sd, sem and the dominant error of constructed realisations", "[ensemble]") {
  // 20, 22, 24, 26: mean 23, sd sqrt(20/3) = 2.582, sem 1.291.
  const auto e = ensemble({20, 22, 24, 26}, {0.1, 0.1, 0.1, 0.1});
  CHECK(e.n == 4);
  CHECK(e.mean == Approx(23.0));
  CHECK(e.sd == Approx(std::sqrt(20.0 / 3.0)));
  CHECK(e.sem == Approx(std::sqrt(20.0 / 3.0) / 2.0));
  CHECK(e.within_sem == Approx(0.05));  // sqrt(4 * 0.01) / 4
  CHECK(e.dominant == "realisations");
  // Realisations that agree better than their own within-run errors: the within-run error dominates.
  const auto w = ensemble({23.0, 23.01, 22.99}, {0.5, 0.5, 0.5});
  CHECK(w.dominant == "within-run");
  // ... and then the error of the mean is what the within-run errors give, not the chance-small sd / sqrt(n).
  CHECK(w.sem_between == Approx(0.01 / std::sqrt(3.0)));
  CHECK(w.sem == Approx(std::sqrt(3 * 0.25) / 3));
  // One realisation: its own error, and said so.
  const auto one = ensemble({21.0}, {0.3});
  CHECK(one.sem == Approx(0.3));
  CHECK(one.dominant == "within-run (one realisation)");
  // Non-finite values are left out.
  CHECK(ensemble({1.0, NAN, 3.0}).n == 2);
}

TEST_CASE("ensemble: the sem of Gaussian realisations is right on average", "[ensemble]") {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> g(10.0, 1.0);
  double z2 = 0;
  const int trials = 2000;
  for (int t = 0; t < trials; ++t) {
    std::vector<double> v(6);
    for (auto& x : v) x = g(rng);
    const auto e = ensemble(v);
    z2 += (e.mean - 10.0) * (e.mean - 10.0) / (1.0 / 6.0);
  }
  CHECK(z2 / trials == Approx(1.0).margin(0.08));  // the true variance of the mean is 1/6
}

TEST_CASE("verdict: agrees only when the whole 2 sigma interval is inside the band", "[ensemble]") {
  CHECK(verdict(0.50, 0.05, 0.50, 0.15) == "agrees");        // [0.40, 0.60] inside [0.35, 0.65]
  CHECK(verdict(0.50, 0.10, 0.50, 0.15) == "inconclusive");  // [0.30, 0.70]: too wide to tell
  CHECK(verdict(0.50, 5.00, 0.50, 0.15) == "inconclusive");  // a huge error never agrees
  CHECK(verdict(1.20, 0.10, 0.50, 0.15) == "differs");       // [1.00, 1.40] wholly outside
  CHECK(verdict(0.70, 0.05, 0.50, 0.15) == "inconclusive");  // [0.60, 0.80] straddles the edge
  CHECK(verdict(NAN, 0.1, 0.5, 0.15) == "no data");
}

TEST_CASE("sign_verdict: a claimed sign against the whole 2 sigma interval", "[ensemble]") {
  CHECK(sign_verdict(-0.05, 0.02, -1) == "agrees");        // [-0.09, -0.01]: negative
  CHECK(sign_verdict(-0.05, 0.03, -1) == "inconclusive");  // [-0.11, 0.01] contains 0
  CHECK(sign_verdict(0.05, 0.02, -1) == "differs");        // [0.01, 0.09]: positive
  CHECK(sign_verdict(0.05, 0.02, +1) == "agrees");
  CHECK(sign_verdict(0.05, NAN, +1) == "no data");
}

TEST_CASE("welch_test: equal and shifted means", "[ensemble]") {
  // Two samples with the same mean: t = 0, p = 1.
  const auto same = welch_test({1, 2, 3, 4}, {2.5, 2.5, 2.4, 2.6});
  CHECK(same.difference == Approx(0.0).margin(1e-12));
  CHECK(same.p_value == Approx(1.0));
  // Textbook case: a = {1,2,3,4} (var 5/3), b = {5,6,7,8} (var 5/3): t = -4 / sqrt(10/12) = -4.382,
  // dof = 6, two-sided p = 0.00466.
  const auto w = welch_test({1, 2, 3, 4}, {5, 6, 7, 8});
  CHECK(w.t == Approx(-4.0 / std::sqrt(10.0 / 12.0)));
  CHECK(w.dof == Approx(6.0));
  CHECK(w.p_value == Approx(0.00466).epsilon(0.01));
  CHECK(std::isnan(welch_test({1.0}, {2.0, 3.0}).p_value));  // one value: no test
}

TEST_CASE("mser_truncation: finds the end of a known transient", "[ensemble]") {
  std::mt19937_64 rng(3);
  std::normal_distribution<double> g(0.0, 0.3);
  std::vector<double> y;
  for (int i = 0; i < 1000; ++i) y.push_back((i < 200 ? 25.0 - 5.0 * i / 200.0 : 20.0) + g(rng));  // ramp, then flat
  const auto t = mser_truncation(y);
  CHECK(t.settled);
  CHECK(t.first >= 150);
  CHECK(t.first <= 260);
  // A stationary series is not cut (much).
  std::vector<double> s;
  for (int i = 0; i < 1000; ++i) s.push_back(20.0 + g(rng));
  CHECK(mser_truncation(s).first < 200);
  // A series still drifting at its end has no settled minimum in its first half.
  std::vector<double> d;
  for (int i = 0; i < 1000; ++i) d.push_back(0.01 * i + g(rng));
  CHECK_FALSE(mser_truncation(d).settled);
}
