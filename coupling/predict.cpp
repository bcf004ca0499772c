#include "coupling/predict.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <sstream>

#include <boost/math/tools/roots.hpp>

#include "continuum/column_static.hpp"
#include "continuum/creep_column.hpp"
#include "core/errors.hpp"
#include "core/interpolate.hpp"
#include "slipmodel/decay_length.hpp"
#include "slipmodel/ensemble.hpp"
#include "slipmodel/fit_least_squares.hpp"
#include "slipmodel/fit_line.hpp"
#include "slipmodel/profile_failure.hpp"

namespace magpile::coupling {

double bulk_kappa(const EnsemblePoint& pt) {
  double s = 0;
  int n = 0;
  for (std::size_t i = 0; i < pt.kappa.size(); ++i)
    if (pt.height_norm[i] >= 0.2 && pt.height_norm[i] <= 0.8 && std::isfinite(pt.kappa[i])) { s += pt.kappa[i]; ++n; }
  return n ? s / n : 0.0;
}

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

// The creep column's parameters, from the fit's vector q (calibrate_at_zero says its layout): mu_s, A, the
// surface fluidity g_s and the walls' Janssen ratio K.
struct Params2 {
  double mu_s, A, g_s, K;
};

// The creep column of one sweep point at tilt alpha [rad], with the parameters p.
continuum::CreepColumn column_of(const EnsemblePoint& pt, const Grains& gr, const PredictOptions& o, const Params2& p,
                                 double alpha) {
  const double mu_s = p.mu_s, A = p.A, g_s = p.g_s;
  continuum::CreepColumn c;
  set_column_of_point(c, pt, gr);
  c.alpha = alpha;
  c.k.mu_s = mu_s;
  c.k.A = A;
  c.k.b = o.b;
  c.surface_fluidity = g_s;
  c.cells = o.cells;
  if (o.side_walls && pt.wall_gap_d > 0) {
    c.wall_gap = pt.wall_gap_d * gr.d;
    c.wall_friction = pt.wall_friction;
    c.wall_ratio = p.K;
    if (o.wall_contacts && std::isfinite(pt.wall_contact_surface) && std::isfinite(pt.wall_contact_bulk) && 0.5 * c.H > gr.d) {
      c.wall_contact_depth = {gr.d, 0.5 * c.H};  // the DEM's surface layer, then its bulk (studies/wall_layer.hpp)
      c.wall_contact_fraction = {pt.wall_contact_surface, pt.wall_contact_bulk};
    }
    if (!o.wall_contacts && o.wall_pull && pt.R > 0 && std::isfinite(pt.wall_pull_Fv))
      c.wall_pull = continuum::wall_suction_stress(pt.wall_pull_Fv, 1.0, pt.R, pt.phi, gr.rho, gr.g, gr.d);
  }
  if (pt.R > 0 && !pt.kappa.empty()) {
    const double unit = pt.R * pt.phi * gr.rho * gr.g * gr.d;  // sigma_c per unit kappa
    const double kb = bulk_kappa(pt);
    for (std::size_t i = pt.kappa.size(); i-- > 0;) {  // height_norm ascending -> depth ascending
      if (!std::isfinite(pt.kappa[i])) continue;
      c.cohesion_depth.push_back((1.0 - pt.height_norm[i]) * c.H);
      c.cohesion_stress.push_back((o.depth_resolved_kappa ? pt.kappa[i] : kb) * unit);
    }
  }
  return c;
}

struct Outputs {
  std::vector<double> alpha_deg, lambda_d, failure_d;
  std::vector<std::string> note;
  std::vector<std::vector<double>> depth_d, speed;
  double slope = NAN;
};

double flux_at(const EnsemblePoint& pt, const Grains& gr, const PredictOptions& o, Params2 p, double a) {
  return continuum::creep_profile(column_of(pt, gr, o, p, a)).flux;
}

// The tilt [rad] at which the column of pt carries flux q0; NaN if none below 60 deg.
double flux_balance_tilt(const EnsemblePoint& pt, const Grains& gr, const PredictOptions& o, Params2 p, double q0,
                         double alpha0) {
  auto f = [&](double a) { return std::log(flux_at(pt, gr, o, p, a) / q0); };
  double lo = std::max(alpha0 - 10 * kDeg, 1 * kDeg), hi = alpha0 + 2 * kDeg;
  while (f(lo) > 0 && lo > 1.5 * kDeg) lo = std::max(lo - 5 * kDeg, 1 * kDeg);
  while (f(hi) < 0) {
    if (hi > 60 * kDeg) return NAN;
    hi += 5 * kDeg;
  }
  boost::math::tools::eps_tolerance<double> tol(40);
  std::uintmax_t it = 100;
  const auto r = boost::math::tools::toms748_solve(f, lo, hi, tol, it);
  return 0.5 * (r.first + r.second);
}

Outputs outputs(const std::vector<EnsemblePoint>& dem, const Grains& gr, const PredictOptions& o, Params2 p, double q0,
                double alpha0) {
  Outputs out;
  for (const auto& pt : dem) {
    const double a = (pt.R > 0 && o.flux_balance) ? flux_balance_tilt(pt, gr, o, p, q0, alpha0) : pt.alpha_deg * kDeg;
    out.alpha_deg.push_back(a / kDeg);
    double lam = NAN, fd = NAN;
    std::string note;
    std::vector<double> zd, v;
    if (std::isfinite(a)) {
      const auto prof = continuum::creep_profile(column_of(pt, gr, o, p, a));
      for (std::size_t i = 0; i < prof.z.size(); ++i) {
        zd.push_back(prof.z[i] / gr.d);
        v.push_back(prof.v[i]);
      }
      const auto dl = slip::decay_length(slip::Profile{zd, v, {}}, pt.H_d);
      if (dl.found) lam = dl.lambda;
      else note = dl.reason;
      std::vector<double> wz, wv;
      for (std::size_t i = 0; i < zd.size(); ++i)
        if (zd[i] <= slip::kDecayWindowFraction * pt.H_d) { wz.push_back(zd[i]); wv.push_back(v[i]); }
      if (wz.size() >= 2 && wv.front() > 0) {
        const auto f = slip::failure_depth_from_data(wz, wv, 0.1);
        if (f.found) fd = f.depth;
      }
    } else {
      note = "no tilt below 60 deg carries the R = 0 flux";
    }
    out.lambda_d.push_back(lam);
    out.failure_d.push_back(fd);
    out.note.push_back(note);
    out.depth_d.push_back(std::move(zd));
    out.speed.push_back(std::move(v));
  }
  std::vector<double> x, y;
  for (std::size_t i = 0; i < dem.size(); ++i)
    if (dem[i].R >= o.slope_R_min && std::isfinite(out.alpha_deg[i])) { x.push_back(dem[i].R); y.push_back(out.alpha_deg[i]); }
  if (x.size() >= 2) out.slope = slip::fit_line(x, y).slope;
  return out;
}

// A prediction's error where the calibration's covariance is singular (a parameter at the edge of its range)
// is unknown: the verdicts then rest on the DEM's errors alone (CreepCalibration::singular says so).
double known(double err) { return std::isfinite(err) ? err : 0.0; }

// A continuum profile without an exponential in the window is a plug (its lambda exceeds the column):
// against a DEM lambda whose band ends below the column height it differs; otherwise the verdict is the
// three-valued one of the two numbers.
std::string lambda_verdict(const PredictedPoint& p, const EnsemblePoint& d, const PredictOptions& o) {
  if (!std::isfinite(p.lambda_d) && !p.depth_d.empty() && std::isfinite(d.lambda_d)) {
    const double band_top = d.lambda_d * (1 + o.lambda_tol_rel) + 2 * (std::isfinite(d.lambda_err) ? d.lambda_err : 0);
    return band_top < d.H_d ? "differs" : "inconclusive";
  }
  return slip::verdict(p.lambda_d, std::hypot(known(p.lambda_err), d.lambda_err), d.lambda_d, o.lambda_tol_rel * d.lambda_d);
}

// A continuum flow that keeps more than a tenth of its surface speed over the whole window reaches deeper
// than 0.8 H: against a DEM failure depth whose band ends above that it differs.
std::string failure_verdict(const PredictedPoint& p, const EnsemblePoint& d, const PredictOptions& o) {
  const double window = slip::kDecayWindowFraction * d.H_d;
  const double derr = std::isfinite(d.failure_err) ? d.failure_err : 0;
  if (!std::isfinite(p.failure_d) && !p.depth_d.empty() && std::isfinite(d.failure_d))
    return d.failure_d + o.failure_tol_d + 2 * derr < window ? "differs" : "inconclusive";
  if (!std::isfinite(p.failure_d) && !p.depth_d.empty() && !std::isfinite(d.failure_d)) return "inconclusive";
  if (std::isfinite(p.failure_d) && !std::isfinite(d.failure_d))
    return p.failure_d + o.failure_tol_d + 2 * known(p.failure_err) < window ? "differs" : "inconclusive";
  return slip::verdict(p.failure_d, std::hypot(known(p.failure_err), derr), d.failure_d, o.failure_tol_d);
}

// The dip of a 3D sweep (Prediction::dip_*): at the R > 0 of the DEM's lowest mean, both sides against the
// DEM's alpha_r(0), which the prediction is calibrated at.
template <class Err>
void set_dip(Prediction& res, const Outputs& mid, Err err) {
  const auto& dem = res.dem;
  if (std::none_of(dem.begin(), dem.end(), [](const EnsemblePoint& p) { return p.wall_gap_d > 0; })) return;
  std::size_t z = dem.size(), k = dem.size();
  for (std::size_t i = 0; i < dem.size(); ++i) {
    if (dem[i].R == 0) z = i;
    else if (std::isfinite(dem[i].alpha_deg) && (k == dem.size() || dem[i].alpha_deg < dem[k].alpha_deg)) k = i;
  }
  if (z == dem.size() || k == dem.size()) return;
  res.dip_R = dem[k].R;
  // Per base pile where the points share their piles (the scatter between piles cancels), else unpaired.
  const bool paired = std::isfinite(dem[k].drop_from_zero_deg) && std::isfinite(dem[k].drop_from_zero_err);
  res.dem_dip = paired ? dem[k].drop_from_zero_deg : dem[z].alpha_deg - dem[k].alpha_deg;
  res.dem_dip_err = paired ? dem[k].drop_from_zero_err : std::hypot(dem[z].alpha_err, dem[k].alpha_err);
  res.dip = dem[z].alpha_deg - mid.alpha_deg[k];
  res.dip_err = err([k](const Outputs& x) { return x.alpha_deg[k]; });
  res.dip_verdict = slip::verdict(res.dip, std::hypot(known(res.dip_err), res.dem_dip_err), res.dem_dip, res.opts.dip_tol_deg);
}

void check_inputs(const std::vector<EnsemblePoint>& dem, const PredictOptions& o) {
  if (!(o.A > 0 && std::isfinite(o.A))) throw InputError("predict: A = " + std::to_string(o.A) + " must be positive");
  if (!(o.b > 0)) throw InputError("predict: b = " + std::to_string(o.b) + " must be positive");
  if (o.cells < 20) throw InputError("predict: cells = " + std::to_string(o.cells) + " must be at least 20");
  if (!(o.wall_ratio >= 0 && std::isfinite(o.wall_ratio)))
    throw InputError("predict: wall_ratio = " + std::to_string(o.wall_ratio) + " must be finite and >= 0");
  const auto zeros = std::count_if(dem.begin(), dem.end(), [](const EnsemblePoint& p) { return p.R == 0; });
  if (zeros == 0) throw InputError("predict: no R = 0 point to calibrate at (magnet.R = 0)");
  if (zeros > 1)
    throw InputError("predict: " + std::to_string(zeros) + " points at R = 0: the sweep must be one R sweep (zero-field piles "
                     "of other conditions go in as zero-field points, --zero-field)");
  if (std::none_of(dem.begin(), dem.end(), [](const EnsemblePoint& p) { return p.R > 0; }))
    throw InputError("predict: no point with magnet.R > 0 to predict");
  for (const auto& p : dem) {
    if (!(p.H_d > 0)) throw InputError("predict: pile height H_d = " + std::to_string(p.H_d) + " at R = " + std::to_string(p.R));
    if (!(p.phi > 0 && p.phi <= 1)) throw InputError("predict: phi = " + std::to_string(p.phi) + " at R = " + std::to_string(p.R));
    if (p.depth_d.size() != p.speed.size() || p.speed.size() != p.speed_err.size())
      throw InputError("predict: profile arrays of R = " + std::to_string(p.R) + " differ in length");
  }
}

}  // namespace

