#include "continuum/flow_model.hpp"

#include <cmath>
#include <numbers>
#include <sstream>

#include "continuum/feeding.hpp"
#include "core/errors.hpp"
#include "core/params.hpp"

namespace magpile::continuum {

double FlowSpec::pressure(double z, double alpha) const {
  const double sn = col.sigma_n(z, alpha);
  return sn + col.cohesion(sn) / mu_yield();
}
double FlowSpec::damping_time() const {
  const double w1 = std::numbers::pi * std::sqrt(modulus / col.unit_stress() * col.g) / (2.0 * col.H);
  return 2.0 * damping_ratio / w1;
}
FlowSpec FlowSpec::at_height(double H) const {
  FlowSpec s = *this;
  s.col.H = H;
  s.alpha0 = alpha_at(0.0, H);
  s.tilt_rate = 0;
  return s;
}
double FlowSpec::velocity_scale() const { return std::sqrt(col.g * col.d); }
double FlowSpec::fluidity_scale() const { return std::sqrt(col.g / col.d); }

namespace {
// The elastic stress is a regularisation: steady flow does not depend on G. Stiffened far enough,
// its slowest mode rings faster than anything the grains do, and the integrator follows that ringing,
// with a cascade of spurious yield events, for the whole run: at t_end = 0.05 s on the default column
// G = 1e8 Pa ran as fast as 1e6 Pa (3.5 s), 1e9 Pa took 10 times, 1e10 Pa 40 times as long and 1e12 Pa
// did not finish in tens of minutes. Refused where 1/omega_1 falls below this fraction of sqrt(d/g)
// (at the default column, above 2e8 Pa).
constexpr double kMinElasticTime = 5e-3;

void require_resolvable_modulus(const FlowSpec& s) {
  const double omega1 = std::numbers::pi * std::sqrt(s.modulus / s.col.unit_stress() * s.col.g) / (2.0 * s.col.H);
  const double grain_time = std::sqrt(s.col.d / s.col.g), elastic_time = 1.0 / omega1;
  if (elastic_time >= kMinElasticTime * grain_time) return;
  const double ratio = elastic_time / (kMinElasticTime * grain_time);
  const double largest = s.modulus * ratio * ratio;  // 1/omega_1 goes as G^-1/2
  std::ostringstream os;
  os.precision(3);
  os << "continuum.modulus = " << s.modulus << " Pa: the slowest elastic mode of the column (1/omega_1 = " << elastic_time
     << " s) is faster than " << kMinElasticTime << " of the grains' time sqrt(d/g) = " << grain_time
     << " s, and the integrator would spend the run resolving its ringing (steady flow does not depend on G); "
     << "use at most " << largest << " Pa for this column (default 1e6)";
  throw InputError(os.str());
}
}  // namespace

void validate(const FlowSpec& s) {
  validate(s.col);
  auto bad = [](const std::string& key, double v, const std::string& why) {
    throw InputError(key + " = " + std::to_string(v) + ": " + why);
  };
  if (s.cells < 2) bad("continuum.cells", s.cells, "the grid needs at least 2 cells");
  if (!(std::fabs(s.alpha0) < std::numbers::pi / 2)) bad("continuum.alpha", s.alpha0 * 180 / std::numbers::pi, "the tilt must be below 90 degrees");
  if (!(s.modulus > 0)) bad("continuum.modulus", s.modulus, "must be > 0");
  require_resolvable_modulus(s);
  if (!(s.t_g > 0)) bad("continuum.relax_time", s.t_g, "must be > 0");
  if (!(s.v_reg > 0)) bad("continuum.wall_v_reg", s.v_reg, "must be > 0");
  if (!s.rheology) throw InputError("continuum.rheology: the flow spec has no rheology");
  s.rheology->validate();
  if (!(s.feed_rate >= 0) || !std::isfinite(s.feed_rate)) bad("continuum.feed_rate", s.feed_rate, "must be >= 0");
  if (s.feeding() && s.tilt_rate != 0)
    bad("continuum.tilt_rate", s.tilt_rate * 180 / std::numbers::pi, "feeding drives the slope itself: set the tilt rate to 0 or continuum.feed_rate = 0");
  if (s.feeding() && !(s.feed_lever > 0 && s.feed_upstream > 0)) bad("continuum.feed_rate", s.feed_rate, "feeding needs the heap geometry (feed_geometry)");
}

FlowInputs flow_inputs_from_params(const Params& p) {
  FlowInputs in;
  in.column = column_inputs_from_params(p);
  in.rheology = rheology_from_params(p);
  in.static_hold = p.boolean("continuum.static_hold");
  in.alpha_deg = p.real("continuum.alpha");
  in.tilt_rate_deg = p.real("continuum.tilt_rate");
  in.cells = static_cast<int>(p.integer("continuum.cells"));
  in.v_reg = p.real("continuum.wall_v_reg");
  in.modulus = p.real("continuum.modulus");
  in.damping_ratio = p.real("continuum.damping_ratio");
  in.relax_time = p.real("continuum.relax_time");
  in.feed_rate = p.real("continuum.feed_rate");
  in.foot_height = p.real("continuum.foot_height");
  return in;
}

FlowSpec flow_from_inputs(const FlowInputs& in) {
  FlowSpec s;
  s.rheology = in.rheology;
  s.col = column_from_inputs(in.column);
  s.hold = s.col;
  // Flowing walls slide: the regularised Coulomb wall friction is the full mu_w sigma_w whatever part of it the
  // static column mobilises (continuum.wall_mobilisation is a property of the held state, kept in `hold`).
  s.col.walls.mobilised = 1;
  s.static_hold = in.static_hold;
  if (!s.rheology) throw InputError("continuum.rheology: the flow spec has no rheology");
  s.col.mu = s.mu_yield();
  s.col.cohesion = slip::cohesion_law(cohesion_inputs(in.column), s.col.mu, s.col.phi, s.col.rho, s.col.g, s.col.d);
  s.alpha0 = in.alpha_deg * std::numbers::pi / 180.0;
  s.tilt_rate = in.tilt_rate_deg * std::numbers::pi / 180.0;
  s.cells = in.cells;
  s.v_reg = in.v_reg;
  s.modulus = in.modulus;
  s.damping_ratio = in.damping_ratio;
  s.t_g = in.relax_time;
  s.feed_rate = in.feed_rate;
  if (s.feeding()) {
    const auto geo = feed_geometry(s.col.H, s.alpha0, in.column.physics.length, in.foot_height);
    s.feed_lever = geo.lever;
    s.feed_upstream = geo.upstream;
    s.feed_foot = geo.foot;
  }
  validate(s);
  return s;
}

FlowSpec flow_from_params(const Params& p) { return flow_from_inputs(flow_inputs_from_params(p)); }

void flow_rhs(const FlowSpec& s, double t, const double* y, long gs, long xs, long xm, double* f, double Hdot, bool held) {
  const long N = s.cells;
  const double a = s.alpha(t), dz = s.dz(), G = s.modulus, td = s.damping_time();
  const double drive = s.col.unit_stress() * std::sin(a);
  auto Y = [&](long j, int q) { return y[kDof * (j - gs) + q]; };
  // Stress-law pieces on face j (below cell j): shear rate, face fluidity, pressure.
  auto face = [&](long j, double& gd, double& gf, double& pf) {
    const double zf = s.z_face(static_cast<int>(j));
    if (j < N - 1) {
      gd = (Y(j, kV) - Y(j + 1, kV)) / dz;
      gf = 0.5 * (Y(j, kG) + Y(j + 1, kG));
    } else {
      gd = Y(j, kV) / (0.5 * dz);
      gf = Y(j, kG);
    }
    pf = s.pressure(zf, a);
  };
  auto total_stress = [&](long j, double& maxwell) {  // tau + t_d dtau/dt on face j
    double gd, gf, pf;
    face(j, gd, gf, pf);
    const double tau = Y(j, kTau);
    maxwell = gd - gf * tau / pf;
    return tau + td * G * maxwell;
  };
  for (long i = xs; i < xs + xm; ++i) {
    double* fi = f + kDof * (i - xs);
    double rate_i = 0, rate_up = 0;
    const double T_i = total_stress(i, rate_i);
    const double T_up = i == 0 ? 0.0 : total_stress(i - 1, rate_up);
    const double zc = s.z_cell(static_cast<int>(i));
    const double v = Y(i, kV);
    const double wall = s.col.wall_density(zc, a) * v / std::sqrt(v * v + s.v_reg * s.v_reg);
    fi[kV] = -(T_i - T_up) / dz + drive - wall;
    fi[kTau] = rate_i;
    if (Hdot != 0) {  // the stretched grid: material points keep their height above the base
      const double uc = (1 - zc / s.col.H) * Hdot, uf = (1 - s.z_face(static_cast<int>(i)) / s.col.H) * Hdot;
      const double vu = i == 0 ? v : Y(i - 1, kV), vl = i == N - 1 ? -v : Y(i + 1, kV);
      fi[kV] -= s.col.unit_stress() / s.col.g * uc * (vl - vu) / (2 * dz);
      if (i < N - 1) fi[kTau] -= uf * (Y(i + 1, kTau) - (i == 0 ? 0.0 : Y(i - 1, kTau))) / (2 * dz * G);
    }
    const double tau_c = 0.5 * ((i == 0 ? 0.0 : Y(i - 1, kTau)) + Y(i, kTau));
    const double pc = s.pressure(zc, a);
    const double mu = std::fabs(tau_c) / pc;
    const double g = Y(i, kG);
    const FluidityCell cell{mu, pc, g, i == 0 ? g : Y(i - 1, kG), i == N - 1 ? g : Y(i + 1, kG), s.col.rho, s.col.d, dz, held};
    fi[kG] = s.rheology->fluidity_residual(cell);
  }
}

void flow_mass(const FlowSpec& s, long xs, long xm, bool dae, double* m) {
  for (long i = 0; i < xm; ++i) {
    m[kDof * i + kV] = s.col.unit_stress() / s.col.g;  // phi rho
    m[kDof * i + kTau] = 1.0 / s.modulus;
    m[kDof * i + kG] = dae ? 0.0 : s.t_g;
  }
  (void)xs;
}

namespace {
// Cell-centre mu and p, and face stresses of the static (or fully mobilised) balance.
void static_fields(const FlowSpec& s, double alpha, bool walls, std::vector<double>& tau_f, std::vector<double>& mu,
                   std::vector<double>& pc) {
  const int N = s.cells;
  const double dz = s.dz();
  tau_f.assign(N, 0);
  mu.assign(N, 0);
  pc.assign(N, 0);
  double above = 0;
  for (int i = 0; i < N; ++i) {
    const double zc = s.z_cell(i);
    const double w = walls ? s.col.wall_density(zc, alpha) : 0.0;
    tau_f[i] = above + dz * (s.col.unit_stress() * std::sin(alpha) - w);
    pc[i] = s.pressure(zc, alpha);
    mu[i] = std::fabs(0.5 * (above + tau_f[i])) / pc[i];
    above = tau_f[i];
  }
}
std::vector<double> fluidity_of(const FlowSpec& s, const std::vector<double>& mu, const std::vector<double>& pc) {
  return s.rheology->fluidity(mu, pc, s.col.rho, s.col.d, s.dz());
}
}  // namespace

Profile steady_profile(const FlowSpec& s, double alpha) {
  const int N = s.cells;
  const double dz = s.dz();
  Profile pr;
  std::vector<double> mu, pc;
  static_fields(s, alpha, true, pr.tau, mu, pc);
  pr.g = fluidity_of(s, mu, pc);
  pr.gamma_dot.assign(N, 0);
  pr.v.assign(N, 0);
  for (int i = 0; i < N; ++i) {
    const double gf = i < N - 1 ? 0.5 * (pr.g[i] + pr.g[i + 1]) : pr.g[i];
    pr.gamma_dot[i] = gf * pr.tau[i] / s.pressure(s.z_face(i), alpha);
  }
  pr.v[N - 1] = pr.gamma_dot[N - 1] * 0.5 * dz;
  for (int i = N - 2; i >= 0; --i) pr.v[i] = pr.v[i + 1] + dz * pr.gamma_dot[i];
  for (int i = 0; i < N; ++i) {
    pr.z_cell.push_back(s.z_cell(i));
    pr.z_face.push_back(s.z_face(i));
  }
  return pr;
}

std::vector<double> rest_state(const FlowSpec& s, double alpha) {
  std::vector<double> tau, mu, pc;
  static_fields(s, alpha, false, tau, mu, pc);
  const auto g = fluidity_of(s, mu, pc);
  std::vector<double> y(kDof * s.cells, 0.0);
  for (int i = 0; i < s.cells; ++i) {
    y[kDof * i + kTau] = tau[i];
    y[kDof * i + kG] = g[i];
  }
  return y;
}

DecayFit fit_decay_length(const std::vector<double>& z, const std::vector<double>& v, double z_max, double lo, double hi) {
  DecayFit fit;
  if (z.size() != v.size() || z.empty()) return fit;
  std::size_t imax = 0;
  for (std::size_t i = 0; i < v.size(); ++i)
    if (v[i] > v[imax]) imax = i;
  const double vmax = v[imax];
  if (!(vmax > 0)) return fit;
  std::size_t k = imax;
  while (k < v.size() && v[k] >= hi * vmax) ++k;
  double sx = 0, sy = 0, sxx = 0, sxy = 0, syy = 0;
  int n = 0;
  for (std::size_t i = k; i < v.size() && z[i] <= z_max && v[i] > lo * vmax; ++i) {
    const double x = z[i], y = std::log(v[i]);
    sx += x; sy += y; sxx += x * x; sxy += x * y; syy += y * y;
    ++n;
    if (n == 1) fit.z_from = x;
    fit.z_to = x;
  }
  fit.points = n;
  if (n < 4) return fit;
  const double cxx = sxx - sx * sx / n, cxy = sxy - sx * sy / n, cyy = syy - sy * sy / n;
  const double slope = cxy / cxx;
  if (!(slope < 0)) return fit;
  fit.lambda = -1.0 / slope;
  fit.r2 = cxy * cxy / (cxx * cyy);
  fit.ok = true;
  return fit;
}

}  // namespace magpile::continuum
