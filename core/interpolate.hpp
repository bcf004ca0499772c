// Linear interpolation in a table of ascending abscissae, the ends held beyond them (the depth tables of the
// continuum columns, the profiles the prediction reads off). x non-empty and sorted, y of the same size.
#pragma once
#include <algorithm>
#include <cstddef>
#include <vector>

namespace magpile {

inline double interpolate_held(const std::vector<double>& x, const std::vector<double>& y, double at) {
  if (at <= x.front()) return y.front();
  if (at >= x.back()) return y.back();
  const auto hi = static_cast<std::size_t>(std::upper_bound(x.begin(), x.end(), at) - x.begin());
  const double t = (at - x[hi - 1]) / (x[hi] - x[hi - 1]);
  return y[hi - 1] + t * (y[hi] - y[hi - 1]);
}

}  // namespace magpile
