// The minimum of alpha_r along R (studies/minimum_fits.hpp, the 3D dip of thesis §4.3.4): the parabola's
// vertex in closed form, the dip located and measured per width from constructed realisations, the
// selection that leaves another sweep's points out, and a sweep whose lowest point is an end.
#include <catch2/catch.hpp>

#include <cmath>

#include "studies/ensemble_table.hpp"
#include "studies/minimum_fits.hpp"
#include "studies/study_spec.hpp"

using namespace magpile;

namespace {

// Two realisations 0.1 deg either side of alpha(R) = 26 + c (R - R0)^2 (a parabola: the three points round
// its lowest lie on it exactly), at width W and wall friction mu_w.
void add_dip(std::vector<nlohmann::json>& out, double W, double mu_w, double c, double R0) {
  for (double R : {0.0, 0.5, 1.0, 1.5, 2.0, 3.0, 5.0})
    for (int k = 0; k < 2; ++k) {
      const nlohmann::json sw{{"container.width", W}, {"walls.mu", mu_w}, {"magnet.R", R}};
      out.push_back({{"point", "W" + std::to_string(W) + "_mu" + std::to_string(mu_w) + "_R" + std::to_string(R)},
                     {"realisation", k},
                     {"swept", sw},
                     {"parameters", sw},
                     {"observables", {{"alpha_r_deg", 26 + c * (R - R0) * (R - R0) + (k ? 0.1 : -0.1)}, {"alpha_r_sem_deg", 0.01}}}});
    }
}

studies::StudySpec dip_spec() {
  studies::StudySpec s;
  s.name = "dip";
  s.x = "magnet.R";
  studies::Comparison c;
  c.column = "alpha_r_deg#dip";
  c.kind = "minimum";
  c.expected = 1.5;
  c.tolerance = 0.5;
  c.group = "container.width";
  c.select = {{"walls.mu", "0.5"}};
  s.compare = {c};
  return s;
}

}  // namespace

TEST_CASE("parabola_vertex: the closed form of a parabola through three points", "[minimum]") {
  const double x[3] = {0.5, 1.0, 2.0};
  double y[3];
  for (int i = 0; i < 3; ++i) y[i] = 5 + 2 * (x[i] - 1.3) * (x[i] - 1.3);
  const auto v = studies::parabola_vertex(x, y);
  CHECK(v.x == Approx(1.3).epsilon(1e-12));
  CHECK(v.y == Approx(5.0).epsilon(1e-12));
}

TEST_CASE("minimum: the dip of each width located and measured, another sweep's points left out", "[minimum]") {
  std::vector<nlohmann::json> recs;
  add_dip(recs, 2.4e-3, 0.5, 2.0, 1.4);  // minimum at R = 1.4, 3.92 deg below R = 0
  add_dip(recs, 8.0e-3, 0.5, 3.0, 1.1);  // minimum at R = 1.1
  add_dip(recs, 2.4e-3, 0.0, 0.0, 0.0);  // mu_w = 0: flat (its points would move the W = 3 d minimum)
  const auto t = studies::ensemble_table(dip_spec(), recs);
  const nlohmann::json* f = nullptr;
  for (const auto& x : t["fits"])
    if (x["kind"] == "minimum") f = &x;
  REQUIRE(f);
  REQUIRE((*f)["groups"].size() == 2);
  const auto& w3 = (*f)["groups"][0];
  CHECK(w3["points"] == 7);  // the mu_w = 0 points are not among them
  CHECK(w3["x_min"].get<double>() == Approx(1.4).epsilon(1e-10));
  CHECK(w3["value_min"].get<double>() == Approx(26.0).epsilon(1e-12));
  CHECK(w3["depth"].get<double>() == Approx(2.0 * 1.4 * 1.4).epsilon(1e-10));
  // Its error: the first point's sem (0.1), y_min's, and the parabola's reach below the lowest mean, 2 (1.5 - 1.4)^2.
  CHECK(w3["depth_error"].get<double>() >= std::hypot(0.1, 2 * 0.1 * 0.1) - 1e-12);
  // Each realisation is the mean shifted by a constant: the same vertex, no spread.
  CHECK(w3["realisation_minima"]["n"] == 2);
  CHECK(w3["realisation_minima"]["mean"].get<double>() == Approx(1.4).epsilon(1e-10));
  // The vertex's error from the three sems of 0.1 deg: finite and small against the band; 1.4 agrees with 1.5 +- 0.5.
  CHECK(w3["x_min_error"].get<double>() > 0);
  CHECK(w3["x_min_error"].get<double>() < 0.2);
  // Its grid part: the lowest point's neighbours at R = 1 and 2, (2 - 1) / (4 sqrt 3).
  CHECK(w3["x_min_error_grid"].get<double>() == Approx(1.0 / (4 * std::sqrt(3.0))).epsilon(1e-12));
  CHECK(w3["x_min_error"].get<double>() ==
        Approx(std::hypot(w3["x_min_error_means"].get<double>(), w3["x_min_error_grid"].get<double>())).epsilon(1e-12));
  CHECK(w3["verdict"] == "agrees");
  const auto& w10 = (*f)["groups"][1];
  CHECK(w10["x_min"].get<double>() == Approx(1.1).epsilon(1e-10));
  CHECK(studies::ensemble_markdown(t).find("| minimum of alpha_r_deg along magnet.R at container.width |") != std::string::npos);
}

TEST_CASE("minimum: a sweep whose lowest point is an end has none inside it", "[minimum]") {
  std::vector<nlohmann::json> recs;
  add_dip(recs, 2.4e-3, 0.5, 0.5, -1.0);  // rising from R = 0: the lowest point is the first
  const auto t = studies::ensemble_table(dip_spec(), recs);
  const auto& g = t["fits"][0]["groups"][0];
  CHECK(g["x_min"].get<double>() == 0.0);
  CHECK(g["x_min_error"].is_null());
  CHECK(g["verdict"].get<std::string>().starts_with("no minimum inside the sweep"));
}
