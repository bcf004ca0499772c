// What `magpile continuum ...` and `magpile slip` share (app/cmd_continuum.cpp, app/cmd_slip.cpp): the static
// summary, the JSON summary and HDF5 groups of a flow run and of the R sweep (the procedures themselves are
// continuum/procedures.hpp). One writer per group, so both commands write the layout docs/hdf5-schema.md describes.
#pragma once
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "continuum/column_static.hpp"
#include "continuum/flow_solver.hpp"
#include "continuum/procedures.hpp"
#include "core/h5.hpp"
#include "core/params.hpp"
#include "core/units.hpp"

namespace magpile::app::cont {


// alpha_max, where and at what depth the column fails, z*(alpha), the layered-block angles (eq. 4.6).
nlohmann::json static_summary(const continuum::ColumnSpec& c, const Params& params, double alpha);
// /static: margin profile at alpha on n + 1 depths, with the summary j's angles.
void write_static(H5Writer& w, const continuum::ColumnSpec& c, double alpha, int n, const nlohmann::json& j);

// start:stop:step with 0 <= start <= stop, step > 0 (InputError naming `what` otherwise).
std::vector<double> parse_range(const std::string& s, const std::string& what);
// Comma-separated increasing times (s) (InputError naming `what` otherwise).
std::vector<double> parse_times(const std::string& s, const std::string& what);

using continuum::FlowRun;
using continuum::SweepResult;

// JSON summary of a run (rank 0): surface speed, shear depths, lambda, events, stick-slip cycles, statistics.
nlohmann::json flow_summary(const FlowRun& fr);
// /flow, /events, /cycles (when there are any) and /solver.
void write_flow(H5Writer& w, const FlowRun& fr, const nlohmann::json& summary);

nlohmann::json sweep_json(const SweepResult& s, bool dynamic);
void write_sweep(H5Writer& w, const SweepResult& s, bool dynamic);

}  // namespace magpile::app::cont
