#include "app/continuum_report.hpp"

#include <cmath>
#include <sstream>

#include "continuum/feeding.hpp"
#include "core/errors.hpp"

namespace magpile::app::cont {

namespace {
std::string location(double z, double H, double d, double zmin) {
  if (z < zmin + 0.5 * d) return "surface";
  if (z > H - 0.5 * d) return "base";
  return "interior";
}
std::vector<double> to_deg(std::vector<double> a) {
  for (auto& x : a) x *= kDegPerRad;
  return a;
}
}  // namespace

nlohmann::json static_summary(const continuum::ColumnSpec& c, const Params& params, double alpha) {
  const auto lim = continuum::max_stable_angle(c);
  const auto zs = continuum::first_failure_depth(c, alpha);
  // Layered sliding block (eqs. 4.5-4.6): critical angle of each grain layer with F_c = kappa F_v.
  std::vector<double> layer_deg;
  const double Rk = params.real("magnet.R") * params.real("continuum.kappa");
  for (int jl = 1; jl * c.d <= c.H + 1e-12; ++jl) layer_deg.push_back(slip::layered_block_angle(c.mu, Rk / jl) * kDegPerRad);
  return {{"layered_block_alpha_deg", layer_deg},
          {"alpha_max_deg", lim.alpha_max * kDegPerRad},
          {"failure_depth_m", lim.failure_depth},
          {"failure_depth_d", lim.failure_depth / c.d},
          {"failure_location", location(lim.failure_depth, c.H, c.d, c.min_depth)},
          {"holds_at_all_angles", lim.holds_everywhere},
          {"alpha_deg", alpha * kDegPerRad},
          {"first_failure_depth_m", zs ? nlohmann::json(*zs) : nlohmann::json(nullptr)},
          {"height_m", c.H},
          {"cohesion", {{"law", slip::to_string(c.cohesion.kind)}, {"c0_Pa", c.cohesion.c0}, {"k", c.cohesion.k}}}};
}

void write_static(H5Writer& w, const continuum::ColumnSpec& c, double alpha, int n, const nlohmann::json& j) {
  const auto layer_deg = j["layered_block_alpha_deg"].get<std::vector<double>>();
  const auto m = continuum::margin_profile(c, alpha, n);
  w.group("/static");
  w.dataset("/static/z", m.z, "m", "depth below the free surface");
  w.dataset("/static/sigma_n", m.sigma_n, "Pa", "overburden normal stress");
  w.dataset("/static/tau", m.tau, "Pa", "driving shear stress");
  w.dataset("/static/cohesion", m.cohesion, "Pa", "cohesion c(sigma_n)");
  w.dataset("/static/wall", m.wall, "Pa", "wall resistance W(z) accumulated above z");
  w.dataset("/static/margin", m.margin, "Pa", "Mohr-Coulomb margin mu sigma_n + c + W - tau");
  w.dataset("/static/layered_block_alpha", layer_deg, "deg", "critical angle of layer j (eq. 4.6)");
  w.attr("/static", "alpha_max_deg", j["alpha_max_deg"].get<double>());
  w.attr("/static", "failure_depth_m", j["failure_depth_m"].get<double>());
  w.attr("/static", "alpha_deg", alpha * kDegPerRad);
}

std::vector<double> parse_range(const std::string& s, const std::string& what) {
  double a = 0, b = 0, h = 0;
  char c1 = 0, c2 = 0;
  std::istringstream in(s);
  if (!(in >> a >> c1 >> b >> c2 >> h) || c1 != ':' || c2 != ':' || !(h > 0) || b < a || a < 0)
    throw InputError(what + " '" + s + "': expected start:stop:step with 0 <= start <= stop and step > 0");
  std::vector<double> v;
  for (int i = 0; a + i * h <= b + 1e-9 * h; ++i) v.push_back(a + i * h);
  if (v.size() > 100000) throw InputError(what + " '" + s + "': more than 100000 points");
  return v;
}

std::vector<double> parse_times(const std::string& s, const std::string& what) {
  std::vector<double> t;
  std::istringstream in(s);
  std::string item;
  while (std::getline(in, item, ',')) {
    std::size_t used = 0;
    double x = 0;
    try {
      x = std::stod(item, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || used != item.size() || !(x > 0) || (!t.empty() && !(x > t.back())))
      throw InputError(what + " '" + s + "': expected increasing times > 0 in seconds, separated by commas");
    t.push_back(x);
  }
  if (t.empty()) throw InputError(what + " '" + s + "': no times");
  return t;
}

nlohmann::json flow_summary(const FlowRun& fr) {
  const auto& spec = fr.spec;
  const auto& res = fr.res;
  const auto& v = res.v.back();
  // A fed column's grid is stretched with H: depths scale with the final height.
  const double H = res.height.back(), stretch = H / spec.col.H;
  std::vector<double> zc = res.z_cell, zf = res.z_face;
  for (auto& z : zc) z *= stretch;
  for (auto& z : zf) z *= stretch;
  const auto fit = continuum::fit_decay_length(zc, v, H - 5 * spec.col.d);
  const auto at_end = spec.feeding() ? spec.at_height(H) : spec;
  const double a_end = res.alpha.back();
  const auto st = continuum::steady_profile(at_end, a_end);
  // Where the motion is (Fig. 4.13): the depth of the largest shear rate and the shear-weighted mean depth.
  double zmax_shear = 0, smax = -1, sw = 0, szw = 0;
  for (int i = 0; i < spec.cells; ++i) {
    const double dv = v[i] - (i + 1 < spec.cells ? v[i + 1] : 0.0);
    if (dv > smax) { smax = dv; zmax_shear = zf[i]; }
    sw += std::fabs(dv);
    szw += std::fabs(dv) * zf[i];
  }
  nlohmann::json ev = nlohmann::json::array();
  for (const auto& e : res.events)
    ev.push_back({{"kind", e.kind}, {"t_s", e.t}, {"depth_m", e.depth}, {"alpha_deg", e.alpha * kDegPerRad}, {"duration_s", e.duration},
                  {"alpha_start_deg", e.alpha_start * kDegPerRad}, {"height_m", e.height}});
  nlohmann::json cyc = nlohmann::json::array();
  for (const auto& c : continuum::stick_slip_cycles(res.events))
    cyc.push_back({{"t_fail_s", c.t_fail}, {"alpha_m_deg", c.alpha_m * kDegPerRad}, {"height_m_m", c.height_m}, {"failure_depth_m", c.depth},
                   {"t_arrest_s", c.t_arrest}, {"alpha_r_deg", c.alpha_r * kDegPerRad}, {"height_r_m", c.height_r},
                   {"duration_s", c.duration}, {"loading_time_s", c.loading_time}});
  const auto& s = res.stats;
  return {{"integrator", fr.so.integrator}, {"linear_solver", fr.so.linear_solver}, {"ranks", res.ranks},
          {"cells", spec.cells}, {"t_end_s", fr.so.t_end}, {"alpha_end_deg", a_end * kDegPerRad}, {"height_end_m", H},
          {"feed_rate_m_per_s", spec.feed_rate}, {"foot_height_m", spec.feed_foot}, {"static_hold", spec.static_hold},
          {"v_surface_m_per_s", v.front()}, {"v_surface_steady_m_per_s", st.v.front()},
          {"max_shear_depth_m", zmax_shear}, {"mean_shear_depth_m", sw > 0 ? szw / sw : std::nan("")},
          {"decay_length", fit.ok ? nlohmann::json{{"lambda_m", fit.lambda}, {"lambda_d", fit.lambda / spec.col.d},
                                                    {"z_from_m", fit.z_from}, {"z_to_m", fit.z_to}, {"points", fit.points},
                                                    {"r2", fit.r2}}
                                  : nlohmann::json(nullptr)},
          {"events", ev},
          {"cycles", cyc},
          {"stats", {{"steps", s.steps}, {"rhs_evals", s.rhs_evals}, {"nonlin_iters", s.nonlin_iters},
                     {"nonlin_conv_fails", s.nonlin_fails}, {"lin_iters", s.lin_iters}, {"prec_evals", s.prec_evals},
                     {"prec_solves", s.prec_solves}, {"root_evals", s.root_evals}, {"err_test_fails", s.err_test_fails},
                     {"jacobian_evals", s.jac_evals}, {"wall_s", s.wall_s}}}};
}

void write_flow(H5Writer& w, const FlowRun& fr, const nlohmann::json& j) {
  const auto& spec = fr.spec;
  const auto& res = fr.res;
  const std::size_t nt = res.times.size(), N = static_cast<std::size_t>(spec.cells);
  auto flat = [&](const std::vector<std::vector<double>>& a) {
    std::vector<double> f;
    for (const auto& row : a) f.insert(f.end(), row.begin(), row.end());
    return f;
  };
  const double H = res.height.back();
  const auto st = continuum::steady_profile(spec.feeding() ? spec.at_height(H) : spec, res.alpha.back());
  w.group("/flow");
  w.dataset("/flow/z_cell", res.z_cell, "m", "depth of the cell centres (v, g) at the initial height");
  w.dataset("/flow/z_face", res.z_face, "m", "depth of the lower cell faces (tau) at the initial height");
  w.dataset("/flow/time", res.times, "s", "output times");
  w.dataset("/flow/alpha", to_deg(res.alpha), "deg", "slope angle at the output times");
  w.dataset("/flow/height", res.height, "m", "column height H at the output times (feeding: the grid depths scale with H / H0)");
  w.dataset("/flow/v", flat(res.v), {nt, N}, "m s^-1", "downslope velocity v(t, z)");
  w.dataset("/flow/tau", flat(res.tau), {nt, N}, "Pa", "shear stress on the lower faces");
  w.dataset("/flow/g", flat(res.g), {nt, N}, "s^-1", "granular fluidity g = gamma_dot / mu");
  w.dataset("/flow/v_steady", st.v, "m s^-1", "steady profile at the final tilt and height (same grid)");
  const auto& dl = j["decay_length"];
  w.attr("/flow", "lambda_m", dl.is_null() ? std::nan("") : dl["lambda_m"].get<double>());
  w.attr("/flow", "integrator", fr.so.integrator);
  w.attr("/flow", "feed_rate_m_per_s", spec.feed_rate);
  w.attr("/flow", "foot_height_m", spec.feed_foot);
  w.group("/events");
  std::vector<double> et, ez, ea, ed, eh;
  std::vector<std::string> ek;
  for (const auto& e : res.events) {
    et.push_back(e.t); ez.push_back(e.depth); ea.push_back(e.alpha * kDegPerRad); ed.push_back(e.duration); eh.push_back(e.height);
    ek.push_back(e.kind);
  }
  w.dataset("/events/time", et, "s", "event time (SUNDIALS root)");
  w.dataset("/events/depth", ez, "m", "failure depth: most stressed face (onset) or largest shear (arrest), or the layer boundary");
  w.dataset("/events/alpha", ea, "deg", "slope angle at the event (alpha_m at onset, alpha_r at arrest)");
  w.dataset("/events/duration", ed, "s", "arrest: time since the motion onset (0 otherwise)");
  w.dataset("/events/height", eh, "m", "column height H at the event");
  // The DEM's event layout (docs/hdf5-schema.md, dem.run): one n x 4 row per event.
  std::vector<double> data;
  const double nan = std::nan("");
  for (const auto& e : res.events) {
    const double zd = e.depth / spec.col.d;
    if (e.kind == "arrest") data.insert(data.end(), {e.alpha_start * kDegPerRad, e.alpha * kDegPerRad, zd, e.duration});
    else data.insert(data.end(), {e.alpha * kDegPerRad, zd, nan, nan});
  }
  w.dataset("/events/data", data, {res.events.size(), 4}, "mixed",
            "arrest: alpha at motion onset (deg), alpha at arrest (deg), depth (d), duration (s); others: alpha (deg), depth (d), NaN, NaN");
  w.dataset_strings("/events/kind", ek, "failure_onset, restabilised, motion_onset, arrest, front_yield, front_heal");
  const auto cycles = continuum::stick_slip_cycles(res.events);
  if (!cycles.empty()) {
    std::vector<double> tf, am, hm, zd, ta, ar, hr, du, lt;
    for (const auto& c : cycles) {
      tf.push_back(c.t_fail); am.push_back(c.alpha_m * kDegPerRad); hm.push_back(c.height_m); zd.push_back(c.depth);
      ta.push_back(c.t_arrest); ar.push_back(c.alpha_r * kDegPerRad); hr.push_back(c.height_r); du.push_back(c.duration);
      lt.push_back(c.loading_time);
    }
    w.group("/cycles");
    w.dataset("/cycles/t_fail", tf, "s", "failure onset of each stick-slip cycle");
    w.dataset("/cycles/alpha_m", am, "deg", "slope angle at the failure onset (maximum angle of stability)");
    w.dataset("/cycles/height_m", hm, "m", "column height at the failure onset");
    w.dataset("/cycles/depth", zd, "m", "failure depth: the most stressed face at the onset");
    w.dataset("/cycles/t_arrest", ta, "s", "arrest that ends the avalanche");
    w.dataset("/cycles/alpha_r", ar, "deg", "slope angle at the arrest (angle of repose)");
    w.dataset("/cycles/height_r", hr, "m", "column height at the arrest");
    w.dataset("/cycles/duration", du, "s", "t_arrest - t_fail");
    w.dataset("/cycles/loading_time", lt, "s", "t_fail - previous arrest (first cycle: since the start)");
  }
  w.group("/solver");
  for (const auto& [k, val] : j["stats"].items())
    w.attr("/solver", k, val.is_number_integer() ? static_cast<double>(val.get<long>()) : val.get<double>());
}

nlohmann::json sweep_json(const SweepResult& s, bool dynamic) {
  nlohmann::json j{{"R", s.R}, {"alpha_max_deg", s.alpha_max}, {"failure_depth_m", s.failure_depth}, {"dalpha_dR_deg", s.dalpha_dR}};
  if (dynamic) { j["alpha_r_deg"] = s.alpha_r; j["dalpha_r_dR_deg"] = s.dalpha_r_dR; j["alpha_r_method"] = s.alpha_r_method; }
  return j;
}

void write_sweep(H5Writer& w, const SweepResult& s, bool dynamic) {
  w.group("/sweep");
  w.dataset("/sweep/R", s.R, "1", "cohesion strength R");
  w.dataset("/sweep/alpha_max", s.alpha_max, "deg", "maximum stable angle");
  w.dataset("/sweep/failure_depth", s.failure_depth, "m", "depth of first failure at alpha_max");
  w.attr("/sweep", "dalpha_dR_deg", s.dalpha_dR);
  if (dynamic) {
    w.dataset("/sweep/alpha_r", s.alpha_r, "deg", "angle of repose: arrest angle of the first stick-slip cycle (fed column) or of a slowly lowered steady flow");
    w.attr("/sweep", "dalpha_r_dR_deg", s.dalpha_r_dR);
    w.attr("/sweep", "alpha_r_method", s.alpha_r_method);
  }
}

}  // namespace magpile::app::cont
