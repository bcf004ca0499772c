// What the coupling layer reads from one DEM run file (kind dem.run, docs/hdf5-schema.md): the
// angle of repose, the velocity profile at x = L/4, the magnetic cancellation F_net/F_v and, from
// the final configuration, the pile height and packing at the profile column; in 3D also the
// transverse magnetic force F_a on the near-wall grains (§4.3.5), which calibrates the continuum's
// wall attraction the way F_net calibrates kappa.
#pragma once
#include <string>
#include <vector>

#include "core/common_params.hpp"
#include "slipmodel/decay_bootstrap.hpp"
#include "slipmodel/fit_profile.hpp"

namespace magpile::coupling {

struct DemRun {
  std::string path;
  PilePhysics physics;    // the run's grains, gravity, R, container and wall model (its /parameters)
  double mu_contact = 0;  // friction.mu of the contacts
  double alpha_deg = 0, alpha_sem_deg = 0;
  slip::Profile profile;  // depth [d], speed [m/s], sem [m/s]
  double profile_x = 0;   // [m]
  double surface_height = 0;  // pile height H at the profile column [m]
  double solid_fraction = 0;  // volume fraction phi of the column's bulk (coupling/column_packing.hpp)
  double wall_attraction = 0; // 3D: F_a / F_v near the front/back walls (/walls@F_a_Fv; 0 if absent)
  double kappa = -1;          // |F_net| / F_v averaged over the bulk (0.2-0.8 of the height); -1: no magnetic data
};

// InputError if the file is missing, truncated or not a dem.run file.
DemRun read_dem_run(const std::string& path);

// The run's averaging window in time blocks of the depth profile (/profile/blocks; `quantity` "speed" or
// "vx"), for slip::bootstrap_decay_length; empty (no blocks) for files written without them.
slip::ProfileBlocks read_profile_blocks(const std::string& path, const std::string& quantity);

}  // namespace magpile::coupling
