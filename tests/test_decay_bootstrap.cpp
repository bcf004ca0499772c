// [fit] The block bootstrap over time of a run's decay length (slipmodel/decay_bootstrap.hpp): on blocks
// whose decay length fluctuates from block to block, the bootstrap's sd is the standard error of the
// mean decay length (sd of the blocks' lambda / sqrt(B)), while the fit's covariance, which treats the
// depth bins as independent, is smaller; too few blocks or inconsistent arrays are refused.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include "core/errors.hpp"
#include "slipmodel/decay_bootstrap.hpp"
#include "slipmodel/decay_length.hpp"

using namespace magpile;
using namespace magpile::slip;

namespace {

// B blocks of v(z) = v0 exp(-z / lambda_b) on 1 d bins, lambda_b ~ N(lambda, sd) per block (a block-wide
// fluctuation: every depth moves together), each block the mean of `samples` profile samples.
ProfileBlocks fluctuating_blocks(std::size_t B, double lambda, double sd, std::vector<double>& lambdas, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> g(lambda, sd);
  ProfileBlocks b;
  for (int k = 0; k < 30; ++k) b.depth.push_back(k + 0.5);
  for (std::size_t i = 0; i < B; ++i) {
    const double l = g(rng);
    lambdas.push_back(l);
    std::vector<double> m, n;
    for (double z : b.depth) {
      m.push_back(0.05 * std::exp(-z / l));
      n.push_back(50);
    }
    b.mean.push_back(m);
    b.samples.push_back(n);
  }
  return b;
}

double sd_of(const std::vector<double>& x) {
  double s = 0, s2 = 0;
  for (double v : x) s += v;
  const double m = s / double(x.size());
  for (double v : x) s2 += (v - m) * (v - m);
  return std::sqrt(s2 / double(x.size() - 1));
}

}  // namespace

TEST_CASE("block bootstrap: the sd of lambda is the sem of the blocks' decay lengths", "[fit]") {
  const std::size_t B = 40;
  std::vector<double> lambdas;
  const auto b = fluctuating_blocks(B, 5.0, 0.6, lambdas, 7);
  const double H = 30.0 / kDecayWindowFraction;  // the window 0-0.8 H covers the 30 bins
  const auto e = bootstrap_decay_length(b, H, 400, 3);
  REQUIRE(e.found);
  CHECK(e.blocks == B);
  CHECK(e.failed == 0);
  const double expected = sd_of(lambdas) / std::sqrt(double(B));
  INFO("bootstrap sd " << e.sd << ", sd/sqrt(B) " << expected);
  // the bootstrap sd of a mean scatters by ~1/sqrt(2 B) about its value, plus the nonlinearity of the fit
  CHECK(e.sd == Approx(expected).epsilon(0.3));
  // the fit of the whole window's profile, weighted by per-bin sems that treat the bins as independent
  std::vector<std::size_t> all(B);
  for (std::size_t i = 0; i < B; ++i) all[i] = i;
  Profile p{b.depth, {}, {}};
  resampled_profile(b, all, p.speed, p.sem);
  const auto whole = decay_length(p, H);
  REQUIRE(whole.found);
  INFO("fit error " << whole.lambda_err);
  CHECK(whole.lambda_err < 0.7 * e.sd);
  // deterministic for a seed
  CHECK(bootstrap_decay_length(b, H, 400, 3).sd == e.sd);
}

TEST_CASE("resampled profile: sample-weighted means, a bin needs two blocks", "[fit]") {
  ProfileBlocks b{{0.5, 1.5}, {{1.0, 2.0}, {3.0, NAN}}, {{1, 4}, {3, 0}}};
  std::vector<double> v, s;
  resampled_profile(b, {0, 1}, v, s);
  CHECK(v[0] == Approx((1.0 * 1 + 3.0 * 3) / 4));
  CHECK(s[0] == Approx(std::sqrt(2.0 / 2)));  // sd of {1, 3} = sqrt(2), over sqrt(2 blocks)
  CHECK(std::isnan(v[1]));                     // only block 0 holds bin 1
  resampled_profile(b, {0, 0}, v, s);
  CHECK(v[1] == Approx(2.0));
  CHECK(s[1] == Approx(0.0));
}

TEST_CASE("block bootstrap refuses too few blocks and inconsistent arrays", "[fit]") {
  std::vector<double> lambdas;
  auto b = fluctuating_blocks(3, 5.0, 0.5, lambdas, 1);
  const auto e = bootstrap_decay_length(b, 40.0);
  CHECK_FALSE(e.found);
  CHECK(e.reason.find("fewer than 4 blocks") != std::string::npos);
  b.samples.pop_back();
  CHECK_THROWS_AS(bootstrap_decay_length(b, 40.0), InputError);
  auto c = fluctuating_blocks(5, 5.0, 0.5, lambdas, 1);
  c.mean[2].pop_back();
  CHECK_THROWS_WITH(bootstrap_decay_length(c, 40.0), Catch::Contains("profile block 2"));
}
