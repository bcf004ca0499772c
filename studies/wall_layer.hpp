// The 3D pile's wall layer against its centre, per R (thesis §4.3.5-4.3.7: "the grains are attracted towards
// the bulk of the pile and away from the walls"), from the ledger's 3D profiles at x = L/4: the volume fraction
// in the surface layer and in the bulk, and the surface speed, in the bins next to the front and back walls
// (the first and last across the width, averaged) and in the bins between them; with alpha_r and F_a / F_v
// beside them. Realisation means with their sem (slip::ensemble). One table per value of the study's other
// swept keys (prediction_groups: width and wall friction for dip3d).
#pragma once
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace magpile::studies {

// {"groups": [{"group": label, "rows": [{"R", "n", "alpha_r_deg", "wall_pull_Fa_Fv", "phi_surface_wall",
// "phi_surface_centre", "phi_bulk_wall", "phi_bulk_centre", "speed_surface_wall_m_s", "speed_surface_centre_m_s"}
// each {"mean", "sem"}]}]}; records without the 3D profiles are left out.
nlohmann::json wall_layer_table(const std::vector<nlohmann::json>& records);
std::string wall_layer_markdown(const nlohmann::json& table);

}  // namespace magpile::studies
