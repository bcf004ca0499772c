// Paired comparisons grouped by a second sweep variable (coupling/paired_groups.hpp, Figs 4.15-4.16), on
// synthetic DEM runs whose alpha_r(R) lines are known: the per-group DEM slopes are recovered, each
// group is calibrated from its own zero-field run, and the continuum's d alpha_max/dR falls as 1/H.
#include <catch2/catch.hpp>

#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>

#include <nlohmann/json.hpp>

#include "continuum/continuum_params.hpp"
#include "core/common_params.hpp"
#include "core/h5.hpp"
#include "core/params.hpp"
#include "coupling/paired_groups.hpp"
#include "test_continuum_util.hpp"

using namespace magpile;

namespace {

using magpile::continuum::testing::schema;

// A DEM run at cohesion R on a line alpha = a0 + slope R (deg), pile height H at the profile column,
// with an exponential velocity profile (lambda = 3 d) so that the paired fits have data.
coupling::DemRun run(double R, double a0, double slope, double H, double L) {
  coupling::DemRun r;
  r.path = "synthetic-L" + std::to_string(L) + "-R" + std::to_string(R);
  r.physics.R = R;
  r.physics.d_mean = 0.8e-3;
  r.physics.density = 7500;
  r.physics.g = 9.81;
  r.physics.length = L;
  r.physics.walls = WallModel::None;
  r.physics.walls_mu = 0.5;
  r.alpha_deg = a0 + slope * R;
  r.alpha_sem_deg = 0.2;
  for (int i = 0; i < 30; ++i) {
    r.profile.depth.push_back(0.5 + i);
    r.profile.speed.push_back(1e-2 * std::exp(-(0.5 + i) / 3.0));
    r.profile.sem.push_back(1e-4 * std::exp(-(0.5 + i) / 3.0) + 1e-7);
  }
  r.profile_x = L / 4;
  r.surface_height = H;
  r.solid_fraction = 0.55;
  r.kappa = R > 0 ? 0.4 : -1;
  return r;
}

}  // namespace

