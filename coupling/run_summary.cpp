#include "coupling/run_summary.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "core/errors.hpp"
#include "core/json_number.hpp"
#include "core/h5.hpp"
#include "coupling/avalanche_stats.hpp"
#include "coupling/dem_run.hpp"
#include "particles/statistics.hpp"
#include "slipmodel/decay_length.hpp"
#include "slipmodel/ensemble.hpp"
#include "slipmodel/profile_failure.hpp"
#include "slipmodel/slope_drops.hpp"

namespace magpile::coupling {
namespace {

// Six significant digits: the profiles' own errors are at the per-cent level, and the ledger stays small.
nlohmann::json compact(const std::vector<double>& v) {
  nlohmann::json a = nlohmann::json::array();
  for (double x : v) {
    if (!std::isfinite(x)) {
      a.push_back(nullptr);
      continue;
    }
    char b[32];
    std::snprintf(b, sizeof b, "%.6g", x);
    a.push_back(std::strtod(b, nullptr));
  }
  return a;
}

// The signed mean over the bulk, 0.2-0.8 of the height (Fig 4.12; the band bulk_kappa averages).
double bulk_mean(const std::vector<double>& h, const std::vector<double>& f) {
  double s = 0;
  int n = 0;
  for (std::size_t i = 0; i < h.size() && i < f.size(); ++i)
    if (h[i] >= 0.2 && h[i] <= 0.8 && std::isfinite(f[i])) { s += f[i]; ++n; }
  return n ? s / n : NAN;
}

}  // namespace

namespace {
// The 3D profiles across the width and up the central strip at x = L/4 (thesis Figs 4.31-4.36,
// docs/hdf5-schema.md: /profile3d), for the figures drawn from the ledger.
void add_profiles_3d(const H5Reader& r, nlohmann::json& prof) {
  if (!r.exists("/profile3d/z_norm")) return;
  for (const char* k : {"z", "z_norm", "height_norm", "volume_fraction_surface", "volume_fraction_surface_sem", "volume_fraction_bulk",
                        "volume_fraction_bulk_sem", "speed_vs_z_surface", "speed_vs_z_surface_sem", "speed_vs_z_bulk", "speed_vs_z_bulk_sem",
                        "speed_vs_height", "speed_vs_height_sem"})
    if (const std::string at = std::string("/profile3d/") + k; r.exists(at)) prof[std::string("profile3d_") + k] = compact(r.doubles(at));
}
}  // namespace

nlohmann::json summarize_dem_bed(const std::string& path) {
  const H5Reader r(path);
  if (!r.has_attr("/", "kind") || r.attr_string("/", "kind") != "dem.bed" || !r.has_attr("/bed", "F_a_Fv"))
    throw InputError("'" + path + "' is not a complete dem.bed file (no /bed@F_a_Fv)");
  nlohmann::json obs, prof = nlohmann::json::object();
  auto bed = [&](const char* k) { return r.has_attr("/bed", k) ? r.attr_double("/bed", k) : NAN; };
  // The same names as a pile's 3D wall forces where they are the same quantity; each with the bed's
  // grain-to-grain standard error (particles/static_bed.hpp).
  obs["wall_attraction_Fa_Fv"] = json_number(bed("F_a_Fv"));
  obs["wall_attraction_sem_Fv"] = json_number(bed("F_a_Fv_sem_grains"));
  obs["wall_attraction_Fa_mg"] = json_number(bed("F_a_mg"));
  obs["wall_attraction_sem_mg"] = json_number(bed("F_a_mg_sem_grains"));
  obs["wall_normal_Fw_mg"] = json_number(bed("F_w_mg"));
  obs["wall_normal_sem_mg"] = json_number(bed("F_w_mg_sem_grains"));
  obs["wall_normal_Fw_Fv"] = json_number(bed("F_w_Fv"));
  obs["wall_normal_sem_Fv"] = json_number(bed("F_w_Fv_sem_grains"));
  obs["wall_sum_mg"] = json_number(bed("F_sum_mg"));
  obs["wall_sum_sem_mg"] = json_number(bed("F_sum_mg_sem_grains"));
  obs["bed_settled"] = bed("settled") != 0;
  obs["bed_settle_time_s"] = json_number(bed("settle_time_s"));
  obs["bed_ke_per_grain_mgd"] = json_number(bed("ke_per_grain_mgd"));
  obs["grains"] = r.doubles("/final/x").size();
  add_profiles_3d(r, prof);
  const nlohmann::json cost{{"wall_s", json_number(bed("wall_s"))}, {"cpu_s", nullptr}};
  return {{"observables", obs}, {"profiles", prof}, {"cost", cost}};
}

nlohmann::json summarize_dem_run(const std::string& path) {
  const DemRun run = read_dem_run(path);  // InputError for a missing, truncated or foreign file
  const H5Reader r(path);
  nlohmann::json obs, prof;

  // alpha_r: MSER truncation of alpha(t), not before the observer's own averaging start.
  const auto t = r.doubles("/series/time"), alpha = r.doubles("/series/alpha_deg"), rough = r.doubles("/series/roughness_d");
  const double avg_start = r.attr_double("/repose", "average_start_s");
  std::size_t from = 0;
  if (std::isfinite(avg_start))
    while (from < t.size() && t[from] < avg_start) ++from;
  else
    from = t.size();  // the run never started averaging (the pile never spanned the container)
  std::vector<double> tail_alpha, tail_rough, tail_t;
  for (std::size_t k = from; k < t.size(); ++k) {
    tail_t.push_back(t[k]);
    tail_alpha.push_back(alpha[k]);
    tail_rough.push_back(k < rough.size() ? rough[k] : NAN);
  }
  // Batches of 1/200 of the series: alpha(t) is correlated over ~1 s (hundreds of samples), and MSER on
  // batches much shorter than that chases the slow fluctuations of a stationary pile. Where MSER finds no
  // end of a transient in the first half, the series is kept from the averaging start.
  const auto cut = slip::mser_truncation(tail_alpha, std::max<std::size_t>(5, tail_alpha.size() / 200));
  const std::size_t first = cut.settled ? cut.first : 0;
  std::vector<double> a, ro;
  for (std::size_t k = first; k < tail_alpha.size(); ++k) {
    if (std::isfinite(tail_alpha[k])) a.push_back(tail_alpha[k]);
    if (std::isfinite(tail_rough[k])) ro.push_back(tail_rough[k]);
  }
  const auto am = dem::mean_sem(a), rm = dem::mean_sem(ro);
  // The thesis's literal surface fit (the whole container, /series/alpha_full_deg), over the same samples.
  if (r.exists("/series/alpha_full_deg")) {
    const auto full = r.doubles("/series/alpha_full_deg");
    std::vector<double> af;
    for (std::size_t k = from + first; k < t.size() && k < full.size(); ++k)
      if (std::isfinite(full[k])) af.push_back(full[k]);
    const auto fm = dem::mean_sem(af);
    obs["alpha_r_full_deg"] = json_number(fm.mean);
    obs["alpha_r_full_sem_deg"] = json_number(fm.sem);
  }
  obs["alpha_r_deg"] = json_number(am.mean);
  obs["alpha_r_sem_deg"] = json_number(am.sem);
  obs["alpha_tau_samples"] = json_number(am.tau_int);
  obs["alpha_samples"] = a.size();
  obs["alpha_from_s"] = json_number(first < tail_t.size() ? tail_t[first] : NAN);
  obs["alpha_settled"] = cut.settled;
  obs["alpha_observer_mean_deg"] = json_number(run.alpha_deg);
  obs["alpha_observer_sem_deg"] = json_number(run.alpha_sem_deg);
  obs["average_start_s"] = json_number(avg_start);
  obs["roughness_d"] = json_number(rm.mean);
  obs["roughness_sem_d"] = json_number(rm.sem);

  const double H = run.surface_height / run.physics.d_mean;
  obs["pile_height_d"] = json_number(H);
  obs["solid_fraction"] = json_number(run.solid_fraction);
  const auto lam = slip::decay_length(run.profile, H);
  obs["lambda_d"] = lam.found ? json_number(lam.lambda) : nlohmann::json(nullptr);
  obs["lambda_err_d"] = lam.found ? json_number(lam.lambda_err) : nlohmann::json(nullptr);
  obs["lambda_reduced_chi2"] = lam.found ? json_number(lam.reduced_chi2) : nlohmann::json(nullptr);
  if (!lam.found) obs["lambda_reason"] = lam.reason;
  // The time-resampling error of lambda (block bootstrap, slipmodel/decay_bootstrap.hpp), beside the fit's.
  auto bootstrap = [&](const std::string& quantity, const std::string& key) {
    const auto blocks = read_profile_blocks(path, quantity);
    if (blocks.mean.empty()) return;  // a file written without /profile/blocks
    const auto b = slip::bootstrap_decay_length(blocks, H);
    obs[key + "_boot_err_d"] = b.found ? json_number(b.sd) : nlohmann::json(nullptr);
    obs[key + "_boot_blocks"] = b.blocks;
    if (!b.found) obs[key + "_boot_reason"] = b.reason;
  };
  bootstrap("speed", "lambda");
  {
    std::vector<double> d, v;
    for (std::size_t i = 0; i < run.profile.depth.size(); ++i)
      if (run.profile.depth[i] <= lam.window_d && std::isfinite(run.profile.speed[i])) {
        d.push_back(run.profile.depth[i]);
        v.push_back(run.profile.speed[i]);
      }
    double fd = NAN;
    if (d.size() >= 2) {
      const auto f = slip::failure_depth_from_data(d, v, 0.1);
      if (f.found) fd = f.depth;
    }
    obs["failure_depth_d"] = json_number(fd);  // where v first falls to 0.1 v(0), read off the data
  }
  if (r.exists("/magnetic/F_net")) {
    const auto h = r.doubles("/magnetic/height_norm");
    obs["F_net_bulk_Fv"] = json_number(bulk_mean(h, r.doubles("/magnetic/F_net")));
    obs["F_total_bulk_Fv"] = json_number(bulk_mean(h, r.doubles("/magnetic/F_total")));
    prof["height_norm"] = compact(h);
    prof["F_total_Fv"] = compact(r.doubles("/magnetic/F_total"));
    prof["F_net_Fv"] = compact(r.doubles("/magnetic/F_net"));
  }
  if (run.physics.dim == 3) obs["wall_attraction_Fa_Fv"] = json_number(run.wall_attraction);
  add_profiles_3d(r, prof);
  obs["grains"] = r.doubles("/final/x").size();
  // The kinetic-energy avalanche events over the window alpha_r averages (coupling/avalanche_stats.hpp).
  if (r.exists("/events/kind") && first < tail_t.size()) {
    const double grain_mass = run.physics.density * M_PI * std::pow(run.physics.d_mean, 3) / 6.0;
    obs.update(avalanche_observables(avalanche_stats_of_run(path, tail_t[first], t.back(), grain_mass)));
  }
  // The avalanches as drops of the slope angle over the same window (slipmodel/slope_drops.hpp, thesis §7.2.4).
  if (first < tail_t.size()) {
    const slip::SlopeDropOptions sd;
    obs.update(slip::slope_drop_observables(slip::slope_drops(t, alpha, tail_t[first], t.back() + 1e-12, sd), sd));
  }
  // The thesis's Fig 4.13 plots the horizontal velocity against the normalised height at L/4: the
  // horizontal component and its decay length are kept beside the speed's (a named variant).
  if (r.exists("/profile/vx")) {
    slip::Profile vx{run.profile.depth, r.doubles("/profile/vx"), r.exists("/profile/vx_sem") ? r.doubles("/profile/vx_sem") : std::vector<double>{}};
    prof["vx_m_s"] = compact(vx.speed);
    if (!vx.sem.empty()) prof["vx_sem_m_s"] = compact(vx.sem);
    const auto lvx = slip::decay_length(vx, H);
    obs["lambda_vx_d"] = lvx.found ? json_number(lvx.lambda) : nlohmann::json(nullptr);
    obs["lambda_vx_err_d"] = lvx.found ? json_number(lvx.lambda_err) : nlohmann::json(nullptr);
    bootstrap("vx", "lambda_vx");
  }
  prof["depth_d"] = compact(run.profile.depth);
  prof["speed_m_s"] = compact(run.profile.speed);
  prof["speed_sem_m_s"] = compact(run.profile.sem);
  prof["profile_x_m"] = run.profile_x;

  nlohmann::json cost;
  for (const char* k : {"steps", "inserted", "removed"}) cost[k] = r.attr_int("/summary", k);
  cost["time_s"] = r.attr_double("/summary", "time_s");
  cost["ms_per_step"] = r.attr_double("/summary", "ms_per_step");
  cost["wall_s"] = r.has_attr("/summary", "total_wall_s") ? r.attr_double("/summary", "total_wall_s") : r.attr_double("/summary", "wall_s");
  cost["cpu_s"] = r.has_attr("/summary", "total_cpu_s") ? json_number(r.attr_double("/summary", "total_cpu_s")) : nlohmann::json(nullptr);
  return {{"observables", obs}, {"profiles", prof}, {"cost", cost}};
}

}  // namespace magpile::coupling
