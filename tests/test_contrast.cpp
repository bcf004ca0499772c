// Contrasts between a study's sweeps (studies/contrast.hpp): the difference of realisation means per point,
// their weighted mean with the scatter-scaled error, the level form, and the errors that name the table.
#include <catch2/catch.hpp>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "core/errors.hpp"
#include "studies/contrast.hpp"
#include "studies/ensemble_table.hpp"
#include "studies/prediction_inputs.hpp"
#include "studies/table_text.hpp"
#include "studies/study_spec.hpp"

using namespace magpile;
namespace fs = std::filesystem;

namespace {

nlohmann::json record(const std::string& law, double R, double alpha, double within = 0.01, int realisation = 0) {
  return {{"point", "contact.normal_" + law + "_magnet.R_" + std::to_string(int(R))},
          {"realisation", realisation},
          {"param_hash", law + std::to_string(R) + "r" + std::to_string(realisation)},
          {"parameters", {{"contact.normal", law}, {"magnet.R", R}, {"contact.damping", "nonlinear"}}},
          {"observables", {{"alpha_r_deg", alpha}, {"alpha_r_sem_deg", within}}}};
}

studies::Contrast hertz_linear(double thesis, double tolerance) {
  studies::Contrast c;
  c.name = "hertz_linear";
  c.figure = "Fig 4.6";
  c.a = {{"contact.normal", "hertz"}};
  c.b = {{"contact.normal", "linear"}};
  c.per = "magnet.R";
  c.thesis = thesis;
  c.tolerance = tolerance;
  return c;
}

}  // namespace

TEST_CASE("contrast: the difference of realisation means at each point and their weighted mean", "[contrast]") {
  // Hertz 20 +- 0.1 and 22 +- 0.1 (two piles each) against linear 18.5 +- 0.1 and 20.5 +- 0.1: 1.5 at both R.
  std::vector<nlohmann::json> recs{record("hertz", 0, 19.9, 0.01, 0), record("hertz", 0, 20.1, 0.01, 1),
                                   record("linear", 0, 18.4, 0.01, 0), record("linear", 0, 18.6, 0.01, 1),
                                   record("hertz", 5, 21.9, 0.01, 0), record("hertz", 5, 22.1, 0.01, 1),
                                   record("linear", 5, 20.4, 0.01, 0), record("linear", 5, 20.6, 0.01, 1)};
  // A base pile is no point of the sweep.
  auto base = record("hertz", 0, 40.0);
  base["point"] = "base_contact.normal_hertz";
  recs.push_back(base);
  const auto r = studies::contrast_results({hertz_linear(1.5, 1.0)}, recs)[0];
  REQUIRE(r["groups"].size() == 2);
  // Each side: mean of two, sem = sd / sqrt(2) = 0.1; the difference's error sqrt(2) * 0.1.
  CHECK(r["groups"][0]["difference"].get<double>() == Approx(1.5).epsilon(1e-12));
  CHECK(r["groups"][0]["error"].get<double>() == Approx(0.1 * std::sqrt(2.0)).epsilon(1e-9));
  // Two equal differences with equal errors: the same value, the error over sqrt(2), chi^2 = 0 (no scaling).
  CHECK(r["value"].get<double>() == Approx(1.5).epsilon(1e-12));
  CHECK(r["error"].get<double>() == Approx(0.1).epsilon(1e-9));
  CHECK(r["reduced_chi2"].get<double>() == Approx(0.0).margin(1e-12));
  // Each side's selection as data, for the figures.
  CHECK(r["a_selects"]["contact.normal"] == "hertz");
  CHECK(r["b_selects"]["contact.normal"] == "linear");
  CHECK(r["verdict"] == "agrees");  // 1.5 +- 0.2 inside [0.5, 2.5]
  CHECK(studies::contrast_results({hertz_linear(4.0, 1.0)}, recs)[0]["verdict"] == "differs");
  CHECK(studies::contrast_results({hertz_linear(2.4, 1.0)}, recs)[0]["verdict"] == "inconclusive");  // 1.3-1.7 straddles 1.4

  // Differences that scatter more than their errors: the error grows by sqrt(chi^2/dof).
  recs[4] = record("hertz", 5, 22.9, 0.01, 0);
  recs[5] = record("hertz", 5, 23.1, 0.01, 1);  // 2.5 at R = 5
  const auto s = studies::contrast_results({hertz_linear(1.5, 1.0)}, recs)[0];
  const double e = 0.1 * std::sqrt(2.0);
  const double chi2 = 2 * (0.5 / e) * (0.5 / e);  // two points 0.5 either side of the mean 2.0, one dof
  CHECK(s["value"].get<double>() == Approx(2.0).epsilon(1e-12));
  CHECK(s["reduced_chi2"].get<double>() == Approx(chi2).epsilon(1e-9));
  CHECK(s["error"].get<double>() == Approx(0.1 * std::sqrt(chi2)).epsilon(1e-9));
}

