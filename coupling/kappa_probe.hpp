// The DEM's magnetic cancellation factor kappa = |F_net| / F_v measured on the running pile, for the
// alongside mode (coupling/alongside.hpp). The DEM's own F_net (particles/observables.hpp, Fig 4.12) is
// a time average kept inside the Observer and written only at the end; the event hook sees the
// Simulation, so the probe takes the same measurement from it: in the profile column at x = L/4, per
// grain the sum of radial dipole forces F.r^ over all grains within the cutoff divided by its touching
// neighbours, binned in height normalised by the surface line (observables.height_bins bins), each
// sample's bin means accumulated like the Observer's. kappa is then |mean of the bulk bins' running
// means| over 0.2-0.8 of the height, exactly what coupling/dem_run.cpp takes from the run file.
#pragma once
#include <cstddef>
#include <limits>
#include <vector>

namespace magpile::dem {
class Simulation;
}

namespace magpile::coupling {

class KappaProbe {
 public:
  // Samples the pile now; false if there is no magnetic force, no surface line or no grain in the column.
  bool sample(const dem::Simulation& sim);
  // Bulk F_net/F_v of the last sample alone and of all samples so far (NaN before the first).
  double kappa_last() const { return last_; }
  double kappa_running() const;
  std::size_t samples() const { return samples_; }
  // Per-bin running means of F_net [F_v] (NaN where a bin never held a touching grain), bin centres.
  std::vector<double> bin_means() const;
  std::vector<double> bin_centres() const;

 private:
  std::vector<double> sum_, count_;
  std::size_t samples_ = 0;
  double last_ = std::numeric_limits<double>::quiet_NaN();
};

// The cohesion factor kappa = -mean of the finite F_net / F_v values among bins whose centre lies in [0.2, 0.8];
// NaN if none. Signed: positive where the dipole force at contacts attracts on average (F_net < 0, every 2D
// pile), negative where it repels (3D piles whose contacts lie mostly beside the field: a field along the
// walls' normal, or wide boxes at small R), which the columns take as a negative cohesion.
double bulk_kappa(const std::vector<double>& centres, const std::vector<double>& f_net);

}  // namespace magpile::coupling
