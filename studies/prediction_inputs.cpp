#include "studies/prediction_inputs.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>

#include "core/errors.hpp"
#include "core/h5.hpp"
#include "coupling/run_summary.hpp"
#include "studies/contrast.hpp"
#include "studies/ledger.hpp"
#include "slipmodel/ensemble.hpp"
#include "studies/table_text.hpp"

namespace magpile::studies {

namespace {

double number(const nlohmann::json& j, const char* key) {
  const auto it = j.find(key);
  return it != j.end() && it->is_number() ? it->get<double>() : NAN;
}

std::vector<double> profile(const nlohmann::json& r, const char* key) { return record_profile(r, key); }

// Per bin: the realisation mean and its error (slip::ensemble) of one profile.
void mean_profile(const std::vector<nlohmann::json>& rs, const char* key, const char* sem_key, std::vector<double>& mean,
                  std::vector<double>* err) {
  const auto first = profile(rs.front(), key);
  mean.assign(first.size(), NAN);
  if (err) err->assign(first.size(), NAN);
  for (std::size_t b = 0; b < first.size(); ++b) {
    std::vector<double> v, s;
    for (const auto& r : rs) {
      const auto p = profile(r, key);
      const auto e = sem_key ? profile(r, sem_key) : std::vector<double>{};
      if (b < p.size()) {
        v.push_back(p[b]);
        s.push_back(b < e.size() ? e[b] : NAN);
      }
    }
    const auto st = slip::ensemble(v, sem_key ? s : std::vector<double>{});
    mean[b] = st.mean;
    if (err) (*err)[b] = st.sem;
  }
}

// The realisation mean of a 3D width profile's two wall bins (the first and last), over the records that have it.
double wall_bins_mean(const std::vector<nlohmann::json>& rs, const char* key) {
  std::vector<double> v;
  for (const auto& r : rs) {
    const double w = wall_and_centre(profile(r, key)).first;
    if (std::isfinite(w)) v.push_back(w);
  }
  return v.empty() ? NAN : slip::ensemble(v).mean;
}

slip::EnsembleStat observable(const std::vector<nlohmann::json>& rs, const char* key, const char* err_key) {
  std::vector<double> v, s;
  for (const auto& r : rs) {
    v.push_back(number(r["observables"], key));
    s.push_back(err_key ? number(r["observables"], err_key) : NAN);
  }
  return slip::ensemble(v, err_key ? s : std::vector<double>{});
}

}  // namespace

std::vector<double> record_profile(const nlohmann::json& r, const char* key) {
  std::vector<double> v;
  const auto& p = r["profiles"];
  if (!p.contains(key)) return v;
  for (const auto& x : p[key]) v.push_back(x.is_number() ? x.get<double>() : NAN);
  return v;
}

std::pair<double, double> wall_and_centre(const std::vector<double>& v) {
  if (v.size() < 3) return {NAN, NAN};
  double c = 0;
  for (std::size_t k = 1; k + 1 < v.size(); ++k) c += v[k];
  return {0.5 * (v.front() + v.back()), c / double(v.size() - 2)};
}

std::vector<coupling::EnsemblePoint> prediction_points(const std::vector<nlohmann::json>& records, coupling::Grains& grains,
                                                       std::vector<std::string>* labels) {
  std::map<std::string, std::vector<nlohmann::json>> by_point;
  bool first = true;
  for (const auto& r : records) {
    const std::string point = r.value("point", std::string());
    if (is_base_record(r) || point.empty()) continue;
    if (r.contains("observables") && r["observables"].contains("bed_settled"))
      throw InputError("prediction: record " + r.value("run_id", std::string("?")) +
                       " is a static bed (dem bed): the continuum forecasts piles");
    const auto& par = r["parameters"];
    const coupling::Grains g{number(par, "grain.diameter"), number(par, "grain.density"), number(par, "gravity.g")};
    if (first) grains = g;
    else if (g.d != grains.d || g.rho != grains.rho || g.g != grains.g)
      throw InputError("prediction: record " + r.value("run_id", std::string("?")) + " has other grains than the study's first record");
    first = false;
    by_point[point].push_back(r);
  }
  if (by_point.empty()) throw InputError("prediction: the study has no records of sweep points");
  std::vector<std::pair<std::string, coupling::EnsemblePoint>> pts;
  for (const auto& [point, rs] : by_point) {
    coupling::EnsemblePoint p;
    p.R = number(rs.front()["parameters"], "magnet.R");
    if (!std::isfinite(p.R)) throw InputError("prediction: record " + rs.front().value("run_id", std::string("?")) + " has no magnet.R");
    p.n = static_cast<int>(rs.size());
    const auto a = observable(rs, "alpha_r_deg", "alpha_r_sem_deg");
    const auto l = observable(rs, "lambda_d", "lambda_err_d");
    const auto f = observable(rs, "failure_depth_d", nullptr);
    p.alpha_deg = a.mean;
    p.alpha_err = a.sem;
    p.lambda_d = l.mean;
    p.lambda_err = l.sem;
    p.failure_d = f.mean;
    // One realisation with a failure depth has no spread: its error is unknown, not zero.
    p.failure_err = f.n >= 2 ? f.sem : NAN;
    if (number(rs.front()["parameters"], "sim.dimension") == 3) {
      p.wall_gap_d = number(rs.front()["parameters"], "container.width") / grains.d;
      p.wall_friction = number(rs.front()["parameters"], "walls.mu");
      p.wall_pull_Fv = observable(rs, "wall_attraction_Fa_Fv", nullptr).mean;
      // The wall layer's packing (normalised by the zero-field point's below, once every point is read).
      p.wall_contact_surface = wall_bins_mean(rs, "profile3d_volume_fraction_surface");
      p.wall_contact_bulk = wall_bins_mean(rs, "profile3d_volume_fraction_bulk");
      if (!(p.wall_gap_d > 0) || !std::isfinite(p.wall_friction))
        throw InputError("prediction: 3D record " + rs.front().value("run_id", std::string("?")) +
                         " lacks container.width or walls.mu");
    }
    p.H_d = observable(rs, "pile_height_d", nullptr).mean;
    p.phi = observable(rs, "solid_fraction", nullptr).mean;
    p.depth_d = profile(rs.front(), "depth_d");
    mean_profile(rs, "speed_m_s", "speed_sem_m_s", p.speed, &p.speed_err);
    if (p.R > 0) {
      p.height_norm = profile(rs.front(), "height_norm");
      std::vector<double> fnet;
      mean_profile(rs, "F_net_Fv", nullptr, fnet, nullptr);
      for (double v : fnet) p.kappa.push_back(-v);  // kappa = -F_net / F_v: negative where contacts repel (coupling/kappa_probe.hpp)
      if (p.kappa.size() != p.height_norm.size()) { p.kappa.clear(); p.height_norm.clear(); }
    }
    pts.emplace_back(point, std::move(p));
  }
  std::stable_sort(pts.begin(), pts.end(), [](const auto& a, const auto& b) { return a.second.R < b.second.R; });
  // The wall contacts left: each point's wall-layer packing against the zero-field point's.
  const auto zero = std::find_if(pts.begin(), pts.end(), [](const auto& q) { return q.second.R == 0; });
  for (auto& [label, p] : pts) {
    const bool ref = zero != pts.end() && zero->second.wall_contact_surface > 0 && zero->second.wall_contact_bulk > 0;
    p.wall_contact_surface = ref ? p.wall_contact_surface / zero->second.wall_contact_surface : NAN;
    p.wall_contact_bulk = ref ? p.wall_contact_bulk / zero->second.wall_contact_bulk : NAN;
  }
  // The drop from the zero-field point per base pile, where the runs continue the same piles (studies/contrast.hpp).
  if (zero != pts.end()) {
    auto runs_of = [&](const std::string& label) {
      std::vector<PileRun> v;
      for (const auto& r : by_point.at(label)) v.push_back({number(r["observables"], "alpha_r_deg"), number(r["observables"], "alpha_r_sem_deg"), pile_of(r)});
      return v;
    };
    const auto z = runs_of(zero->first);
    for (auto& [label, p] : pts) {
      if (p.R == 0) continue;
      const auto m = matched_difference(z, runs_of(label));
      if (m.stat.n == 0) continue;
      p.drop_from_zero_deg = m.stat.mean;
      p.drop_from_zero_err = m.stat.sem;
    }
  }
  std::vector<coupling::EnsemblePoint> out;
  for (auto& [label, p] : pts) {
    if (labels) labels->push_back(label);
    out.push_back(std::move(p));
  }
  return out;
}

bool is_base_record(const nlohmann::json& r) {
  const auto it = r.find("protocol");
  return r.value("point", std::string()) == "base" || (it != r.end() && it->is_object() && it->contains("base_of_realisation"));
}

std::vector<std::pair<std::string, std::vector<nlohmann::json>>> prediction_groups(const std::vector<nlohmann::json>& records) {
  std::map<std::string, std::vector<nlohmann::json>, NaturalLess> by;  // numbers in the labels compared as numbers
  for (const auto& r : records) {
    if (is_base_record(r)) continue;
    std::string label;
    const auto it = r.find("swept");
    if (it != r.end() && it->is_object())
      for (const auto& [k, v] : it->items()) {
        if (k == "magnet.R") continue;
        label += (label.empty() ? "" : ", ") + k + " = " + json_text(v);
      }
    by[label].push_back(r);
  }
  return {by.begin(), by.end()};
}

namespace {

nlohmann::json one_report(const StudySpec& spec, const std::vector<nlohmann::json>& records, const coupling::PredictOptions& opts,
                          const std::string& zero_field_study, const std::vector<nlohmann::json>& zero_field_records) {
  coupling::Grains grains;
  const auto pts = prediction_points(records, grains);
  std::vector<coupling::EnsemblePoint> zf;
  std::vector<std::string> zl;
  // The zero-field study's R = 0 piles are the conditions (a study that sweeps R too, fig4_15_16 over L, gives
  // its R = 0 points).
  std::vector<nlohmann::json> zero_records;
  for (const auto& r : zero_field_records)
    if (r.contains("parameters") && number(r["parameters"], "magnet.R") == 0) zero_records.push_back(r);
  if (!zero_field_records.empty() && zero_records.empty())
    throw InputError("prediction: study " + zero_field_study + " has no magnet.R = 0 record to calibrate from");
  if (!zero_records.empty()) {
    coupling::Grains zg;
    zf = prediction_points(zero_records, zg, &zl);
    if (zg.d != grains.d || zg.rho != grains.rho || zg.g != grains.g)
      throw InputError("prediction: study " + zero_field_study + " has other grains than " + spec.name);
    for (auto& l : zl) l = zero_field_study + " " + l;
  }
  const auto pred = coupling::predict(pts, grains, opts, zf, zl);
  nlohmann::json out = coupling::to_json(pred);
  out["study"] = spec.name;
  out["zero_field_study"] = zero_field_study;
  out["ablation"] = coupling::ablation(pts, grains, opts, zf, zl);
  out["markdown"] = coupling::prediction_markdown(pred);
  out["calibration_markdown"] = coupling::calibration_markdown(pred);
  out["ablation_markdown"] = coupling::ablation_markdown(out["ablation"]);
  return out;
}

std::string one_markdown(const nlohmann::json& r) {
  return r["markdown"].get<std::string>() + "\nAblation (each row recalibrated at R = 0):\n\n" + r["ablation_markdown"].get<std::string>();
}

}  // namespace

nlohmann::json prediction_report(const StudySpec& spec, const std::vector<nlohmann::json>& records,
                                 const coupling::PredictOptions& opts, const std::string& zero_field_study,
                                 const std::vector<nlohmann::json>& zero_field_records) {
  const auto groups = prediction_groups(records);
  if (groups.size() == 1 && groups.front().first.empty())
    return one_report(spec, groups.front().second, opts, zero_field_study, zero_field_records);
  if (!zero_field_records.empty())
    throw InputError("prediction: study " + spec.name + " sweeps more than magnet.R; zero-field piles of " + zero_field_study +
                     " calibrate a single R sweep");
  // One R sweep per value of the other swept keys (a 3D study: per width and wall friction), each calibrated
  // at its own R = 0; a group that cannot be predicted (no R = 0 or no R > 0 point yet) says why.
  nlohmann::json out = {{"study", spec.name}, {"groups", nlohmann::json::array()}};
  for (const auto& [label, recs] : groups) {
    nlohmann::json g;
    try {
      g = one_report(spec, recs, opts, "", {});
    } catch (const InputError& e) {
      g = {{"error", e.what()}};
    }
    g["group"] = label;
    out["groups"].push_back(std::move(g));
  }
  return out;
}

std::string prediction_report_markdown(const nlohmann::json& r) {
  if (!r.contains("groups")) return one_markdown(r);
  std::string md;
  for (const auto& g : r["groups"]) {
    md += "**" + g["group"].get<std::string>() + "**\n\n";
    md += g.contains("error") ? "Not predicted: " + g["error"].get<std::string>() + ".\n\n" : one_markdown(g) + "\n";
  }
  return md;
}

std::vector<nlohmann::json> records_of_runs(const std::vector<std::string>& files) {
  std::vector<nlohmann::json> out;
  for (const auto& f : files) {
    nlohmann::json rec = coupling::summarize_dem_run(f);  // InputError for a file that is not a dem.run
    rec["parameters"] = parameter_values(nlohmann::json::parse(H5Reader(f).attr_string("/parameters", "json")));
    const double R = number(rec["parameters"], "magnet.R");
    char b[32];
    std::snprintf(b, sizeof b, "R=%.17g", R);
    rec["point"] = b;
    rec["run_id"] = f;
    out.push_back(std::move(rec));
  }
  return out;
}

nlohmann::json forecast_of_runs(const std::vector<std::string>& files, const coupling::PredictOptions& opts) {
  const auto recs = records_of_runs(files);
  for (const auto& r : recs)
    if (number(r["parameters"], "sim.dimension") != 2)
      return {{"error", "the continuum's forecast is of 2D sweeps; " + r["run_id"].get<std::string>() + " is a 3D run"}};
  try {
    coupling::Grains grains;
    const auto pred = coupling::predict(prediction_points(recs, grains), grains, opts);
    auto j = coupling::to_json(pred);
    j["markdown"] = coupling::prediction_markdown(pred);
    return j;
  } catch (const InputError& e) {
    return {{"error", e.what()}};
  }
}

}  // namespace magpile::studies
