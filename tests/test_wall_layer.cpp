// The 3D wall layer against the centre (studies/wall_layer.hpp): the bins next to the two walls averaged, the
// inner bins averaged, realisation means and sems, records without the 3D profiles left out.
#include <catch2/catch.hpp>

#include <cmath>

#include "studies/wall_layer.hpp"

using namespace magpile;

namespace {
nlohmann::json record(double R, int k, double wall, double centre) {
  nlohmann::json r;
  r["point"] = "magnet.R_" + std::to_string(R);
  r["run_id"] = r["point"].get<std::string>() + ".r" + std::to_string(k);
  r["swept"] = {{"magnet.R", R}};
  r["parameters"] = {{"magnet.R", R}};
  r["observables"] = {{"alpha_r_deg", 25.0 + k}, {"wall_attraction_Fa_Fv", 0.1}};
  r["profiles"] = {{"profile3d_volume_fraction_surface", {wall, centre, centre, centre, centre, wall + 0.02}},
                   {"profile3d_volume_fraction_bulk", {0.46, 0.6, 0.6, 0.6, 0.6, 0.46}},
                   {"profile3d_speed_vs_z_surface", {0.01, 0.02, 0.02, 0.01}}};
  return r;
}
}  // namespace

TEST_CASE("wall layer: walls' bins against the centre's, realisation means and sems", "[study]") {
  std::vector<nlohmann::json> recs{record(0, 0, 0.30, 0.50), record(0, 1, 0.34, 0.46), record(1.5, 0, 0.20, 0.40)};
  nlohmann::json bare = record(1.5, 1, 0, 0);
  bare["profiles"] = nlohmann::json::object();  // made before the records carried the 3D profiles
  recs.push_back(bare);
  const auto t = studies::wall_layer_table(recs);
  REQUIRE(t["groups"].size() == 1);
  const auto& rows = t["groups"][0]["rows"];
  REQUIRE(rows.size() == 2);
  CHECK(rows[0]["R"] == 0.0);
  CHECK(rows[0]["n"] == 2);
  // walls: (0.30 + 0.32) / 2 and (0.34 + 0.36) / 2, mean 0.33, sem |0.31 - 0.35| / 2 = 0.02
  CHECK(rows[0]["phi_surface_wall"]["mean"].get<double>() == Approx(0.33));
  CHECK(rows[0]["phi_surface_wall"]["sem"].get<double>() == Approx(0.02));
  CHECK(rows[0]["phi_surface_centre"]["mean"].get<double>() == Approx(0.48));
  CHECK(rows[0]["speed_surface_wall_m_s"]["mean"].get<double>() == Approx(0.01));
  CHECK(rows[0]["speed_surface_centre_m_s"]["mean"].get<double>() == Approx(0.02));
  CHECK(rows[0]["alpha_r_deg"]["mean"].get<double>() == Approx(25.5));
  CHECK(rows[1]["n"] == 1);  // the record without profiles is left out
  CHECK(rows[1]["phi_surface_wall"]["mean"].get<double>() == Approx(0.21));
  const std::string md = studies::wall_layer_markdown(t);
  CHECK_THAT(md, Catch::Contains("| 0 | 2 | 25.50 ± 0.50 |"));
}
