// The index of the thesis's figures (studies/figure_index.hpp): rows ordered by figure number, a per-point
// comparison collapsed into one row with its range and verdict counts, and a comparison two studies share
// (the same runs) shown once.
#include <catch2/catch.hpp>

#include "studies/figure_index.hpp"

using namespace magpile;

namespace {

nlohmann::json mean_fit(const std::string& figure, double R, double value, const std::string& verdict) {
  return {{"observable", "F_net_bulk_Fv"}, {"kind", "mean"}, {"figure", figure}, {"point", "magnet.R_" + std::to_string(int(R))},
          {"x", "magnet.R"}, {"x_min", R}, {"thesis", -0.4}, {"tolerance", 0.15}, {"value", value}, {"error", 0.01}, {"verdict", verdict}};
}

}  // namespace

TEST_CASE("figure index: ordered by figure, per-point comparisons collapsed, shared ones once", "[figures]") {
  nlohmann::json slope{{"observable", "alpha_r_deg"}, {"kind", "slope"}, {"figure", "Fig 4.5"}, {"x", "magnet.R"}, {"x_min", 2}, {"thesis", 0.5},
                       {"tolerance", 0.15}, {"value", 0.36}, {"error", 0.03}, {"verdict", "inconclusive"}};
  nlohmann::json lam{{"observable", "lambda_d"}, {"kind", "mean"}, {"figure", "Fig 4.13"}, {"point", "magnet.R_0"}, {"x", "magnet.R"}, {"x_min", 0},
                     {"thesis", 3.8}, {"tolerance", 0.5}, {"value", 4.18}, {"error", 0.05}, {"verdict", "agrees"}};
  nlohmann::json contrast{{"figure", "Fig 4.9"}, {"observable", "alpha_r_deg"}, {"a", "friction.mu = 0"}, {"b", ""}, {"thesis", 13.0},
                          {"tolerance", 1.0}, {"value", 11.2}, {"error", 0.5}, {"verdict", "inconclusive"}, {"groups", nlohmann::json::array()}};
  const nlohmann::json big{{"fits", {lam, slope}}, {"contrasts", {contrast}}};
  const nlohmann::json forces{{"fits", {mean_fit("Fig 4.12", 1, -0.49, "agrees"), mean_fit("Fig 4.12", 2, -0.50, "agrees"),
                                        mean_fit("Fig 4.12", 3, -0.60, "inconclusive")}},
                              {"contrasts", nlohmann::json::array()}};
  const nlohmann::json sharing{{"fits", {lam}}, {"contrasts", nlohmann::json::array()}};
  const auto rows = studies::figure_index({{"fig4_5", big}, {"fig4_10_12", forces}, {"fig4_13", sharing}});
  REQUIRE(rows.size() == 4);
  CHECK(rows[0]["figure"] == "Fig 4.5");  // 4.5 < 4.9 < 4.12 < 4.13: by number, not by text
  CHECK(rows[1]["figure"] == "Fig 4.9");
  CHECK(rows[1]["quantity"] == "alpha_r_deg at friction.mu = 0");
  CHECK(rows[2]["figure"] == "Fig 4.12");
  CHECK(rows[2]["quantity"] == "F_net_bulk_Fv at magnet.R = 1 to 3 (3 points)");
  CHECK(rows[2]["range"][0].get<double>() == Approx(-0.60));
  CHECK(rows[2]["range"][1].get<double>() == Approx(-0.49));
  CHECK(rows[2]["verdict"] == "agrees at 2 of 3; inconclusive at 1 of 3");
  CHECK(rows[3]["study"] == "fig4_5, fig4_13");  // the same comparison from shared runs: one row
  const auto md = studies::figure_index_markdown(rows);
  CHECK(md.find("| Fig 4.5 | d alpha_r_deg / d magnet.R over magnet.R >= 2 | 0.50 ± 0.15 | 0.360 ± 0.030 | inconclusive | fig4_5 |") !=
        std::string::npos);
  CHECK(md.find("-0.600 to -0.490 (each ± 0.010 or less)") != std::string::npos);
}

TEST_CASE("figure index: points at the same x that differ in another key stay rows of their own", "[figures]") {
  auto at_length = [](const std::string& L, double v) {
    return nlohmann::json{{"observable", "avalanche_rate_hz"}, {"kind", "mean"}, {"figure", "§4.2.7"},
                          {"point", "container.length_" + L + "_magnet.R_0"}, {"x", "magnet.R"}, {"x_min", 0}, {"thesis", 2.5},
                          {"tolerance", 0.5}, {"value", v}, {"error", 0.2}, {"verdict", "inconclusive"}};
  };
  const nlohmann::json t{{"fits", {at_length("0.032", 2.06), at_length("0.04", 2.4)}}, {"contrasts", nlohmann::json::array()}};
  const auto rows = studies::figure_index({{"fig4_15_16", t}});
  REQUIRE(rows.size() == 2);
  CHECK(rows[0]["quantity"] == "avalanche_rate_hz at container.length_0.032_magnet.R_0");
  CHECK_FALSE(rows[0].contains("range"));
}
