// Paired comparison: the DEM runs of a sweep in R and the continuum column on the same
// parameters, calibrated from those runs (calibration.hpp), side by side.
//
// Per run (one R): DEM angle of repose alpha_r with its standard error; the DEM velocity profile's
// decay length lambda (the one definition, slipmodel/decay_length.hpp) and failure depth (where v first falls to
// 0.1 v(0), read off the profile); the continuum's maximum stable angle alpha_max and depth of first
// failure (static Mohr-Coulomb), and the decay length and failure depth of its steady flow just above
// alpha_max (the same definition, unweighted, with the same H; the same reading on the same depth window). Across runs: d alpha/dR on both sides by line fits with uncertainties.
// Each pair gets a verdict against the stated tolerances.
#pragma once
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/params.hpp"
#include "coupling/calibration.hpp"

namespace magpile::coupling {

struct PairedOptions {
  double alpha_tol_deg = 3.0;    // |alpha_dem - alpha_cont|
  double lambda_tol_rel = 0.5;   // |lambda_dem - lambda_cont| / lambda_dem
  double slope_tol = 0.3;        // deg per unit R: the band of the three-valued verdict (slipmodel/ensemble.hpp)
  double slope_R_min = 0.0;      // fit d alpha/dR over R >= this (the thesis: non-linear below R = 2)
  double excess_angle_deg = 0.5; // continuum flow tilt above alpha_max
  double depth_window = 0.8;     // read failure depths over depth <= this fraction of H (lambda: always the definition's 0.8 H)
  double kappa_default = 0.4;    // when no run measured F_net
};

struct ProfileData { std::vector<double> depth, speed; };

struct PairedPoint {
  double R = 0, H = 0, H_d = 0;  // H: DEM pile height at the profile column [m], H_d in grain diameters
  double dem_alpha = 0, dem_alpha_err = 0;
  double dem_lambda = NAN, dem_lambda_err = NAN, dem_failure = NAN;
  double cont_alpha = 0, cont_failure_static = NAN;
  double cont_lambda = NAN, cont_lambda_err = NAN, cont_failure_flow = NAN;
  ProfileData dem_profile, cont_profile;
  std::string alpha_verdict, lambda_verdict;
};

struct PairedResult {
  Calibration cal;
  std::vector<PairedPoint> points;  // sorted by R
  double dem_slope = NAN, dem_slope_err = NAN, cont_slope = NAN, cont_slope_err = NAN;
  std::string slope_verdict;
  PairedOptions opts;
  std::vector<std::string> files;
};

// base: the parameter set for the continuum's own keys (continuum.*); the shared keys (grains, walls,
// R) are taken from each DEM run so both sides use the same values.
PairedResult compare(const std::vector<DemRun>& runs, const Params& base, const PairedOptions& opts);

// One HDF5 file (kind coupling.paired), a markdown and a CSV table next to it (same stem).
void write_paired(const PairedResult& res, const Params& base, const std::string& h5_path);
nlohmann::json to_json(const PairedResult& res);
std::string markdown_table(const PairedResult& res);

// A number for the markdown and CSV tables: 10 significant digits, shortest form.
std::string table_number(double v);

}  // namespace magpile::coupling
