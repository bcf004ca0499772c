// Whether a converged profile fit identifies its parameters, i.e. whether the data determine each of
// them and the values mean what the model says they mean. Levenberg-Marquardt "converges" on a
// parameter the data cannot see (an exponential profile fitted with a Gaussian width runs w off to
// 1e5 d with a flat chi^2), so convergence alone is not a result. A fit is identified when all of:
//  1. the optimiser converged (fit_least_squares.hpp's status);
//  2. the covariance is finite and positive definite (Cholesky succeeds, every variance > 0);
//  3. the parameters lie inside their physics bounds: speeds > 0; lengths (lambda, w) in
//     (0, length_bound], length_bound the pile depth H where the caller knows it, else twice the
//     deepest fitted depth (a decay length or width longer than the pile is no decay within it, and
//     a pile is at least as deep as its data); a kink depth strictly inside the fitted depths
//     (outside them the layer above it is not in the data);
//  4. every parameter's relative standard error is at most max_relative_error (50 % by default: the
//     value at least two standard errors from zero; all parameters of the profile models are
//     positive scales, so a relative error is meaningful for each).
// The first rule that fails is the reason.
#pragma once
#include <string>
#include <vector>

#include "slipmodel/fit_least_squares.hpp"
#include "slipmodel/profile_models.hpp"

namespace magpile::slip {

inline constexpr double kMaxRelativeError = 0.5;  // rule 4, default
inline constexpr double kLengthBoundDepths = 2.0;  // rule 3 without a pile depth: multiple of the deepest fitted depth

struct Identification {
  bool identified = false;
  std::string reason;  // empty when identified
};

// depth: the fitted depths [d]; length_bound <= 0: kLengthBoundDepths times the deepest of them.
Identification identify(const ProfileModel& m, const LsqResult& r, const std::vector<double>& depth,
                        double length_bound, double max_relative_error = kMaxRelativeError);

}  // namespace magpile::slip