TEST_CASE("contrast: a level against the thesis, one realisation, and no runs", "[contrast]") {
  studies::Contrast level;
  level.a = {{"contact.normal", "linear"}};
  level.thesis = 13.0;
  level.tolerance = 1.0;
  std::vector<nlohmann::json> recs{record("linear", 0, 12.9, 0.01, 0), record("linear", 0, 13.1, 0.01, 1)};
  auto r = studies::contrast_results({level}, recs)[0];
  CHECK(r["value"].get<double>() == Approx(13.0).epsilon(1e-12));
  CHECK(r["verdict"] == "agrees");
  // One pile: its within-run error alone says nothing of the scatter between piles.
  r = studies::contrast_results({level}, {recs[0]})[0];
  CHECK(r["verdict"].get<std::string>().starts_with("inconclusive (one realisation"));
  // Runs of one side only: shown at their point, no difference, no verdict.
  r = studies::contrast_results({hertz_linear(1.5, 1.0)}, {record("hertz", 2, 20.0, 0.1, 0), record("hertz", 2, 20.2, 0.1, 1)})[0];
  REQUIRE(r["groups"].size() == 1);
  CHECK(r["groups"][0]["n_a"] == 2);
  CHECK(r["groups"][0]["n_b"] == 0);
  CHECK(r["groups"][0]["difference"].is_null());
  CHECK(r["verdict"] == "no data");
  // A selector key no run has: said in the verdict.
  auto typo = hertz_linear(1.5, 1.0);
  typo.b = {{"contact.normall", "linear"}};
  CHECK(studies::contrast_results({typo}, {record("hertz", 2, 20.0)})[0]["verdict"].get<std::string>().find("'contact.normall'") !=
        std::string::npos);
  // Without a thesis value: the measurement, no verdict.
  auto ablation = hertz_linear(NAN, NAN);
  CHECK(studies::contrast_results({ablation}, {record("hertz", 2, 20.0, 0.01, 0), record("hertz", 2, 20.2, 0.01, 1),
                                               record("linear", 2, 19.0, 0.01, 0), record("linear", 2, 19.2, 0.01, 1)})[0]["verdict"]
            .get<std::string>()
            .starts_with("no thesis value"));
  // The same run under two sweep points (one parameter hash) counts once.
  const auto twice = studies::contrast_results({hertz_linear(1.5, 1.0)}, {record("hertz", 2, 20.0, 0.01, 0), record("hertz", 2, 20.0, 0.01, 0),
                                                                          record("hertz", 2, 20.2, 0.01, 1)})[0];
  CHECK(twice["groups"][0]["n_a"] == 2);
  r = studies::contrast_results({hertz_linear(1.5, 1.0)}, {})[0];
  CHECK(r["groups"].empty());
  CHECK(r["verdict"] == "no data");
  CHECK(studies::contrast_markdown(studies::contrast_results({hertz_linear(1.5, 1.0)}, {})).find("no runs yet") != std::string::npos);
}

