// The continuum prediction's ablation, JSON and markdown (coupling/predict.hpp).
#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>

#include "core/json_number.hpp"
#include "continuum/column_static.hpp"
#include "core/errors.hpp"
#include "coupling/predict.hpp"
#include "slipmodel/cohesion_laws.hpp"
#include "slipmodel/ensemble.hpp"
#include "slipmodel/fit_line.hpp"

namespace magpile::coupling {

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

std::string fmt(double v, int digits = 2) {
  if (!std::isfinite(v)) return "-";
  std::ostringstream s;
  s.setf(std::ios::fixed);
  s.precision(digits);
  s << v;
  return s.str();
}

// The predicted alpha_r, lambda and failure depth per R, for figures.
nlohmann::json curves(const Prediction& p) {
  nlohmann::json R = nlohmann::json::array(), a = R, l = R, f = R;
  for (const auto& q : p.points) {
    R.push_back(q.R);
    a.push_back(json_number(q.alpha_deg));
    l.push_back(json_number(q.lambda_d));
    f.push_back(json_number(q.failure_d));
  }
  return {{"R", R}, {"alpha_r_deg", a}, {"lambda_d", l}, {"failure_depth_d", f}};
}

// The summary of one prediction: verdict counts and errors over R > 0.
nlohmann::json summary(const Prediction& p, const std::string& name, const std::string& what) {
  int la = 0, ld = 0, li = 0, fa = 0, fd = 0, fi = 0, n = 0;
  double lam_rel = 0, fail = 0, alpha = 0;
  int nl = 0, nf = 0;
  for (std::size_t i = 0; i < p.points.size(); ++i) {
    const auto& q = p.points[i];
    const auto& d = p.dem[i];
    if (d.R <= 0) continue;
    ++n;
    la += q.lambda_verdict == "agrees";
    ld += q.lambda_verdict == "differs";
    li += q.lambda_verdict == "inconclusive";
    fa += q.failure_verdict == "agrees";
    fd += q.failure_verdict == "differs";
    fi += q.failure_verdict == "inconclusive";
    if (std::isfinite(q.lambda_d) && std::isfinite(d.lambda_d)) { lam_rel += std::pow(q.lambda_d / d.lambda_d - 1, 2); ++nl; }
    if (std::isfinite(q.failure_d) && std::isfinite(d.failure_d)) { fail += std::pow(q.failure_d - d.failure_d, 2); ++nf; }
    alpha += std::pow(q.alpha_deg - d.alpha_deg, 2);
  }
  return {{"name", name}, {"what", what}, {"A", p.cal.A}, {"mu_s", json_number(p.cal.mu_s)}, {"xi0_d", json_number(p.cal.xi0_d)},
          {"slope", json_number(p.slope)}, {"slope_err", json_number(p.slope_err)}, {"slope_verdict", p.slope_verdict},
          {"lambda_verdicts", {{"agrees", la}, {"differs", ld}, {"inconclusive", li}}},
          {"failure_verdicts", {{"agrees", fa}, {"differs", fd}, {"inconclusive", fi}}},
          {"lambda_rms_relative", json_number(nl ? std::sqrt(lam_rel / nl) : NAN)},
          {"failure_rms_d", json_number(nf ? std::sqrt(fail / nf) : NAN)},
          {"alpha_rms_deg", json_number(n ? std::sqrt(alpha / n) : NAN)}, {"points", n}, {"curves", curves(p)},
          {"dip_deg", json_number(p.dip)}, {"dip_err", json_number(p.dip_err)}, {"dip_verdict", p.dip_verdict}};
}

bool has_side_walls(const std::vector<EnsemblePoint>& dem) {
  return std::any_of(dem.begin(), dem.end(), rubbing_walls);
}

// The static Mohr-Coulomb column of `couple paired` (continuum/column_static.hpp) on the same inputs:
// mu = tan alpha_r(0), the bulk kappa, the DEM's H; it fails at its base, so its flow is a plug.
nlohmann::json static_row(const Prediction& ref, const Grains& gr) {
  std::vector<double> x, y;
  double a0 = 0;
  for (const auto& d : ref.dem)
    if (d.R == 0) a0 = d.alpha_deg * kDeg;
  double rms = 0;
  int n = 0, base = 0;
  for (const auto& d : ref.dem) {
    if (d.R <= 0) continue;
    const double kb = bulk_kappa(d);
    continuum::ColumnSpec c;
    set_column_of_point(c, d, gr);
    c.mu = std::tan(a0);
    c.min_depth = gr.d;
    c.cohesion = slip::magnetic_law(c.mu, d.R, kb, d.phi, gr.rho, gr.g, gr.d);
    const auto lim = continuum::max_stable_angle(c);
    const double a = lim.alpha_max / kDeg;
    rms += std::pow(a - d.alpha_deg, 2);
    ++n;
    base += lim.failure_depth >= 0.99 * c.H;  // fails at its base: its flow is a plug
    if (d.R >= ref.opts.slope_R_min) { x.push_back(d.R); y.push_back(a); }
  }
  const double slope = x.size() >= 2 ? slip::fit_line(x, y).slope : NAN;
  return {{"name", "static Mohr-Coulomb column"},
          {"what", "couple paired's column: mu = tan alpha_r(0), bulk kappa; " + std::to_string(base) + " of " + std::to_string(n) +
                       " points fail at the base, whose flow is a plug (no lambda: differs), the others are not compared"},
          {"slope", json_number(slope)}, {"slope_err", 0.0},
          {"slope_verdict", slip::verdict(slope, ref.dem_slope_err, ref.dem_slope, ref.opts.slope_tol)},
          {"lambda_verdicts", {{"agrees", 0}, {"differs", base}, {"inconclusive", n - base}}},
          {"failure_verdicts", nullptr}, {"lambda_rms_relative", nullptr}, {"failure_rms_d", nullptr},
          {"alpha_rms_deg", json_number(n ? std::sqrt(rms / n) : NAN)}, {"points", n}};
}

}  // namespace

