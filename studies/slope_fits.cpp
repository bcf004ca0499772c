#include "studies/slope_fits.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <sstream>

#include "slipmodel/fit_line.hpp"
#include "studies/table_text.hpp"

namespace magpile::studies {

namespace {

using Selects = std::function<bool(const nlohmann::json& swept)>;

// The slope over the points `selects` admits: the weighted fit across the points' means, and each
// realisation's own slope (its points share one base pile, so their errors are correlated; the spread of
// these slopes carries that correlation).
nlohmann::json fit_over(const Comparison& cmp, const std::string& obs, const std::string& xkey, const std::vector<SlopePoint>& pts,
                        const std::vector<nlohmann::json>& records, const Selects& selects) {
  nlohmann::json f{{"observable", obs}, {"kind", "slope"}, {"x", xkey}, {"x_min", std::max(cmp.x_min, -1e300)},
                   {"thesis", json_number(cmp.expected)}, {"tolerance", cmp.tolerance}};
  std::vector<double> xs, ys, ss;
  for (const auto& p : pts) {
    if (!selects(p.swept) || !(p.x >= cmp.x_min && p.x <= cmp.x_max) || !std::isfinite(p.stat.mean) || !(p.stat.sem > 0)) continue;
    xs.push_back(p.x);
    ys.push_back(p.stat.mean);
    ss.push_back(p.stat.sem);
  }
  f["points"] = xs.size();
  double value = slip::kNaN, err = slip::kNaN;
  if (xs.size() >= 3) {
    const auto fit = slip::fit_line(xs, ys, ss);
    value = fit.slope;
    err = slip::slope_err_with_scatter(fit);
    f["fit_error"] = json_number(fit.slope_err);
    f["reduced_chi2"] = json_number(fit.reduced_chi2);
    f["p_value"] = json_number(fit.p_value);
  }
  std::map<int, std::pair<std::vector<double>, std::vector<double>>> per;
  for (const auto& r : records) {
    if (is_base_point(r.value("point", std::string()))) continue;
    const auto& sw = r.value("swept", nlohmann::json::object());
    const double x = number_in(sw, xkey);
    const double y = number_in(r.value("observables", nlohmann::json::object()), obs);
    if (!selects(sw) || !(x >= cmp.x_min && x <= cmp.x_max) || !std::isfinite(y)) continue;
    per[r.value("realisation", -1)].first.push_back(x);
    per[r.value("realisation", -1)].second.push_back(y);
  }
  std::vector<double> slopes;
  for (const auto& [k, xy] : per)
    if (xy.first.size() >= 3) slopes.push_back(slip::fit_line(xy.first, xy.second, {}, {.absolute_sigma = false}).slope);
  const auto rs = slip::ensemble(slopes);
  f["realisation_slopes"] = {{"n", rs.n}, {"mean", json_number(rs.mean)}, {"sd", json_number(rs.sd)}, {"sem", json_number(rs.sem)}};
  f["value"] = json_number(value);
  f["error"] = json_number(err);
  f["verdict"] = std::isfinite(cmp.expected) ? slip::verdict(value, err, cmp.expected, cmp.tolerance)
                 : std::isfinite(value)      ? std::string("no thesis value (a measurement beside the thesis's)")
                                             : std::string("no data");
  return f;
}

// The claimed sign of a change against its 2 sigma interval.
std::string sign_verdict(double value, double err, const std::string& trend) {
  return slip::sign_verdict(value, err, trend == "decreasing" ? -1 : 1);
}

// How the groups' slopes change with the group key (trend) and whether they follow 1/key (law).
void trend_and_law(const Comparison& cmp, nlohmann::json& out) {
  std::vector<double> g, s, e;
  for (const auto& grp : out["groups"])
    if (grp["group_value"].is_number() && grp["value"].is_number() && grp["error"].is_number() && grp["error"].get<double>() > 0) {
      g.push_back(grp["group_value"].get<double>());
      s.push_back(grp["value"].get<double>());
      e.push_back(grp["error"].get<double>());
    }
  if (!cmp.trend.empty()) {
    double v = slip::kNaN, err = slip::kNaN;
    if (g.size() >= 3) {
      const auto fit = slip::fit_line(g, s, e);
      v = fit.slope;
      err = slip::slope_err_with_scatter(fit);
    } else if (g.size() == 2) {
      v = (s[1] - s[0]) / (g[1] - g[0]);
      err = std::hypot(e[0], e[1]) / std::abs(g[1] - g[0]);
    }
    out["trend"] = {{"claim", cmp.trend}, {"groups", g.size()}, {"value", json_number(v)}, {"error", json_number(err)},
                    {"verdict", sign_verdict(v, err, cmp.trend)}};
  }
  if (cmp.law == "inverse") {
    nlohmann::json law{{"law", "inverse"}, {"groups", g.size()}};
    if (std::any_of(g.begin(), g.end(), [](double x) { return !(x > 0); })) {
      law["verdict"] = "no data (the 1/" + cmp.group + " law needs its values above zero)";
    } else if (g.size() >= 2) {
      std::vector<double> inv, one(g.size(), 1.0);
      for (double x : g) inv.push_back(1.0 / x);
      const auto li = slip::fit_scale(inv, s, e);
      const auto lc = slip::fit_scale(one, s, e);
      law["scale"] = json_number(li.scale);
      law["scale_error"] = json_number(li.scale_err);
      law["reduced_chi2"] = json_number(li.reduced_chi2);
      law["p_value"] = json_number(li.p_value);
      law["constant"] = {{"value", json_number(lc.scale)}, {"error", json_number(lc.scale_err)}, {"reduced_chi2", json_number(lc.reduced_chi2)}, {"p_value", json_number(lc.p_value)}};
      law["verdict"] = li.p_value < 0.05 ? "differs" : lc.p_value < 0.05 ? "agrees" : "inconclusive";
    } else {
      law["verdict"] = "no data";
    }
    out["law"] = law;
  }
}

}  // namespace

std::vector<nlohmann::json> group_values(const std::vector<SlopePoint>& pts, const std::string& key) {
  std::vector<nlohmann::json> values;
  for (const auto& p : pts)
    if (p.swept.contains(key) && std::find(values.begin(), values.end(), p.swept[key]) == values.end()) values.push_back(p.swept[key]);
  std::sort(values.begin(), values.end(), [](const nlohmann::json& a, const nlohmann::json& b) {
    return a.is_number() && b.is_number() ? a.get<double>() < b.get<double>() : a.dump() < b.dump();
  });
  return values;
}

nlohmann::json slope_comparison(const Comparison& cmp, const std::string& obs, const std::string& xkey,
                                const std::vector<SlopePoint>& pts, const std::vector<nlohmann::json>& records) {
  if (cmp.group.empty()) return fit_over(cmp, obs, xkey, pts, records, [](const nlohmann::json&) { return true; });
  const auto values = group_values(pts, cmp.group);
  nlohmann::json out{{"observable", obs}, {"kind", "group_slope"}, {"x", xkey}, {"x_min", std::max(cmp.x_min, -1e300)},
                     {"group", cmp.group}, {"thesis", json_number(cmp.expected)}, {"tolerance", cmp.tolerance}, {"groups", nlohmann::json::array()}};
  for (const auto& v : values) {
    auto f = fit_over(cmp, obs, xkey, pts, records, [&](const nlohmann::json& sw) { return sw.contains(cmp.group) && sw[cmp.group] == v; });
    f["group_value"] = v;
    out["groups"].push_back(f);
  }
  trend_and_law(cmp, out);
  return out;
}

std::string group_slope_markdown(const nlohmann::json& f) {
  std::ostringstream md;
  const std::string group = f["group"].get<std::string>();
  md << "| slope of " << f["observable"].get<std::string>() << " against " << f["x"].get<std::string>() << " (>= " << fmt(f["x_min"], 0)
     << ") at " << group << " | points | magpile | chi^2/dof | realisations' own slopes | thesis | tolerance | verdict |\n"
     << "|---|---|---|---|---|---|---|---|\n";
  for (const auto& g : f["groups"]) {
    const auto& rs = g["realisation_slopes"];
    md << "| " << json_text(g["group_value"]) << " | " << g["points"] << " | " << fmt(g["value"], 3) << " ± " << fmt(g["error"], 3) << " | "
       << fmt(g.value("reduced_chi2", nlohmann::json()), 2) << " | " << fmt(rs["mean"], 3) << " ± " << fmt(rs["sem"], 3) << " (n = " << rs["n"]
       << ") | " << fmt(g["thesis"], 2) << " | " << (g["thesis"].is_number() ? fmt(g["tolerance"], 2) : std::string("-")) << " | " << g["verdict"].get<std::string>() << " |\n";
  }
  if (f.contains("trend")) {
    const auto& t = f["trend"];
    md << "| the slope's change per unit " << group << " (claim: " << t["claim"].get<std::string>() << ") | " << t["groups"] << " groups | "
       << fmt(t["value"], 3) << " ± " << fmt(t["error"], 3) << " | - | - | " << t["claim"].get<std::string>() << " | - | "
       << t["verdict"].get<std::string>() << " |\n";
  }
  if (f.contains("law")) {
    const auto& l = f["law"];
    const auto c = l.value("constant", nlohmann::json::object());
    md << "| slope = A / " << group << " (against a constant: " << fmt(c.value("value", nlohmann::json()), 3) << ", chi^2/dof "
       << fmt(c.value("reduced_chi2", nlohmann::json()), 2) << ", p " << fmt(c.value("p_value", nlohmann::json()), 3) << ") | " << l["groups"]
       << " groups | A = " << fmt(l.value("scale", nlohmann::json()), 5) << " ± " << fmt(l.value("scale_error", nlohmann::json()), 5)
       << " | " << fmt(l.value("reduced_chi2", nlohmann::json()), 2) << " (p " << fmt(l.value("p_value", nlohmann::json()), 3)
       << ") | - | 1/" << group << " | - | " << l["verdict"].get<std::string>() << " |\n";
  }
  return md.str();
}

}  // namespace magpile::studies
