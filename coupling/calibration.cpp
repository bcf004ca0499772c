#include "coupling/calibration.hpp"

#include <cmath>
#include <numbers>

#include "core/errors.hpp"

namespace magpile::coupling {

namespace {
void mean_sd(const std::vector<double>& v, double& mean, double& sd) {
  mean = 0;
  for (double x : v) mean += x;
  mean /= static_cast<double>(v.size());
  sd = 0;
  for (double x : v) sd += (x - mean) * (x - mean);
  sd = v.size() > 1 ? std::sqrt(sd / static_cast<double>(v.size() - 1)) : 0.0;
}
}  // namespace

Calibration calibrate(const std::vector<DemRun>& runs, double kappa_default) {
  if (runs.empty()) throw InputError("calibration needs at least one DEM run");
  Calibration c;
  const double deg = std::numbers::pi / 180;
  double w_sum = 0, mu_sum = 0;
  std::vector<double> phis, kappas;
  for (const auto& r : runs) {
    phis.push_back(r.solid_fraction);
    if (r.physics.R > 0 && r.kappa > 0) kappas.push_back(r.kappa);
    if (r.physics.R != 0) continue;
    if (!std::isfinite(r.alpha_deg))
      throw InputError("calibration: the zero-field run '" + r.path + "' has no angle of repose (alpha_r is not finite: "
                       "the pile never spanned the container, so no time average started; run it longer)");
    ++c.zero_field_runs;
    const double mu = std::tan(r.alpha_deg * deg);
    const double err = (1 + mu * mu) * std::max(r.alpha_sem_deg, 1e-3) * deg;  // d tan(a) = sec^2(a) da
    mu_sum += mu / (err * err);
    w_sum += 1 / (err * err);
  }
  if (c.zero_field_runs == 0)
    throw InputError("calibration needs a zero-field DEM run (magnet.R = 0) to take the bulk friction from");
  c.mu = mu_sum / w_sum;
  c.mu_err = 1 / std::sqrt(w_sum);
  mean_sd(phis, c.phi, c.phi_spread);
  if (!kappas.empty()) {
    mean_sd(kappas, c.kappa, c.kappa_spread);
    c.kappa_measured = true;
  } else {
    c.kappa = kappa_default;
  }
  return c;
}

}  // namespace magpile::coupling
