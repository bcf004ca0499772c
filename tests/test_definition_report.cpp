// The slope under the thesis's definition of the surface line (studies/definition_report.hpp): the campaign's
// slope by magpile's definition plus the slope of the paired difference of the two definitions. Constructed
// paired records with a known difference, delta(R) = 0.5 + 0.2 R (each R's piles scattered symmetrically by
// +-0.05 deg about it), give a difference slope of 0.2 exactly; the sum is the campaign's slope plus it, with
// the errors added in quadrature; the campaign is fig4_5 from the repository's ledger.
#include <catch2/catch.hpp>

#include <cmath>

#include "studies/definition_report.hpp"
#include "studies/ledger.hpp"

using namespace magpile;

TEST_CASE("definition comparison: the campaign's slope plus the definitions' paired difference", "[ledger]") {
  const auto spec = studies::load_study(std::string(MAGPILE_SOURCE_DIR) + "/studies/fig4_5.toml");
  const auto crec = studies::Ledger(std::string(MAGPILE_SOURCE_DIR) + "/results").records("fig4_5");
  REQUIRE(!crec.empty());
  std::vector<nlohmann::json> paired;
  for (double R : {0.0, 2.0, 6.0, 10.0})
    for (double e : {-0.05, 0.05, -0.05, 0.05}) {
      const double a = 20 + 0.3 * R;
      paired.push_back({{"point", "magnet.R_" + std::to_string(int(R))}, {"swept", {{"magnet.R", R}}},
                        {"observables", {{"alpha_r_deg", a}, {"alpha_r_full_deg", a + 0.5 + 0.2 * R + e}}}});
    }
  const auto c = studies::definition_comparison(spec, crec, paired);
  CHECK(c["difference_slope"].get<double>() == Approx(0.2).margin(1e-12));
  CHECK(c["differences"].size() == 4);
  CHECK(c["differences"][3]["mean"].get<double>() == Approx(2.5).margin(1e-12));
  const double sum = c["campaign_slope"].get<double>() + 0.2;
  CHECK(c["thesis_definition_slope"].get<double>() == Approx(sum).margin(1e-12));
  const double err = std::hypot(c["campaign_slope_err"].get<double>(), c["difference_slope_err"].get<double>());
  CHECK(c["thesis_definition_slope_err"].get<double>() == Approx(err).margin(1e-12));
  CHECK(c["thesis"].get<double>() == 0.5);
  const std::string v = c["verdict"];
  CHECK((v == "agrees" || v == "differs" || v == "inconclusive"));
  CHECK_THAT(studies::definition_markdown(c), Catch::Contains("by the thesis's definition"));
}