TEST_CASE("paired comparison per container length: DEM slopes per group, continuum slope ~ 1/H", "[coupling]") {
  const Params base = Params::resolve(schema(), std::string("2d"), std::nullopt, {});
  std::vector<coupling::DemRun> runs;
  std::vector<std::string> labels;
  std::vector<double> values;
  // Two container lengths; the larger pile is twice as high. Small R keeps the continuum near its R -> 0 law.
  const double Ls[2] = {32e-3, 64e-3}, Hs[2] = {10e-3, 20e-3}, slopes[2] = {0.8, 0.4}, a0s[2] = {22.0, 20.0};
  for (int k = 0; k < 2; ++k)
    for (double R : {0.0, 0.25, 0.5, 0.75}) {
      runs.push_back(run(R, a0s[k], slopes[k], Hs[k], Ls[k]));
      labels.push_back("container.length=" + std::to_string(Ls[k]));
      values.push_back(Ls[k]);
    }
  // A group without a zero-field run is reported, not compared.
  runs.push_back(run(5.0, 25.0, 0.5, 30e-3, 96e-3));
  labels.push_back("container.length=0.096");
  values.push_back(96e-3);

  const auto groups = coupling::compare_grouped(runs, labels, values, base, coupling::PairedOptions{});
  REQUIRE(groups.size() == 3);
  for (int k = 0; k < 2; ++k) {
    const auto& g = groups[std::size_t(k)];
    CHECK(g.value == Ls[k]);
    CHECK(g.runs == 4);
    CHECK(g.note.empty());
    // The synthetic lines are exact: the weighted fit returns their slope; the error is the weights' (0.2 deg).
    CHECK(g.result.dem_slope == Approx(slopes[k]).margin(1e-9));
    CHECK(g.result.dem_slope_err > 0);
    CHECK(g.result.dem_slope_err < 1.0);
    // Each group's mu is tan alpha_r(0) of its own zero-field run.
    CHECK(g.result.cal.mu == Approx(std::tan(a0s[k] * std::numbers::pi / 180)).epsilon(1e-12));
    CHECK(g.H0_d == Approx(Hs[k] / 0.8e-3).epsilon(1e-12));
    // Near R = 0 the continuum's slope is the 1/H law kappa (d/H) sin a0 (a few per cent of curvature over R <= 0.75).
    CHECK(g.result.cont_slope == Approx(g.small_R_slope).epsilon(0.05));
  }
  // Twice the height, half the slope, times the ratio of sin a0 of the two zero-field angles.
  CHECK(groups[0].result.cont_slope / groups[1].result.cont_slope ==
        Approx(2.0 * std::sin(a0s[0] * std::numbers::pi / 180) / std::sin(a0s[1] * std::numbers::pi / 180)).epsilon(0.05));
  CHECK(groups[0].small_R_slope == Approx(180 / std::numbers::pi * 0.4 * std::sin(a0s[0] * std::numbers::pi / 180) / 12.5).epsilon(1e-12));
  CHECK_FALSE(groups[2].note.empty());
  CHECK(std::isnan(groups[2].result.dem_slope));

  // The table goes to HDF5 with units, and to JSON / markdown.
  const std::string path = "test_coupling_groups.h5";
  {
    H5Writer w(path, "test", nullptr);
    coupling::write_groups(w, "/paired_groups", "container.length", groups);
    w.commit();
  }
  const H5Reader r(path);
  CHECK(r.attr_string("/paired_groups", "key") == "container.length");
  CHECK(r.doubles("/paired_groups/dem_dalpha_dR")[1] == Approx(0.4).margin(1e-9));
  CHECK(r.attr_string("/paired_groups/dem_dalpha_dR", "units") == "deg");
  const auto j = coupling::groups_json("container.length", groups);
  CHECK(j["groups"].size() == 3);
  CHECK(coupling::groups_markdown("container.length", groups).find("no zero-field run") != std::string::npos);
  std::remove(path.c_str());
}

