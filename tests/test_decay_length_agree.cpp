// One decay length per run: a short DEM pile made here gives the same lambda through `magpile analyze`,
// `magpile fit` (its first, labelled result), the paired coupling and slip::decay_length itself; the
// variants of `magpile fit` default to the definition's window and report another one by name.
#include <catch2/catch.hpp>

#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "core/params.hpp"
#include "core/h5.hpp"
#include "coupling/dem_run.hpp"
#include "coupling/run_summary.hpp"
#include "coupling/paired.hpp"
#include "slipmodel/decay_length.hpp"
#include "test_continuum_util.hpp"

using namespace magpile;

namespace {

std::string tmp(const std::string& name) { return "/tmp/magpile-test-decay-" + std::to_string(::getpid()) + "-" + name; }

int run(const std::string& args, std::string& out) {
  const std::string o = tmp("stdout.txt");
  const int rc = std::system((std::string(MAGPILE_BINARY) + " " + args + " > " + o + " 2>/dev/null").c_str());
  std::ifstream f(o);
  std::stringstream s;
  s << f.rdbuf();
  out = s.str();
  std::remove(o.c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

}  // namespace

TEST_CASE("analyze, fit and the coupling give the same decay length on the same DEM file", "[fit][dem]") {
  // L = 15 d, a grain every 600 steps, 3 s: a pile of a few hundred grains with a profile at L/4.
  const std::string h5 = tmp("pile.h5");
  std::string out;
  REQUIRE(run("dem run -q --json -o " + h5 +
                  " --set container.length=12e-3 --set insert.interval=600 --set time.duration=3"
                  " --set observables.skip_left=2 --set observables.skip_right=1 --set observables.profile_every=400",
              out) == 0);

  const auto dem = coupling::read_dem_run(h5);
  const double H_d = dem.surface_height / dem.physics.d_mean;
  const auto lam = slip::decay_length(dem.profile, H_d);
  INFO("H = " << H_d << " d: " << lam.reason);
  REQUIRE(lam.found);

  // The averaging window's time blocks: their sample-weighted mean is the whole window's profile.
  const H5Reader r(h5);
  const auto blocks = coupling::read_profile_blocks(h5, "speed");
  REQUIRE(blocks.mean.size() == std::size_t(r.attr_int("/profile/blocks", "blocks")));
  REQUIRE(blocks.mean.size() >= 4);
  std::size_t bins = 0;
  for (std::size_t k = 0; k < dem.profile.speed.size(); ++k) {
    double sum = 0, count = 0;
    for (std::size_t i = 0; i < blocks.mean.size(); ++i)
      if (blocks.samples[i][k] > 0) { sum += blocks.mean[i][k] * blocks.samples[i][k]; count += blocks.samples[i][k]; }
    if (count == 0) continue;
    CHECK(sum / count == Approx(dem.profile.speed[k]).epsilon(1e-12));
    ++bins;
  }
  CHECK(bins >= 4);

  REQUIRE(run("analyze --json " + h5, out) == 0);
  const auto an = nlohmann::json::parse(out);
  // analyze and the ledger's summary report the same block-bootstrap error
  const auto boot = slip::bootstrap_decay_length(blocks, H_d);
  INFO(boot.reason);
  CHECK(an["decay_length"]["bootstrap"]["blocks"].get<std::size_t>() == blocks.mean.size());
  if (boot.found) {
    CHECK(an["decay_length"]["bootstrap"]["error_d"].get<double>() == boot.sd);
    CHECK(coupling::summarize_dem_run(h5)["observables"]["lambda_boot_err_d"].get<double>() == boot.sd);
  }
  CHECK(an["decay_length"]["lambda"]["value"].get<double>() == Approx(lam.lambda).epsilon(1e-12));
  CHECK(an["decay_length"]["lambda"]["error"].get<double>() == Approx(lam.lambda_err).epsilon(1e-12));
  CHECK(an["lambda_exp_d"].get<double>() == Approx(lam.lambda).epsilon(1e-12));
  CHECK(an["decay_length"]["window_d"][1].get<double>() == Approx(0.8 * H_d).epsilon(1e-12));
  for (const auto& [name, fit] : an["decay_length_variants"]["fits"].items()) {
    INFO(name);
    CHECK(fit.contains("identified"));
    CHECK(fit.contains("reason"));
  }

  REQUIRE(run("fit --json " + h5, out) == 0);
  const auto fj = nlohmann::json::parse(out);
  CHECK(fj["decay_length"]["found"] == true);
  CHECK(fj["decay_length"]["lambda"]["value"].get<double>() == Approx(lam.lambda).epsilon(1e-12));
  CHECK(fj["decay_length"]["pile_height_d"].get<double>() == Approx(H_d).epsilon(1e-12));
  // the variants: by default over the definition's window, so the exp variant is the definition
  CHECK(fj["depth_window_d"][1].get<double>() == Approx(0.8 * H_d).epsilon(1e-12));
  CHECK(fj["fits"]["exp"]["lambda"]["value"].get<double>() == Approx(lam.lambda).epsilon(1e-9));
  for (const auto& [name, fit] : fj["fits"].items()) {
    INFO(name);
    CHECK(fit.contains("identified"));
    if (fit["identified"] == false) CHECK_FALSE(fit["reason"].get<std::string>().empty());
  }
  // an explicit window is a named variant; the run's lambda stays the definition's
  REQUIRE(run("fit --json --model exp --max-depth 4 " + h5, out) == 0);
  const auto fv = nlohmann::json::parse(out);
  CHECK(fv["depth_window_source"] == "fit.min_depth, fit.max_depth");
  CHECK(fv["depth_window_d"][1].get<double>() == 4.0);
  CHECK(fv["decay_length"]["lambda"]["value"].get<double>() == Approx(lam.lambda).epsilon(1e-12));

  // The coupling compares the same lambda (the run is its own zero-field calibration).
  const Params base = Params::resolve(continuum::testing::schema(), std::string("2d"), std::nullopt, {});
  const auto paired = coupling::compare({dem}, base, {});
  REQUIRE(paired.points.size() == 1);
  CHECK(paired.points[0].dem_lambda == Approx(lam.lambda).epsilon(1e-12));
  CHECK(paired.points[0].dem_lambda_err == Approx(lam.lambda_err).epsilon(1e-12));
  std::remove(h5.c_str());
}
