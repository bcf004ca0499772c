// The decay length of a run: the one definition magpile reports as lambda (analyze, fit, the coupling,
// the results ledger). Thesis §4.2.7 (Fig 4.13) reports a zero-field decay length of 3.8 d for the mean
// velocity against depth at x = L/4, which "decayed exponentially with depth", without saying how it
// was fitted (docs/fits.md sets the two side by side). magpile's definition, stated in full:
//   profile  the DEM's /profile/speed (mean speed of the grains per depth bin of observables.depth_bin,
//            1 d by default, in a column of half width observables.profile_halfwidth, 1 d, at x = L/4,
//            time-averaged over the averaging window), with its standard errors /profile/speed_sem;
//   window   depths 0 <= z <= 0.8 H, H the pile height at x = L/4 (the lowest fifth is the sticky base's
//            creep, which the exponential does not describe);
//   model    exp (slipmodel/profile_exp.hpp), least squares weighted by the standard errors;
//   error    the fit's covariance: the statistical error of one time-averaged profile (absolute when
//            weighted; scaled by the reduced chi^2 for a profile without sem), bins taken as independent.
//            Beside it, the time-resampling error of slipmodel/decay_bootstrap.hpp (a block bootstrap
//            over the averaging window). Neither contains the scatter between realisations; an
//            ensemble's lambda is the mean over realisations with their sem (the results ledger);
//   found    only when the fit is identified (fit_identify.hpp), lambda bounded by the pile height H.
// Other models and windows (`magpile fit`) are variants reported beside it under their own names. The
// thesis's text says it measured the horizontal velocity; the same fit to /profile/vx is the ledger's
// lambda_vx_d (coupling/run_summary.cpp). The speed carries a fluctuation floor that v_x does not (their
// ratio grows from ~1.2 at the surface to ~4 at 12 d in zero-field piles), so its lambda is the longer.
#pragma once
#include <limits>
#include <string>

#include "slipmodel/fit_profile.hpp"

namespace magpile::slip {

inline constexpr double kDecayWindowFraction = 0.8;  // of the pile height H
inline constexpr const char* kDecayModel = "exp";
// The definition in one line, for output files and the CLI.
inline constexpr const char* kDecayDefinition =
    "exp fit v0 exp(-z/lambda) to /profile/speed at x = L/4, least squares weighted by /profile/speed_sem, "
    "depths 0 <= z <= 0.8 H (slipmodel/decay_length.hpp)";

struct DecayLength {
  bool found = false;
  std::string reason;  // why not found ("fewer than 4 ... in the window", "... not identified: <rule>", ...)
  double lambda = 0, lambda_err = 0;  // [d]
  double window_d = 0;                // the window's deepest depth, 0.8 H [d]
  std::size_t points = 0;
  double reduced_chi2 = std::numeric_limits<double>::quiet_NaN();  // also set when the fit ran but was not identified
  double surface_speed = 0;  // fitted v0 [m/s]
};

// profile in depth units of d (sem empty: unweighted); pile_height_d = H / d.
DecayLength decay_length(const Profile& profile, double pile_height_d);

}  // namespace magpile::slip
