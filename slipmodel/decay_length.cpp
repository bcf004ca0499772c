#include "slipmodel/decay_length.hpp"

#include <cmath>

#include "core/errors.hpp"

namespace magpile::slip {

DecayLength decay_length(const Profile& profile, double pile_height_d) {
  DecayLength d;
  d.window_d = kDecayWindowFraction * pile_height_d;
  if (!(pile_height_d > 0)) {
    d.reason = "no pile height at the profile column";
    return d;
  }
  const Profile w = depth_window(profile, 0.0, d.window_d);
  d.points = w.depth.size();
  if (w.depth.size() < 4) {
    d.reason = "fewer than 4 sampled depth bins in the window 0-0.8 H";
    return d;
  }
  try {
    ProfileFitOptions o;
    o.absolute_sigma = !w.sem.empty();
    const auto fit = fit_profile(profile_model(kDecayModel), w, o);
    if (!fit.lsq.converged) {
      d.reason = "the exponential fit did not converge";
      return d;
    }
    if (!(fit.lambda > 0) || !std::isfinite(fit.lambda_err)) {
      d.reason = "the exponential fit gave no finite positive lambda";
      return d;
    }
    d.found = true;
    d.lambda = fit.lambda;
    d.lambda_err = fit.lambda_err;
    d.reduced_chi2 = fit.lsq.reduced_chi2;
    d.surface_speed = fit.surface_speed;
  } catch (const InputError& e) {
    d.reason = e.what();
  }
  return d;
}

}  // namespace magpile::slip
