// HDF5 input/output of the DEM: frozen configurations (positions, diameters, velocities, fixed
// flags; reusable by the benchmarks), checkpoints (complete state, so that a resumed run follows
// the same trajectory bit for bit) and the parameter set stored in a file.
#pragma once
#include <cstdint>
#include <string>

#include <nlohmann/json.hpp>

#include "core/h5.hpp"
#include "core/params.hpp"
#include "particles/dem.hpp"
#include "particles/observables.hpp"

namespace magpile::dem {

// Datasets under `group`: x, y, vx, vy, omega, phi, diameter (m...), fixed, id; with
// `dynamics` also fx, fy, torque, wall_xi (checkpoints).
void write_configuration(H5Writer& w, const std::string& group, const Grains& g, bool dynamics = false);
// Appends the grains of `group` to sim (ids kept; sim's next id set past them).
void read_configuration(const H5Reader& r, const std::string& group, Simulation& sim, bool dynamics = false);

// What a run has cost so far and which builds ran it: the wall and CPU seconds of all its parts, kept so
// that a resumed run's record counts the whole run, and its segments, one per process that stepped it
// ({git_commit, simd_target, cpu_model, from_step, to_step}): a run checkpointed on one machine and
// resumed on another from another commit says so in its output (/summary@segments) and its ledger
// record. read_checkpoint returns them (zeros and no segments for a checkpoint that has none).
struct RunCost {
  double wall_s = 0, cpu_s = 0;
  nlohmann::json segments = nlohmann::json::array();
};
// `earlier`'s segments followed by this process's, which stepped the run from step `from` to `to`.
nlohmann::json run_segments(const RunCost& earlier, std::int64_t from, std::int64_t to);
void write_checkpoint(const std::string& path, const Params& p, const Simulation& sim, Observer& obs, RunCost cost = {});
RunCost read_checkpoint(const std::string& path, Simulation& sim, Observer& obs);

// The parameter set recorded in a magpile HDF5 file, resolved against `schema`.
Params params_from_file(const H5Reader& r, const ParamSchema& schema);

}  // namespace magpile::dem
