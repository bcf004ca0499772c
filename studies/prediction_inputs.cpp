#include "studies/prediction_inputs.hpp"

#include <cmath>
#include <map>

#include "core/errors.hpp"
#include "slipmodel/ensemble.hpp"

namespace magpile::studies {

namespace {

double number(const nlohmann::json& j, const char* key) {
  const auto it = j.find(key);
  return it != j.end() && it->is_number() ? it->get<double>() : NAN;
}

std::vector<double> profile(const nlohmann::json& r, const char* key) {
  std::vector<double> v;
  const auto& p = r["profiles"];
  if (!p.contains(key)) return v;
  for (const auto& x : p[key]) v.push_back(x.is_number() ? x.get<double>() : NAN);
  return v;
}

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

slip::EnsembleStat observable(const std::vector<nlohmann::json>& rs, const char* key, const char* err_key) {
  std::vector<double> v, s;
  for (const auto& r : rs) {
    v.push_back(number(r["observables"], key));
    s.push_back(err_key ? number(r["observables"], err_key) : NAN);
  }
  return slip::ensemble(v, err_key ? s : std::vector<double>{});
}

}  // namespace

std::vector<coupling::EnsemblePoint> prediction_points(const std::vector<nlohmann::json>& records, coupling::Grains& grains) {
  std::map<double, std::vector<nlohmann::json>> by_R;
  bool first = true;
  for (const auto& r : records) {
    if (r.value("point", std::string()) == "base") continue;
    const auto& sw = r["swept"];
    if (!sw.contains("magnet.R")) continue;
    const auto& par = r["parameters"];
    const coupling::Grains g{number(par, "grain.diameter"), number(par, "grain.density"), number(par, "gravity.g")};
    if (first) grains = g;
    else if (g.d != grains.d || g.rho != grains.rho || g.g != grains.g)
      throw InputError("prediction: record " + r.value("run_id", std::string("?")) + " has other grains than the study's first record");
    first = false;
    by_R[sw["magnet.R"].get<double>()].push_back(r);
  }
  if (by_R.empty()) throw InputError("prediction: no record of the study sweeps magnet.R");
  std::vector<coupling::EnsemblePoint> pts;
  for (const auto& [R, rs] : by_R) {
    coupling::EnsemblePoint p;
    p.R = R;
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
    p.H_d = observable(rs, "pile_height_d", nullptr).mean;
    p.phi = observable(rs, "solid_fraction", nullptr).mean;
    p.depth_d = profile(rs.front(), "depth_d");
    mean_profile(rs, "speed_m_s", "speed_sem_m_s", p.speed, &p.speed_err);
    if (R > 0) {
      p.height_norm = profile(rs.front(), "height_norm");
      std::vector<double> fnet;
      mean_profile(rs, "F_net_Fv", nullptr, fnet, nullptr);
      for (double v : fnet) p.kappa.push_back(std::fabs(v));
      if (p.kappa.size() != p.height_norm.size()) { p.kappa.clear(); p.height_norm.clear(); }
    }
    pts.push_back(std::move(p));
  }
  return pts;
}

nlohmann::json prediction_report(const StudySpec& spec, const std::vector<nlohmann::json>& records,
                                 const coupling::PredictOptions& opts) {
  coupling::Grains grains;
  const auto pts = prediction_points(records, grains);
  const auto pred = coupling::predict(pts, grains, opts);
  nlohmann::json out = coupling::to_json(pred);
  out["study"] = spec.name;
  out["ablation"] = coupling::ablation(pts, grains, opts);
  out["markdown"] = coupling::prediction_markdown(pred);
  out["ablation_markdown"] = coupling::ablation_markdown(out["ablation"]);
  return out;
}

std::string prediction_report_markdown(const nlohmann::json& r) {
  return r["markdown"].get<std::string>() + "\nAblation (each row recalibrated at R = 0):\n\n" + r["ablation_markdown"].get<std::string>();
}

}  // namespace magpile::studies
