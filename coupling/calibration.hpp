// Calibrating the continuum from DEM runs, where the physics says how:
//  * bulk friction mu = tan alpha_r(R = 0): a cohesionless pile rests at its angle of repose, which the
//    continuum's Mohr-Coulomb column reproduces without walls only if mu is the bulk, not the contact,
//    friction (friction.mu of the DEM is the grain-grain coefficient 0.5; the bulk value is lower);
//  * solid fraction phi from the DEM packing at x = L/4;
//  * cancellation factor kappa = |F_net| / F_v of the DEM's bulk (§4.2.6, thesis ~0.4);
//  * column height H = the DEM pile height at x = L/4 (per run: it grows with R).
#pragma once
#include <vector>

#include "coupling/dem_run.hpp"

namespace magpile::coupling {

struct Calibration {
  double mu = 0, mu_err = 0;        // from the zero-field run(s)
  double phi = 0, phi_spread = 0;   // mean and standard deviation over runs
  double kappa = 0, kappa_spread = 0;
  bool kappa_measured = false;      // false: no run had magnetic data, the given default is used
  int zero_field_runs = 0;
};

// InputError if there is no zero-field run (magnet.R = 0) to take mu from.
Calibration calibrate(const std::vector<DemRun>& runs, double kappa_default);

}  // namespace magpile::coupling
