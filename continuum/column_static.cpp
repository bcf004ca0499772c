#include "continuum/column_static.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include <boost/math/tools/minima.hpp>
#include <boost/math/tools/roots.hpp>

#include "core/errors.hpp"
#include "core/params.hpp"

namespace magpile::continuum {

namespace {
void require(bool ok, const std::string& key, double v, const std::string& what) {
  if (!ok) throw InputError(key + " = " + std::to_string(v) + ": " + what);
}
}  // namespace

void validate(const ColumnSpec& c) {
  require(std::isfinite(c.H) && c.H > 0, "continuum.height", c.H, "the column height must be > 0");
  require(std::isfinite(c.phi) && c.phi > 0 && c.phi <= 1, "continuum.phi", c.phi, "packing fraction must be in (0, 1]");
  require(std::isfinite(c.rho) && c.rho > 0, "grain.density", c.rho, "must be > 0");
  require(std::isfinite(c.g) && c.g > 0, "gravity.g", c.g, "must be > 0");
  require(std::isfinite(c.d) && c.d > 0, "grain.diameter", c.d, "must be > 0");
  require(std::isfinite(c.mu) && c.mu >= 0, "friction.mu", c.mu, "must be >= 0");
  require(c.cohesion.c0 >= 0 && std::isfinite(c.cohesion.c0), "continuum.cohesion_c0", c.cohesion.c0, "must be >= 0");
  require(c.cohesion.k >= 0 && std::isfinite(c.cohesion.k), "continuum.cohesion_k", c.cohesion.k, "must be >= 0");
  require(c.walls.p >= 0 && c.walls.p <= 1, "walls.p", c.walls.p, "must be in [0, 1]");
  require(c.walls.beta >= 0, "walls.beta", c.walls.beta, "must be >= 0");
  require(c.walls.mu_w >= 0, "walls.mu", c.walls.mu_w, "must be >= 0");
  require(c.walls.width >= 0, "container.width", c.walls.width, "must be >= 0");
  require(c.walls.mobilised >= 0 && c.walls.mobilised <= 1, "continuum.wall_mobilisation", c.walls.mobilised,
          "must be in [0, 1]");
  require(std::isfinite(c.walls.suction), "continuum.wall_attraction", c.walls.suction, "the wall suction n_w F_a must be finite");
  require(c.min_depth >= 0 && c.min_depth < c.H, "continuum.min_layer", c.min_depth / c.d,
          "the thinnest sliding layer must be >= 0 and thinner than the column");
}


ColumnInputs column_inputs_from_params(const Params& p) {
  ColumnInputs in;
  in.physics = PilePhysics::from(p);
  in.phi = p.real("continuum.phi");
  in.H = p.real("continuum.height");
  in.mu = p.real("friction.mu");
  in.janssen_K = p.real("continuum.janssen_K");
  in.janssen = p.boolean("continuum.janssen");
  in.wall_mobilisation = p.real("continuum.wall_mobilisation");
  in.wall_attraction = p.real("continuum.wall_attraction");
  in.wall_contacts = p.real("continuum.wall_contacts");
  in.cohesion.kind = slip::cohesion_kind(p.choice("continuum.cohesion"), "continuum.cohesion");
  in.cohesion.kappa = p.real("continuum.kappa");
  in.cohesion.k = p.real("continuum.cohesion_k");
  in.cohesion.c0 = p.real("continuum.cohesion_c0");
  in.min_layer = p.real("continuum.min_layer");
  return in;
}

slip::CohesionInputs cohesion_inputs(const ColumnInputs& in) {
  slip::CohesionInputs coh = in.cohesion;
  coh.R = in.physics.R;  // the one R: the shared block's magnet.R
  return coh;
}

ColumnSpec column_from_inputs(const ColumnInputs& in) {
  ColumnSpec c;
  c.phi = in.phi;
  c.rho = in.physics.density;
  c.g = in.physics.g;
  c.d = in.physics.d_mean;
  c.H = in.H;
  c.mu = in.mu;
  c.dimension = in.physics.dim;
  c.walls.kind = in.physics.walls;
  c.walls.mu_w = in.physics.walls_mu;
  c.walls.p = in.physics.walls_p;
  c.walls.beta = in.physics.walls_beta;
  c.walls.width = c.dimension == 3 ? in.physics.width : 0.0;
  c.walls.janssen_K = in.janssen_K;
  c.walls.janssen = in.janssen;
  c.walls.mobilised = in.wall_mobilisation;
  if (c.dimension == 3)
    c.walls.suction = wall_suction_stress(in.wall_attraction, in.wall_contacts, in.physics.R, c.phi, c.rho, c.g, c.d);
  c.cohesion = slip::cohesion_law(cohesion_inputs(in), c.mu, c.phi, c.rho, c.g, c.d);
  c.min_depth = in.min_layer * c.d;
  validate(c);
  return c;
}

ColumnSpec column_from_params(const Params& p) { return column_from_inputs(column_inputs_from_params(p)); }

double ColumnSpec::wall_lambda() const {
  double l = 0;
  if (walls.kind == WallModel::Fraction) l += walls.mu_w * walls.p * dimension / d;
  if (real_walls()) l += walls.mobilised * 2.0 * walls.mu_w * walls.janssen_K / walls.width;
  return l;
}

namespace {
// The pieces of the clipped 3D wall term (s_a != 0): lf the fraction walls' l, l3 = 2 m_w mu_w / W per unit
// of sigma_w, and the normal stress sigma_0 = s_a / K at which the wall contacts come back.
struct Clipped {
  double lf, l3, K, sa;
};
Clipped clipped(const ColumnSpec& c) {
  const auto& w = c.walls;
  return {w.kind == WallModel::Fraction ? w.mu_w * w.p * c.dimension / c.d : 0.0, w.mobilised * 2.0 * w.mu_w / w.width,
          w.janssen_K, w.suction};
}
// Janssen region 1 (sigma_w = 0): d sigma/dz = s - lf sigma.
double janssen_free(double s, double lf, double z) { return lf * z < 1e-12 ? s * z : s * (-std::expm1(-lf * z)) / lf; }
}  // namespace

double ColumnSpec::wall_clear_depth(double alpha) const {
  if (!real_walls() || walls.suction <= 0) return 0.0;
  if (walls.janssen_K <= 0) return std::numeric_limits<double>::infinity();
  const double s = unit_stress() * std::cos(alpha), sigma0 = walls.suction / walls.janssen_K;
  if (!walls.janssen) return sigma0 / s;
  const double lf = clipped(*this).lf;
  if (lf <= 0) return sigma0 / s;
  if (lf * sigma0 >= s) return std::numeric_limits<double>::infinity();  // the overburden saturates below sigma_0
  return -std::log1p(-lf * sigma0 / s) / lf;
}

double ColumnSpec::sigma_n(double z, double alpha) const {
  const double s = unit_stress() * std::cos(alpha);
  if (!walls.janssen) return s * z;
  if (!real_walls() || walls.suction == 0) {  // the unclipped Janssen form, as before the attraction existed
    const double l = wall_lambda();
    if (l * z < 1e-12) return s * z;
    return s * (-std::expm1(-l * z)) / l;
  }
  const auto k = clipped(*this);
  const double z0 = wall_clear_depth(alpha);
  if (z <= z0) return janssen_free(s, k.lf, z);
  // Region 2: d sigma/dz = (s + l3 s_a) - L sigma from sigma(z0) = max(0, sigma_0).
  const double start = std::max(0.0, k.sa / k.K), src = s + k.l3 * k.sa, L = k.lf + k.l3 * k.K, dz = z - z0;
  const double sig = L * dz < 1e-12 ? start + (src - L * start) * dz : src / L + (start - src / L) * std::exp(-L * dz);
  return std::max(0.0, sig);  // a strong push onto the walls (s_a < 0) can hang the whole weight on them
}

double ColumnSpec::wall_normal_stress(double z, double alpha) const {
  if (!real_walls()) return 0.0;
  return std::max(0.0, walls.janssen_K * sigma_n(z, alpha) - walls.suction);
}

double ColumnSpec::wall_density(double z, double alpha) const {
  const double drag = walls.kind == WallModel::Drag ? walls.beta * unit_stress() : 0.0;
  if (!real_walls() || walls.suction == 0) return wall_lambda() * sigma_n(z, alpha) + drag;
  const auto k = clipped(*this);
  const double w = k.lf * sigma_n(z, alpha) + k.l3 * wall_normal_stress(z, alpha);
  // Janssen: the walls carry at most the weight (d sigma_n/dz >= 0), the case sigma_n clipped to 0 above.
  return (walls.janssen ? std::min(w, unit_stress() * std::cos(alpha)) : w) + drag;
}

double ColumnSpec::wall_stress(double z, double alpha) const {
  const double s = unit_stress() * std::cos(alpha);
  const double drag = walls.kind == WallModel::Drag ? walls.beta * unit_stress() * z : 0.0;
  if (!real_walls() || walls.suction == 0) {
    const double l = wall_lambda();
    if (!walls.janssen || l * z < 1e-8) return drag + 0.5 * l * s * z * z;
    return drag + s * (z + std::expm1(-l * z) / l);  // int_0^z (1 - e^{-lz'}) dz'
  }
  if (walls.janssen) return drag + s * z - sigma_n(z, alpha);  // d sigma_n/dz = s - w: W is the weight not carried
  const auto k = clipped(*this);
  double w3 = 0;  // l3 int_0^z max(0, K s z' - s_a) dz'
  if (k.sa < 0) w3 = k.l3 * (0.5 * k.K * s * z * z - k.sa * z);
  else if (k.K > 0) {
    const double over = std::max(0.0, z - wall_clear_depth(alpha));
    w3 = 0.5 * k.l3 * k.K * s * over * over;
  }
  return drag + 0.5 * k.lf * s * z * z + w3;
}

double ColumnSpec::margin(double z, double alpha) const {
  const double sn = sigma_n(z, alpha);
  return mu * sn + cohesion(sn) + wall_stress(z, alpha) - shear(z, alpha);
}

double ColumnSpec::margin_rate(double z, double alpha) const { return margin(z, alpha) / z; }

MarginProfile margin_profile(const ColumnSpec& c, double alpha, int n) {
  MarginProfile m;
  for (int i = 0; i <= n; ++i) {
    const double z = c.H * i / n;
    const double sn = c.sigma_n(z, alpha);
    m.z.push_back(z);
    m.sigma_n.push_back(sn);
    m.tau.push_back(c.shear(z, alpha));
    m.cohesion.push_back(c.cohesion(sn));
    m.wall.push_back(c.wall_stress(z, alpha));
    m.margin.push_back(c.margin(z, alpha));
  }
  return m;
}

namespace {
constexpr int kScan = 800;

// Shallowest depth a layer can slide at: min_depth (a grain layer), or the surface limit z -> 0+.
double z_top(const ColumnSpec& c) { return std::max(c.min_depth, 1e-9 * c.H); }

// min over [z_top, H] of M(z)/z, with the depth where it is reached (the shallowest one within round-off).
std::pair<double, double> min_margin_rate(const ColumnSpec& c, double alpha) {
  const double z0 = z_top(c);
  auto zi = [&](int i) { return z0 + (c.H - z0) * i / kScan; };
  std::vector<double> s(kScan + 1);
  int imin = 0;
  for (int i = 0; i <= kScan; ++i) {
    s[i] = c.margin_rate(zi(i), alpha);
    if (s[i] < s[imin]) imin = i;
  }
  double zbest = zi(imin), sbest = s[imin];
  if (imin > 0 && imin < kScan) {  // interior minimum: refine
    auto f = [&](double z) { return c.margin_rate(z, alpha); };
    const auto r = boost::math::tools::brent_find_minima(f, zi(imin - 1), zi(imin + 1), 50);
    if (r.second < sbest) { zbest = r.first; sbest = r.second; }
  }
  // Load-proportional cohesion makes M/z constant: report the shallowest depth that attains the minimum.
  const double tol = 1e-10 * std::max(std::fabs(sbest), c.unit_stress());
  for (int i = 0; i <= kScan; ++i)
    if (s[i] <= sbest + tol) return {sbest, std::min(zbest, i == 0 && c.min_depth <= 0 ? 0.0 : zi(i))};
  return {sbest, zbest};
}
}  // namespace

std::optional<double> first_failure_depth(const ColumnSpec& c, double alpha) {
  auto f = [&](double z) { return c.margin_rate(z, alpha); };
  const double z0 = z_top(c);
  if (f(z0) < 0) return c.min_depth > 0 ? z0 : 0.0;
  double prev = z0;
  for (int i = 1; i <= kScan; ++i) {
    const double z = z0 + (c.H - z0) * i / kScan;
    if (f(z) < 0) {
      boost::math::tools::eps_tolerance<double> tol(52);
      std::uintmax_t it = 200;
      const auto r = boost::math::tools::toms748_solve(f, prev, z, tol, it);
      return 0.5 * (r.first + r.second);
    }
    prev = z;
  }
  return std::nullopt;
}

StabilityLimit max_stable_angle(const ColumnSpec& c) {
  const double scale = c.unit_stress();
  auto f = [&](double a) { return min_margin_rate(c, a).first / scale; };
  const double top = std::numbers::pi / 2 * (1 - 1e-12);
  if (f(0.0) <= 0) return {0.0, min_margin_rate(c, 0.0).second, false};
  if (f(top) > 0) return {std::numbers::pi / 2, c.H, true};
  boost::math::tools::eps_tolerance<double> tol(52);
  std::uintmax_t it = 300;
  const auto r = boost::math::tools::toms748_solve(f, 0.0, top, tol, it);
  const double a = 0.5 * (r.first + r.second);
  return {a, min_margin_rate(c, a).second, false};
}

}  // namespace magpile::continuum
