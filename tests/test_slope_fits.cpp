// Slopes fitted per group (studies/slope_fits.hpp): each group's d alpha/dR recovered from constructed
// realisations, the trend's and the 1/key law's verdicts (thesis Fig 4.16), the one-parameter scale fit's
// closed form, and the study file's errors that name the field.
#include <catch2/catch.hpp>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "core/errors.hpp"
#include "slipmodel/fit_line.hpp"
#include "studies/ensemble_table.hpp"
#include "studies/study_spec.hpp"

using namespace magpile;
namespace fs = std::filesystem;

namespace {

// Two realisations per point, 0.1 deg either side of the line alpha = 20 + s(L) R: each point's mean lies on
// the line and its realisation sem is 0.1.
std::vector<nlohmann::json> records(double (*slope_of)(double)) {
  std::vector<nlohmann::json> out;
  for (double L : {1.0, 2.0, 4.0})
    for (int R : {0, 2, 5, 10})
      for (int k = 0; k < 2; ++k) {
        const double alpha = 20 + slope_of(L) * R + (k ? 0.1 : -0.1);
        out.push_back({{"point", "container.length_" + std::to_string(int(L)) + "_magnet.R_" + std::to_string(R)},
                       {"realisation", k},
                       {"swept", {{"container.length", L}, {"magnet.R", R}}},
                       {"observables", {{"alpha_r_deg", alpha}, {"alpha_r_sem_deg", 0.01}}}});
      }
  return out;
}

studies::StudySpec spec_with(const std::string& trend, const std::string& law) {
  studies::StudySpec s;
  s.name = "sizes";
  s.x = "magnet.R";
  studies::Comparison c;
  c.column = "alpha_r_deg#by_length";
  c.kind = "slope";
  c.expected = NAN;
  c.x_min = 2;
  c.group = "container.length";
  c.trend = trend;
  c.law = law;
  s.compare = {c};
  return s;
}

const nlohmann::json& group_fit(const nlohmann::json& table) {
  for (const auto& f : table["fits"])
    if (f["kind"] == "group_slope") return f;
  FAIL("no grouped slope in the table");
  return table;
}

}  // namespace

TEST_CASE("grouped slopes: each container length's slope, a decreasing trend and the 1/L law", "[slopes]") {
  const auto t = studies::ensemble_table(spec_with("decreasing", "inverse"), records([](double L) { return 0.8 / L; }));
  const auto& f = group_fit(t);
  REQUIRE(f["groups"].size() == 3);
  // The points lie on each line: the slopes are exact, chi^2 = 0, and the error is the absolute one of three
  // points at R = 2, 5, 10 with sigma 0.1: 0.1 / sqrt(Sxx), Sxx = sum (R - 17/3)^2 = 98/3.
  const double err = 0.1 / std::sqrt(98.0 / 3.0);
  for (std::size_t i = 0; i < 3; ++i) {
    const double L = f["groups"][i]["group_value"].get<double>();
    CHECK(L == Approx(std::pow(2.0, double(i))));
    CHECK(f["groups"][i]["value"].get<double>() == Approx(0.8 / L).epsilon(1e-10));
    CHECK(f["groups"][i]["error"].get<double>() == Approx(err).epsilon(1e-9));
    CHECK(f["groups"][i]["realisation_slopes"]["n"] == 2);
    CHECK(f["groups"][i]["verdict"].get<std::string>().starts_with("no thesis value"));
  }
  CHECK(f["trend"]["value"].get<double>() < 0);
  CHECK(f["trend"]["verdict"] == "agrees");
  // Slopes exactly 0.8 / L: the law's scale is 0.8 with chi^2 = 0; a constant misses them by many sigma.
  CHECK(f["law"]["scale"].get<double>() == Approx(0.8).epsilon(1e-10));
  CHECK(f["law"]["p_value"].get<double>() == Approx(1.0));
  CHECK(f["law"]["constant"]["p_value"].get<double>() < 1e-6);
  CHECK(f["law"]["verdict"] == "agrees");
  CHECK(studies::ensemble_markdown(t).find("slope = A / container.length") != std::string::npos);
  // The opposite claim is refuted by the same slopes.
  const auto u = studies::ensemble_table(spec_with("increasing", ""), records([](double L) { return 0.8 / L; }));
  CHECK(group_fit(u)["trend"]["verdict"] == "differs");
}

