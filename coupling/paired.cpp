#include "coupling/paired.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <numbers>
#include <sstream>

#include "continuum/column_static.hpp"
#include "continuum/flow_model.hpp"
#include "core/errors.hpp"
#include "core/h5.hpp"
#include "core/output_file.hpp"
#include "slipmodel/decay_length.hpp"
#include "slipmodel/ensemble.hpp"
#include "slipmodel/fit_line.hpp"
#include "slipmodel/fit_profile.hpp"
#include "slipmodel/profile_failure.hpp"
#include "core/units.hpp"

namespace magpile::coupling {

namespace {



// The decay length by the one definition (slipmodel/decay_length.hpp) on both sides: the DEM's
// profile weighted by its speed_sem, the continuum's (no sem) unweighted, each with its own column
// height H_d (the continuum's is the DEM run's, continuum.height). NaN unless found; the reason then.
std::string decay_length_of(const slip::Profile& prof, double H_d, double& lambda, double& lambda_err) {
  const auto d = slip::decay_length(prof, H_d);
  lambda = d.found ? d.lambda : NAN;
  lambda_err = d.found ? d.lambda_err : NAN;
  return d.reason;
}

// Depth where the profile first falls to 10% of its surface speed, read off the data (no model), within
// the fitted window; NaN if it never does there.
double data_failure_depth(const ProfileData& p, double max_depth) {
  std::vector<double> d, v;
  for (std::size_t i = 0; i < p.depth.size(); ++i)
    if (p.depth[i] <= max_depth && std::isfinite(p.speed[i])) { d.push_back(p.depth[i]); v.push_back(p.speed[i]); }
  if (d.size() < 2) return NAN;
  try {
    const auto f = slip::failure_depth_from_data(d, v, 0.1);
    return f.found ? f.depth : NAN;
  } catch (const InputError&) {
    return NAN;
  }
}

// The continuum of one DEM run: base's own continuum.* values, the run's grains, gravity, walls and
// container, the calibrated phi and kappa, and the bulk friction mu as both the held column's friction and
// the rheology's mu_s.
continuum::FlowInputs continuum_inputs(const continuum::FlowInputs& base, const DemRun& run, const Calibration& cal) {
  continuum::FlowInputs in = base;
  auto& c = in.column;
  c.physics = run.physics;
  // The continuum's F_a = a_w R m g (continuum/column_static.hpp) with the run's own F_a / F_v.
  c.wall_attraction = std::clamp(run.wall_attraction, -1.0, 1.0);
  c.H = run.surface_height;
  c.phi = cal.phi;
  c.cohesion.kappa = cal.kappa;
  c.mu = cal.mu;
  in.rheology = in.rheology->with_mu_s(cal.mu);
  return in;
}

}  // namespace

namespace {

// With walls (2D wall models, or the front/back walls of a 3D box) the continuum's alpha_max at R = 0
// is atan(mu) plus the walls' share, so mu = tan alpha_r(0) would count the walls twice: mu is the
// root of alpha_max(mu; R = 0) = alpha_r(0) instead (bisection; alpha_max rises with mu).
void calibrate_mu_with_walls(const std::vector<DemRun>& runs, const continuum::FlowInputs& base, Calibration& cal) {
  const auto zero = std::find_if(runs.begin(), runs.end(), [](const DemRun& r) { return r.physics.R == 0; });
  if (zero == runs.end() || (zero->physics.walls == WallModel::None && zero->physics.dim != 3)) return;
  const double target = std::atan(cal.mu);
  auto alpha_at = [&](double mu) {
    Calibration c = cal;
    c.mu = mu;
    return continuum::max_stable_angle(continuum::column_from_inputs(continuum_inputs(base, *zero, c).column)).alpha_max;
  };
  double lo = 1e-3, hi = cal.mu;
  if (alpha_at(lo) > target) {
    cal.mu = lo;  // the walls alone hold the column above alpha_r(0)
    return;
  }
  for (int k = 0; k < 60; ++k) {
    const double mid = 0.5 * (lo + hi);
    (alpha_at(mid) < target ? lo : hi) = mid;
  }
  cal.mu = 0.5 * (lo + hi);
}


// One DEM run against the continuum on its parameters: angles, decay lengths, failure depths and verdicts.
PairedPoint compare_point(const DemRun& run, const continuum::FlowInputs& base_in, const Calibration& cal,
                          const PairedOptions& opts) {
  PairedPoint pt;
  pt.R = run.physics.R;
  pt.H = run.surface_height;
  pt.H_d = run.surface_height / run.physics.d_mean;
  pt.dem_alpha = run.alpha_deg;
  pt.dem_alpha_err = run.alpha_sem_deg;
  const double window = opts.depth_window * run.surface_height / run.physics.d_mean;
  std::string no_lambda;
  if (const auto why = decay_length_of(run.profile, pt.H_d, pt.dem_lambda, pt.dem_lambda_err); !why.empty())
    no_lambda = "DEM: " + why;
  for (std::size_t i = 0; i < run.profile.depth.size(); ++i)
    if (std::isfinite(run.profile.speed[i])) {
      pt.dem_profile.depth.push_back(run.profile.depth[i]);
      pt.dem_profile.speed.push_back(run.profile.speed[i]);
    }
  pt.dem_failure = data_failure_depth(pt.dem_profile, window);

  const auto in = continuum_inputs(base_in, run, cal);
  const auto col = continuum::column_from_inputs(in.column);
  const auto lim = continuum::max_stable_angle(col);
  pt.cont_alpha = lim.alpha_max * kDegPerRad;
  pt.cont_failure_static = lim.failure_depth / run.physics.d_mean;
  if (!lim.holds_everywhere) {
    const auto spec = continuum::flow_from_inputs(in);
    const auto prof = continuum::steady_profile(spec, lim.alpha_max + opts.excess_angle_deg / kDegPerRad);
    slip::Profile cp;
    for (std::size_t i = 0; i < prof.z_cell.size(); ++i) {
      cp.depth.push_back(prof.z_cell[i] / run.physics.d_mean);
      cp.speed.push_back(prof.v[i]);
    }
    pt.cont_profile = {cp.depth, cp.speed};
    if (const auto why = decay_length_of(cp, in.column.H / run.physics.d_mean, pt.cont_lambda, pt.cont_lambda_err);
        !why.empty())
      no_lambda += (no_lambda.empty() ? "continuum: " : "; continuum: ") + why;
    pt.cont_failure_flow = data_failure_depth(pt.cont_profile, window);
  } else {
    no_lambda += std::string(no_lambda.empty() ? "" : "; ") + "continuum: the column holds at every angle, no flow";
  }
  // Three outcomes (slipmodel/ensemble.hpp): the difference's 2 sigma interval against the tolerance band,
  // so a pile whose own error is large is inconclusive, never in agreement.
  // At R = 0 the continuum's mu is tan alpha_r(0) of these very piles: equal by construction, not a test.
  pt.alpha_verdict = pt.R == 0 ? std::string("calibrated (mu = tan alpha_r(0))")
                               : slip::verdict(pt.dem_alpha - pt.cont_alpha, pt.dem_alpha_err, 0.0, opts.alpha_tol_deg);
  if (std::isfinite(pt.dem_lambda) && std::isfinite(pt.cont_lambda))
    pt.lambda_verdict = slip::verdict(pt.dem_lambda - pt.cont_lambda, std::hypot(pt.dem_lambda_err, std::isfinite(pt.cont_lambda_err) ? pt.cont_lambda_err : 0.0), 0.0,
                                      opts.lambda_tol_rel * pt.dem_lambda);
  else
    pt.lambda_verdict = "no lambda" + (no_lambda.empty() ? std::string() : " (" + no_lambda + ")");
  return pt;
}

// d alpha / dR on both sides.
void fit_slopes(PairedResult& res, const PairedOptions& opts) {
  std::vector<double> R, a, s, ac;
  for (const auto& pt : res.points) {
    if (pt.R < opts.slope_R_min || !std::isfinite(pt.dem_alpha)) continue;  // a run without a time average
    R.push_back(pt.R);
    a.push_back(pt.dem_alpha);
    s.push_back(std::max(pt.dem_alpha_err, 1e-6));
    ac.push_back(pt.cont_alpha);
  }
  std::vector<double> distinct = R;
  std::sort(distinct.begin(), distinct.end());
  distinct.erase(std::unique(distinct.begin(), distinct.end()), distinct.end());
  if (distinct.size() >= 3) {
    const auto fd = slip::fit_line(R, a, s);
    res.dem_slope = fd.slope;
    res.dem_slope_err = slip::slope_err_with_scatter(fd);  // one pile per R: their scatter about the line counts
    slip::LineFitOptions lo;
    lo.absolute_sigma = false;
    const auto fc = slip::fit_line(R, ac, {}, lo);
    res.cont_slope = fc.slope;
    res.cont_slope_err = fc.slope_err;
    // Three outcomes (slipmodel/ensemble.hpp): a large error makes the comparison inconclusive, never agree.
    res.slope_verdict = slip::verdict(res.dem_slope - res.cont_slope, std::hypot(res.dem_slope_err, res.cont_slope_err), 0.0, opts.slope_tol);
  } else {
    res.slope_verdict = "needs >= 3 distinct values of R";
  }
}

}  // namespace

PairedResult compare(const std::vector<DemRun>& runs_in, const Params& base, const PairedOptions& opts) {
  PairedResult res;
  res.opts = opts;
  res.cal = calibrate(runs_in, opts.kappa_default);
  const auto base_in = continuum::flow_inputs_from_params(base);
  calibrate_mu_with_walls(runs_in, base_in, res.cal);
  auto runs = runs_in;
  std::sort(runs.begin(), runs.end(), [](const DemRun& a, const DemRun& b) { return a.physics.R < b.physics.R; });
  for (const auto& run : runs) {
    res.files.push_back(run.path);
    res.points.push_back(compare_point(run, base_in, res.cal, opts));
  }
  fit_slopes(res, opts);
  return res;
}

nlohmann::json to_json(const PairedResult& res) {
  nlohmann::json pts = nlohmann::json::array();
  for (const auto& p : res.points)
    pts.push_back({{"R", p.R}, {"H_m", p.H}, {"dem_alpha_deg", p.dem_alpha}, {"dem_alpha_sem_deg", p.dem_alpha_err},
                   {"cont_alpha_deg", p.cont_alpha}, {"alpha_verdict", p.alpha_verdict},
                   {"dem_lambda_d", p.dem_lambda}, {"dem_lambda_err_d", p.dem_lambda_err},
                   {"cont_lambda_d", p.cont_lambda}, {"lambda_verdict", p.lambda_verdict},
                   {"dem_failure_depth_d", p.dem_failure}, {"cont_failure_depth_static_d", p.cont_failure_static},
                   {"cont_failure_depth_flow_d", p.cont_failure_flow}});
  return {{"calibration", {{"mu", res.cal.mu}, {"mu_err", res.cal.mu_err}, {"phi", res.cal.phi},
                           {"kappa", res.cal.kappa}, {"kappa_measured", res.cal.kappa_measured}}},
          {"points", pts},
          {"dalpha_dR", {{"dem", res.dem_slope}, {"dem_err", res.dem_slope_err}, {"continuum", res.cont_slope},
                         {"continuum_err", res.cont_slope_err}, {"verdict", res.slope_verdict}, {"R_min", res.opts.slope_R_min}}},
          {"tolerances", {{"alpha_deg", res.opts.alpha_tol_deg}, {"lambda_rel", res.opts.lambda_tol_rel}, {"slope", res.opts.slope_tol}}}};
}

std::string markdown_table(const PairedResult& res) {
  std::ostringstream md;
  md.precision(3);
  md << std::fixed;
  md << "Calibration: mu = tan alpha_r(0) = " << res.cal.mu << " +- " << res.cal.mu_err << ", phi = " << res.cal.phi
     << ", kappa = " << res.cal.kappa << (res.cal.kappa_measured ? " (measured F_net/F_v)" : " (default)") << "\n\n";
  md << "| R | H [d] | alpha_r DEM [deg] | alpha_max continuum [deg] | | lambda DEM [d] | lambda continuum [d] | "
        "| failure depth DEM [d] | failure depth continuum, static / flow [d] |\n|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& p : res.points) {
    md << "| " << p.R << " | " << p.H_d << " | " << p.dem_alpha << " +- " << p.dem_alpha_err
       << " | " << p.cont_alpha << " | " << p.alpha_verdict << " | " << p.dem_lambda << " +- " << p.dem_lambda_err << " | "
       << p.cont_lambda << " | " << p.lambda_verdict << " | " << p.dem_failure << " | " << p.cont_failure_static << " / "
       << p.cont_failure_flow << " |\n";
  }
  md << "\nd alpha/dR (R >= " << res.opts.slope_R_min << "): DEM " << res.dem_slope << " +- " << res.dem_slope_err
     << ", continuum " << res.cont_slope << " +- " << res.cont_slope_err << " deg per unit R: " << res.slope_verdict
     << " (agrees if the 2 sigma interval of the difference lies within +-" << res.opts.slope_tol
     << ", differs if it lies outside). Thesis (Fig 4.5): 0.50 deg per unit R; lambda(0) = 3.8 d (§4.2.7).\n";
  return md.str();
}