TEST_CASE("contrast: the study file's tables, and errors that name the table and key", "[contrast]") {
  const fs::path f = fs::temp_directory_path() / ("magpile-test-contrast-" + std::to_string(::getpid()) + ".toml");
  auto write = [&](const std::string& text) {
    std::ofstream(f) << "[study]\nname = \"x\"\ncommand = [\"dem\", \"run\"]\n" << text;
    return f.string();
  };
  const auto cs = studies::read_contrasts(write("[contrast.b]\nfigure = \"Fig 4.9\"\na = { \"friction.mu\" = 0.0 }\nthesis = 13\ntolerance = 1\n"
                                                "[contrast.a]\nfigure = \"Fig 4.8\"\na = { \"contact.e\" = 0.1 }\nb = { \"contact.e\" = 0.95 }\n"
                                                "thesis = 0\ntolerance = 1\n"));
  REQUIRE(cs.size() == 2);
  CHECK(cs[0].figure == "Fig 4.8");  // in figure order
  CHECK(cs[0].a[0].second == "0.1");  // the shortest text of the number
  CHECK(cs[1].b.empty());
  CHECK(cs[1].observable == "alpha_r_deg");
  CHECK_THROWS_WITH(studies::read_contrasts(write("[contrast.c]\na = { \"x\" = 1 }\nthesis = 1\ntolerance = 1\nslope = 2\n")),
                    Catch::Contains("[contrast.c]") && Catch::Contains("unknown key 'slope'"));
  CHECK_THROWS_WITH(studies::read_contrasts(write("[contrast.c]\nthesis = 1\ntolerance = 1\n")), Catch::Contains("a = { ... }"));
  CHECK_THROWS_WITH(studies::read_contrasts(write("[contrast.c]\na = { \"x\" = 1 }\nthesis = 1\ntolerance = -1\n")),
                    Catch::Contains("tolerance must be >= 0"));
  CHECK_THROWS_WITH(studies::read_contrasts(write("[contrast.c]\na = { \"x\" = 1 }\nobservable = \"alpha\"\nthesis = 1\ntolerance = 1\n")),
                    Catch::Contains("observable = 'alpha'") && Catch::Contains("alpha_r_deg"));
  // Through the study file; a thesis value is optional (an ablation beside the thesis's), never half given.
  const std::string study = write("[sweep]\n\"magnet.R\" = [0, 2]\n\"contact.normal\" = [\"hertz\", \"linear\"]\n"
                                  "[contrast.c]\na = { \"contact.normal\" = \"hertz\" }\nb = { \"contact.normal\" = \"linear\" }\n"
                                  "per = \"magnet.R\"\n");
  const auto spec = studies::load_study(study);
  REQUIRE(spec.contrasts.size() == 1);
  CHECK(std::isnan(spec.contrasts[0].thesis));
  CHECK_THROWS_WITH(studies::read_contrasts(write("[contrast.c]\na = { \"x\" = 1 }\nthesis = 1\n")), Catch::Contains("go together"));
  fs::remove(f);
}

TEST_CASE("ensemble table: a point's mean profiles bin by bin, with the sem over realisations", "[ensemble]") {
  studies::StudySpec spec;
  spec.name = "profiles";
  spec.sweep = {{"magnet.R", {"5"}}};
  auto rec = [](int realisation, std::vector<double> f_net, std::vector<double> f_total) {
    auto r = record("hertz", 5, 20.0, 0.01, realisation);
    r["swept"] = {{"magnet.R", 5.0}};
    r["profiles"] = {{"height_norm", {0.25, 0.75}}, {"F_net_Fv", f_net}, {"F_total_Fv", f_total}, {"profile_x_m", 0.01}};
    return r;
  };
  // Two realisations: F_net (-0.4, -0.6) and (-0.6, -0.4): means -0.5, -0.5 and sem |a - b| / 2 = 0.1 per bin.
  // F_total has another binning in the second record (three bins): left out, not averaged across unlike bins.
  const auto t = studies::ensemble_table(spec, {rec(0, {-0.4, -0.6}, {-1.7, -1.8}), rec(1, {-0.6, -0.4}, {-1.7, -1.8, -1.9})});
  const auto& pr = t["points"][0]["profiles"];
  REQUIRE(pr.contains("F_net_Fv"));
  CHECK(pr["F_net_Fv"]["mean"][0].get<double>() == Approx(-0.5).epsilon(1e-12));
  CHECK(pr["F_net_Fv"]["mean"][1].get<double>() == Approx(-0.5).epsilon(1e-12));
  CHECK(pr["F_net_Fv"]["sem"][0].get<double>() == Approx(0.1).epsilon(1e-9));
  CHECK(pr["height_norm"]["sem"][1].get<double>() == Approx(0.0).margin(1e-15));
  CHECK_FALSE(pr.contains("F_total_Fv"));
  CHECK_FALSE(pr.contains("profile_x_m"));  // a number, not a profile
}

