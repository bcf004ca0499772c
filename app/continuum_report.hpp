// What `magpile continuum ...` and `magpile slip` share (app/cmd_continuum.cpp, app/cmd_slip.cpp): the static
// summary, the flow run from parameters with its JSON summary and HDF5 groups, the R sweep. One writer per
// group, so both commands write the layout docs/hdf5-schema.md describes.
#pragma once
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "continuum/column_static.hpp"
#include "continuum/flow_solver.hpp"
#include "core/h5.hpp"
#include "core/params.hpp"

namespace magpile::app::cont {

inline constexpr double kDeg = 57.29577951308232;  // 180 / pi

// alpha_max, where and at what depth the column fails, z*(alpha), the layered-block angles (eq. 4.6).
nlohmann::json static_summary(const continuum::ColumnSpec& c, const Params& params, double alpha);
// /static: margin profile at alpha on n + 1 depths, with the summary j's angles.
void write_static(H5Writer& w, const continuum::ColumnSpec& c, double alpha, int n, const nlohmann::json& j);

// start:stop:step with 0 <= start <= stop, step > 0 (InputError naming `what` otherwise).
std::vector<double> parse_range(const std::string& s, const std::string& what);
// Comma-separated increasing times (s) (InputError naming `what` otherwise).
std::vector<double> parse_times(const std::string& s, const std::string& what);

continuum::SolverOptions solver_options(const Params& params);
std::vector<double> steady_state(const continuum::FlowSpec& spec);
// Arrest angle of a steady flow started 2 deg above the yield angle and lowered at continuum.tilt_rate
// (default -1 deg/s), feeding off; NaN (with a note on stderr) if it does not arrest within 10 deg.
double dynamic_repose_angle(const Params& params, const std::string& who);
double fit_slope(const std::vector<double>& x, const std::vector<double>& y);  // least squares

struct FlowRun {
  continuum::FlowSpec spec;
  continuum::SolverOptions so;
  continuum::FlowResult res;
};
// Collective; times: if not empty, the profile output times.
FlowRun run_flow(const Params& params, bool progress, const std::vector<double>& times = {});
// JSON summary of a run (rank 0): surface speed, shear depths, lambda, events, stick-slip cycles, statistics.
nlohmann::json flow_summary(const FlowRun& fr);
// /flow, /events, /cycles (when there are any) and /solver.
void write_flow(H5Writer& w, const FlowRun& fr, const nlohmann::json& summary);

struct SweepResult {
  std::vector<double> R, alpha_max, failure_depth, alpha_r;
  double dalpha_dR = 0, dalpha_r_dR = 0;
  std::string alpha_r_method;  // "first stick-slip cycle" (fed, held column) or "lowered steady flow"
};
// dynamic: alpha_r(R) too — from the first stick-slip cycle of the same flow run at each R when the
// parameters feed a held column (NaN if none within continuum.t_end), else dynamic_repose_angle.
SweepResult sweep_R(Params params, const std::vector<double>& Rs, bool dynamic, const std::string& who);
nlohmann::json sweep_json(const SweepResult& s, bool dynamic);
void write_sweep(H5Writer& w, const SweepResult& s, bool dynamic);

}  // namespace magpile::app::cont