void write_paired(const PairedResult& res, const Params& base, const std::string& h5_path) {
  H5Writer w(h5_path, "coupling.paired", &base);
  auto col = [&](const char* name, auto get, const char* units, const char* doc) {
    std::vector<double> v;
    for (const auto& p : res.points) v.push_back(get(p));
    w.dataset(std::string("/paired/") + name, v, units, doc);
  };
  col("R", [](const PairedPoint& p) { return p.R; }, "1", "cohesion strength R of each DEM run");
  col("H", [](const PairedPoint& p) { return p.H; }, "m", "DEM pile height at the profile column (the continuum's H)");
  col("dem_alpha", [](const PairedPoint& p) { return p.dem_alpha; }, "deg", "DEM angle of repose alpha_r");
  col("dem_alpha_sem", [](const PairedPoint& p) { return p.dem_alpha_err; }, "deg", "its standard error");
  col("cont_alpha", [](const PairedPoint& p) { return p.cont_alpha; }, "deg", "continuum maximum stable angle");
  col("dem_lambda", [](const PairedPoint& p) { return p.dem_lambda; }, "d", "DEM decay length (slipmodel/decay_length.hpp)");
  col("dem_lambda_err", [](const PairedPoint& p) { return p.dem_lambda_err; }, "d", "its standard error");
  col("cont_lambda", [](const PairedPoint& p) { return p.cont_lambda; }, "d", "continuum steady-flow decay length (the same definition, unweighted)");
  col("dem_failure_depth", [](const PairedPoint& p) { return p.dem_failure; }, "d", "DEM depth where v first falls to 0.1 v(0) (read off the profile)");
  col("cont_failure_depth_static", [](const PairedPoint& p) { return p.cont_failure_static; }, "d", "continuum depth of first failure at alpha_max");
  col("cont_failure_depth_flow", [](const PairedPoint& p) { return p.cont_failure_flow; }, "d", "continuum flow depth where v = 0.1 v(0)");
  for (std::size_t i = 0; i < res.points.size(); ++i) {
    const auto& p = res.points[i];
    const std::string g = "/profiles/run" + std::to_string(i);
    w.dataset(g + "/dem_depth", p.dem_profile.depth, "d", "DEM profile depths");
    w.dataset(g + "/dem_speed", p.dem_profile.speed, "m s^-1", "DEM mean speed");
    w.dataset(g + "/cont_depth", p.cont_profile.depth, "d", "continuum cell depths");
    w.dataset(g + "/cont_speed", p.cont_profile.speed, "m s^-1", "continuum steady speed just above alpha_max");
    w.attr(g, "R", p.R);
  }
  w.dataset_strings("/paired/files", res.files, "DEM run files, one per row");
  w.attr("/paired", "calibration_mu", res.cal.mu);
  w.attr("/paired", "calibration_mu_err", res.cal.mu_err);
  w.attr("/paired", "calibration_phi", res.cal.phi);
  w.attr("/paired", "calibration_kappa", res.cal.kappa);
  w.attr("/paired", "dem_dalpha_dR", res.dem_slope);
  w.attr("/paired", "dem_dalpha_dR_err", res.dem_slope_err);
  w.attr("/paired", "cont_dalpha_dR", res.cont_slope);
  w.attr("/paired", "cont_dalpha_dR_err", res.cont_slope_err);
  w.attr("/paired", "slope_verdict", res.slope_verdict);
  w.attr("/paired", "summary_json", to_json(res).dump());
  w.commit();
  const auto stem = std::filesystem::path(h5_path).replace_extension("");
  write_file_atomically(stem.string() + ".md", "# Paired DEM / continuum comparison\n\n" + markdown_table(res));
  std::ostringstream csv;
  csv << "R,H_m,dem_alpha_deg,dem_alpha_sem_deg,cont_alpha_deg,dem_lambda_d,dem_lambda_err_d,cont_lambda_d,"
         "dem_failure_d,cont_failure_static_d,cont_failure_flow_d\n";
  for (const auto& p : res.points)
    csv << table_number(p.R) << "," << table_number(p.H) << "," << table_number(p.dem_alpha) << "," << table_number(p.dem_alpha_err) << "," << table_number(p.cont_alpha)
        << "," << table_number(p.dem_lambda) << "," << table_number(p.dem_lambda_err) << "," << table_number(p.cont_lambda) << "," << table_number(p.dem_failure)
        << "," << table_number(p.cont_failure_static) << "," << table_number(p.cont_failure_flow) << "\n";
  write_file_atomically(stem.string() + ".csv", csv.str());
}

std::string table_number(double v) {
  std::ostringstream os;
  os.precision(10);
  os << v;
  return os.str();
}

}  // namespace magpile::coupling
