#include "studies/campaign_beside.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include "core/errors.hpp"
#include "core/json_number.hpp"
#include "slipmodel/ensemble.hpp"
#include "studies/ensemble_table.hpp"

namespace magpile::studies {
namespace {

double margin_of(const std::string& observable) {
  for (const auto& m : kCampaignMargins)
    if (observable == m.observable) return m.margin;
  return NAN;
}

double number(const nlohmann::json& v) { return v.is_number() ? v.get<double>() : NAN; }

const nlohmann::json* point_at(const nlohmann::json& et, double x) {
  for (const auto& p : et["points"])
    if (number(p["x"]) == x) return &p;
  return nullptr;
}

// The thesis's value of an observable at x from the quick study's [compare] "mean" entries, if any.
std::pair<double, double> thesis_at(const StudySpec& s, const std::string& observable, double x) {
  for (const auto& c : s.compare)
    if (c.kind == "mean" && c.column.substr(0, c.column.find('#')) == observable && x >= c.x_min && x <= c.x_max)
      return {c.expected, c.tolerance};
  return {NAN, NAN};
}

nlohmann::json row(const std::string& what, double q, double qe, std::size_t qn, double c, double ce, std::size_t cn,
                   std::pair<double, double> thesis, double margin) {
  const double diff = q - c, err = std::hypot(qe, ce);
  nlohmann::json r{{"quantity", what}, {"quick", json_number(q)}, {"quick_error", json_number(qe)}, {"quick_n", qn}, {"campaign", json_number(c)},
                   {"campaign_error", json_number(ce)}, {"campaign_n", cn}, {"thesis", json_number(thesis.first)}, {"thesis_tolerance", json_number(thesis.second)},
                   {"difference", json_number(diff)}, {"difference_error", json_number(err)}, {"margin", margin}};
  r["verdict"] = !std::isfinite(c) ? std::string("no campaign value yet")
                 : qn < 2 || cn < 2 ? std::string("inconclusive (one realisation)")
                                    : slip::verdict(diff, err, 0.0, margin);
  return r;
}

}  // namespace

nlohmann::json campaign_beside(const StudySpec& quick, const nlohmann::json& quick_et, const StudySpec& campaign,
                               const nlohmann::json& campaign_et) {
  nlohmann::json rows = nlohmann::json::array();
  for (const auto& p : quick_et["points"]) {
    const double x = number(p["x"]);
    if (!std::isfinite(x)) continue;  // the base piles
    const auto* cp = point_at(campaign_et, x);
    for (const char* obs : {"alpha_r_deg", "alpha_r_full_deg", "lambda_d", "lambda_vx_d"}) {
      const auto& q = p["observables"][obs];
      const nlohmann::json none{{"mean", nullptr}, {"sem", nullptr}, {"n", 0}};
      const auto& c = cp ? (*cp)["observables"][obs] : none;
      char what[96];
      std::snprintf(what, sizeof what, "%s at %s = %g", obs, quick_et.value("x", std::string("x")).c_str(), x);
      rows.push_back(row(what, number(q["mean"]), number(q["sem"]), q.value("n", std::size_t(0)), number(c["mean"]), number(c["sem"]),
                         c.value("n", std::size_t(0)), thesis_at(quick, obs, x), margin_of(obs)));
    }
  }
  for (const auto& f : quick_et["fits"]) {
    if (f.value("kind", std::string()) != "slope") continue;
    const nlohmann::json* cf = nullptr;
    for (const auto& g : campaign_et["fits"])
      if (g.value("kind", std::string()) == "slope" && g["observable"] == f["observable"] && g["x_min"] == f["x_min"]) cf = &g;
    const std::string what = "d " + f["observable"].get<std::string>() + " / d " + f["x"].get<std::string>() + " over " +
                             f["x"].get<std::string>() + " >= " + std::to_string(int(number(f["x_min"])));
    auto r = row(what, number(f["value"]), number(f["error"]), f.value("points", std::size_t(0)), cf ? number((*cf)["value"]) : NAN,
                 cf ? number((*cf)["error"]) : NAN, cf ? (*cf).value("points", std::size_t(0)) : 0,
                 {number(f["thesis"]), number(f["tolerance"])}, margin_of("slope"));
    r["quick_reduced_chi2"] = f.value("reduced_chi2", nlohmann::json(nullptr));
    r["quick_against_thesis"] = f.value("verdict", std::string("no data"));
    if (cf) r["campaign_against_thesis"] = cf->value("verdict", std::string("no data"));
    rows.push_back(r);
  }
  return {{"study", quick.name}, {"campaign", campaign.name}, {"rows", rows},
          {"note", "the quick study continues the campaign's own base piles with other seeds: the two are not independent"}};
}

std::string campaign_beside_markdown(const nlohmann::json& b) {
  auto pm = [](const nlohmann::json& v, const nlohmann::json& e, const nlohmann::json& n) {
    if (!v.is_number()) return std::string("-");
    char s[64];
    std::snprintf(s, sizeof s, "%.2f ± %.2f (n = %d)", v.get<double>(), e.is_number() ? e.get<double>() : NAN, n.get<int>());
    return std::string(s);
  };
  std::ostringstream md;
  md << "| quantity | this study | campaign " << b["campaign"].get<std::string>() << " (results ledger) | thesis | this study - campaign |\n"
     << "|---|---|---|---|---|\n";
  for (const auto& r : b["rows"]) {
    char th[48] = "-";
    if (r["thesis"].is_number()) std::snprintf(th, sizeof th, "%.2f ± %.2f", number(r["thesis"]), number(r["thesis_tolerance"]));
    std::string quick = pm(r["quick"], r["quick_error"], r["quick_n"]);
    if (r.contains("quick_against_thesis")) {
      char chi[64];
      std::snprintf(chi, sizeof chi, ", chi^2/dof %.2f; against the thesis: %s", r["quick_reduced_chi2"].is_number() ? r["quick_reduced_chi2"].get<double>() : NAN,
                    r["quick_against_thesis"].get<std::string>().c_str());
      quick += chi;
    }
    std::string camp = r["campaign"].is_number() ? pm(r["campaign"], r["campaign_error"], r["campaign_n"]) : std::string("not yet run");
    if (r.contains("campaign_against_thesis") && r["campaign"].is_number())
      camp += "; against the thesis: " + r["campaign_against_thesis"].get<std::string>();
    char diff[96] = "-";
    if (r["difference"].is_number())
      std::snprintf(diff, sizeof diff, "%+.2f ± %.2f: %s (margin %.2f)", number(r["difference"]), number(r["difference_error"]),
                    r["verdict"].get<std::string>().c_str(), r["margin"].get<double>());
    md << "| " << r["quantity"].get<std::string>() << " | " << quick << " | " << camp << " | " << th << " | " << diff << " |\n";
  }
  md << "\n(" << b["note"].get<std::string>() << ")\n";
  return md.str();
}

nlohmann::json campaign_ensemble(const StudySpec& quick, const RunnerOptions& opts, StudySpec& campaign_out) {
  const auto file = std::filesystem::path(quick.path).parent_path() / (quick.campaign + ".toml");
  if (!std::filesystem::is_regular_file(file))
    throw InputError("study file '" + quick.path + "': [study] campaign = '" + quick.campaign + "': no study file " + file.string());
  campaign_out = load_study(file.string());
  RunnerOptions o = opts;
  o.fast = false;
  o.ledger_dir.clear();  // the campaign's own ledger: the repository's results/
  return ensemble_table(campaign_out, current_records(campaign_out, o));
}

}  // namespace magpile::studies
