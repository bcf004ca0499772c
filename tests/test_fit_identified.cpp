// Identification of profile fits (slipmodel/fit_identify.hpp) and the decay length of a run
// (slipmodel/decay_length.hpp): synthetic profiles of known shape with seeded noise are recovered
// within 3 stated standard errors and identified; a Gaussian width an exponential profile cannot
// show is not identified and not chosen by model selection; each identification rule on its own.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "slipmodel/decay_length.hpp"
#include "slipmodel/fit_identify.hpp"
#include "slipmodel/fit_profile.hpp"

using namespace magpile;
using namespace magpile::slip;

namespace {

// 40 bins 0.5 d apart, as the DEM writes them; the standard error has a floor (the noise of the
// slowest bins) and a part proportional to the speed.
Profile synthetic(const std::string& model, const std::vector<double>& p, std::mt19937_64& rng, int n = 40) {
  const auto& m = profile_model(model);
  std::normal_distribution<double> gauss(0.0, 1.0);
  Profile out;
  for (int i = 0; i < n; ++i) {
    const double z = 0.25 + 0.5 * i;
    const double v = m.value(p.data(), z);
    const double s = 0.01 * p[0] + 0.04 * v;
    out.depth.push_back(z);
    out.speed.push_back(v + s * gauss(rng));
    out.sem.push_back(s);
  }
  return out;
}

const std::vector<double> kExp{2e-3, 3.8}, kLinExp{5e-3, 4.0, 2.5}, kExpGauss{3e-3, 6.0, 5.0};

// A converged two-parameter result {v0, lambda} with the given errors and correlation.
LsqResult result(double v0, double lam, double e0, double e1, double rho = 0) {
  LsqResult r;
  r.k = 2;
  r.n = 20;
  r.p = {v0, lam};
  r.err = {e0, e1};
  r.cov = {e0 * e0, rho * e0 * e1, rho * e0 * e1, e1 * e1};
  r.converged = r.covariance_ok = true;
  return r;
}

}  // namespace

TEST_CASE("exp, linexp and expgauss profiles with noise: identified, parameters within 3 stated sigma", "[fit]") {
  for (const auto& [name, truth] : std::vector<std::pair<std::string, std::vector<double>>>{
           {"exp", kExp}, {"linexp", kLinExp}, {"expgauss", kExpGauss}}) {
    for (unsigned seed = 1; seed <= 5; ++seed) {
      std::mt19937_64 rng(1000 * seed + name.size());
      const auto f = fit_profile(profile_model(name), synthetic(name, truth, rng));
      INFO(name << " seed " << seed << ": " << f.reason);
      REQUIRE(f.identified);
      CHECK(f.reason.empty());
      for (std::size_t j = 0; j < truth.size(); ++j) {
        INFO(f.model->param_names[j] << " = " << f.lsq.p[j] << " +- " << f.lsq.err[j] << ", truth " << truth[j]);
        CHECK(std::abs(f.lsq.p[j] - truth[j]) < 3 * f.lsq.err[j]);
        CHECK(f.lsq.err[j] < kMaxRelativeError * truth[j]);
      }
    }
  }
}

TEST_CASE("an exponential profile cannot identify a Gaussian width: expgauss is not identified nor selected", "[fit]") {
  int unidentified = 0;
  const int N = 40;
  for (int rep = 0; rep < N; ++rep) {
    std::mt19937_64 rng(500 + rep);
    const auto prof = synthetic("exp", kExp, rng);
    const auto sel = select_profile_model(prof, {"exp", "expgauss"});
    const auto& eg = sel.fits[1];
    INFO("replica " << rep << ": w = " << eg.lsq.p[2] << " +- " << eg.lsq.err[2] << ", " << eg.reason);
    REQUIRE(sel.fits[0].identified);
    if (eg.identified) continue;
    ++unidentified;
    CHECK_FALSE(eg.reason.empty());
    // model selection sees only the exponential
    CHECK(sel.best_aic == 0);
    CHECK(sel.best_bic == 0);
    CHECK(std::isnan(sel.delta_aic[1]));
    CHECK(sel.akaike_weight[1] == 0.0);
    CHECK(sel.akaike_weight[0] == 1.0);
  }
  // Half the noise realisations curve ln v downwards, and some of those by two standard errors or more,
  // which a 50 % error on w passes (7 of these 40: w = 13-19 d, inside the data): a fair fit of those
  // data, however the profile was made. The rest run w off to infinity or past the bounds.
  CHECK(unidentified >= N * 3 / 4);

  // Noise-free: the optimum is w -> infinity, where the data carry no information on w.
  Profile exact;
  for (int i = 0; i < 40; ++i) {
    exact.depth.push_back(0.25 + 0.5 * i);
    exact.speed.push_back(kExp[0] * std::exp(-exact.depth.back() / kExp[1]));
    exact.sem.push_back(1e-5);
  }
  const auto f = fit_profile(profile_model("expgauss"), exact);
  INFO("w = " << f.lsq.p[2] << " +- " << f.lsq.err[2] << ": " << f.reason);
  CHECK_FALSE(f.identified);
  CHECK_FALSE(f.reason.empty());
}

