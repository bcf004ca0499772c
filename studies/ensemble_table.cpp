#include "studies/ensemble_table.hpp"

#include <cmath>
#include <cstdio>
#include <map>
#include <sstream>

#include "core/errors.hpp"
#include "core/json_number.hpp"
#include "slipmodel/ensemble.hpp"
#include "studies/contrast.hpp"
#include "studies/minimum_fits.hpp"
#include "studies/slope_fits.hpp"
#include "studies/table_text.hpp"

namespace magpile::studies {

const std::vector<ObservableColumn>& ensemble_columns() {
  static const std::vector<ObservableColumn> c = {
      {"alpha_r_deg", "alpha_r_sem_deg", "deg", "angle of repose (MSER-truncated mean of alpha(t))"},
      {"alpha_r_full_deg", "alpha_r_full_sem_deg", "deg",
       "angle of repose by the surface fit over the whole container (the thesis's literal definition), same samples"},
      {"roughness_d", "roughness_sem_d", "d", "rms distance of the surface grains from the surface line"},
      // lambda's within-run error: the block bootstrap over time where the run wrote time blocks, else the fit's
      {"lambda_d", "lambda_boot_err_d|lambda_err_d", "d", "decay length of v(z) at L/4 (exp fit over 0-0.8 H)"},
      {"lambda_vx_d", "lambda_vx_boot_err_d|lambda_vx_err_d", "d", "decay length of the horizontal velocity v_x(z) at L/4 (the quantity of Fig 4.13), same fit"},
      {"failure_depth_d", "", "d", "depth where v first falls to 0.1 v(0)"},
      {"F_total_bulk_Fv", "", "F_v", "dipole force per grain, bulk 0.2-0.8 H (Fig 4.12)"},
      {"F_net_bulk_Fv", "", "F_v", "dipole force per contact, bulk 0.2-0.8 H (Fig 4.12)"},
      {"pile_height_d", "", "d", "pile height at L/4"},
      {"solid_fraction", "", "1", "solid fraction at L/4"},
      {"grains", "", "1", "grains in the final pile"},
      {"avalanche_rate_hz", "avalanche_rate_err_hz", "1/s", "kinetic-energy avalanche events started per second over alpha_r's window"},
      {"avalanche_duration_s", "avalanche_duration_err_s", "s", "mean kinetic-energy event duration"},
      {"slope_drop_rate_hz", "slope_drop_rate_err_hz", "1/s", "drops of alpha(t) per second over alpha_r's window (slipmodel/slope_drops.hpp)"},
      {"slope_drop_deg", "slope_drop_err_deg", "deg", "mean drop of alpha(t), alpha_max - alpha_min"},
      {"slope_drop_duration_s", "slope_drop_duration_err_s", "s", "mean time from a maximum of alpha(t) to the minimum after it"},
      {"avalanche_mass_grains", "avalanche_mass_err_grains", "grains", "mean mass moved per avalanche, in mean grains"},
      {"avalanche_depth_d", "avalanche_depth_err_d", "d", "mean depth reached by the moved grains"},
      {"wall_attraction_Fa_Fv", "wall_attraction_sem_Fv", "F_v",
       "3D: transverse magnetic force F_a on the grains touching the front and back walls, positive towards the bulk (Figs 4.27-4.29)"},
      {"wall_attraction_Fa_mg", "wall_attraction_sem_mg", "m g", "3D static bed: F_a in units of the grain weight (Figs 4.22-4.23)"},
      {"wall_normal_Fw_mg", "wall_normal_sem_mg", "m g", "3D static bed: normal force of a wall-touching grain on the wall (Figs 4.22-4.23)"},
      {"wall_sum_mg", "wall_sum_sem_mg", "m g", "3D static bed: F_a + F_w (Fig 4.22: roughly constant at W = 3 d)"},
  };
  return c;
}

namespace {

double get(const nlohmann::json& obj, const std::string& key) {
  if (const auto bar = key.find('|'); bar != std::string::npos) {
    const double first = get(obj, key.substr(0, bar));
    return std::isfinite(first) || obj.contains(key.substr(0, bar)) ? first : get(obj, key.substr(bar + 1));
  }
  if (!obj.contains(key) || !obj[key].is_number()) return NAN;
  return obj[key].get<double>();
}

nlohmann::json stat_json(const slip::EnsembleStat& e) {
  return {{"n", e.n}, {"mean", json_number(e.mean)}, {"sd", json_number(e.sd)}, {"sem", json_number(e.sem)}, {"sem_between", json_number(e.sem_between)}, {"within_sem", json_number(e.within_sem)},
          {"dominant", e.dominant}};
}

// The realisations' mean profiles of a point, bin by bin, with the sem over realisations (the figures of
// profiles against height, Figs 4.10 and 4.12, draw them). A profile whose bins differ between records (another
// binning) is left out rather than averaged across unlike bins.
nlohmann::json mean_profiles(const std::vector<const nlohmann::json*>& recs) {
  nlohmann::json out = nlohmann::json::object();
  if (recs.empty() || !recs.front()->contains("profiles")) return out;
  for (const auto& [key, first] : (*recs.front())["profiles"].items()) {
    if (!first.is_array() || first.empty()) continue;
    bool same = true;
    for (const auto* r : recs) {
      const auto& pr = r->value("profiles", nlohmann::json::object());
      same = same && pr.contains(key) && pr[key].is_array() && pr[key].size() == first.size();
    }
    if (!same) continue;
    nlohmann::json mean = nlohmann::json::array(), sem = nlohmann::json::array();
    for (std::size_t i = 0; i < first.size(); ++i) {
      std::vector<double> v;
      for (const auto* r : recs)
        if (const auto& x = (*r)["profiles"][key][i]; x.is_number()) v.push_back(x.get<double>());
      const auto st = slip::ensemble(v);
      mean.push_back(json_number(st.mean));
      sem.push_back(json_number(st.sem));
    }
    out[key] = {{"mean", mean}, {"sem", sem}};
  }
  return out;
}

std::string x_key_of(const StudySpec& spec) {
  if (!spec.x.empty()) return spec.x;
  return spec.sweep.empty() ? std::string() : spec.sweep.front().first;
}

}  // namespace

nlohmann::json ensemble_table(const StudySpec& spec, const std::vector<nlohmann::json>& records) {
  const std::string xkey = x_key_of(spec);
  // point -> records
  std::map<std::string, std::vector<const nlohmann::json*>, NaturalLess> by_point;  // the table's rows in reading order
  for (const auto& r : records) by_point[r.value("point", std::string("?"))].push_back(&r);
  nlohmann::json points = nlohmann::json::array();
  struct Pt {
    double x;
    std::map<std::string, slip::EnsembleStat> s;
    nlohmann::json swept = nlohmann::json::object();
    const nlohmann::json* params = nullptr;  // the first record's resolved parameters (what [compare] select reads)
  };
  std::vector<std::pair<std::string, Pt>> pts;
  for (const auto& [point, recs] : by_point) {
    nlohmann::json pj{{"point", point}, {"realisations", recs.size()}};
    static const nlohmann::json none = nlohmann::json::object();
    Pt pt{NAN, {}, nlohmann::json::object(), recs.front()->contains("parameters") ? &(*recs.front())["parameters"] : &none};
    if (!is_base_point(point) && !recs.empty() && recs.front()->contains("swept")) {
      const auto& sw = (*recs.front())["swept"];
      pj["swept"] = sw;
      pt.swept = sw;
      if (!xkey.empty() && sw.contains(xkey) && sw[xkey].is_number()) pt.x = sw[xkey].get<double>();
    }
    pj["x"] = json_number(pt.x);
    nlohmann::json obs;
    double cpu = 0;
    int ncpu = 0;
    for (const auto& col : ensemble_columns()) {
      std::vector<double> v, e;
      for (const auto* r : recs) {
        const auto& o = (*r)["observables"];
        v.push_back(get(o, col.name));
        e.push_back(col.within_err[0] ? get(o, col.within_err) : NAN);
      }
      const auto st = slip::ensemble(v, col.within_err[0] ? e : std::vector<double>{});
      pt.s[col.name] = st;
      obs[col.name] = stat_json(st);
      nlohmann::json each = nlohmann::json::array();
      for (double x : v) each.push_back(json_number(x));
      obs[col.name]["values"] = each;  // one per realisation (the figures draw them)
    }
    for (const auto* r : recs)
      if (const double c = get(r->value("cost", nlohmann::json::object()), "cpu_s"); std::isfinite(c)) { cpu += c; ++ncpu; }
    pj["cpu_s_mean"] = ncpu ? json_number(cpu / ncpu) : nlohmann::json(nullptr);
    pj["observables"] = obs;
    pj["profiles"] = mean_profiles(recs);
    points.push_back(pj);
    if (!is_base_point(point)) pts.emplace_back(point, pt);
  }
  std::sort(pts.begin(), pts.end(), [](const auto& a, const auto& b) { return a.second.x < b.second.x; });

  nlohmann::json fits = nlohmann::json::array();
  for (const auto& cmp : spec.compare) {
    // "name" or "name#tag" (several comparisons of one observable, e.g. lambda_d#R0).
    const std::string obs = cmp.column.substr(0, cmp.column.find('#'));
    bool known = false;
    for (const auto& c : ensemble_columns()) known = known || obs == c.name;
    if (!known) continue;  // a per-file column of the older aggregate
    if (cmp.kind == "mean") {
      // Each point inside [x_min, x_max]: its ensemble mean against the thesis's value.
      for (const auto& [id, p] : pts) {
        if (!(p.x >= cmp.x_min && p.x <= cmp.x_max) || (!cmp.select.empty() && !selection_matches(*p.params, cmp.select))) continue;
        const auto& st = p.s.at(obs);
        fits.push_back({{"observable", obs}, {"kind", "mean"}, {"figure", cmp.figure}, {"point", id}, {"x", xkey}, {"x_min", p.x}, {"thesis", json_number(cmp.expected)},
                        {"tolerance", cmp.tolerance}, {"value", json_number(st.mean)}, {"error", json_number(st.sem)}, {"points", st.n},
                        {"verdict", st.n == 0  ? std::string("no data")
                                   : st.n < 2 ? std::string("inconclusive (one realisation: no pile-to-pile scatter)")
                                   : cmp.sign.empty() ? slip::verdict(st.mean, st.sem, cmp.expected, cmp.tolerance)
                                                      : slip::sign_verdict(st.mean, st.sem, cmp.sign == "negative" ? -1 : 1)}});
        if (!cmp.sign.empty()) fits.back()["claim"] = cmp.sign;
      }
      continue;
    }
    if (cmp.kind != "slope" && cmp.kind != "minimum") continue;
    // [compare] select: only the points (and their records) with those parameter values.
    std::vector<SlopePoint> sp;
    for (const auto& [id, p] : pts)
      if (cmp.select.empty() || selection_matches(*p.params, cmp.select)) sp.push_back({p.x, p.swept, p.s.at(obs)});
    std::vector<nlohmann::json> chosen;
    for (const auto& r : records)
      if (cmp.select.empty() || selection_matches(r.value("parameters", nlohmann::json::object()), cmp.select)) chosen.push_back(r);
    auto f = cmp.kind == "minimum" ? minimum_comparison(cmp, obs, xkey, sp, chosen) : slope_comparison(cmp, obs, xkey, sp, chosen);
    f["figure"] = cmp.figure;
    if (!cmp.select.empty()) {
      f["select"] = nlohmann::json::object();
      for (const auto& [k, v] : cmp.select) f["select"][k] = v;
    }
    fits.push_back(f);
  }
  // The grain diameter all records share (the figures give lengths in grain diameters); null where they differ.
  double d = NAN;
  bool one_d = true;
  for (const auto& r : records) {
    const double di = number_in(r.value("parameters", nlohmann::json::object()), "grain.diameter");
    if (!std::isfinite(di)) continue;
    if (!std::isfinite(d)) d = di;
    else if (di != d) one_d = false;
  }
  return {{"study", spec.name}, {"title", spec.title}, {"reproduces", spec.reproduces}, {"x", xkey},
          {"grain_diameter_m", json_number(one_d ? d : NAN)}, {"records", records.size()}, {"points", points}, {"fits", fits}, {"contrasts", contrast_results(spec.contrasts, records)},
          {"plot", spec.plot}};
}

std::string ensemble_markdown(const nlohmann::json& t) {
  std::ostringstream md;
  // The piles' table, where the records are piles (a study of static beds has its wall table alone).
  bool piles = false;
  for (const auto& p : t["points"]) piles = piles || p["observables"]["alpha_r_deg"]["n"].get<std::size_t>() > 0;
  if (piles) md << "| point | n | alpha_r [deg] | sd | within-run | dominant | alpha_r, whole container [deg] | roughness [d] | lambda [d] | lambda of v_x [d] | failure depth [d] | F_net bulk [F_v] | CPU per run [s] |\n"
                << "|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& p : t["points"]) {
    if (!piles) break;
    const auto& o = p["observables"];
    const auto& a = o["alpha_r_deg"];
    md << "| " << display_point(p["point"].get<std::string>()) << " | " << a["n"] << " | " << fmt(a["mean"], 2) << " ± " << fmt(a["sem"], 2) << " | "
       << fmt(a["sd"], 2) << " | " << fmt(a["within_sem"], 2) << " | " << a["dominant"].get<std::string>() << " | "
       << fmt(o["alpha_r_full_deg"]["mean"], 2) << " ± " << fmt(o["alpha_r_full_deg"]["sem"], 2) << " | "
       << fmt(o["roughness_d"]["mean"], 2) << " ± " << fmt(o["roughness_d"]["sem"], 2) << " | " << fmt(o["lambda_d"]["mean"], 2) << " ± "
       << fmt(o["lambda_d"]["sem"], 2) << " | " << fmt(o["lambda_vx_d"]["mean"], 2) << " ± " << fmt(o["lambda_vx_d"]["sem"], 2) << " | "
       << fmt(o["failure_depth_d"]["mean"], 1) << " ± " << fmt(o["failure_depth_d"]["sem"], 1) << " | "
       << fmt(o["F_net_bulk_Fv"]["mean"], 3) << " | " << fmt(p["cpu_s_mean"], 0) << " |\n";
  }
  bool ungrouped = false;
  for (const auto& f : t["fits"]) ungrouped = ungrouped || (f["kind"] != "group_slope" && f["kind"] != "minimum");
  if (ungrouped) {
    md << "\n| comparison | over | magpile | chi^2/dof | realisations' own slopes | thesis | tolerance | verdict |\n|---|---|---|---|---|---|---|---|\n";
    for (const auto& f : t["fits"]) {
      if (f.value("kind", std::string()) == "group_slope" || f.value("kind", std::string()) == "minimum") continue;  // tables of their own, below
      if (f.value("kind", std::string()) == "mean") {
        md << "| " << f["observable"].get<std::string>() << " at " << display_point(f["point"].get<std::string>()) << " | - | " << fmt(f["value"], 3) << " ± "
           << fmt(f["error"], 3) << " | - | (n = " << f["points"] << ") | " << (f.contains("claim") ? f["claim"].get<std::string>() : fmt(f["thesis"], 2))
           << " | " << fmt(f["tolerance"], 2) << " | "
           << f["verdict"].get<std::string>() << " |\n";
        continue;
      }
      const auto& rs = f["realisation_slopes"];
      md << "| " << f["observable"].get<std::string>() << " | " << f["x"].get<std::string>() << " >= " << fmt(f["x_min"], 0) << " | "
         << fmt(f["value"], 3) << " ± " << fmt(f["error"], 3) << " | " << fmt(f["reduced_chi2"], 2) << " | " << fmt(rs["mean"], 3) << " ± "
         << fmt(rs["sem"], 3) << " (n = " << rs["n"] << ") | " << fmt(f["thesis"], 2) << " | " << fmt(f["tolerance"], 2) << " | "
         << f["verdict"].get<std::string>() << " |\n";
    }
  }
  for (const auto& f : t["fits"])
    if (f.value("kind", std::string()) == "group_slope") md << "\n" << group_slope_markdown(f);
    else if (f.value("kind", std::string()) == "minimum") md << "\n" << minimum_markdown(f);
  // The avalanches, where the records carry them: the kinetic-energy events (coupling/avalanche_stats.hpp) and
  // the drops of the slope angle (slipmodel/slope_drops.hpp; records made since they were added).
  auto has = [&](const nlohmann::json& p, const char* key) { return p["observables"][key]["n"].get<std::size_t>() > 0; };
  bool avalanches = false;
  for (const auto& p : t["points"]) avalanches = avalanches || has(p, "avalanche_rate_hz") || has(p, "slope_drop_rate_hz");
  if (avalanches) {
    md << "\n| point | n | kinetic-energy events per s | duration [s] | mass moved [grains] | depth reached [d] | slope drops per s | "
          "drop [deg] | drop duration [s] |\n|---|---|---|---|---|---|---|---|---|\n";
    auto pm = [](const nlohmann::json& o, int digits) { return fmt(o["mean"], digits) + " ± " + fmt(o["sem"], digits); };
    for (const auto& p : t["points"]) {
      if (!has(p, "avalanche_rate_hz") && !has(p, "slope_drop_rate_hz")) continue;
      const auto& o = p["observables"];
      md << "| " << display_point(p["point"].get<std::string>()) << " | " << std::max(o["avalanche_rate_hz"]["n"].get<std::size_t>(), o["slope_drop_rate_hz"]["n"].get<std::size_t>())
         << " | " << pm(o["avalanche_rate_hz"], 2) << " | " << pm(o["avalanche_duration_s"], 3) << " | " << pm(o["avalanche_mass_grains"], 0) << " | "
         << pm(o["avalanche_depth_d"], 1) << " | " << pm(o["slope_drop_rate_hz"], 2) << " | " << pm(o["slope_drop_deg"], 2) << " | "
         << pm(o["slope_drop_duration_s"], 3) << " |\n";
    }
  }
  // The 3D piles' wall forces (particles/observables_3d.hpp), where the records carry them.
  bool walls = false;
  for (const auto& p : t["points"]) walls = walls || p["observables"]["wall_attraction_Fa_Fv"]["n"].get<std::size_t>() > 0;
  if (walls) {
    md << "\n| point | n | F_a/F_v at the walls (towards the bulk +) | sd | F_a/(m g) | F_w/(m g) | (F_a + F_w)/(m g) |\n"
       << "|---|---|---|---|---|---|---|\n";
    auto pm = [](const nlohmann::json& o) { return fmt(o["mean"], 3) + " ± " + fmt(o["sem"], 3); };
    for (const auto& p : t["points"]) {
      const auto& ob = p["observables"];
      const auto& o = ob["wall_attraction_Fa_Fv"];
      if (o["n"].get<std::size_t>() == 0) continue;
      md << "| " << display_point(p["point"].get<std::string>()) << " | " << o["n"] << " | " << pm(o) << " | " << fmt(o["sd"], 3) << " | "
         << pm(ob["wall_attraction_Fa_mg"]) << " | " << pm(ob["wall_normal_Fw_mg"]) << " | " << pm(ob["wall_sum_mg"]) << " |\n";
    }
  }
  if (t.contains("contrasts") && !t["contrasts"].empty()) md << "\n" << contrast_markdown(t["contrasts"]);
  return md.str();
}

}  // namespace magpile::studies
