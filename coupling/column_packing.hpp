// The pile's height and solid volume fraction at the profile column x_p, from grain positions: what the
// continuum column is calibrated with (H and phi), in both dimensions.
//   H   = the highest grain top within 2 d of x_p;
//   phi = grain volume / window volume over the bulk window |x - x_p| < 3 d, 1.5 d < y < H - 2 d
//         (grains counted by centre). In 3D the window spans the box width W. In 2D the grains are
//         spheres in a slab one diameter thick: phi = (2/3) x the area fraction of their discs.
#pragma once
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <numbers>

namespace magpile::coupling {

struct ColumnPacking { double H = 0, phi = 0; };

// width = 0: 2D. x, y, radius: n grains.
inline ColumnPacking column_packing(const double* x, const double* y, const double* radius, std::size_t n, double xp,
                                    double d, double width) {
  ColumnPacking c;
  for (std::size_t i = 0; i < n; ++i)
    if (std::abs(x[i] - xp) < 2 * d) c.H = std::max(c.H, y[i] + radius[i]);
  const double x0 = xp - 3 * d, x1 = xp + 3 * d, y0 = 1.5 * d, y1 = c.H - 2 * d;
  if (!(y1 > y0)) return c;
  double s = 0;
  for (std::size_t i = 0; i < n; ++i)
    if (x[i] > x0 && x[i] < x1 && y[i] > y0 && y[i] < y1)
      s += width > 0 ? 4.0 / 3.0 * std::numbers::pi * radius[i] * radius[i] * radius[i]
                     : std::numbers::pi * radius[i] * radius[i];
  c.phi = width > 0 ? s / ((x1 - x0) * (y1 - y0) * width) : 2.0 * s / (3.0 * (x1 - x0) * (y1 - y0));
  return c;
}

}  // namespace magpile::coupling