TEST_CASE("table text: a point id's 17-digit values in their shortest form that reads back the same", "[ensemble]") {
  CHECK(studies::display_point("contact.e_0.10000000000000001") == "contact.e_0.1");
  CHECK(studies::display_point("base_container.width_0.0023999999999999998") == "base_container.width_0.0024");
  CHECK(studies::display_point("container.width_0.0023999999999999998_magnet.mts_every_20") ==
        "container.width_0.0024_magnet.mts_every_20");
  // Short values, keys with digits and ids without values are left as they are.
  CHECK(studies::display_point("magnet.R_10") == "magnet.R_10");
  CHECK(studies::display_point("fig4_5") == "fig4_5");
  CHECK(studies::display_point("base") == "base");
  // A long number that is not one double stays as written.
  CHECK(studies::display_point("seed_12345678901234567x") == "seed_12345678901234567x");
  CHECK(studies::display_point("sim.seed_12345678901234567") == "sim.seed_12345678901234567");
}

TEST_CASE("table text: point ids in reading order, their numbers compared as numbers", "[ensemble]") {
  const studies::NaturalLess less;
  CHECK(less("magnet.R_2", "magnet.R_10"));
  CHECK_FALSE(less("magnet.R_10", "magnet.R_2"));
  CHECK(less("magnet.R_1.5", "magnet.R_2"));
  CHECK(less("container.width_0.0023999999999999998_magnet.R_10", "container.width_0.0080000000000000002_magnet.R_0"));
  CHECK(less("base", "base_contact.e_0.1"));  // a prefix first
  CHECK_FALSE(less("magnet.R_5", "magnet.R_5"));
  CHECK(less("fig4_5", "fig4_13"));  // digits after '_' are numbers
}

TEST_CASE("contrast: each point's own verdict, and a difference that varies with per said so", "[contrast]") {
  // Hertz - linear: 0 at R = 0, 2 at R = 2, 4 at R = 5 (each side two piles 0.2 apart: sem 0.1, difference
  // error 0.14): the points scatter about their weighted mean far beyond their errors.
  std::vector<nlohmann::json> recs;
  for (const auto& [R, diff] : std::vector<std::pair<double, double>>{{0, 0.0}, {2, 2.0}, {5, 4.0}})
    for (int k = 0; k < 2; ++k) {
      recs.push_back(record("hertz", R, 20.0 + diff + (k ? 0.1 : -0.1), 0.01, k));
      recs.push_back(record("linear", R, 20.0 + (k ? 0.1 : -0.1), 0.01, k));
    }
  const auto r = studies::contrast_results({hertz_linear(0.0, 1.0)}, recs)[0];
  REQUIRE(r["groups"].size() == 3);
  CHECK(r["groups"][0]["verdict"] == "agrees");   // 0 +- 0.14 inside 0 +- 1
  CHECK(r["groups"][1]["verdict"] == "differs");  // 2 +- 0.14 outside
  CHECK(r["groups"][2]["verdict"] == "differs");
  CHECK(r["reduced_chi2"].get<double>() > studies::kVariesChi2);
  CHECK(r["verdict"].get<std::string>().find("varies with magnet.R") != std::string::npos);
  CHECK(studies::contrast_markdown(nlohmann::json::array({r})).find("(2/2, differs)") != std::string::npos);
  // Equal differences (the first test's data) are one number: no such note.
  std::vector<nlohmann::json> flat;
  for (double R : {0.0, 2.0, 5.0})
    for (int k = 0; k < 2; ++k) {
      flat.push_back(record("hertz", R, 21.5 + (k ? 0.1 : -0.1), 0.01, k));
      flat.push_back(record("linear", R, 20.0 + (k ? 0.1 : -0.1), 0.01, k));
    }
  CHECK(studies::contrast_results({hertz_linear(1.5, 1.0)}, flat)[0]["verdict"] == "agrees");
}