TEST_CASE("grouped slopes: a slope that does not change with L refutes the 1/L law and shows no trend", "[slopes]") {
  const auto t = studies::ensemble_table(spec_with("decreasing", "inverse"), records([](double) { return 0.4; }));
  const auto& f = group_fit(t);
  CHECK(f["trend"]["value"].get<double>() == Approx(0.0).margin(1e-9));
  CHECK(f["trend"]["verdict"] == "inconclusive");
  CHECK(f["law"]["constant"]["p_value"].get<double>() == Approx(1.0));
  CHECK(f["law"]["p_value"].get<double>() < 1e-6);
  CHECK(f["law"]["verdict"] == "differs");
}

TEST_CASE("fit_scale: the weighted one-parameter fit's closed form", "[slopes]") {
  // y = 2 f with one point off by +1 sigma: A = sum(f y / s^2) / sum(f^2 / s^2).
  const std::vector<double> f{1, 2, 3}, y{2, 4.5, 6}, s{1, 0.5, 1};
  const auto r = slip::fit_scale(f, y, s);
  const double sff = 1 + 16 + 9, sfy = 2 + 36 + 18;
  CHECK(r.scale == Approx(sfy / sff).epsilon(1e-14));
  CHECK(r.scale_err == Approx(1 / std::sqrt(sff)).epsilon(1e-14));
  double chi2 = 0;
  for (int i = 0; i < 3; ++i) chi2 += std::pow((y[i] - r.scale * f[i]) / s[i], 2);
  CHECK(r.chi2 == Approx(chi2).epsilon(1e-12));
  CHECK(r.dof == 2);
  CHECK(r.p_value == Approx(std::exp(-chi2 / 2)).epsilon(1e-10));  // chi^2 with 2 dof: p = exp(-chi^2 / 2)
  CHECK_THROWS_AS(slip::fit_scale({1}, {1}, {1}), InputError);
  CHECK_THROWS_AS(slip::fit_scale({0, 0}, {1, 2}, {1, 1}), InputError);
}

TEST_CASE("grouped slopes: the study file's errors name the field", "[slopes]") {
  const fs::path f = fs::temp_directory_path() / ("magpile-test-slopes-" + std::to_string(::getpid()) + ".toml");
  auto load = [&](const std::string& compare) {
    std::ofstream(f) << "[study]\nname = \"x\"\ncommand = [\"dem\", \"run\"]\n[sweep]\n\"magnet.R\" = [0, 2]\n"
                     << "\"container.length\" = [0.03, 0.04]\n[aggregate]\nx = \"magnet.R\"\n[compare]\n" << compare << "\n";
    return studies::load_study(f.string());
  };
  const auto s = load("\"alpha_r_deg#L\" = { group = \"container.length\", x_min = 2, trend = \"decreasing\", law = \"inverse\" }");
  REQUIRE(s.compare.size() == 1);
  CHECK(s.compare[0].kind == "slope");
  CHECK(std::isnan(s.compare[0].expected));  // no thesis value
  CHECK_THROWS_WITH(load("\"alpha_r_deg\" = { group = \"walls.p\" }"), Catch::Contains("compare.alpha_r_deg.group: 'walls.p' is not a swept key"));
  CHECK_THROWS_WITH(load("\"alpha_r_deg\" = { group = \"magnet.R\", trend = \"down\" }"), Catch::Contains("compare.alpha_r_deg.trend: 'down'"));
  CHECK_THROWS_WITH(load("\"alpha_r_deg\" = { group = \"magnet.R\", law = \"exp\" }"), Catch::Contains("compare.alpha_r_deg.law: 'exp'"));
  CHECK_THROWS_WITH(load("\"alpha_r_deg\" = { slope = 0.5, trend = \"decreasing\" }"), Catch::Contains("give slope and group"));
  CHECK_THROWS_WITH(load("\"alpha_r_deg\" = { mean = 0.5, group = \"magnet.R\" }"), Catch::Contains("not a mean"));
  CHECK_THROWS_WITH(load("\"alpha_r_deg\" = { minimum = 1.5, select = 3 }"), Catch::Contains("compare.alpha_r_deg.select must be a table"));
  CHECK_THROWS_WITH(load("\"alpha_r_deg\" = { minimum = 1.5, group = \"container.length\", law = \"inverse\" }"), Catch::Contains("give slope and group"));
  const auto m = load("\"alpha_r_deg#dip\" = { minimum = 1.5, tolerance = 0.5, group = \"container.length\", select = { \"walls.mu\" = 0.5 } }");
  CHECK(m.compare[0].kind == "minimum");
  CHECK(m.compare[0].expected == 1.5);
  REQUIRE(m.compare[0].select.size() == 1);
  CHECK(m.compare[0].select[0].first == "walls.mu");
  fs::remove(f);
}