nlohmann::json ablation(const std::vector<EnsemblePoint>& dem, const Grains& gr, const PredictOptions& base,
                        const std::vector<EnsemblePoint>& zf, const std::vector<std::string>& zl) {
  nlohmann::json rows = nlohmann::json::array();
  const auto ref = predict(dem, gr, base, zf, zl);
  const std::string how = ref.cal.A_fitted ? "A fitted to " + std::to_string(ref.cal.conditions.size()) + " zero-field conditions"
                                           : "A = " + fmt(base.A) + " fixed";
  rows.push_back(summary(ref, "prediction", "as run: " + how + ", kappa(z) from the DEM, tilt from the flux balance"));
  for (double A : {0.3, 0.48, 0.9, 1.2, 1.5}) {
    if (!ref.cal.A_fitted && A == ref.cal.A) continue;  // that row is the prediction itself
    auto o = base;
    o.A = A;
    o.fit_A = false;
    rows.push_back(summary(predict(dem, gr, o), "A = " + fmt(A), "A fixed, one zero-field condition (the sweep's R = 0)" +
                                                                    std::string(A == 0.48 ? ": Henann & Kamrin's glass beads" : "")));
  }
  {
    auto o = base;
    o.depth_resolved_kappa = !base.depth_resolved_kappa;
    rows.push_back(summary(predict(dem, gr, o, zf, zl), o.depth_resolved_kappa ? "kappa(z)" : "constant kappa",
                           o.depth_resolved_kappa ? "kappa(z) from the DEM's F_net(z)" : "kappa(z) replaced by its bulk mean"));
  }
  {
    auto o = base;
    o.flux_balance = false;
    auto row = summary(predict(dem, gr, o, zf, zl), "DEM's tilt", "lambda and failure depth at the DEM's alpha_r (no alpha predicted)");
    row["slope"] = row["slope_err"] = nullptr;  // the DEM's own angles: nothing predicted
    row["slope_verdict"] = "-";
    row["alpha_rms_deg"] = nullptr;
    row["dip_deg"] = row["dip_err"] = nullptr;
    row["dip_verdict"] = "-";
    rows.push_back(row);
  }
  if (has_side_walls(dem)) {
    // Which wall ingredient makes the 3D dip: the column without walls, the walls without the magnetic pull,
    // and another Janssen ratio.
    auto o = base;
    o.side_walls = false;
    rows.push_back(summary(predict(dem, gr, o, zf, zl), "no side walls", "the 1D column of the 2D piles: no wall friction"));
    o = base;
    o.wall_pull = false;
    rows.push_back(summary(predict(dem, gr, o, zf, zl), "walls without the pull",
                           "sidewall friction on K sigma_n alone: F_a does not lower the walls' normal stress"));
    if (std::any_of(dem.begin(), dem.end(), [](const EnsemblePoint& p) { return std::isfinite(p.wall_contact_surface); })) {
      o = base;
      o.wall_contacts = true;
      rows.push_back(summary(predict(dem, gr, o, zf, zl), "the DEM's wall contacts",
                             "the walls' stress scaled by the wall layer's packing left at each R (surface, bulk), no pull"));
      o.wall_ratio = 0.5;
      o.fit_wall_ratio = false;
      rows.push_back(summary(predict(dem, gr, o, zf, zl), "the DEM's wall contacts, K = 0.50",
                             "the same with Janssen's ratio fixed at 0.50"));
    }
    for (double K : {0.25, 0.5}) {
      o = base;
      o.wall_ratio = K;
      o.fit_wall_ratio = false;
      rows.push_back(summary(predict(dem, gr, o, zf, zl), "K = " + fmt(K, 2), "Janssen's ratio fixed at " + fmt(K, 2)));
    }
    o = base;
    o.fit_wall_ratio = !base.fit_wall_ratio;
    rows.push_back(summary(predict(dem, gr, o, zf, zl), o.fit_wall_ratio ? "K fitted" : "K fixed",
                           o.fit_wall_ratio ? "K fitted with mu_s and g_s to the R = 0 profile" : "K fixed at " + fmt(base.wall_ratio, 2)));
  }
  rows.push_back(static_row(ref, gr));
  return rows;
}

