#include "particles/static_bed.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <random>

#include "core/errors.hpp"
#include "core/json_number.hpp"
#include "core/h5.hpp"
#include "particles/dem.hpp"
#include "particles/dem_io.hpp"
#include "particles/observables.hpp"
#include "particles/observables_3d.hpp"

namespace magpile::dem {
namespace {

// Per-grain time averages over the window: the spread between grains is the error of a static
// bed's F_a and F_w (the time series of a bed at rest hardly fluctuates, so its standard error
// says little about how well the grains sample the packing).
struct PerGrain {
  std::map<std::int64_t, std::pair<double, double>> sum;  // id -> (sum, samples)
  void add(std::int64_t id, double v) {
    auto& s = sum[id];
    s.first += v;
    s.second += 1;
  }
  MeanSem between_grains() const {
    MeanSem r;
    std::vector<double> m;
    for (const auto& [id, s] : sum) m.push_back(s.first / s.second);
    r.n = m.size();
    if (m.empty()) return r;
    double a = 0;
    for (double v : m) a += v;
    r.mean = a / double(m.size());
    if (m.size() < 2) return r;
    double q = 0;
    for (double v : m) q += (v - r.mean) * (v - r.mean);
    r.sem = std::sqrt(q / double(m.size() - 1) / double(m.size()));
    return r;
  }
};

}  // namespace

BedConfig BedConfig::from(const Params& p) {
  BedConfig b;
  b.layers = p.integer("bed.layers");
  b.pitch = p.real("bed.pitch");
  b.jitter = p.real("bed.jitter");
  b.ke_threshold = p.real("bed.ke_threshold");
  b.max_time = p.real("bed.max_time");
  b.window = p.real("bed.window");
  b.right_wall = p.boolean("bed.right_wall");
  return b;
}

std::size_t build_bed(Simulation& sim, const BedConfig& b) {
  const DemConfig& c = sim.config();
  if (!sim.three_d())
    throw InputError("sim.dimension = " + std::to_string(c.dim) +
                     ": the static bed (§4.3.3) is a 3D mode with front and back walls (use --preset 3d)");
  const double d = c.d_mean, dmax = c.d_mean + c.d_cut * c.d_sigma, p = b.pitch * dmax, W = c.width;
  const double x_end = c.length - (b.right_wall ? d : 0.0);
  // The jitter must not make neighbours overlap: two points move towards each other by up to 2 jitter.
  if (2.0 * b.jitter * d > p - dmax + 1e-12)
    throw InputError("bed.jitter = " + std::to_string(b.jitter) + " d: neighbouring grid points (pitch bed.pitch = " +
                     std::to_string(b.pitch) + " largest diameters) could overlap; at most " +
                     std::to_string(0.5 * (p - dmax) / d) + " d");
  const auto nx = std::int64_t(std::floor(x_end / p)), nz = std::int64_t(std::floor(W / p));
  if (nx < 1 || nz < 1)
    throw InputError("container.length / container.width: no grid point of pitch " + std::to_string(p) + " m fits the box");
  std::mt19937_64 jitter(c.seed ^ 0x5bd1e995ULL);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::size_t mobile = 0;
  for (std::int64_t l = 0; l < b.layers; ++l) {
    const bool odd = l % 2 == 1;
    const std::int64_t cols = odd ? nx - 1 : nx, rows = odd && nz > 1 ? nz - 1 : nz;
    const double z0 = 0.5 * (W - double(rows - 1) * p), y = (double(l) + 0.55) * p;
    for (std::int64_t i = 0; i < cols; ++i)
      for (std::int64_t k = 0; k < rows; ++k) {
        const double dg = sim.sample_diameter(), r = 0.5 * dg;
        const double x = std::clamp((double(i) + (odd ? 1.0 : 0.5)) * p + b.jitter * d * u(jitter), r, x_end - r);
        const double z = std::clamp(z0 + double(k) * p + b.jitter * d * u(jitter), r, W - r);
        sim.add_grain(x, y, z, dg, false);
        ++mobile;
      }
  }
  if (b.right_wall) {
    // Touching grains on a square grid: the largest gap between them, (sqrt 2 - 1) d / 2, lets
    // no grain through. Moment 0: the wall has no magnetic part, like the flat walls.
    const auto nzw = std::int64_t(std::ceil((W - d) / d - 1e-9)) + 1;
    const double dzw = nzw > 1 ? (W - d) / double(nzw - 1) : 0.0;
    const auto nyw = std::int64_t(std::ceil((double(b.layers) + 1.0) * p / d));
    for (std::int64_t j = 0; j < nyw; ++j)
      for (std::int64_t k = 0; k < nzw; ++k) {
        sim.add_grain(c.length - 0.5 * d, (double(j) + 0.5) * d, 0.5 * d + double(k) * dzw, d, true);
        sim.grains().moment.back() = 0.0;
      }
  }
  return mobile;
}

nlohmann::json run_static_bed(const Params& p, const std::string& output, bool progress) {
  const DemConfig cfg = DemConfig::from(p);
  require_stable_time_step(cfg);
  const BedConfig b = BedConfig::from(p);
  Container box;
  box.insertion = false;
  Simulation sim(cfg, box);
  const std::size_t mobile = build_bed(sim, b);
  sim.refresh();
  Observer3d obs(cfg);
  const double e_unit = cfg.mass_of(cfg.d_mean) * cfg.g * cfg.d_mean;
  auto ke_per_grain = [&] {
    std::size_t n = 0;
    for (std::size_t i = 0; i < sim.grains().size(); ++i) n += sim.grains().fixed[i] ? 0 : 1;
    return n ? sim.kinetic_energy() / (double(n) * e_unit) : 0.0;
  };
  const auto t0 = std::chrono::steady_clock::now();
  auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); };
  const auto max_steps = std::llround(b.max_time / cfg.dt), window_steps = std::llround(b.window / cfg.dt);
  std::vector<double> ts, kes;
  bool settled = false;
  double ke = ke_per_grain();
  // Settling: the energy check on the observables.every grid; the time limit ends it too.
  while (sim.steps() < max_steps) {
    sim.step();
    if (sim.steps() % cfg.observe.every != 0) continue;
    ke = ke_per_grain();
    ts.push_back(sim.time());
    kes.push_back(ke);
    if (progress && sim.steps() % cfg.run.progress_every == 0) {
      const double el = elapsed(), rate = double(sim.steps()) / std::max(el, 1e-9);
      std::fprintf(stderr, "dem bed: settling  t = %.4f s  KE = %.3g m g d per grain (threshold %.3g)  %.0f steps/s  "
                   "at most %.0f s more\n", sim.time(), ke, b.ke_threshold, rate, double(max_steps - sim.steps()) / rate);
    }
    if (ke < b.ke_threshold) {
      settled = true;
      break;
    }
  }
  const double t_settle = sim.time();
  if (!settled && progress)
    std::fprintf(stderr, "dem bed: KE = %.3g m g d per grain after bed.max_time = %g s, above bed.ke_threshold = %g; "
                 "measuring anyway (\"settled\": false); raise bed.max_time for a bed that is still settling, or "
                 "bed.ke_threshold if its energy has stopped falling\n", ke, b.max_time, b.ke_threshold);
  PerGrain ga, gw, gam;
  const std::int64_t s_end = sim.steps() + window_steps;
  auto measure = [&] {
    const WallSample w = obs.sample_walls(sim);
    const SurfaceFit s = fit_surface(sim.grains().x, sim.grains().y, cfg);
    if (std::isfinite(s.alpha_deg)) obs.sample_profiles(sim, s.line.a, s.line.b);
    const Grains& g = sim.grains();
    for (std::size_t k = 0; k < w.layer.size(); ++k)
      if (obs.in_bulk(g.x[w.layer[k]])) { ga.add(g.id[w.layer[k]], w.fa_Fv[k]); gam.add(g.id[w.layer[k]], w.fa_mg[k]); }
    for (std::size_t k = 0; k < w.touch.size(); ++k)
      if (obs.in_bulk(g.x[w.touch[k]])) gw.add(g.id[w.touch[k]], w.fw_mg[k]);
  };
  measure();
  while (sim.steps() < s_end) {
    sim.step();
    if (sim.steps() % cfg.observe.every == 0) measure();
  }
  const double wall = elapsed();

  nlohmann::json j = obs.summary();
  const MeanSem a = ga.between_grains(), am = gam.between_grains(), w = gw.between_grains();
  j["F_a_Fv_sem_grains"] = json_number(a.sem);
  j["F_a_mg_sem_grains"] = json_number(am.sem);
  j["F_w_mg_sem_grains"] = json_number(w.sem);
  j["F_w_Fv_sem_grains"] = cfg.R > 0 ? json_number(w.sem / cfg.R) : nlohmann::json(nullptr);
  j["F_sum_Fv_sem_grains"] = cfg.R > 0 ? json_number(std::hypot(a.sem, w.sem / cfg.R)) : nlohmann::json(nullptr);
  j["F_sum_mg_sem_grains"] = json_number(std::hypot(am.sem, w.sem));
  j["wall_layer_grains_distinct"] = a.n;
  j["wall_touching_grains_distinct"] = w.n;
  j["R"] = cfg.R;
  j["width_d"] = cfg.width / cfg.d_mean;
  j["settled"] = settled;
  j["settle_time_s"] = t_settle;
  j["ke_per_grain_mgd"] = ke;
  j["grains"] = mobile;
  j["steps"] = sim.steps();
  j["time_s"] = sim.time();
  j["wall_s"] = wall;
  j["ms_per_step"] = 1e3 * wall / double(std::max<std::int64_t>(1, sim.steps()));
  if (!output.empty()) {
    H5Writer h(output, "dem.bed", &p);
    obs.write(h);
    h.dataset("/bed/series/time", ts, "s", "times of the settling energy checks");
    h.dataset("/bed/series/ke_per_grain", kes, "m g d", "kinetic energy (translational + rotational) per mobile grain");
    write_configuration(h, "/final", sim.grains());
    h.group("/bed");
    h.attr("/bed", "settled", std::int64_t(settled));
    h.attr("/bed", "settle_time_s", t_settle);
    h.attr("/bed", "ke_per_grain_mgd", ke);
    h.attr("/bed", "window_s", b.window);
    h.attr("/bed", "mobile_grains", std::int64_t(mobile));
    auto value_of = [&](const std::string& k) {
      return !j.contains(k) || j[k].is_null() ? std::numeric_limits<double>::quiet_NaN() : j[k].get<double>();
    };
    // Each result X with its grain-to-grain standard error, the one that matters for a bed at rest, as
    // /bed@X_sem_grains and again as /bed@X + /bed@X_sem (the pair the study runner and plots read;
    // /walls@X_sem is the much smaller time-series error).
    for (const std::string k : {"F_a_Fv", "F_a_mg", "F_w_mg", "F_w_Fv", "F_sum_Fv", "F_sum_mg"}) {
      h.attr("/bed", k + "_sem_grains", value_of(k + "_sem_grains"));
      h.attr("/bed", k, value_of(k));
      h.attr("/bed", k + "_sem", value_of(k + "_sem_grains"));
    }
    h.attr("/bed", "wall_s", wall);
    h.commit();
  }
  return j;
}

}  // namespace magpile::dem
