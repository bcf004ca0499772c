// Shared helpers of the [dem] tests: a schema with the core and DEM blocks, and Params from --set lists.
#pragma once
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "core/common_params.hpp"
#include "core/params.hpp"
#include "particles/dem_params.hpp"

namespace magpile::dem::testing {

inline const ParamSchema& schema() {
  static const ParamSchema s = [] {
    ParamSchema t;
    declare_common_parameters(t);
    declare_dem_parameters(t);
    return t;
  }();
  return s;
}

inline Params params(const std::vector<std::string>& sets, const std::string& preset = "2d") {
  return Params::resolve(schema(), preset, std::nullopt, sets);
}

inline DemConfig config(const std::vector<std::string>& sets) { return DemConfig::from(params(sets)); }

// A random cloud of dipoles for the dipole-sum tests: uniform in a 40 d x 25 d box (6 d deep in 3D), so that
// many pairs cross the cutoff; moments scattered around one value, a tenth of them negative; a random unit
// field, with a z component in 2D too when field_z.
struct DipoleCloud {
  std::vector<double> x, y, z, m;
  double b[3];
};
inline DipoleCloud random_cloud(unsigned seed, int n, bool d3, bool field_z, double d = 0.8e-3) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  DipoleCloud c;
  for (int k = 0; k < n; ++k) {
    c.x.push_back(40 * d * u(rng));
    c.y.push_back(25 * d * u(rng));
    if (d3) c.z.push_back(6 * d * u(rng));
    c.m.push_back((u(rng) < 0.1 ? -1.0 : 1.0) * 1e-6 * (0.5 + u(rng)));
  }
  std::normal_distribution<double> g(0.0, 1.0);
  const double a = g(rng), b = g(rng), z = (d3 || field_z) ? g(rng) : 0.0, s = std::sqrt(a * a + b * b + z * z);
  c.b[0] = a / s;
  c.b[1] = b / s;
  c.b[2] = z / s;
  return c;
}

}  // namespace magpile::dem::testing
