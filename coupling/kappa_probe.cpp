#include "coupling/kappa_probe.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "particles/dem.hpp"
#include "particles/dipole_kernel.hpp"
#include "particles/observables.hpp"

namespace magpile::coupling {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
}

bool KappaProbe::sample(const dem::Simulation& sim) {
  const auto& c = sim.config();
  const auto& g = sim.grains();
  const auto nh = static_cast<std::size_t>(std::max<std::int64_t>(1, c.observe.height_bins));
  if (sum_.size() != nh) { sum_.assign(nh, 0.0); count_.assign(nh, 0.0); }
  if (!(c.R > 0) || !(c.Fv > 0)) return false;
  const dem::SurfaceFit s = dem::fit_surface(g.x, g.y, c);
  const double xc = c.observe.profile_x * c.length, hw = c.observe.profile_halfwidth * c.d_mean;
  const double ys = s.line.a + s.line.b * xc;
  if (!std::isfinite(s.alpha_deg) || !(ys > 0)) return false;
  const double kc = dipole::prefactor(1.0, 1.0), rc2 = c.cutoff * c.cutoff;
  const auto b = c.field_dir;
  std::vector<double> sn(nh, 0.0), nn(nh, 0.0);
  for (std::size_t i = 0; i < g.size(); ++i) {
    if (std::fabs(g.x[i] - xc) > hw || g.contacts[i] <= 0) continue;
    double ft = 0;
    for (std::size_t j = 0; j < g.size(); ++j) {
      const double dx = g.x[j] - g.x[i], dy = g.y[j] - g.y[i];
      if (j == i || dx * dx + dy * dy >= rc2) continue;
      ft += dipole::radial_force(dx, dy, 0.0, b.x, b.y, b.z, kc * g.moment[i] * g.moment[j]);
    }
    const auto bh = std::min(nh - 1, static_cast<std::size_t>(std::max(0.0, g.y[i] / ys) * double(nh)));
    sn[bh] += ft / c.Fv / g.contacts[i];
    nn[bh] += 1;
  }
  std::vector<double> now(nh, kNaN);
  bool any = false;
  for (std::size_t k = 0; k < nh; ++k)
    if (nn[k] > 0) {
      now[k] = sn[k] / nn[k];
      sum_[k] += now[k];
      count_[k] += 1;
      any = true;
    }
  if (!any) return false;
  ++samples_;
  last_ = bulk_kappa(bin_centres(), now);
  return true;
}

std::vector<double> KappaProbe::bin_centres() const {
  std::vector<double> h(sum_.size());
  for (std::size_t k = 0; k < h.size(); ++k) h[k] = (double(k) + 0.5) / double(h.size());
  return h;
}

std::vector<double> KappaProbe::bin_means() const {
  std::vector<double> m(sum_.size(), kNaN);
  for (std::size_t k = 0; k < m.size(); ++k)
    if (count_[k] > 0) m[k] = sum_[k] / count_[k];
  return m;
}

double KappaProbe::kappa_running() const { return samples_ ? bulk_kappa(bin_centres(), bin_means()) : kNaN; }

double bulk_kappa(const std::vector<double>& centres, const std::vector<double>& f_net) {
  double s = 0;
  int n = 0;
  for (std::size_t i = 0; i < centres.size() && i < f_net.size(); ++i)
    if (centres[i] >= 0.2 && centres[i] <= 0.8 && std::isfinite(f_net[i])) { s += f_net[i]; ++n; }
  return n > 0 ? -s / n : kNaN;
}

}  // namespace magpile::coupling
