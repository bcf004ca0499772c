#include "studies/wall_layer.hpp"

#include <cmath>
#include <cstdio>
#include <map>
#include <sstream>

#include "core/json_number.hpp"
#include "slipmodel/ensemble.hpp"
#include "studies/prediction_inputs.hpp"
#include "studies/table_text.hpp"

namespace magpile::studies {

namespace {

double observable(const nlohmann::json& r, const char* key) {
  const auto& o = r["observables"];
  return o.contains(key) && o[key].is_number() ? o[key].get<double>() : NAN;
}

nlohmann::json stat(const std::vector<double>& v) {
  const auto s = slip::ensemble(v);
  return {{"mean", json_number(s.mean)}, {"sem", json_number(s.sem)}};
}

}  // namespace

nlohmann::json wall_layer_table(const std::vector<nlohmann::json>& records) {
  nlohmann::json out{{"groups", nlohmann::json::array()}};
  for (const auto& [label, group] : prediction_groups(records)) {
    std::map<double, std::vector<const nlohmann::json*>> by_R;
    for (const auto& r : group)
      if (r["profiles"].contains("profile3d_volume_fraction_surface")) by_R[r["parameters"].value("magnet.R", NAN)].push_back(&r);
    if (by_R.empty()) continue;
    nlohmann::json rows = nlohmann::json::array();
    for (const auto& [R, rs] : by_R) {
      std::map<std::string, std::vector<double>> v;
      for (const auto* r : rs) {
        const auto [sw, sc] = wall_and_centre(record_profile(*r, "profile3d_volume_fraction_surface"));
        const auto [bw, bc] = wall_and_centre(record_profile(*r, "profile3d_volume_fraction_bulk"));
        const auto [uw, uc] = wall_and_centre(record_profile(*r, "profile3d_speed_vs_z_surface"));
        v["alpha_r_deg"].push_back(observable(*r, "alpha_r_deg"));
        v["wall_pull_Fa_Fv"].push_back(observable(*r, "wall_attraction_Fa_Fv"));
        v["phi_surface_wall"].push_back(sw);
        v["phi_surface_centre"].push_back(sc);
        v["phi_bulk_wall"].push_back(bw);
        v["phi_bulk_centre"].push_back(bc);
        v["speed_surface_wall_m_s"].push_back(uw);
        v["speed_surface_centre_m_s"].push_back(uc);
      }
      nlohmann::json row{{"R", R}, {"n", rs.size()}};
      for (const auto& [k, x] : v) row[k] = stat(x);
      rows.push_back(row);
    }
    out["groups"].push_back({{"group", label}, {"rows", rows}});
  }
  return out;
}

std::string wall_layer_markdown(const nlohmann::json& t) {
  auto f = [](const nlohmann::json& m, const char* fmt, double scale = 1) {
    char a[32] = "-", b[32] = "-";
    if (m["mean"].is_number()) std::snprintf(a, sizeof a, fmt, scale * m["mean"].get<double>());
    if (m["sem"].is_number()) std::snprintf(b, sizeof b, fmt, scale * m["sem"].get<double>());
    return std::string(a) + " ± " + b;
  };
  std::ostringstream s;
  for (const auto& g : t["groups"]) {
    const std::string label = g["group"].get<std::string>();
    s << "\n**" << (label.empty() ? std::string("the sweep") : label) << "**\n\n"
      << "| R | n | alpha_r [deg] | F_a / F_v | phi surface: walls | centre | phi bulk: walls | centre | surface speed: walls "
         "[mm/s] | centre [mm/s] |\n|---|---|---|---|---|---|---|---|---|---|\n";
    for (const auto& r : g["rows"])
      s << "| " << json_text(r["R"]) << " | " << r["n"].get<int>() << " | " << f(r["alpha_r_deg"], "%.2f") << " | "
        << f(r["wall_pull_Fa_Fv"], "%.3f") << " | " << f(r["phi_surface_wall"], "%.3f") << " | " << f(r["phi_surface_centre"], "%.3f")
        << " | " << f(r["phi_bulk_wall"], "%.3f") << " | " << f(r["phi_bulk_centre"], "%.3f") << " | "
        << f(r["speed_surface_wall_m_s"], "%.1f", 1e3) << " | " << f(r["speed_surface_centre_m_s"], "%.1f", 1e3) << " |\n";
  }
  return s.str();
}

}  // namespace magpile::studies