nlohmann::json to_json(const Prediction& p) {
  nlohmann::json pts = nlohmann::json::array();
  for (std::size_t i = 0; i < p.points.size(); ++i) {
    const auto& q = p.points[i];
    const auto& d = p.dem[i];
    pts.push_back({{"R", q.R}, {"realisations", d.n},
                   {"dem", {{"alpha_r_deg", json_number(d.alpha_deg)}, {"alpha_r_err", json_number(d.alpha_err)}, {"lambda_d", json_number(d.lambda_d)},
                            {"lambda_err", json_number(d.lambda_err)}, {"failure_depth_d", json_number(d.failure_d)},
                            {"failure_depth_err", json_number(d.failure_err)}, {"H_d", d.H_d}, {"phi", d.phi}}},
                   {"continuum", {{"alpha_r_deg", json_number(q.alpha_deg)}, {"alpha_r_err", json_number(q.alpha_err)}, {"lambda_d", json_number(q.lambda_d)},
                                  {"lambda_err", json_number(q.lambda_err)}, {"lambda_note", q.lambda_note},
                                  {"failure_depth_d", json_number(q.failure_d)}, {"failure_depth_err", json_number(q.failure_err)}}},
                   {"lambda_verdict", q.lambda_verdict}, {"failure_verdict", q.failure_verdict}});
  }
  const auto& c = p.cal;
  nlohmann::json conds = nlohmann::json::array();
  for (const auto& z : c.conditions)
    conds.push_back({{"label", z.label}, {"alpha0_deg", z.alpha0_deg}, {"H0_d", z.H0_d}, {"dem_lambda_d", json_number(z.dem_lambda_d)},
                     {"dem_lambda_err", json_number(z.dem_lambda_err)}, {"surface_fluidity_per_s", z.g_s},
                     {"ln_surface_fluidity_err", json_number(z.ln_g_s_err)}, {"xi0_d", json_number(z.xi0_d)}, {"lambda_d", json_number(z.lambda_d)}});
  return {{"model", "nonlocal creep column beneath an agitated surface (continuum/creep_column.hpp)"},
          {"options", {{"A", p.opts.A}, {"b", p.opts.b}, {"depth_resolved_kappa", p.opts.depth_resolved_kappa},
                       {"flux_balance", p.opts.flux_balance}, {"lambda_tol_rel", p.opts.lambda_tol_rel},
                       {"failure_tol_d", p.opts.failure_tol_d}, {"slope_tol", p.opts.slope_tol},
                       {"slope_R_min", p.opts.slope_R_min}, {"cells", p.opts.cells}, {"side_walls", p.opts.side_walls},
                       {"wall_ratio", p.opts.wall_ratio},
                       {"fit_wall_ratio", p.opts.fit_wall_ratio}, {"wall_pull", p.opts.wall_pull}, {"dip_tol_deg", p.opts.dip_tol_deg}}},
          {"calibration", {{"alpha0_deg", c.alpha0_deg}, {"H0_d", c.H0_d}, {"mu_s", c.mu_s}, {"mu_s_err", c.mu_s_err},
                           {"A", c.A}, {"A_err", c.A_err}, {"A_fitted", c.A_fitted}, {"A_note", c.A_note}, {"conditions", conds},
                           {"side_walls", c.walls}, {"wall_ratio", c.K}, {"wall_ratio_err", c.K_err},
                           {"surface_fluidity_per_s", c.g_s}, {"ln_surface_fluidity_err", c.ln_g_s_err}, {"xi0_d", c.xi0_d},
                           {"reduced_chi2", c.reduced_chi2}, {"covariance_singular", c.singular}, {"points", c.points}, {"flux0_m2_per_s", c.flux0}}},
          {"points", pts},
          {"dalpha_dR", {{"continuum", json_number(p.slope)}, {"continuum_err", json_number(p.slope_err)}, {"dem", json_number(p.dem_slope)},
                         {"dem_err", json_number(p.dem_slope_err)}, {"dem_reduced_chi2", json_number(p.dem_slope_chi2)},
                         {"verdict", p.slope_verdict}}},
          {"dip", {{"R", json_number(p.dip_R)}, {"continuum_deg", json_number(p.dip)}, {"continuum_err", json_number(p.dip_err)}, {"dem_deg", json_number(p.dem_dip)},
                   {"dem_err", json_number(p.dem_dip_err)}, {"verdict", p.dip_verdict}}}};
}

