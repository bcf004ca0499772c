// Fits of the velocity-profile models (profile_models.hpp) to a measured profile v(depth), and the
// choice between them by information criteria.
//  * fit_profile: weighted least squares (fit_least_squares.hpp) from several starting points
//    derived from the data (log-linear and log-quadratic regressions, a scan of kink depths), keeping
//    the converged optimum of lowest chi^2; then the derived quantities: the surface speed v(0), the
//    failure depth where the fitted v(z) = f v(0), and for model (b) the kink depth, each with a
//    standard error propagated from the covariance (delta method); and whether the fit identifies
//    its parameters (fit_identify.hpp: covariance, relative errors, physics bounds), with the reason
//    when it does not.
//  * select_profile_model: fits every model to the same points and ranks the identified ones by AIC
//    (with Akaike weights) and BIC; a fit that does not identify its parameters is no candidate.
// Depth in grain diameters [d] below the free surface, speeds in m/s. sem empty: unweighted.
#pragma once
#include <limits>
#include <string>
#include <vector>

#include "slipmodel/fit_identify.hpp"
#include "slipmodel/fit_least_squares.hpp"
#include "slipmodel/profile_models.hpp"

namespace magpile::slip {

struct Profile {
  std::vector<double> depth;  // [d]
  std::vector<double> speed;  // [m/s]
  std::vector<double> sem;    // standard errors of speed [m/s]; empty: unweighted
};

// The points with min_depth <= depth <= max_depth that carry information: a point whose depth or
// speed is not finite (the DEM writes NaN for empty depth bins, e.g. below the pile base) or, in a
// weighted profile, whose standard error is not finite and positive (a bin sampled once) is dropped,
// and counted in *dropped. InputError if the arrays differ in length or the window is inverted.
Profile depth_window(const Profile& p, double min_depth, double max_depth, std::size_t* dropped = nullptr);

struct ProfileFitOptions {
  double failure_fraction = 0.1;  // f in v(z_f) = f v(0)
  bool absolute_sigma = true;     // sem are standard errors (true) or relative weights (false)
  double length_bound = 0;        // [d] upper bound of lambda and w: the pile depth H; <= 0: unknown (fit_identify.hpp)
  double max_relative_error = kMaxRelativeError;  // identification limit on every parameter's relative error
};

struct ProfileFit {
  const ProfileModel* model = nullptr;
  LsqResult lsq;
  bool identified = false;  // converged and identified (fit_identify.hpp); false: see reason
  std::string reason;       // why not identified; empty when identified
  int starts = 0;  // starting points tried
  double surface_speed = 0, surface_speed_err = 0;  // fitted v(0) [m/s]
  double lambda = 0, lambda_err = 0;                // decay length [d]
  double failure_depth = 0, failure_depth_err = 0;  // fitted v(z) = f v(0) [d]
  double kink_depth = std::numeric_limits<double>::quiet_NaN();  // model (b) only [d]
  double kink_depth_err = std::numeric_limits<double>::quiet_NaN();
  bool kink_resolved = false;  // model (b): the kink lies strictly inside the fitted depth range
  std::vector<double> fitted;    // model at the data depths [m/s]
  std::vector<double> residual;  // data - model [m/s]
};

ProfileFit fit_profile(const ProfileModel& model, const Profile& prof, const ProfileFitOptions& opt = {});

struct ModelSelection {
  std::vector<ProfileFit> fits;  // in the order of profile_models() (or of the requested names)
  std::vector<double> delta_aic, delta_bic, akaike_weight;
  // Over the identified fits only; their delta_aic, delta_bic and Akaike weights likewise (NaN and 0
  // for the others).
  int best_aic = -1, best_bic = -1;  // indices into fits; -1 if none is identified
};

ModelSelection select_profile_model(const Profile& prof, const std::vector<std::string>& models,
                                    const ProfileFitOptions& opt = {});

}  // namespace magpile::slip