namespace {

// The fit's parameter vector: q[0] = ln(mu_s - tan of the steepest calibration heap); q[1] = ln A when A is
// fitted; then ln(g_s / sqrt(g / d)) per zero-field condition (the sweep's own first). Without side walls the
// column must lie below yield at every depth (else it flows throughout), hence mu_s > tan alpha0; with them
// mu(z) falls with depth, the surface layer may flow above yield over a creeping bulk (Jop et al.'s heap
// flow), and q[0] = ln mu_s.
// With side walls and PredictOptions::fit_wall_ratio, ln K follows (A's slot, if fitted, first).
struct Layout {
  bool fit_A = false;
  bool walls = false, fit_K = false;
  double t_max = 0;  // tan alpha0 of the steepest condition
  std::size_t kK = 1, gs0 = 1;
  Params2 of(const std::vector<double>& q, const PredictOptions& o, const Grains& gr, std::size_t cond) const {
    return {(walls ? 0.0 : t_max) + std::exp(q[0]), fit_A ? std::exp(q[1]) : o.A, std::exp(q[gs0 + cond]) * std::sqrt(gr.g / gr.d),
            fit_K ? std::exp(q[kK]) : o.wall_ratio};
  }
};

bool has_walls(const EnsemblePoint& p, const PredictOptions& o) {
  return o.side_walls && rubbing_walls(p) && o.wall_ratio > 0;
}

struct Datum {
  std::size_t cond;
  double depth_d, speed, sem;
};

CreepCalibration calibrate_at_zero(const std::vector<const EnsemblePoint*>& conds, const std::vector<std::string>& labels,
                                   const Grains& gr, const PredictOptions& o, Layout& lay, std::vector<double>& q_out,
                                   std::vector<double>& cov_out) {
  lay.fit_A = o.fit_A && conds.size() > 1;
  lay.t_max = 0;
  for (const auto* c : conds) lay.t_max = std::max(lay.t_max, std::tan(c->alpha_deg * kDeg));
  lay.walls = has_walls(*conds[0], o);
  lay.fit_K = lay.walls && o.fit_wall_ratio;
  lay.kK = lay.fit_A ? 2 : 1;
  lay.gs0 = lay.kK + (lay.fit_K ? 1 : 0);
  std::vector<Datum> data;
  for (std::size_t j = 0; j < conds.size(); ++j) {
    const auto& z0 = *conds[j];
    std::size_t used = 0;
    for (std::size_t i = 0; i < z0.depth_d.size(); ++i)
      if (z0.depth_d[i] <= slip::kDecayWindowFraction * z0.H_d && std::isfinite(z0.speed[i]) && z0.speed_err[i] > 0) {
        data.push_back({j, z0.depth_d[i], z0.speed[i], z0.speed_err[i]});
        ++used;
      }
    if (used < 4)
      throw InputError("predict: the zero-field profile '" + labels[j] + "' has " + std::to_string(used) +
                       " usable depths above 0.8 H (need 4)");
  }
  slip::LsqProblem prob;
  for (std::size_t i = 0; i < data.size(); ++i) {
    prob.x.push_back(static_cast<double>(i));
    prob.y.push_back(data[i].speed);
    prob.sigma.push_back(data[i].sem);
  }
  const std::size_t np = lay.gs0 + conds.size();
  prob.n_params = static_cast<int>(np);
  prob.absolute_sigma = true;
  // One column solve per condition and parameter vector: the model is evaluated at every depth for the same q.
  std::map<std::vector<double>, std::vector<continuum::CreepProfile>> cache;
  auto profile = [&](const double* qp, std::size_t cond) -> const continuum::CreepProfile& {
    std::vector<double> key(qp, qp + np);
    auto it = cache.find(key);
    if (it == cache.end()) {
      if (cache.size() > 64) cache.clear();
      std::vector<continuum::CreepProfile> all;
      for (std::size_t j = 0; j < conds.size(); ++j) {
        const auto p = lay.of(key, o, gr, j);
        all.push_back(continuum::creep_profile(column_of(*conds[j], gr, o, p, conds[j]->alpha_deg * kDeg)));
      }
      it = cache.emplace(std::move(key), std::move(all)).first;
    }
    return it->second[cond];
  };
  auto model = [&](const double* qp, double x) {
    const auto& d = data[static_cast<std::size_t>(x)];
    const auto& pr = profile(qp, d.cond);
    return interpolate_held(pr.z, pr.v, d.depth_d * gr.d);
  };
  prob.f = model;
  prob.df = [&](const double* qp, double x, double* grad) {
    std::vector<double> a(qp, qp + np), b(qp, qp + np);
    for (std::size_t k = 0; k < np; ++k) {
      a[k] += 1e-5;
      b[k] -= 1e-5;
      grad[k] = (model(a.data(), x) - model(b.data(), x)) / 2e-5;
      a[k] = b[k] = qp[k];
    }
  };
  // Start from the closed form: xi_0 = the DEM's lambda of the sweep's own R = 0 point, v(0) = mu g_s xi_0.
  std::vector<double> q0(np);
  const auto lam_of = [](const EnsemblePoint& p) { return std::isfinite(p.lambda_d) && p.lambda_d > 0 ? p.lambda_d : 4.0; };
  const double t0 = std::tan(conds[0]->alpha_deg * kDeg);
  const double excess0 = std::pow(o.A / lam_of(*conds[0]), 2);  // mu_s - tan alpha0 of the sweep's point
  q0[0] = std::log(std::max(excess0 - (lay.t_max - t0), 1e-3));
  if (lay.walls)  // Jop et al.: the flowing layer h ~ lambda deep sets tan alpha0 = mu_s + mu_w K h / W
    q0[0] = std::log(std::max(t0 - conds[0]->wall_friction * o.wall_ratio * lam_of(*conds[0]) / conds[0]->wall_gap_d, 0.05));
  if (lay.fit_A) q0[1] = std::log(o.A);
  if (lay.fit_K) q0[lay.kK] = std::log(o.wall_ratio);
  for (std::size_t j = 0; j < conds.size(); ++j) {
    const double first = conds[j]->speed.empty() ? 0.0 : conds[j]->speed.front();
    const double g_s = std::max(first, 1e-6) / (std::tan(conds[j]->alpha_deg * kDeg) * lam_of(*conds[j]) * gr.d);
    q0[lay.gs0 + j] = std::log(g_s / std::sqrt(gr.g / gr.d));
  }
  const auto fit = slip::least_squares(prob, q0);
  if (!fit.converged) throw RunError("predict: the zero-field calibration did not converge (" + fit.status_text + ")");
  q_out = fit.p;
  cov_out = fit.cov;
  CreepCalibration cal;
  const auto p = lay.of(fit.p, o, gr, 0);
  const double ex = std::exp(fit.p[0]);
  cal.alpha0_deg = conds[0]->alpha_deg;
  cal.H0_d = conds[0]->H_d;
  cal.mu_s = p.mu_s;
  cal.mu_s_err = ex * std::sqrt(fit.cov_at(0, 0));
  cal.A = p.A;
  cal.A_fitted = lay.fit_A;
  cal.A_err = lay.fit_A ? p.A * std::sqrt(fit.cov_at(1, 1)) : 0.0;
  cal.walls = lay.walls;
  cal.K = p.K;
  cal.K_err = lay.fit_K ? p.K * std::sqrt(fit.cov_at(static_cast<int>(lay.kK), static_cast<int>(lay.kK))) : 0.0;
  cal.g_s = p.g_s;
  const int g0 = static_cast<int>(lay.gs0);
  cal.ln_g_s_err = std::sqrt(fit.cov_at(g0, g0));
  cal.xi0_d = p.mu_s > t0 ? p.A / std::sqrt(p.mu_s - t0) : NAN;  // NaN: the surface layer flows (side walls)
  cal.reduced_chi2 = fit.reduced_chi2;
  cal.points = static_cast<int>(data.size());
  for (std::size_t j = 0; j < conds.size(); ++j) {
    const auto pj = lay.of(fit.p, o, gr, j);
    const auto& c = *conds[j];
    ZeroFieldFit z;
    z.label = labels[j];
    z.alpha0_deg = c.alpha_deg;
    z.H0_d = c.H_d;
    z.dem_lambda_d = c.lambda_d;
    z.dem_lambda_err = c.lambda_err;
    z.g_s = pj.g_s;
    z.ln_g_s_err = std::sqrt(fit.cov_at(g0 + static_cast<int>(j), g0 + static_cast<int>(j)));
    const double excess_j = pj.mu_s - std::tan(c.alpha_deg * kDeg);
    z.xi0_d = excess_j > 0 ? pj.A / std::sqrt(excess_j) : NAN;
    const auto prof = continuum::creep_profile(column_of(c, gr, o, pj, c.alpha_deg * kDeg));
    std::vector<double> zd;
    for (double zz : prof.z) zd.push_back(zz / gr.d);
    const auto dl = slip::decay_length(slip::Profile{zd, prof.v, {}}, c.H_d);
    z.lambda_d = dl.found ? dl.lambda : NAN;
    if (j == 0) cal.flux0 = prof.flux;
    cal.conditions.push_back(z);
  }
  return cal;
}

}  // namespace

