#include "studies/definition_report.hpp"

#include <cmath>
#include <cstdio>
#include <map>
#include <sstream>

#include "core/errors.hpp"
#include "core/json_number.hpp"
#include "slipmodel/ensemble.hpp"
#include "slipmodel/fit_line.hpp"
#include "studies/ensemble_table.hpp"
#include "studies/table_text.hpp"

namespace magpile::studies {

namespace {

double number(const nlohmann::json& v) { return v.is_number() ? v.get<double>() : NAN; }

}  // namespace

nlohmann::json definition_comparison(const StudySpec& campaign, const std::vector<nlohmann::json>& crec,
                                     const std::vector<nlohmann::json>& prec) {
  const auto table = ensemble_table(campaign, crec);
  const nlohmann::json* fit = nullptr;
  for (const auto& f : table["fits"])
    if (f.value("kind", std::string()) == "slope" && f.value("observable", std::string()) == "alpha_r_deg") fit = &f;
  if (!fit) throw InputError("definition comparison: study " + campaign.name + " has no [compare] slope of alpha_r_deg");
  const double x_min = number((*fit)["x_min"]);
  // Per R, the pile-by-pile difference of the two definitions.
  std::map<double, std::vector<double>> diff;
  for (const auto& r : prec) {
    if (r.value("point", std::string()) == "base" || !r["swept"].contains("magnet.R")) continue;
    const auto& o = r["observables"];
    const double a = number(o.value("alpha_r_deg", nlohmann::json())), f = number(o.value("alpha_r_full_deg", nlohmann::json()));
    if (std::isfinite(a) && std::isfinite(f)) diff[r["swept"]["magnet.R"].get<double>()].push_back(f - a);
  }
  nlohmann::json rows = nlohmann::json::array();
  std::vector<double> x, y, s;
  for (const auto& [R, d] : diff) {
    const auto st = slip::ensemble(d);
    rows.push_back({{"R", R}, {"n", st.n}, {"mean", json_number(st.mean)}, {"sd", json_number(st.sd)}, {"sem", json_number(st.sem)}});
    if (R >= x_min && st.n >= 2 && st.sem > 0) {
      x.push_back(R);
      y.push_back(st.mean);
      s.push_back(st.sem);
    }
  }
  double dslope = NAN, dslope_err = NAN, chi2 = NAN;
  if (x.size() >= 3) {
    const auto lf = slip::fit_line(x, y, s);
    dslope = lf.slope;
    dslope_err = slip::slope_err_with_scatter(lf);
    chi2 = lf.reduced_chi2;
  } else if (x.size() == 2) {  // two points: their slope, no chi^2
    dslope = (y[1] - y[0]) / (x[1] - x[0]);
    dslope_err = std::hypot(s[0], s[1]) / (x[1] - x[0]);
  }
  const double cs = number((*fit)["value"]), ce = number((*fit)["error"]);
  const double sum = cs + dslope, err = std::hypot(ce, dslope_err);
  const double thesis = number((*fit)["thesis"]), tol = number((*fit)["tolerance"]);
  return {{"campaign", campaign.name}, {"x_min", x_min}, {"differences", rows},
          {"difference_slope", json_number(dslope)}, {"difference_slope_err", json_number(dslope_err)}, {"difference_reduced_chi2", json_number(chi2)},
          {"campaign_slope", json_number(cs)}, {"campaign_slope_err", json_number(ce)},
          {"thesis_definition_slope", json_number(sum)}, {"thesis_definition_slope_err", json_number(err)},
          {"thesis", json_number(thesis)}, {"tolerance", json_number(tol)},
          {"verdict", slip::verdict(sum, err, thesis, tol)},
          {"campaign_verdict", (*fit).value("verdict", std::string("no data"))}};
}

std::string definition_markdown(const nlohmann::json& c) {
  std::ostringstream md;
  md << "| R | piles | alpha_r (whole container) - alpha_r (magpile's) [deg] | sd |\n|---|---|---|---|\n";
  for (const auto& r : c["differences"])
    md << "| " << fmt(r["R"], 0) << " | " << r["n"] << " | " << fmt(r["mean"], 2) << " ± " << fmt(r["sem"], 2) << " | " << fmt(r["sd"], 2)
       << " |\n";
  md << "\n| d alpha_r/dR over R >= " << fmt(c["x_min"], 0) << " | value [deg] | thesis | verdict |\n|---|---|---|---|\n"
     << "| " << c["campaign"].get<std::string>() << ", magpile's surface fit | " << fmt(c["campaign_slope"], 3) << " ± "
     << fmt(c["campaign_slope_err"], 3) << " | " << fmt(c["thesis"], 2) << " ± " << fmt(c["tolerance"], 2) << " | "
     << c["campaign_verdict"].get<std::string>() << " |\n"
     << "| the definitions' difference (paired, chi^2/dof " << fmt(c["difference_reduced_chi2"], 2) << ") | "
     << fmt(c["difference_slope"], 3) << " ± " << fmt(c["difference_slope_err"], 3) << " | - | - |\n"
     << "| " << c["campaign"].get<std::string>() << " by the thesis's definition (the sum) | " << fmt(c["thesis_definition_slope"], 3)
     << " ± " << fmt(c["thesis_definition_slope_err"], 3) << " | " << fmt(c["thesis"], 2) << " ± " << fmt(c["tolerance"], 2) << " | **"
     << c["verdict"].get<std::string>() << "** |\n";
  return md.str();
}

}  // namespace magpile::studies
