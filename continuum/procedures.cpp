#include "continuum/procedures.hpp"

#include <cmath>
#include <iostream>

#include "continuum/feeding.hpp"
#include "continuum/petsc_session.hpp"
#include "core/errors.hpp"
#include "slipmodel/fit_line.hpp"
#include "core/units.hpp"

namespace magpile::continuum {

namespace {
}  // namespace

SolverOptions solver_options_from_params(const Params& params) {
  SolverOptions so;
  so.integrator = params.choice("continuum.integrator");
  so.linear_solver = params.choice("continuum.linear_solver");
  so.rtol = params.real("continuum.rtol");
  so.atol = params.real("continuum.atol");
  so.t_end = params.real("continuum.t_end");
  so.outputs = static_cast<int>(params.integer("continuum.outputs"));
  so.max_steps = params.integer("continuum.max_steps");
  so.v_arrest = params.real("continuum.v_arrest");
  return so;
}

std::vector<double> steady_state(const FlowSpec& spec) {
  const auto st0 = steady_profile(spec, spec.alpha0);
  std::vector<double> y0(kDof * spec.cells, 0.0);
  for (int i = 0; i < spec.cells; ++i) {
    y0[kDof * i + kV] = st0.v[i];
    y0[kDof * i + kTau] = st0.tau[i];
    y0[kDof * i + kG] = st0.g[i];
  }
  return y0;
}

double dynamic_repose_angle(const Params& params, const std::string& who) {
  auto spec = flow_from_params(params);
  spec.feed_rate = 0;
  spec.static_hold = false;
  auto yield = spec.col;
  yield.min_depth = 0;
  const double ay = max_stable_angle(yield).alpha_max;
  spec.alpha0 = ay + 2.0 / kDegPerRad;
  spec.tilt_rate = spec.tilt_rate < 0 ? spec.tilt_rate : -1.0 / kDegPerRad;
  auto so = solver_options_from_params(params);
  so.t_end = (10.0 / kDegPerRad) / -spec.tilt_rate;
  so.outputs = 1;
  const auto y0 = steady_state(spec);
  try {
    const auto res = run_flow(spec, so, &y0);
    for (const auto& e : res.events)
      if (e.kind == "arrest") return e.alpha * kDegPerRad;
  } catch (const RunError& e) {
    std::cerr << who << ": R = " << params.real("magnet.R") << ": " << e.what() << "\n";
    return std::nan("");
  }
  std::cerr << who << ": R = " << params.real("magnet.R") << ": no arrest within 10 degrees below the yield angle\n";
  return std::nan("");
}

FlowRun run_flow(const Params& params, bool progress, const std::vector<double>& times) {
  FlowRun fr;
  fr.spec = flow_from_params(params);
  fr.so = solver_options_from_params(params);
  fr.so.progress = progress;
  fr.so.output_times = times;
  ensure_petsc();
  std::vector<double> y0;
  if (params.choice("continuum.initial") == "steady") y0 = steady_state(fr.spec);
  fr.res = run_flow(fr.spec, fr.so, y0.empty() ? nullptr : &y0);
  return fr;
}

double sweep_slope(const std::vector<double>& x, const std::vector<double>& y) {
  if (x.size() < 2) return 0.0;
  for (std::size_t i = 0; i < x.size(); ++i)
    if (!std::isfinite(x[i]) || !std::isfinite(y[i])) return std::nan("");
  if (x.size() == 2) return (y[1] - y[0]) / (x[1] - x[0]);
  return slip::fit_line(x, y).slope;
}

SweepResult sweep_R(Params params, const std::vector<double>& Rs, bool dynamic, const std::string& who) {
  SweepResult s;
  s.R = Rs;
  if (dynamic) ensure_petsc();
  const bool fed = params.real("continuum.feed_rate") > 0 && params.boolean("continuum.static_hold");
  s.alpha_r_method = fed ? "first stick-slip cycle" : "lowered steady flow";
  for (double R : Rs) {
    params.set_value("magnet.R", R, "--R");
    const auto c = column_from_params(params);
    const auto lim = max_stable_angle(c);
    s.alpha_max.push_back(lim.alpha_max * kDegPerRad);
    s.failure_depth.push_back(lim.failure_depth);
    if (!dynamic) continue;
    if (!fed) {
      s.alpha_r.push_back(dynamic_repose_angle(params, who));
      continue;
    }
    const auto cycles = stick_slip_cycles(run_flow(params, false).res.events);
    if (cycles.empty()) std::cerr << who << ": R = " << R << ": no stick-slip cycle within continuum.t_end\n";
    s.alpha_r.push_back(cycles.empty() ? std::nan("") : cycles.front().alpha_r * kDegPerRad);
  }
  s.dalpha_dR = sweep_slope(Rs, s.alpha_max);
  if (dynamic) s.dalpha_r_dR = sweep_slope(Rs, s.alpha_r);
  return s;
}

}  // namespace magpile::continuum