Prediction predict(const std::vector<EnsemblePoint>& dem_in, const Grains& gr, const PredictOptions& o,
                   const std::vector<EnsemblePoint>& zero_field, const std::vector<std::string>& zero_labels) {
  check_inputs(dem_in, o);
  for (const auto& z : zero_field)
    if (z.R != 0) throw InputError("predict: a zero-field calibration point has R = " + std::to_string(z.R));
  Prediction res;
  res.opts = o;
  res.dem = dem_in;
  std::sort(res.dem.begin(), res.dem.end(), [](const auto& a, const auto& b) { return a.R < b.R; });
  const auto& z0 = *std::find_if(res.dem.begin(), res.dem.end(), [](const auto& p) { return p.R == 0; });
  std::vector<const EnsemblePoint*> conds{&z0};
  std::vector<std::string> labels{"sweep R = 0"};
  for (std::size_t j = 0; j < zero_field.size(); ++j) {
    conds.push_back(&zero_field[j]);
    labels.push_back(j < zero_labels.size() ? zero_labels[j] : "zero field " + std::to_string(j + 1));
  }
  Layout lay;
  std::vector<double> q, cov;
  res.cal = calibrate_at_zero(conds, labels, gr, o, lay, q, cov);
  if (res.cal.A_fitted && !(res.cal.A_err < kMaxRelativeAError * res.cal.A)) {
    std::ostringstream note;
    note.precision(3);
    note << "the " << conds.size() << " zero-field conditions leave A unidentified (fit: A = " << res.cal.A << " +- "
         << res.cal.A_err << "; " << why_A_unidentified(conds) << "); A fixed at " << o.A;
    // Calibrate on the sweep's own zero-field point alone; the others stay as a test of the column: at
    // fixed A its lambda at their angles, against theirs.
    auto fixed = o;
    fixed.fit_A = false;
    res.cal = calibrate_at_zero({&z0}, {labels[0]}, gr, fixed, lay, q, cov);
    res.cal.A_note = note.str() + "; calibrated on the sweep's own R = 0 point, the other conditions are not fitted";
    const auto p = lay.of(q, fixed, gr, 0);
    for (std::size_t j = 1; j < conds.size(); ++j) {
      const auto& c = *conds[j];
      ZeroFieldFit z;
      z.label = labels[j] + " (not fitted)";
      z.alpha0_deg = c.alpha_deg;
      z.H0_d = c.H_d;
      z.dem_lambda_d = c.lambda_d;
      z.dem_lambda_err = c.lambda_err;
      z.g_s = NAN;
      z.ln_g_s_err = NAN;
      const double excess = p.mu_s - std::tan(c.alpha_deg * kDeg);
      z.xi0_d = excess > 0 ? p.A / std::sqrt(excess) : NAN;
      const auto prof = continuum::creep_profile(column_of(c, gr, fixed, p, c.alpha_deg * kDeg));
      std::vector<double> zd;
      for (double zz : prof.z) zd.push_back(zz / gr.d);
      const auto dl = slip::decay_length(slip::Profile{zd, prof.v, {}}, c.H_d);
      z.lambda_d = dl.found ? dl.lambda : NAN;
      res.cal.conditions.push_back(z);
    }
  }
  const double a0 = z0.alpha_deg * kDeg;
  auto run = [&](const std::vector<double>& qq) {
    const auto p = lay.of(qq, o, gr, 0);
    const double q0 = continuum::creep_profile(column_of(z0, gr, o, p, a0)).flux;
    return outputs(res.dem, gr, o, p, q0, a0);
  };
  const Outputs mid = run(q);
  // Error propagation: J C J^T over the parameters the prediction depends on (mu_s, A if fitted, the sweep's g_s).
  std::vector<std::size_t> ks{0};
  if (lay.fit_A) ks.push_back(1);
  if (lay.fit_K) ks.push_back(lay.kK);
  ks.push_back(lay.gs0);
  const double h = 1e-3;
  std::vector<Outputs> plus, minus;
  for (auto k : ks) {
    auto a = q, b = q;
    a[k] += h;
    b[k] -= h;
    plus.push_back(run(a));
    minus.push_back(run(b));
  }
  const std::size_t np = q.size();
  for (auto k : ks) res.cal.singular = res.cal.singular || !(cov[k * np + k] >= 0 && std::isfinite(cov[k * np + k]));
  auto err = [&](auto get) {
    double v = 0;
    for (std::size_t i = 0; i < ks.size(); ++i)
      for (std::size_t j = 0; j < ks.size(); ++j) {
        const double ji = (get(plus[i]) - get(minus[i])) / (2 * h), jj = (get(plus[j]) - get(minus[j])) / (2 * h);
        v += ji * jj * cov[ks[i] * np + ks[j]];
      }
    return std::sqrt(std::max(v, 0.0));
  };
  for (std::size_t i = 0; i < res.dem.size(); ++i) {
    const auto& d = res.dem[i];
    PredictedPoint pp;
    pp.R = d.R;
    pp.alpha_deg = mid.alpha_deg[i];
    pp.alpha_err = err([i](const Outputs& x) { return x.alpha_deg[i]; });
    pp.lambda_d = mid.lambda_d[i];
    pp.lambda_err = err([i](const Outputs& x) { return x.lambda_d[i]; });
    pp.failure_d = mid.failure_d[i];
    pp.failure_err = err([i](const Outputs& x) { return x.failure_d[i]; });
    pp.lambda_note = mid.note[i];
    pp.depth_d = mid.depth_d[i];
    pp.speed = mid.speed[i];
    pp.lambda_verdict = lambda_verdict(pp, d, o);
    pp.failure_verdict = failure_verdict(pp, d, o);
    res.points.push_back(std::move(pp));
  }
  res.slope = mid.slope;
  res.slope_err = err([](const Outputs& x) { return x.slope; });
  std::vector<double> x, y, s;
  for (const auto& d : res.dem)
    if (d.R >= o.slope_R_min && std::isfinite(d.alpha_deg) && d.alpha_err > 0) {
      x.push_back(d.R);
      y.push_back(d.alpha_deg);
      s.push_back(d.alpha_err);
    }
  if (x.size() >= 3) {
    const auto f = slip::fit_line(x, y, s);
    res.dem_slope = f.slope;
    res.dem_slope_err = slip::slope_err_with_scatter(f);
    res.dem_slope_chi2 = f.reduced_chi2;
  } else {
    res.dem_slope = res.dem_slope_err = res.dem_slope_chi2 = NAN;
  }
  res.slope_verdict = slip::verdict(res.slope, std::hypot(known(res.slope_err), res.dem_slope_err), res.dem_slope, o.slope_tol);
  set_dip(res, mid, err);
  return res;
}

}  // namespace magpile::coupling