TEST_CASE("each identification rule on its own names its reason", "[fit]") {
  const auto& m = profile_model("exp");
  const std::vector<double> z{0.5, 1.5, 2.5, 3.5, 4.5, 5.5, 6.5, 7.5, 8.5, 9.5};
  CHECK(identify(m, result(1e-3, 3.0, 1e-5, 0.1), z, 0).identified);

  auto r = result(1e-3, 3.0, 1e-5, 0.1);
  r.converged = false;
  r.status_text = "too many function evaluations";
  CHECK_THAT(identify(m, r, z, 0).reason, Catch::Contains("not converged"));

  r = result(1e-3, 3.0, 1e-5, 0.1);
  r.covariance_ok = false;
  r.cov.assign(4, std::numeric_limits<double>::quiet_NaN());
  CHECK_THAT(identify(m, r, z, 0).reason, Catch::Contains("not finite"));

  r = result(1e-3, 3.0, 1e-5, 0.1, 1.5);  // |correlation| > 1: an indefinite matrix
  CHECK_THAT(identify(m, r, z, 0).reason, Catch::Contains("not positive definite"));

  r = result(1e-3, 3.0, 1e-5, 0.6 * 3.0);  // 60 % relative error on lambda
  const auto id = identify(m, r, z, 0);
  CHECK_FALSE(id.identified);
  CHECK_THAT(id.reason, Catch::Contains("relative error of lambda") && Catch::Contains("50 %"));
  CHECK(identify(m, r, z, 0, 0.7).identified);  // the limit is a parameter

  // lengths: within the pile depth where given, else within twice the deepest fitted depth (19 d)
  CHECK_THAT(identify(m, result(1e-3, 25.0, 1e-5, 1.0), z, 0).reason, Catch::Contains("deepest fitted depth"));
  CHECK(identify(m, result(1e-3, 25.0, 1e-5, 1.0), z, 30.0).identified);
  CHECK_THAT(identify(m, result(1e-3, 25.0, 1e-5, 1.0), z, 20.0).reason, Catch::Contains("pile depth"));
  CHECK_THAT(identify(m, result(1e-3, -3.0, 1e-5, 0.1), z, 0).reason, Catch::Contains("not positive"));
  CHECK_THAT(identify(m, result(-1e-3, 3.0, 1e-5, 0.1), z, 0).reason, Catch::Contains("v0"));

  // a kink must lie inside the fitted depths
  const auto& lm = profile_model("linexp");
  LsqResult k;
  k.k = 3;
  k.p = {5e-3, 12.0, 2.5};
  k.err = {1e-4, 0.5, 0.1};
  k.cov = {1e-8, 0, 0, 0, 0.25, 0, 0, 0, 0.01};
  k.converged = k.covariance_ok = true;
  CHECK_THAT(identify(lm, k, z, 0).reason, Catch::Contains("outside the fitted depths"));
  k.p[1] = 4.0;
  CHECK(identify(lm, k, z, 0).identified);
}

TEST_CASE("decay length of a run: exp over 0-0.8 H, weighted, bounded by the pile height", "[fit]") {
  std::mt19937_64 rng(11);
  // H = 20 d: the definition's window holds the 32 bins above 16 d; below it a base creep that
  // flattens the profile and would bias an exponential fit over the whole depth.
  auto prof = synthetic("exp", kExp, rng);
  for (std::size_t i = 0; i < prof.depth.size(); ++i)
    if (prof.depth[i] > 16.0) prof.speed[i] += 2e-4;
  const auto d = decay_length(prof, 20.0);
  INFO(d.reason);
  REQUIRE(d.found);
  CHECK(d.points == 32);
  CHECK(d.window_d == Approx(16.0));
  CHECK(std::abs(d.lambda - kExp[1]) < 3 * d.lambda_err);
  CHECK(d.reduced_chi2 == Approx(1.0).margin(0.6));

  // A profile that barely decays over a shallow pile: lambda beyond H is no decay length of it.
  Profile flat;
  for (int i = 0; i < 16; ++i) {
    flat.depth.push_back(0.25 + 0.5 * i);
    flat.speed.push_back(1e-3 * std::exp(-flat.depth.back() / 40.0));
    flat.sem.push_back(1e-6);
  }
  const auto f = decay_length(flat, 10.0);
  CHECK_FALSE(f.found);
  CHECK_THAT(f.reason, Catch::Contains("not identified") && Catch::Contains("pile depth"));
  CHECK_FALSE(decay_length(flat, 0.0).found);
}