TEST_CASE("grouped paired study end to end: d alpha/dR per container length in the summary and Fig 4.16", "[coupling][study]") {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("magpile-test-groups-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const fs::path f = dir / "size.toml";
  // fig4_15_16 in miniature: two container lengths x R = 0, 4, 8, short piles. One 1.2 s pile's
  // alpha scatters by ~4-6 deg between seeds (scripts/regenerate-references.sh), so the R range is
  // wide enough for the slope to stand out of that: with R = 0, 2, 4 its sign depends on the last
  // bits of the forces (-0.67 +- 1.82 and -3.03 +- 1.11 deg at L = 10 mm on two builds that differ
  // only in rounding, where 0, 4, 8 gives 0.52 +- 0.81 and 0.53 +- 1.62).
  std::ofstream(f) << "[study]\nname = \"size\"\ncommand = [\"dem\", \"run\"]\npaired = true\n"
                   << "[set]\n\"time.duration\" = 1.2\n\"insert.interval\" = 1000\n"
                   << "[sweep]\n\"container.length\" = [10e-3, 12e-3]\n\"magnet.R\" = [0, 4, 8]\n"
                   << "[aggregate]\nx = \"magnet.R\"\ncolumns = [\"/repose@alpha_mean_deg\", \"/repose@alpha_sem_deg\"]\n"
                   << "[compare]\n\"/repose@alpha_mean_deg\" = { slope = 0.5, tolerance = 0.3 }\n";
  // The figures are drawn as well (they are checked by eye in the studies' fast modes, docs/coupling.md).
  const std::string cmd = std::string(MAGPILE_BINARY) + " study run '" + f.string() + "' --jobs 2 --json --out '" +
                          dir.string() + "' > '" + (dir / "out.json").string() + "' 2> '" + (dir / "err.txt").string() + "'";
  REQUIRE(std::system(cmd.c_str()) == 0);
  std::ifstream js(dir / "out.json");
  const auto out = nlohmann::json::parse(js);
  const fs::path d = dir / "size";
  const H5Reader s((d / "summary.h5").string());
  REQUIRE(s.exists("/paired_groups/dem_dalpha_dR"));
  CHECK(s.attr_string("/paired_groups", "key") == "container.length");
  const auto L = s.doubles("/paired_groups/value"), slope = s.doubles("/paired_groups/dem_dalpha_dR"),
             err = s.doubles("/paired_groups/dem_dalpha_dR_err"), cont = s.doubles("/paired_groups/cont_dalpha_dR"),
             law = s.doubles("/paired_groups/cont_small_R_dalpha_dR"), H0 = s.doubles("/paired_groups/H0");
  REQUIRE(L.size() == 2);
  // The aggregated comparison, grouped by L and weighted by alpha_sem, fits the same lines as the paired DEM side.
  for (const auto& c : out["aggregate"]["comparisons"]) {
    const double Lc = c["group"].get<std::string>().find("0.012") != std::string::npos ? 12e-3 : 10e-3;
    const std::size_t k = L[0] == Lc ? 0 : 1;
    CHECK(c["value"].get<double>() == Approx(slope[k]).epsilon(1e-9));
    CHECK(c["uncertainty"].get<double>() == Approx(err[k]).epsilon(1e-9));
    CHECK(c["weighted"].get<bool>());
  }
  for (std::size_t k = 0; k < 2; ++k) {
    INFO("L = " << L[k] << " m: DEM " << slope[k] << " +- " << err[k] << ", continuum " << cont[k] << ", 1/H law " << law[k]);
    CHECK(std::isfinite(err[k]));
    CHECK(err[k] > 0);
    // Cohesion raises the angle of repose in both containers. These 1.2 s piles measure the slope
    // only to +-1-2 deg (their error, from each pile's own standard error, is an underestimate):
    // assert that they do not contradict it at 2 sigma.
    CHECK(slope[k] > -2 * err[k]);
    CHECK(cont[k] > -0.5);
    CHECK(law[k] > 0);
    CHECK(H0[k] > 4);
  }
  std::ostringstream g0, g1;
  g0 << "paired_container.length_" << 0.01 << ".h5";
  g1 << "paired_container.length_" << 0.012 << ".h5";
  CHECK(fs::exists(d / g0.str()));
  CHECK(fs::exists(d / g1.str()));
  CHECK(fs::exists(d / "paired_groups.csv"));
  std::ifstream md(d / "summary.md");
  const std::string mds((std::istreambuf_iterator<char>(md)), std::istreambuf_iterator<char>());
  CHECK(mds.find("d alpha/dR per container.length") != std::string::npos);
  CHECK(out["paired_groups"]["groups"].size() == 2);
  fs::remove_all(dir);
}

TEST_CASE("with front/back walls (3D) mu is calibrated so the continuum's alpha_max(R = 0) is alpha_r(0)", "[coupling]") {
  // The walls add their own share to the continuum's alpha_max; taking mu = tan alpha_r(0) would count it twice.
  const Params base = Params::resolve(schema(), std::string("2d"), std::nullopt, {});
  std::vector<coupling::DemRun> runs;
  for (double R : {0.0, 1.0, 2.0}) {
    auto r = run(R, 30.0, 0.5, 8e-3, 20e-3);
    r.physics.dim = 3;
    r.physics.width = 2.4e-3;
    r.wall_attraction = 0.1;
    runs.push_back(r);
  }
  const auto res = coupling::compare(runs, base, {});
  CHECK(res.cal.mu < std::tan(30.0 * std::numbers::pi / 180) - 0.02);
  CHECK(res.points.front().cont_alpha == Approx(30.0).margin(1e-6));
  // Without walls the closed form stands: mu = tan alpha_r(0).
  for (auto& r : runs) r.physics.dim = 2, r.physics.width = 0;
  const auto flat = coupling::compare(runs, base, {});
  CHECK(flat.cal.mu == Approx(std::tan(30.0 * std::numbers::pi / 180)).epsilon(1e-12));
}