namespace {

// A pile continued from base pile `base` of realisation r at field R.
nlohmann::json continued(double R, int r, double alpha, double within, const std::string& base = "b0") {
  return {{"point", "magnet.R_" + std::to_string(R)},
          {"realisation", r},
          {"param_hash", "R" + std::to_string(R) + "r" + std::to_string(r) + base},
          {"protocol", {{"kind", "continued"}, {"base_hash", base}, {"base_run", "base.r" + std::to_string(r)}}},
          {"parameters", {{"magnet.R", R}}},
          {"observables", {{"alpha_r_deg", alpha}, {"alpha_r_sem_deg", within}}}};
}

studies::Contrast dip(bool matched) {
  studies::Contrast c;
  c.name = "dip";
  c.a = {{"magnet.R", "0"}};
  c.b = {{"magnet.R", "1.5"}};
  c.thesis = 0.0;
  c.tolerance = 0.5;
  c.matched = matched;
  return c;
}

}  // namespace

TEST_CASE("contrast: matched = true takes the difference per base pile", "[contrast]") {
  // Three piles whose angles scatter by 1 deg between realisations at both R, their difference by 0.02 deg:
  // 21, 22, 23 at R = 0 against 20.98, 22.0, 23.02 at R = 1.5 (differences 0.02, 0, -0.02).
  const std::vector<nlohmann::json> recs{continued(0, 0, 21.0, 0.01), continued(0, 1, 22.0, 0.01), continued(0, 2, 23.0, 0.01),
                                         continued(1.5, 0, 20.98, 0.01), continued(1.5, 1, 22.0, 0.01), continued(1.5, 2, 23.02, 0.01)};
  const auto unpaired = studies::contrast_results({dip(false)}, recs)[0];
  // Unpaired: the sides' sds are 1 and 1.02, the difference's error hypot(1, 1.02)/sqrt(3): too wide for +-0.5.
  CHECK(unpaired["error"].get<double>() == Approx(std::hypot(1.0, 1.02) / std::sqrt(3.0)).epsilon(1e-9));
  CHECK(unpaired["verdict"] == "inconclusive");
  const auto m = studies::contrast_results({dip(true)}, recs)[0];
  CHECK(m["matched"] == true);
  REQUIRE(m["groups"].size() == 1);
  CHECK(m["groups"][0]["n_pairs"] == 3);
  CHECK(m["groups"][0]["unmatched"] == 0);
  CHECK(m["groups"][0]["pairs"].size() == 3);  // each pile's two values, for the figure
  CHECK(m["value"].get<double>() == Approx(0.0).margin(1e-12));
  // The differences' sd is 0.02, their sem 0.02/sqrt(3) (above the within-run floor sqrt(3 * 2e-4)/3 = 0.0082).
  CHECK(m["groups"][0]["pair_sd"].get<double>() == Approx(0.02).epsilon(1e-9));
  CHECK(m["error"].get<double>() == Approx(0.02 / std::sqrt(3.0)).epsilon(1e-9));
  CHECK(m["verdict"] == "agrees");
  CHECK(studies::contrast_markdown(studies::contrast_results({dip(true)}, recs)).find("3 pairs") != std::string::npos);

  // A run without its partner (realisation 3 at R = 0 only) is left out and counted.
  auto more = recs;
  more.push_back(continued(0, 3, 30.0, 0.01));
  const auto left = studies::contrast_results({dip(true)}, more)[0];
  CHECK(left["groups"][0]["n_pairs"] == 3);
  CHECK(left["groups"][0]["unmatched"] == 1);
  CHECK(left["value"].get<double>() == Approx(0.0).margin(1e-12));

  // Two a-runs of one pile (a selection that takes in two of its continuations): one pair, one unmatched.
  auto twice = recs;
  twice.push_back(continued(0, 0, 21.5, 0.01));
  twice.back()["param_hash"] = "other continuation of pile 0";
  const auto dup = studies::contrast_results({dip(true)}, twice)[0];
  CHECK(dup["groups"][0]["n_pairs"] == 3);
  CHECK(dup["groups"][0]["unmatched"] == 1);

  // One pair: its within-run errors alone, and a verdict that says so.
  const auto one = studies::contrast_results({dip(true)}, {recs[0], recs[3]})[0];
  CHECK(one["error"].get<double>() == Approx(0.01 * std::sqrt(2.0)).epsilon(1e-9));
  CHECK(one["verdict"].get<std::string>().starts_with("inconclusive (one pair"));

  // Sides continued from different base piles (a model change regrows the base): nothing to pair, said.
  const auto none = studies::contrast_results({dip(true)}, {continued(0, 0, 21.0, 0.01, "bA"), continued(1.5, 0, 21.0, 0.01, "bB")})[0];
  CHECK(none["value"].is_null());
  CHECK(none["verdict"].get<std::string>().find("same base pile") != std::string::npos);
}

