// Avalanche statistics of a fed pile (thesis §4.2.7: the feed is slow enough that there is no constantly
// moving surface layer; the thesis gives no rate), from the recorded events of a DEM run (/events: avalanche_start and avalanche_stop, found by the
// kinetic-energy signal with hysteresis, particles/observables.hpp) over the run's averaging window:
//   rate      avalanches started per second, error sqrt(n) / T (counting; the loading between avalanches
//             makes them more regular than a Poisson process, so this error is an upper bound);
//   duration  mean time from start to stop [s];
//   mass      mean mass moved per avalanche, in mean grains (grains displaced more than
//             observables.avalanche_displacement between start and stop, or gone);
//   depth     mean depth the moved grains reached below the surface [d];
//   drop      mean alpha_before - alpha_after [deg] (instantaneous surface lines: noisy one by one).
// Errors of the means are the sem over avalanches.
#pragma once
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace magpile::coupling {

struct AvalancheEvent {
  double t_start = 0, duration = 0;                  // s
  double alpha_before = 0, alpha_after = 0;          // deg
  double depth_d = 0, mass_kg = 0;
};

struct AvalancheStats {
  std::size_t n = 0;          // started in the window
  std::size_t completed = 0;  // of those, stopped before its end (the means are over these)
  std::size_t insertions = 0, events = 0;  // avalanche_stats_of_run: grains inserted in the window, events in the file
  double window_s = 0;
  double rate_hz = 0, rate_err_hz = 0;
  double duration_s = 0, duration_err_s = 0;
  double mass_grains = 0, mass_err_grains = 0;
  double depth_d = 0, depth_err_d = 0;
  double drop_deg = 0, drop_err_deg = 0;
  double drop_positive_fraction = 0;  // of the completed avalanches, those with alpha_after < alpha_before
  double mass_kg = 0;                 // mean mass moved [kg]
};

// The avalanches that started in [t_from, t_end) and stopped (one still running at the end is left out
// of the means, counted in the rate). grain_mass: the mean grain's mass [kg].
AvalancheStats avalanche_stats(const std::vector<AvalancheEvent>& completed, std::size_t started, double t_from, double t_end,
                               double grain_mass);

// From a run file's /events over [t_from, t_end): InputError if the file has no /events.
AvalancheStats avalanche_stats_of_run(const std::string& path, double t_from, double t_end, double grain_mass);

// The ledger's observables: avalanche_rate_hz, avalanche_rate_err_hz, avalanche_duration_s, ..._err_s,
// avalanche_mass_grains, ..._err_grains, avalanche_depth_d, ..._err_d, avalanche_drop_deg, ..._err_deg,
// avalanche_count (null means where there were fewer than two avalanches).
nlohmann::json avalanche_observables(const AvalancheStats& s);

}  // namespace magpile::coupling