std::string why_A_unidentified(const std::vector<const EnsemblePoint*>& conds) {
  std::vector<double> x, y, s;
  for (const auto* c : conds) {
    x.push_back(std::tan(c->alpha_deg * std::numbers::pi / 180));
    y.push_back(c->lambda_d);
    s.push_back(c->lambda_err);
  }
  if (std::any_of(s.begin(), s.end(), [](double e) { return !(e > 0); })) s.clear();
  try {
    const auto f = slip::fit_line(x, y, s);
    if (f.slope + 2 * slip::slope_err_with_scatter(f) < 0) {
      std::ostringstream w;
      w.precision(3);
      w << "the DEM's lambda falls as alpha_r(0) rises across them (d lambda / d tan alpha = " << f.slope << " +- "
        << slip::slope_err_with_scatter(f) << " d), where the column's rises for every A";
      return w.str();
    }
  } catch (const InputError&) {  // fewer than 3 conditions, or one angle: no trend to read
  }
  return "their tan alpha_r(0) differ too little";
}

std::string calibration_markdown(const Prediction& p) {
  std::ostringstream md;
  const auto& c = p.cal;
  md << "Calibration at R = 0 (" << c.conditions.size() << " zero-field condition" << (c.conditions.size() > 1 ? "s" : "") << ", "
     << c.points << " depths): mu_s = " << fmt(c.mu_s, 4) << " ± " << fmt(c.mu_s_err, 4) << ", A = " << fmt(c.A, 3)
     << (c.A_fitted ? " ± " + fmt(c.A_err, 3) + " (fitted)" : " (fixed)")
     << (c.walls ? ", side walls' K = " + fmt(c.K, 3) + (c.K_err > 0 ? " ± " + fmt(c.K_err, 3) + " (fitted)" : " (fixed)") : "")
     << ", chi^2/dof = " << fmt(c.reduced_chi2) << "."
     << (c.singular ? " Its covariance is singular (a parameter at the edge of its range): the continuum's errors are unknown "
                      "(-) and the verdicts rest on the DEM's errors alone." : "")
     << (c.A_note.empty() ? "" : " Note: " + c.A_note + ".") << "\n\n";
  md << "| zero-field condition | alpha_r(0) [deg] | H [d] | lambda DEM [d] | lambda fitted column [d] | xi_0 [d] | g_s [1/s] |\n"
        "|---|---|---|---|---|---|---|\n";
  for (const auto& z : c.conditions)
    md << "| " << z.label << " | " << fmt(z.alpha0_deg) << " | " << fmt(z.H0_d, 1) << " | " << fmt(z.dem_lambda_d) << " ± "
       << fmt(z.dem_lambda_err) << " | " << fmt(z.lambda_d) << " | " << fmt(z.xi0_d) << " | " << fmt(z.g_s, 2) << " |\n";
  return md.str();
}

