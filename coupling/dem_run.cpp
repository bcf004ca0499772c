#include "coupling/dem_run.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/errors.hpp"
#include "core/h5.hpp"
#include "coupling/kappa_probe.hpp"

namespace magpile::coupling {

DemRun read_dem_run(const std::string& path) {
  const H5Reader r(path);
  const std::string kind = r.attr_string("/", "kind");
  if (kind != "dem.run") throw InputError("'" + path + "' is a " + kind + " file, not a DEM pile run (dem.run)");
  DemRun run;
  run.path = path;
  run.R = r.attr_double("/parameters", "magnet.R");
  run.d = r.attr_double("/parameters", "grain.diameter");
  run.rho = r.attr_double("/parameters", "grain.density");
  run.g = r.attr_double("/parameters", "gravity.g");
  run.length = r.attr_double("/parameters", "container.length");
  run.mu_contact = r.attr_double("/parameters", "friction.mu");
  run.walls = r.attr_string("/parameters", "walls.model");
  run.walls_p = r.attr_double("/parameters", "walls.p");
  run.walls_beta = r.attr_double("/parameters", "walls.beta");
  run.walls_mu = r.attr_double("/parameters", "walls.mu");
  run.alpha_deg = r.attr_double("/repose", "alpha_mean_deg");
  run.alpha_sem_deg = r.attr_double("/repose", "alpha_sem_deg");
  run.profile.depth = r.doubles("/profile/depth");
  run.profile.speed = r.doubles("/profile/speed");
  run.profile.sem = r.doubles("/profile/speed_sem");
  run.profile_x = r.attr_double("/profile", "x_m");

  // Pile height and packing at the profile column, from the final configuration.
  const auto x = r.doubles("/final/x"), y = r.doubles("/final/y"), dia = r.doubles("/final/diameter");
  const double half = 2.0 * run.d;
  double top = 0;
  for (std::size_t i = 0; i < x.size(); ++i)
    if (std::abs(x[i] - run.profile_x) < half) top = std::max(top, y[i] + dia[i] / 2);
  if (!(top > 4 * run.d)) throw InputError("'" + path + "': no pile at the profile column x = " + std::to_string(run.profile_x) + " m");
  run.surface_height = top;
  // Area fraction of the discs (sphere cross-sections) in a window of the bulk, clipped to the window.
  const double x0 = run.profile_x - 3 * run.d, x1 = run.profile_x + 3 * run.d, y0 = 1.5 * run.d, y1 = top - 2 * run.d;
  double area = 0;
  for (std::size_t i = 0; i < x.size(); ++i)
    if (x[i] > x0 && x[i] < x1 && y[i] > y0 && y[i] < y1) area += std::numbers::pi * dia[i] * dia[i] / 4;
  const double phi_area = area / ((x1 - x0) * (y1 - y0));
  run.solid_fraction = 2.0 * phi_area / 3.0;  // spheres of diameter d in a slab of thickness d

  if (r.exists("/magnetic/F_net")) {
    const double k = bulk_kappa(r.doubles("/magnetic/height_norm"), r.doubles("/magnetic/F_net"));
    if (std::isfinite(k)) run.kappa = k;
  }
  return run;
}

}  // namespace magpile::coupling
