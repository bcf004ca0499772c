#include "coupling/dem_run.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "core/errors.hpp"
#include "core/h5.hpp"
#include "coupling/column_packing.hpp"
#include "coupling/kappa_probe.hpp"

namespace magpile::coupling {

DemRun read_dem_run(const std::string& path) {
  const H5Reader r(path);
  const std::string kind = r.attr_string("/", "kind");
  if (kind != "dem.run") throw InputError("'" + path + "' is a " + kind + " file, not a DEM pile run (dem.run)");
  DemRun run;
  run.path = path;
  // The shared block as the run resolved it (core/common_params.hpp), from its /parameters.
  run.physics = PilePhysics::read([&](const char* k) { return r.attr_double("/parameters", k); },
                                  [&](const char* k) { return r.attr_int("/parameters", k); },
                                  [&](const char* k) { return r.attr_string("/parameters", k); });
  const PilePhysics& ph = run.physics;
  run.mu_contact = r.attr_double("/parameters", "friction.mu");
  run.alpha_deg = r.attr_double("/repose", "alpha_mean_deg");
  run.alpha_sem_deg = r.attr_double("/repose", "alpha_sem_deg");
  run.profile.depth = r.doubles("/profile/depth");
  run.profile.speed = r.doubles("/profile/speed");
  run.profile.sem = r.doubles("/profile/speed_sem");
  run.profile_x = r.attr_double("/profile", "x_m");

  // Pile height and packing at the profile column, from the final configuration.
  const auto x = r.doubles("/final/x"), y = r.doubles("/final/y"), dia = r.doubles("/final/diameter");
  std::vector<double> rad(dia.size());
  for (std::size_t i = 0; i < dia.size(); ++i) rad[i] = 0.5 * dia[i];
  if (ph.dim == 3 && r.exists("/walls")) {
    const double a = r.attr_double("/walls", "F_a_Fv");
    if (std::isfinite(a)) run.wall_attraction = a;
  }
  const ColumnPacking cp = column_packing(x.data(), y.data(), rad.data(), x.size(), run.profile_x, ph.d_mean, ph.width);
  if (!(cp.H > 4 * ph.d_mean)) throw InputError("'" + path + "': no pile at the profile column x = " + std::to_string(run.profile_x) + " m");
  run.surface_height = cp.H;
  run.solid_fraction = cp.phi;

  if (r.exists("/magnetic/F_net")) {
    const double k = bulk_kappa(r.doubles("/magnetic/height_norm"), r.doubles("/magnetic/F_net"));
    if (std::isfinite(k)) run.kappa = k;
  }
  return run;
}

slip::ProfileBlocks read_profile_blocks(const std::string& path, const std::string& quantity) {
  const H5Reader r(path);
  slip::ProfileBlocks b;
  if (!r.exists("/profile/blocks/" + quantity)) return b;
  b.depth = r.doubles("/profile/depth");
  std::vector<std::size_t> dims;
  const auto m = r.doubles("/profile/blocks/" + quantity, &dims);
  const auto n = r.doubles("/profile/blocks/samples");
  if (dims.size() != 2 || dims[1] != b.depth.size() || n.size() != m.size())
    throw InputError("'" + path + "': /profile/blocks/" + quantity + " is not blocks x " + std::to_string(b.depth.size()) + " depth bins");
  for (std::size_t i = 0; i < dims[0]; ++i) {
    const auto row = std::ptrdiff_t(i * dims[1]), end = row + std::ptrdiff_t(dims[1]);
    b.mean.emplace_back(m.begin() + row, m.begin() + end);
    b.samples.emplace_back(n.begin() + row, n.begin() + end);
  }
  return b;
}

}  // namespace magpile::coupling
