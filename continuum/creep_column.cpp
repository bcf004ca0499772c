#include "continuum/creep_column.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "continuum/rheology_nonlocal.hpp"
#include "core/errors.hpp"
#include "core/interpolate.hpp"

namespace magpile::continuum {

namespace {
void require(bool ok, const std::string& field, double value, const char* rule) {
  if (!ok) throw InputError("creep column: " + field + " = " + std::to_string(value) + " " + rule);
}
}  // namespace

void validate(const CreepColumn& c) {
  require(c.H > 0 && std::isfinite(c.H), "H", c.H, "must be positive");
  require(c.d > 0 && std::isfinite(c.d), "d", c.d, "must be positive");
  require(c.phi > 0 && c.phi <= 1, "phi", c.phi, "must lie in (0, 1]");
  require(c.rho > 0, "rho", c.rho, "must be positive");
  require(c.g > 0, "g", c.g, "must be positive");
  require(c.alpha > 0 && c.alpha < 1.5707963267948966, "alpha", c.alpha, "must lie in (0, pi/2) rad");
  require(c.cells >= 4, "cells", c.cells, "must be at least 4");
  require(c.surface_fluidity >= 0 && std::isfinite(c.surface_fluidity), "surface_fluidity", c.surface_fluidity,
          "must be finite and >= 0");
  require(c.k.A > 0, "fluidity.A", c.k.A, "must be positive");
  require(c.k.mu_s > 0, "fluidity.mu_s", c.k.mu_s, "must be positive");
  require(c.cohesion_depth.size() == c.cohesion_stress.size(), "cohesion_stress size",
          static_cast<double>(c.cohesion_stress.size()), "must match cohesion_depth's");
  require(std::is_sorted(c.cohesion_depth.begin(), c.cohesion_depth.end()), "cohesion_depth", 0,
          "must be sorted by depth");
  require(c.wall_gap >= 0 && std::isfinite(c.wall_gap), "wall_gap", c.wall_gap, "must be finite and >= 0 (0: no side walls)");
  require(c.wall_friction >= 0 && std::isfinite(c.wall_friction), "wall_friction", c.wall_friction, "must be finite and >= 0");
  require(c.wall_ratio >= 0 && std::isfinite(c.wall_ratio), "wall_ratio", c.wall_ratio, "must be finite and >= 0");
  require(std::isfinite(c.wall_pull), "wall_pull", c.wall_pull, "must be finite");
  require(c.wall_contact_depth.size() == c.wall_contact_fraction.size(), "wall_contact_fraction size",
          static_cast<double>(c.wall_contact_fraction.size()), "must match wall_contact_depth's");
  require(std::is_sorted(c.wall_contact_depth.begin(), c.wall_contact_depth.end()), "wall_contact_depth", 0,
          "must be sorted by depth");
  for (double f : c.wall_contact_fraction)
    require(f >= 0 && std::isfinite(f), "wall_contact_fraction", f, "must be finite and >= 0");
}

double wall_contact(const CreepColumn& c, double z) {
  return c.wall_contact_depth.empty() ? 1.0 : interpolate_held(c.wall_contact_depth, c.wall_contact_fraction, z);
}

double shear_stress(const CreepColumn& c, double z) {
  const double unit = c.phi * c.rho * c.g, tau = unit * z * std::sin(c.alpha);
  if (c.wall_gap <= 0 || c.wall_friction <= 0 || c.wall_ratio <= 0) return tau;
  const double slope = c.wall_ratio * unit * std::cos(c.alpha);  // d(K sigma_n)/dz
  const double z_a = std::max(c.wall_pull, 0.0) / slope;         // sigma_w = 0 above z_a
  double wall = z > z_a ? 0.5 * slope * (z - z_a) * (z - z_a) : 0.0;
  if (!c.wall_contact_depth.empty() && z > z_a) {
    // int_{z_a}^z c_w(z') slope (z' - z_a) dz' by the midpoint rule (c_w is piecewise linear: 256 steps put
    // the error far below the DEM's errors of c_w).
    constexpr int kSteps = 256;
    const double h = (z - z_a) / kSteps;
    wall = 0;
    for (int k = 0; k < kSteps; ++k) {
      const double zm = z_a + (k + 0.5) * h;
      wall += wall_contact(c, zm) * slope * (zm - z_a) * h;
    }
  }
  return std::max(tau - 2.0 * c.wall_friction * wall / c.wall_gap, 0.0);
}

double cohesive_stress(const CreepColumn& c, double z) {
  return c.cohesion_depth.empty() ? 0.0 : interpolate_held(c.cohesion_depth, c.cohesion_stress, z);
}

CreepProfile creep_profile(const CreepColumn& c) {
  validate(c);
  const int n = c.cells;
  const double dz = c.H / n, unit = c.phi * c.rho * c.g;
  CreepProfile out;
  out.z.resize(n);
  out.mu.resize(n);
  out.p.resize(n);
  for (int i = 0; i < n; ++i) {
    const double z = (i + 0.5) * dz;
    out.z[i] = z;
    // A repulsive sigma_c (kappa < 0) can cancel the weight near the surface: the contacts there carry no
    // normal stress, held at a thousandth of a grain layer's so that mu = tau / p stays finite (and far above
    // mu_s: that layer flows).
    out.p[i] = std::max(unit * z * std::cos(c.alpha) + cohesive_stress(c, z), 1e-3 * unit * c.d);
    out.mu[i] = shear_stress(c, z) / out.p[i];
  }
  out.g = solve_fluidity(c.k, c.d, c.rho, dz, out.mu, out.p, c.surface_fluidity);
  out.gamma_dot.resize(n);
  out.v.assign(n, 0.0);
  for (int i = 0; i < n; ++i) out.gamma_dot[i] = out.g[i] * out.mu[i];
  // v at cell centres, integrated up from the no-slip base (midpoint rule, as steady_profile does).
  double below = 0;  // v on the lower face of cell i
  for (int i = n - 1; i >= 0; --i) {
    out.v[i] = below + 0.5 * dz * out.gamma_dot[i];
    below += dz * out.gamma_dot[i];
  }
  for (int i = 0; i < n; ++i) out.flux += out.v[i] * dz;
  return out;
}

}  // namespace magpile::continuum
