#include "slipmodel/decay_length.hpp"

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
    o.length_bound = pile_height_d;  // a decay length longer than the pile is no decay within it
    const auto fit = fit_profile(profile_model(kDecayModel), w, o);
    d.reduced_chi2 = fit.lsq.reduced_chi2;
    if (!fit.identified) {
      d.reason = "the exponential fit is not identified: " + fit.reason;
      return d;
    }
    d.found = true;
    d.lambda = fit.lambda;
    d.lambda_err = fit.lambda_err;
    d.surface_speed = fit.surface_speed;
  } catch (const InputError& e) {
    d.reason = e.what();
  }
  return d;
}

}  // namespace magpile::slip
