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
#include "slipmodel/decay_length.hpp"
#include "slipmodel/ensemble.hpp"
#include "slipmodel/fit_least_squares.hpp"
#include "slipmodel/fit_line.hpp"
#include "slipmodel/profile_failure.hpp"

namespace magpile::coupling {

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

// The bulk of kappa(z): its mean over 0.2-0.8 of the height (Fig 4.12's bulk, as coupling/calibration.hpp).
double bulk_kappa(const EnsemblePoint& pt) {
  double s = 0;
  int n = 0;
  for (std::size_t i = 0; i < pt.kappa.size(); ++i)
    if (pt.height_norm[i] >= 0.2 && pt.height_norm[i] <= 0.8 && std::isfinite(pt.kappa[i])) { s += pt.kappa[i]; ++n; }
  return n ? s / n : 0.0;
}

// The creep column of one sweep point at tilt alpha [rad], with mu_s and g_s.
continuum::CreepColumn column_of(const EnsemblePoint& pt, const Grains& gr, const PredictOptions& o, double mu_s,
                                 double g_s, double alpha) {
  continuum::CreepColumn c;
  c.phi = pt.phi;
  c.rho = gr.rho;
  c.g = gr.g;
  c.d = gr.d;
  c.H = pt.H_d * gr.d;
  c.alpha = alpha;
  c.k.mu_s = mu_s;
  c.k.A = o.A;
  c.k.b = o.b;
  c.surface_fluidity = g_s;
  c.cells = o.cells;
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

double interp(const std::vector<double>& x, const std::vector<double>& y, double at) {
  if (at <= x.front()) return y.front();
  if (at >= x.back()) return y.back();
  const auto hi = static_cast<std::size_t>(std::upper_bound(x.begin(), x.end(), at) - x.begin());
  const double t = (at - x[hi - 1]) / (x[hi] - x[hi - 1]);
  return y[hi - 1] + t * (y[hi] - y[hi - 1]);
}

// Calibration parameters: q[0] = ln(mu_s - tan alpha0), q[1] = ln(g_s / sqrt(g / d)).
struct Params2 {
  double mu_s, g_s;
};
Params2 unpack(const double* q, double tan0, const Grains& gr) {
  return {tan0 + std::exp(q[0]), std::exp(q[1]) * std::sqrt(gr.g / gr.d)};
}

struct Outputs {
  std::vector<double> alpha_deg, lambda_d, failure_d;
  std::vector<std::string> note;
  std::vector<std::vector<double>> depth_d, speed;
  double slope = NAN;
};

double flux_at(const EnsemblePoint& pt, const Grains& gr, const PredictOptions& o, Params2 p, double a) {
  return continuum::creep_profile(column_of(pt, gr, o, p.mu_s, p.g_s, a)).flux;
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
      const auto prof = continuum::creep_profile(column_of(pt, gr, o, p.mu_s, p.g_s, a));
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

void check_inputs(const std::vector<EnsemblePoint>& dem, const PredictOptions& o) {
  if (!(o.A > 0 && std::isfinite(o.A))) throw InputError("predict: A = " + std::to_string(o.A) + " must be positive");
  if (!(o.b > 0)) throw InputError("predict: b = " + std::to_string(o.b) + " must be positive");
  if (o.cells < 20) throw InputError("predict: cells = " + std::to_string(o.cells) + " must be at least 20");
  if (std::none_of(dem.begin(), dem.end(), [](const EnsemblePoint& p) { return p.R == 0; }))
    throw InputError("predict: no R = 0 point to calibrate at (magnet.R = 0)");
  for (const auto& p : dem) {
    if (!(p.H_d > 0)) throw InputError("predict: pile height H_d = " + std::to_string(p.H_d) + " at R = " + std::to_string(p.R));
    if (!(p.phi > 0 && p.phi <= 1)) throw InputError("predict: phi = " + std::to_string(p.phi) + " at R = " + std::to_string(p.R));
    if (p.depth_d.size() != p.speed.size() || p.speed.size() != p.speed_err.size())
      throw InputError("predict: profile arrays of R = " + std::to_string(p.R) + " differ in length");
  }
}

}  // namespace

namespace {

CreepCalibration calibrate_at_zero(const EnsemblePoint& z0, const Grains& gr, const PredictOptions& o,
                                   std::vector<double>& q_out, std::vector<double>& cov_out) {
  const double a0 = z0.alpha_deg * kDeg, tan0 = std::tan(a0);
  slip::LsqProblem prob;
  for (std::size_t i = 0; i < z0.depth_d.size(); ++i)
    if (z0.depth_d[i] <= slip::kDecayWindowFraction * z0.H_d && std::isfinite(z0.speed[i]) && z0.speed_err[i] > 0) {
      prob.x.push_back(z0.depth_d[i]);
      prob.y.push_back(z0.speed[i]);
      prob.sigma.push_back(z0.speed_err[i]);
    }
  if (prob.x.size() < 4)
    throw InputError("predict: the R = 0 profile has " + std::to_string(prob.x.size()) + " usable depths above 0.8 H (need 4)");
  prob.n_params = 2;
  prob.absolute_sigma = true;
  // One column solve per parameter vector: the model is evaluated at every depth for the same q.
  std::map<std::pair<double, double>, continuum::CreepProfile> cache;
  auto profile = [&](const double* q) -> const continuum::CreepProfile& {
    const auto key = std::make_pair(q[0], q[1]);
    auto it = cache.find(key);
    if (it == cache.end()) {
      if (cache.size() > 64) cache.clear();
      const auto p = unpack(q, tan0, gr);
      it = cache.emplace(key, continuum::creep_profile(column_of(z0, gr, o, p.mu_s, p.g_s, a0))).first;
    }
    return it->second;
  };
  auto model = [&](const double* q, double x) {
    const auto& pr = profile(q);
    return interp(pr.z, pr.v, x * gr.d);
  };
  prob.f = model;
  prob.df = [&](const double* q, double x, double* grad) {
    for (int k = 0; k < 2; ++k) {
      double qp[2] = {q[0], q[1]}, qm[2] = {q[0], q[1]};
      qp[k] += 1e-5;
      qm[k] -= 1e-5;
      grad[k] = (model(qp, x) - model(qm, x)) / 2e-5;
    }
  };
  // Start from the closed form: xi0 = the DEM's lambda, v(0) = mu g_s xi0.
  const double lam = std::isfinite(z0.lambda_d) && z0.lambda_d > 0 ? z0.lambda_d : 4.0;
  const double excess = std::pow(o.A / lam, 2);
  const double g_s = prob.y.front() / (tan0 * lam * gr.d);
  const auto fit = slip::least_squares(prob, {std::log(excess), std::log(g_s / std::sqrt(gr.g / gr.d))});
  if (!fit.converged) throw RunError("predict: the R = 0 calibration did not converge (" + fit.status_text + ")");
  q_out = fit.p;
  cov_out = fit.cov;
  CreepCalibration cal;
  const auto p = unpack(fit.p.data(), tan0, gr);
  cal.alpha0_deg = z0.alpha_deg;
  cal.H0_d = z0.H_d;
  cal.mu_s = p.mu_s;
  cal.g_s = p.g_s;
  const double ex = std::exp(fit.p[0]);
  cal.mu_s_err = ex * std::sqrt(fit.cov_at(0, 0));
  cal.ln_g_s_err = std::sqrt(fit.cov_at(1, 1));
  cal.cov_mu_lng = ex * fit.cov_at(0, 1);
  cal.xi0_d = o.A / std::sqrt(ex);
  cal.reduced_chi2 = fit.reduced_chi2;
  cal.points = static_cast<int>(prob.x.size());
  cal.flux0 = continuum::creep_profile(column_of(z0, gr, o, p.mu_s, p.g_s, a0)).flux;
  return cal;
}

// sqrt(J C J^T) for one output, J by central differences in the calibration parameters.
double propagated(double plus0, double minus0, double plus1, double minus1, const std::vector<double>& cov, double h) {
  const double j0 = (plus0 - minus0) / (2 * h), j1 = (plus1 - minus1) / (2 * h);
  const double v = j0 * j0 * cov[0] + 2 * j0 * j1 * cov[1] + j1 * j1 * cov[3];
  return std::sqrt(std::max(v, 0.0));
}

}  // namespace

Prediction predict(const std::vector<EnsemblePoint>& dem_in, const Grains& gr, const PredictOptions& o) {
  check_inputs(dem_in, o);
  Prediction res;
  res.opts = o;
  res.dem = dem_in;
  std::sort(res.dem.begin(), res.dem.end(), [](const auto& a, const auto& b) { return a.R < b.R; });
  const auto& z0 = *std::find_if(res.dem.begin(), res.dem.end(), [](const auto& p) { return p.R == 0; });
  std::vector<double> q, cov;
  res.cal = calibrate_at_zero(z0, gr, o, q, cov);
  const double a0 = z0.alpha_deg * kDeg, tan0 = std::tan(a0);
  auto run = [&](const std::vector<double>& qq) {
    const auto p = unpack(qq.data(), tan0, gr);
    const double q0 = continuum::creep_profile(column_of(z0, gr, o, p.mu_s, p.g_s, a0)).flux;
    return outputs(res.dem, gr, o, p, q0, a0);
  };
  const Outputs mid = run(q);
  const double h = 1e-3;
  const Outputs p0 = run({q[0] + h, q[1]}), m0 = run({q[0] - h, q[1]}), p1 = run({q[0], q[1] + h}), m1 = run({q[0], q[1] - h});
  for (std::size_t i = 0; i < res.dem.size(); ++i) {
    const auto& d = res.dem[i];
    PredictedPoint pp;
    pp.R = d.R;
    pp.alpha_deg = mid.alpha_deg[i];
    pp.alpha_err = propagated(p0.alpha_deg[i], m0.alpha_deg[i], p1.alpha_deg[i], m1.alpha_deg[i], cov, h);
    pp.lambda_d = mid.lambda_d[i];
    pp.lambda_err = propagated(p0.lambda_d[i], m0.lambda_d[i], p1.lambda_d[i], m1.lambda_d[i], cov, h);
    pp.failure_d = mid.failure_d[i];
    pp.failure_err = propagated(p0.failure_d[i], m0.failure_d[i], p1.failure_d[i], m1.failure_d[i], cov, h);
    pp.lambda_note = mid.note[i];
    pp.depth_d = mid.depth_d[i];
    pp.speed = mid.speed[i];
    pp.lambda_verdict = slip::verdict(pp.lambda_d, std::hypot(pp.lambda_err, d.lambda_err), d.lambda_d, o.lambda_tol_rel * d.lambda_d);
    pp.failure_verdict = slip::verdict(pp.failure_d, std::hypot(pp.failure_err, d.failure_err), d.failure_d, o.failure_tol_d);
    res.points.push_back(std::move(pp));
  }
  res.slope = mid.slope;
  res.slope_err = propagated(p0.slope, m0.slope, p1.slope, m1.slope, cov, h);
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
  res.slope_verdict = slip::verdict(res.slope, std::hypot(res.slope_err, res.dem_slope_err), res.dem_slope, o.slope_tol);
  return res;
}

}  // namespace magpile::coupling
