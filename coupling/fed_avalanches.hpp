// The fed column's avalanches against the DEM's (thesis §4.2.7: the feed is slow enough that the surface layer
// does not flow all the time; the DEM's statistics: slipmodel/slope_drops.hpp, where the records carry them, else
// coupling/avalanche_stats.hpp). Each DEM point (realisation means of one R of
// one pile geometry) is run as the fed, held column of continuum/feeding.hpp at the DEM's own geometry and feed:
//   column at x = L/4, H0 = the DEM's height there, alpha0 = its alpha_r, foot h_f = H0 - (3 L / 4) tan alpha_r
//     (the surface plane through the open edge);
//   feed   = the bulk area the inserted grains add per second, over the column's upstream area per height:
//     feed_rate = (grains per second) (pi d^2 / 4) / phi_2D / upstream, phi_2D = (3/2) phi, because the DEM's
//     phi is the volume fraction of spheres in a slab one diameter thick (coupling/column_packing.hpp);
//   rheology: calibrated at R = 0 only: the flow yields at mu_s = tan alpha_r(0) (the angle the zero-field heap
//     flows at) and the held column fails at friction.mu = tan(alpha_r(0) + drop(0)) (its angle before an
//     avalanche): Pouliquen's mu_start > mu_stop, the hysteresis that makes stick-slip; at R > 0 the cohesion
//     kappa R phi rho g d takes the DEM's bulk kappa = -F_net / F_v at that R (a depth input, as in predict).
// Reported per point: the column's rate, drop and duration of its stick-slip cycles over [t_skip, t_end) at
// that feed, with verdicts against the DEM's (agrees: the 2 sigma interval of the difference inside
// `tolerance` x the DEM's value); the share of the feed each sheds in avalanche drops,
//   share = rate * Delta(tan alpha) * (area per unit tan alpha) / (bulk area fed per second)
// (DEM: the whole heap pivots about its foot, area L^2 / 2 per unit tan alpha; column: its upstream area,
// i.e. rate (H_m - H_r) / feed_rate): 1 when every fed grain leaves in an avalanche (stick-slip), 0 for a
// steady flow; and, at each geometry's R = 0, the critical feed below which the column sticks and slips
// (bisection in log feed).
#pragma once
#include <cmath>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/params.hpp"

namespace magpile::coupling {

struct Measured {
  double value = NAN, err = NAN;
};

// One DEM point: realisation means (and their errors) of its records.
struct FedPilePoint {
  std::string label;                 // the geometry (the study's other swept keys), "" for none
  double R = 0;
  int n = 0;                         // realisations
  double length = 0, d = 0, rho = 0; // m: container.length, grain.diameter; kg/m^3: grain.density
  double height = 0, phi = 0;        // m at L/4; volume fraction (slab spheres)
  double alpha_r_deg = 0, kappa = 0; // kappa: -F_net / F_v in the bulk (R > 0; negative: repulsion)
  double grains_per_s = 0;           // 1 / (insert.interval dt)
  Measured rate_hz, drop_deg, duration_s, depth_d;
  std::string events = "kinetic-energy events";  // or "slope drops": what the DEM's avalanches were read from
};

struct FedColumnRun {
  int cycles = 0;                    // complete stick-slip cycles in the window
  double rate_hz = 0, drop_deg = NAN, duration_s = NAN, share = 0;
  double alpha_end_deg = NAN;        // the angle at t_end (a steady flow's angle)
};

struct FedOptions {
  double t_end = 5.0, t_skip = 0.5;  // s: run length; the first failure's transient left out of the rates
  int cells = 100;
  double tolerance = 0.3;            // relative band of the rate and drop verdicts
  int bisections = 5;                // of the critical feed, in log feed between feed / 64 and feed
};

// Bulk area per second the inserted grains add (m^2/s per unit width) and the feed rate of the column at L/4.
double fed_area_rate(const FedPilePoint& p);
double column_feed_rate(const FedPilePoint& p);
// The DEM's share of the feed shed in avalanche drops (see above); NaN without avalanches.
double dem_avalanche_share(const FedPilePoint& p);

// base: a full parameter set (the DEM's grains, gravity and cohesion law; continuum.* keys set here).
// Points of one label form a group calibrated at its own R = 0 point; a group without one is reported with
// an error. Collective over PETSc (continuum::ensure_petsc is called).
nlohmann::json fed_avalanche_report(const std::vector<FedPilePoint>& points, const Params& base, const FedOptions& o = {});
std::string fed_avalanche_markdown(const nlohmann::json& report);

}  // namespace magpile::coupling
