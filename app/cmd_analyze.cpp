// `magpile analyze run.h5 [--json]`: the summary a physicist wants from one DEM pile run: alpha_r with
// its standard error (autocorrelation allowed for), roughness, the run's decay length by the one
// definition (slipmodel/decay_length.hpp) with the exp and linexp4 variants beside it, the magnetic
// cancellation in the bulk, and the event counts. Reads a dem.run file; writes nothing.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <optional>

#include "app/command.hpp"
#include "app/decay_report.hpp"
#include "core/errors.hpp"
#include "core/h5.hpp"
#include "coupling/avalanche_stats.hpp"
#include "coupling/dem_run.hpp"
#include "slipmodel/fit_profile.hpp"
#include "slipmodel/slope_drops.hpp"

namespace magpile::app {
namespace {

struct Opts {
  std::string file;
  std::optional<double> max_depth;
  slip::SlopeDropOptions drops;
  bool json = false;
};

double finite_mean(const std::vector<double>& v) {
  double s = 0;
  int n = 0;
  for (double x : v) if (std::isfinite(x)) { s += x; ++n; }
  return n ? s / n : NAN;
}

// The run's decay length by the one definition (slipmodel/decay_length.hpp), then, as named variants
// beside it, exp and linexp4 over 0-0.8 H (or 0 to --max-depth) with the one the identified fits prefer.
void decay_lengths(const coupling::DemRun& dem, const Opts& o, nlohmann::json& j) {
  const PileHeight h{true, dem.surface_height / dem.physics.d_mean, ""};
  const auto lam = slip::decay_length(dem.profile, h.H_d);
  j["decay_length"] = decay_length_json(lam, h);
  // flat copies of the definition's lambda, the numbers a table or a regression test reads
  j["lambda_exp_d"] = lam.found ? nlohmann::json(lam.lambda) : nlohmann::json(nullptr);
  j["lambda_exp_err_d"] = lam.found ? nlohmann::json(lam.lambda_err) : nlohmann::json(nullptr);
  j["exp_reduced_chi2"] = lam.reduced_chi2;
  // The time-resampling error beside the fit's (slipmodel/decay_bootstrap.hpp); files without time blocks have none.
  const auto blocks = coupling::read_profile_blocks(dem.path, "speed");
  if (!blocks.mean.empty()) {
    const auto b = slip::bootstrap_decay_length(blocks, h.H_d);
    j["decay_length"]["bootstrap"] = {{"found", b.found}, {"blocks", b.blocks}, {"resamples", b.resamples}, {"failed", b.failed},
                                      {"error_d", b.found ? nlohmann::json(b.sd) : nlohmann::json(nullptr)},
                                      {"method", "block bootstrap over time of the averaging window (non-overlapping blocks)"}};
    if (!b.found) j["decay_length"]["bootstrap"]["reason"] = b.reason;
    j["lambda_exp_boot_err_d"] = b.found && lam.found ? nlohmann::json(b.sd) : nlohmann::json(nullptr);
  }

  const double max_depth = o.max_depth ? *o.max_depth : slip::kDecayWindowFraction * h.H_d;
  const auto w = slip::depth_window(dem.profile, 0.0, max_depth);
  nlohmann::json v{{"depth_window_d", {0.0, max_depth}},
                   {"depth_window_source", o.max_depth ? "--max-depth" : "the definition's 0-0.8 H"}};
  if (w.depth.size() >= 5) {
    slip::ProfileFitOptions fo;
    fo.length_bound = h.H_d;
    const auto sel = slip::select_profile_model(w, {"exp", "linexp4"}, fo);
    nlohmann::json fits = nlohmann::json::object();
    for (const auto& f : sel.fits) {
      auto fj = identification_json(f);
      fj["lambda_d"] = f.lambda;
      fj["lambda_err_d"] = f.lambda_err;
      fj["reduced_chi2"] = f.lsq.reduced_chi2;
      fj["failure_depth_d"] = f.failure_depth;
      fits[f.model->name] = fj;
    }
    v["fits"] = fits;
    v["best_model_bic"] = sel.best_bic >= 0 ? sel.fits[static_cast<std::size_t>(sel.best_bic)].model->name : "none";
  } else {
    v["reason"] = "fewer than 5 sampled depth bins in the window";
  }
  j["decay_length_variants"] = v;
}

// The human summary of `analyze` without --json: one line per observable, and why a value is missing.
void print_summary(const std::string& file, const nlohmann::json& j) {
  auto num = [](const nlohmann::json& v, int prec) {
    if (!v.is_number() || !std::isfinite(v.get<double>())) return std::string("-");
    char b[48];
    std::snprintf(b, sizeof b, "%.*f", prec, v.get<double>());
    return std::string(b);
  };
  auto at = [&](const char* k) { return j.contains(k) ? j[k] : nlohmann::json(nullptr); };
  std::cout << file << ": R = " << num(at("R"), 2) << ", " << num(at("time_s"), 2) << " s simulated, " << at("inserted") << " grains in, "
            << at("removed") << " out\n";
  if (at("alpha_r_deg").is_number() && std::isfinite(at("alpha_r_deg").get<double>()))
    std::cout << "  angle of repose   alpha_r = " << num(at("alpha_r_deg"), 2) << " +- " << num(at("alpha_r_sem_deg"), 2)
              << " deg (within-run error of one pile; separately grown piles scatter more: see docs/results.md)\n";
  else
    std::cout << "  angle of repose   none: no stationary window yet (the pile never spanned the container, so no time "
                 "average started); run it longer or set observables.wait_for_outflow = false\n";
  std::cout << "  roughness         " << num(at("roughness_d"), 2) << " d\n";
  const auto& dl = at("decay_length");
  if (dl.is_object() && dl.value("found", false))
    std::cout << "  decay length      lambda = " << num(dl["lambda"]["value"], 2) << " +- " << num(dl["lambda"]["error"], 2)
              << " d (exp fit of v(z) at L/4 over 0-0.8 H = " << num(dl["window_d"][1], 1) << " d; reduced chi^2 "
              << num(dl["reduced_chi2"], 2) << ")\n";
  if (dl.is_object() && dl.value("found", false) && dl.contains("bootstrap")) {
    const auto& b = dl["bootstrap"];
    if (b.value("found", false))
      std::cout << "                    +- " << num(b["error_d"], 2) << " d over time (block bootstrap, " << b["blocks"]
                << " blocks; the fit's error above treats the depth bins as independent)\n";
    else
      std::cout << "                    no time-resampling error: " << b.value("reason", std::string()) << "\n";
  }
  else
    std::cout << "  decay length      none: " << (dl.is_object() ? dl.value("reason", std::string("no profile")) : std::string("no profile")) << "\n";
  if (at("F_net_bulk_over_F_v").is_number())
    std::cout << "  F_net in the bulk " << num(at("F_net_bulk_over_F_v"), 3) << " F_v per contact (Fig 4.12)\n";
  if (at("avalanches").is_number())
    std::cout << "  avalanches        " << at("avalanches") << " (" << num(at("avalanches_per_s"), 2) << " per s), mean depth "
              << num(at("avalanche_depth_mean_d"), 1) << " d\n";
  std::cout << "  (--json for every field)\n";
}

void run(const Opts& o) {
  if (o.max_depth && !(*o.max_depth > 0))
    throw InputError("--max-depth must be a positive number of diameters, got " + std::to_string(*o.max_depth));
  if (!(o.drops.threshold_deg > 0 && o.drops.threshold_deg <= 45))
    throw InputError("--drop-threshold must be in (0, 45] deg, got " + std::to_string(o.drops.threshold_deg));
  if (!(o.drops.smooth_s > 0 && o.drops.smooth_s <= 10))
    throw InputError("--drop-smooth must be in (0, 10] s, got " + std::to_string(o.drops.smooth_s));
  const auto dem = coupling::read_dem_run(o.file);  // InputError for a missing, truncated or foreign file
  const H5Reader r(o.file);
  nlohmann::json j{{"file", o.file}, {"R", dem.physics.R}, {"alpha_r_deg", dem.alpha_deg}, {"alpha_r_sem_deg", dem.alpha_sem_deg},
                   {"roughness_d", finite_mean(r.doubles("/series/roughness_d"))},
                   {"pile_height_at_profile_d", dem.surface_height / dem.physics.d_mean}, {"solid_fraction", dem.solid_fraction}};
  if (dem.kappa > 0) j["F_net_bulk_over_F_v"] = -dem.kappa;
  if (r.exists("/magnetic/F_total")) j["F_total_mean_over_F_v"] = finite_mean(r.doubles("/magnetic/F_total"));
  decay_lengths(dem, o, j);
  // Events over the whole run (coupling/avalanche_stats.hpp; the ledger's record takes alpha_r's window).
  const H5Reader& rr = r;
  if (rr.exists("/events/kind") && rr.exists("/series/time")) {
    const auto ts = rr.doubles("/series/time");
    const double grain_mass = dem.physics.density * M_PI * std::pow(dem.physics.d_mean, 3) / 6.0;
    const auto a = ts.size() > 1 ? coupling::avalanche_stats_of_run(o.file, ts.front(), ts.back() + 1e-12, grain_mass)
                                 : coupling::AvalancheStats{};
    j["events"] = a.events;
    j["insertions"] = a.insertions;
    j["avalanche_starts"] = a.n;
    j["avalanches"] = a.completed;  // completed: start and stop
    j["avalanches_per_s"] = a.rate_hz;
    j["avalanche_alpha_drop_mean_deg"] = a.drop_deg;
    j["avalanche_alpha_drop_positive_fraction"] = a.drop_positive_fraction;
    j["avalanche_depth_mean_d"] = a.depth_d;
    j["avalanche_mass_mean_kg"] = a.mass_kg;
    j["avalanche_duration_mean_s"] = a.duration_s;
  }
  // The avalanches as drops of the slope angle (slipmodel/slope_drops.hpp), over the whole run.
  if (rr.exists("/series/alpha_deg")) {
    const auto ts = rr.doubles("/series/time");
    if (ts.size() > 1) {
      const auto sd = slip::slope_drops(ts, rr.doubles("/series/alpha_deg"), ts.front(), ts.back() + 1e-12, o.drops);
      j["slope_drops"] = slip::slope_drop_observables(sd, o.drops);
      auto& list = j["slope_drops"]["drops"] = nlohmann::json::array();  // [t_max, t_min, alpha_max, alpha_min] (s, deg)
      for (const auto& d : sd.drops) list.push_back({d.t_max, d.t_min, d.alpha_max, d.alpha_min});
    }
  }
  j["steps"] = rr.attr_int("/summary", "steps");
  j["time_s"] = rr.attr_double("/summary", "time_s");
  j["inserted"] = rr.attr_int("/summary", "inserted");
  j["removed"] = rr.attr_int("/summary", "removed");
  if (o.json) {
    print_json(j);
    return;
  }
  print_summary(o.file, j);
}

const RegisterCommand reg("analyze", [](CLI::App& root) {
  auto o = std::make_shared<Opts>();
  auto* cmd = root.add_subcommand("analyze", "summary of a DEM pile run: alpha_r, roughness, decay length, cancellation, events");
  cmd->add_option("file", o->file, "DEM run file (kind dem.run)")->required();
  cmd->add_option("--max-depth", o->max_depth,
                  "fit the variant models down to this depth [d] (default 0.8 H; the run's lambda keeps the definition's window)");
  cmd->add_option("--drop-threshold", o->drops.threshold_deg, "slope drops: the smallest drop of alpha(t) that counts [deg], (0, 45]")
      ->capture_default_str();
  cmd->add_option("--drop-smooth", o->drops.smooth_s, "slope drops: the running mean's width over alpha(t) [s], (0, 10]")
      ->capture_default_str();
  cmd->add_flag("--json", o->json, "one JSON object on stdout");
  cmd->callback([o] { run(*o); });
});

}  // namespace
}  // namespace magpile::app