TEST_CASE("contrast: matched must be a boolean and needs a b side", "[contrast]") {
  const fs::path dir = fs::temp_directory_path() / ("magpile_contrast_matched_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  auto study_with = [&](const std::string& body) {
    const auto p = dir / "s.toml";
    std::ofstream(p) << "[contrast.dip]\n" << body;
    return p.string();
  };
  CHECK(studies::read_contrasts(study_with("a = { \"magnet.R\" = 0 }\nb = { \"magnet.R\" = 1.5 }\nmatched = true\n"))[0].matched);
  CHECK_THROWS_WITH(studies::read_contrasts(study_with("a = { \"magnet.R\" = 0 }\nb = { \"magnet.R\" = 1.5 }\nmatched = \"yes\"\n")),
                    Catch::Contains("[contrast.dip]: matched must be true or false"));
  CHECK_THROWS_WITH(studies::read_contrasts(study_with("a = { \"magnet.R\" = 0 }\nmatched = true\n")), Catch::Contains("b = { ... } is required"));
  fs::remove_all(dir);
}

TEST_CASE("prediction points: the drop from R = 0 per base pile where the runs continue the same piles", "[contrast][predict]") {
  // Two piles of a 3D sweep: 22 and 23 deg at R = 0, 21.9 and 22.95 at R = 1.5 (drops 0.1 and 0.05).
  auto rec = [](double R, int r, double alpha) {
    auto j = continued(R, r, alpha, 0.01);
    j["point"] = "magnet.R_" + std::to_string(R);
    j["parameters"] = {{"magnet.R", R}, {"grain.diameter", 8e-4}, {"grain.density", 7500.0}, {"gravity.g", 9.81}};
    j["observables"]["lambda_d"] = 3.0;
    j["observables"]["failure_depth_d"] = 5.0;
    return j;
  };
  coupling::Grains g;
  const auto pts = studies::prediction_points({rec(0, 0, 22.0), rec(0, 1, 23.0), rec(1.5, 0, 21.9), rec(1.5, 1, 22.95)}, g, nullptr);
  REQUIRE(pts.size() == 2);
  CHECK(std::isnan(pts[0].drop_from_zero_deg));
  CHECK(pts[1].drop_from_zero_deg == Approx(0.075).epsilon(1e-9));
  // The drops' sem (0.025) is above the within-run floor (sqrt(2) 0.01 / sqrt(2) = 0.01).
  CHECK(pts[1].drop_from_zero_err == Approx(0.025).epsilon(1e-9));
  // Unpaired (the sides' means) the scatter between piles would be in it: 0.5 deg per side.
  CHECK(std::hypot(pts[0].alpha_err, pts[1].alpha_err) > 0.5);
}
