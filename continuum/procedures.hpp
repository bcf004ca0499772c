// Continuum procedures on resolved parameters, the continuum's counterpart of particles/driver.cpp: the
// solver options of the continuum.* keys, a flow run from parameters, the dynamic angle of repose of a
// lowered steady flow, and the sweep of the static (and dynamic) angles over the cohesion strength R.
// The CLI (app/continuum_report.*) only prints, and writes JSON and HDF5, around these.
#pragma once
#include <string>
#include <vector>

#include "continuum/flow_solver.hpp"
#include "core/params.hpp"

namespace magpile::continuum {

SolverOptions solver_options_from_params(const Params& params);
// The steady profile at alpha0 as a kDof-interleaved state (continuum.initial = steady).
std::vector<double> steady_state(const FlowSpec& spec);
// Arrest angle (deg) of a steady flow started 2 deg above the yield angle and lowered at continuum.tilt_rate
// (default -1 deg/s), feeding off; NaN (with a note on stderr, prefixed by `who`) if it does not arrest
// within 10 deg.
double dynamic_repose_angle(const Params& params, const std::string& who);

struct FlowRun {
  FlowSpec spec;
  SolverOptions so;
  FlowResult res;
};
// Collective; times: if not empty, the profile output times.
FlowRun run_flow(const Params& params, bool progress, const std::vector<double>& times = {});

struct SweepResult {
  std::vector<double> R, alpha_max, failure_depth, alpha_r;  // angles in deg
  double dalpha_dR = 0, dalpha_r_dR = 0;                      // deg per unit R
  std::string alpha_r_method;  // "first stick-slip cycle" (fed, held column) or "lowered steady flow"
};
// dynamic: alpha_r(R) too — from the first stick-slip cycle of the same flow run at each R when the
// parameters feed a held column (NaN if none within continuum.t_end), else dynamic_repose_angle.
SweepResult sweep_R(Params params, const std::vector<double>& Rs, bool dynamic, const std::string& who);
// Least-squares slope of a sweep: slip::fit_line's (slipmodel/fit_line.hpp) from 3 points on; the
// two-point slope for 2, 0 for fewer, NaN if a value is not finite (an alpha_r that did not arrest).
double sweep_slope(const std::vector<double>& x, const std::vector<double>& y);

}  // namespace magpile::continuum
