#include "studies/fed_avalanche_inputs.hpp"

#include <algorithm>
#include <cmath>
#include <map>

#include "core/errors.hpp"
#include "slipmodel/ensemble.hpp"
#include "studies/prediction_inputs.hpp"

namespace magpile::studies {

namespace {

double number(const nlohmann::json& j, const std::string& key) {
  const auto it = j.find(key);
  return it != j.end() && it->is_number() ? it->get<double>() : NAN;
}

double parameter(const nlohmann::json& r, const std::string& key) {
  const double v = number(r["parameters"], key);
  if (!std::isfinite(v))
    throw InputError("fed avalanches: record " + r.value("run_id", std::string("?")) + " has no parameter " + key);
  return v;
}

// The realisation mean of an observable, with the runs' own errors where they give them (slip::ensemble).
coupling::Measured mean_of(const std::vector<nlohmann::json>& rs, const std::string& key, const std::string& err_key = "") {
  std::vector<double> v, s;
  for (const auto& r : rs) {
    v.push_back(number(r["observables"], key));
    s.push_back(err_key.empty() ? NAN : number(r["observables"], err_key));
  }
  const auto st = slip::ensemble(v, err_key.empty() ? std::vector<double>{} : s);
  return {st.mean, st.sem};
}

}  // namespace

std::vector<coupling::FedPilePoint> fed_pile_points(const std::vector<nlohmann::json>& records) {
  std::vector<coupling::FedPilePoint> out;
  for (const auto& [label, group] : prediction_groups(records)) {
    const std::size_t first = out.size();
    std::map<std::string, std::vector<nlohmann::json>> by_point;
    for (const auto& r : group)
      if (std::isfinite(number(r["observables"], "avalanche_rate_hz")) || std::isfinite(number(r["observables"], "slope_drop_rate_hz")))
        by_point[r.value("point", std::string())].push_back(r);
    for (const auto& [point, rs] : by_point) {
      const auto& r0 = rs.front();
      if (parameter(r0, "sim.dimension") != 2)
        throw InputError("fed avalanches: record " + r0.value("run_id", std::string("?")) + " is a 3D pile: the fed column is the 2D heap's");
      coupling::FedPilePoint p;
      p.label = label;
      p.R = parameter(r0, "magnet.R");
      p.n = static_cast<int>(rs.size());
      p.length = parameter(r0, "container.length");
      p.d = parameter(r0, "grain.diameter");
      p.rho = parameter(r0, "grain.density");
      p.grains_per_s = 1.0 / (parameter(r0, "insert.interval") * parameter(r0, "time.dt"));
      p.alpha_r_deg = mean_of(rs, "alpha_r_deg").value;
      p.height = mean_of(rs, "pile_height_d").value * p.d;
      p.phi = mean_of(rs, "solid_fraction").value;
      p.kappa = -mean_of(rs, "F_net_bulk_Fv").value;  // signed, as coupling/kappa_probe.hpp's
      // The drops of the slope angle where every realisation's record has them (slipmodel/slope_drops.hpp: what an
      // avalanche does to the slope), else the kinetic-energy events (records made before the slope drops).
      const bool drops = std::all_of(rs.begin(), rs.end(), [](const nlohmann::json& r) { return std::isfinite(number(r["observables"], "slope_drop_rate_hz")); });
      const std::string ev = drops ? "slope_drop" : "avalanche";
      p.events = drops ? "slope drops" : "kinetic-energy events";
      p.rate_hz = mean_of(rs, ev + "_rate_hz", ev + "_rate_err_hz");
      p.drop_deg = drops ? mean_of(rs, "slope_drop_deg", "slope_drop_err_deg") : mean_of(rs, "avalanche_drop_deg", "avalanche_drop_err_deg");
      p.duration_s = mean_of(rs, ev + "_duration_s", ev + "_duration_err_s");
      p.depth_d = mean_of(rs, "avalanche_depth_d", "avalanche_depth_err_d");
      if (!(p.height > 0) || !(p.phi > 0) || !std::isfinite(p.alpha_r_deg))
        throw InputError("fed avalanches: point " + point + " lacks the pile's height, solid fraction or alpha_r");
      out.push_back(p);
    }
    std::stable_sort(out.begin() + std::ptrdiff_t(first), out.end(), [](const auto& a, const auto& b) { return a.R < b.R; });
  }
  return out;
}

nlohmann::json fed_avalanche_study(const StudySpec& spec, const std::vector<nlohmann::json>& records, const Params& base,
                                   const coupling::FedOptions& opts) {
  const auto pts = fed_pile_points(records);
  if (pts.empty()) throw InputError("fed avalanches: no record of study " + spec.name + " has avalanche statistics");
  auto rep = coupling::fed_avalanche_report(pts, base, opts);
  rep["study"] = spec.name;
  return rep;
}

}  // namespace magpile::studies