std::string prediction_markdown(const Prediction& p) {
  std::ostringstream md;
  md << calibration_markdown(p) << "\n";
  md << "| R | n | alpha_r DEM [deg] | alpha_r continuum [deg] | lambda DEM [d] | lambda continuum [d] | verdict (30 %) "
        "| failure depth DEM [d] | failure depth continuum [d] | verdict (3 d) |\n|---|---|---|---|---|---|---|---|---|---|\n";
  for (std::size_t i = 0; i < p.points.size(); ++i) {
    const auto& q = p.points[i];
    const auto& d = p.dem[i];
    const bool cal = d.R == 0;
    md << "| " << fmt(d.R, d.R == std::round(d.R) ? 0 : 1) << " | " << d.n << " | " << fmt(d.alpha_deg) << " ± " << fmt(d.alpha_err) << " | "
       << (cal ? "(calibrated)" : fmt(q.alpha_deg) + " ± " + fmt(q.alpha_err)) << " | " << fmt(d.lambda_d) << " ± "
       << fmt(d.lambda_err) << " | " << fmt(q.lambda_d) << " ± " << fmt(q.lambda_err) << (cal ? " (fitted)" : "") << " | "
       << q.lambda_verdict << " | " << fmt(d.failure_d, 1) << " ± " << fmt(d.failure_err, 1) << " | " << fmt(q.failure_d, 1)
       << " ± " << fmt(q.failure_err, 1) << " | " << q.failure_verdict << " |\n";
  }
  md << "\nd alpha_r/dR over R >= " << fmt(p.opts.slope_R_min, 0) << ": continuum " << fmt(p.slope, 3) << " ± "
     << fmt(p.slope_err, 3) << ", DEM " << fmt(p.dem_slope, 3) << " ± " << fmt(p.dem_slope_err, 3) << " (chi^2/dof "
     << fmt(p.dem_slope_chi2) << "): **" << p.slope_verdict << "** (tolerance " << fmt(p.opts.slope_tol) << " deg per unit R).\n";
  if (std::isfinite(p.dem_dip))
    md << "\nThe dip alpha_r(0) - alpha_r(" << fmt(p.dip_R, 1) << ") (the DEM's lowest R > 0): continuum " << fmt(p.dip) << " ± "
       << fmt(p.dip_err) << ", DEM " << fmt(p.dem_dip) << " ± " << fmt(p.dem_dip_err) << ": **" << p.dip_verdict << "** (tolerance "
       << fmt(p.opts.dip_tol_deg) << " deg).\n";
  return md.str();
}

std::string ablation_markdown(const nlohmann::json& rows) {
  std::ostringstream md;
  const bool dips = std::any_of(rows.begin(), rows.end(), [](const nlohmann::json& r) { return r.value("dip_deg", nlohmann::json()).is_number(); });
  md << "| row | what changes | mu_s | xi_0 [d] | d alpha/dR [deg] | verdict | lambda: agrees / differs / inconclusive | "
        "rms lambda error | rms failure-depth error [d] | rms alpha_r error [deg] |"
     << (dips ? " dip [deg] | verdict |" : "") << "\n|---|---|---|---|---|---|---|---|---|---|" << (dips ? "---|---|" : "") << "\n";
  auto f = [](const nlohmann::json& v, int dg) { return v.is_number() ? fmt(v.get<double>(), dg) : std::string("-"); };
  for (const auto& r : rows) {
    const auto& lv = r["lambda_verdicts"];
    md << "| " << r["name"].get<std::string>() << " | " << r["what"].get<std::string>() << " | " << f(r.value("mu_s", nlohmann::json()), 4)
       << " | " << f(r.value("xi0_d", nlohmann::json()), 2) << " | " << f(r["slope"], 3) << " ± " << f(r["slope_err"], 3) << " | "
       << r["slope_verdict"].get<std::string>() << " | " << lv["agrees"] << " / " << lv["differs"] << " / " << lv["inconclusive"]
       << " | " << (r["lambda_rms_relative"].is_number() ? fmt(100 * r["lambda_rms_relative"].get<double>(), 0) + " %" : "-")
       << " | " << f(r["failure_rms_d"], 1) << " | " << f(r["alpha_rms_deg"], 2) << " |";
    if (dips)
      md << " " << f(r.value("dip_deg", nlohmann::json()), 2) << " ± " << f(r.value("dip_err", nlohmann::json()), 2) << " | "
         << r.value("dip_verdict", std::string("-")) << " |";
    md << "\n";
  }
  return md.str();
}

}  // namespace magpile::coupling
