#include "coupling/alongside.hpp"

#include <cmath>
#include <numbers>

#include "continuum/column_static.hpp"
#include "continuum/flow_model.hpp"
#include "core/errors.hpp"
#include "core/h5.hpp"
#include "coupling/column_packing.hpp"
#include "particles/dem.hpp"
#include "particles/observables.hpp"
#include "slipmodel/profile_failure.hpp"
#include "core/units.hpp"

namespace magpile::coupling {

namespace {

}  // namespace

Alongside::Alongside(const Params& p, double mu) : in_(continuum::flow_inputs_from_params(p)), mu_(mu) {
  d_ = p.real("grain.diameter");
  profile_x_ = p.real("observables.profile_x") * p.real("container.length");
  kappa_default_ = p.real("continuum.kappa");
  if (!(mu > 0) || !std::isfinite(mu)) throw InputError("alongside: the bulk friction mu must be positive, got " + std::to_string(mu));
  in_.column.mu = mu;  // the calibration: the bulk friction is the column's and the rheology's mu_s
  in_.rheology = in_.rheology->with_mu_s(mu);
}

void Alongside::on_event(const dem::Simulation& sim, const dem::Observer& obs, std::size_t k) {
  const dem::Event& e = obs.events()[k];
  // Several events of one sampling step see the same pile: one measurement.
  if (sim.steps() != last_probe_step_) {
    last_probe_step_ = sim.steps();
    if (probe_.sample(sim)) kap_.push_back({sim.time(), probe_.kappa_last(), probe_.kappa_running()});
  }
  if (const auto* start = std::get_if<dem::AvalancheStart>(&e)) {
    AlongsideRecord r;
    r.t_start = start->time;
    r.alpha_start_deg = start->alpha_before_deg;
    const auto& g = sim.grains();
    const ColumnPacking cp = column_packing(g.x.data(), g.y.data(), g.radius.data(), g.size(), profile_x_, d_,
                                            sim.three_d() ? sim.config().width : 0.0);
    r.H = cp.H;
    r.phi = cp.phi;
    if (!(r.H > 4 * d_) || !(r.phi > 0) || !(r.alpha_start_deg > 0)) return;  // no pile (or no slope) at L/4 yet
    continuum::FlowInputs in = in_;
    in.column.H = r.H;
    in.column.phi = std::min(r.phi, 0.999);
    const double kr = probe_.kappa_running();
    r.kappa_measured = std::isfinite(kr) && kr > 0;
    r.kappa = r.kappa_measured ? std::min(kr, 10.0) : kappa_default_;
    in.column.cohesion.kappa = r.kappa;  // the DEM's F_net/F_v so far
    const auto col = continuum::column_from_inputs(in.column);
    const auto lim = continuum::max_stable_angle(col);
    r.cont_alpha_max_deg = lim.alpha_max * kDegPerRad;
    const double a = r.alpha_start_deg / kDegPerRad;
    if (const auto z = continuum::first_failure_depth(col, a)) {
      r.cont_predicts_failure = true;
      r.cont_failure_depth_d = *z / d_;
    } else {
      r.cont_failure_depth_d = lim.failure_depth / d_;
    }
    if (!lim.holds_everywhere) {
      const auto spec = continuum::flow_from_inputs(in);
      const auto prof = continuum::steady_profile(spec, std::max(a, lim.alpha_max) + 0.5 / kDegPerRad);
      std::vector<double> z, v;
      for (std::size_t i = 0; i < prof.z_cell.size(); ++i) { z.push_back(prof.z_cell[i] / d_); v.push_back(prof.v[i]); }
      try {
        const auto f = slip::failure_depth_from_data(z, v, 0.1);
        r.cont_flow_depth_d = f.found ? f.depth : r.H / d_;
      } catch (const InputError&) {
      }
    }
    rec_.push_back(r);
    open_ = true;
  } else if (const auto* stop = std::get_if<dem::AvalancheStop>(&e); stop && open_ && !rec_.empty()) {
    auto& r = rec_.back();
    r.t_stop = stop->time;
    r.dem_alpha_after_deg = stop->alpha_after_deg;
    r.dem_depth_d = stop->depth_d;
    r.dem_mass_kg = stop->mass_kg;
    open_ = false;
  }
}

nlohmann::json Alongside::summary() const {
  // How well the predicted failure depth tracks the depth the DEM avalanche reached.
  std::vector<double> a, b;
  int predicted = 0;
  for (const auto& r : rec_) {
    if (r.cont_predicts_failure) ++predicted;
    if (std::isfinite(r.dem_depth_d) && std::isfinite(r.cont_failure_depth_d)) { a.push_back(r.cont_failure_depth_d); b.push_back(r.dem_depth_d); }
  }
  double corr = NAN, mean_a = 0, mean_b = 0;
  if (a.size() >= 3) {
    for (std::size_t i = 0; i < a.size(); ++i) { mean_a += a[i]; mean_b += b[i]; }
    mean_a /= double(a.size());
    mean_b /= double(b.size());
    double sab = 0, saa = 0, sbb = 0;
    for (std::size_t i = 0; i < a.size(); ++i) {
      sab += (a[i] - mean_a) * (b[i] - mean_b);
      saa += (a[i] - mean_a) * (a[i] - mean_a);
      sbb += (b[i] - mean_b) * (b[i] - mean_b);
    }
    corr = saa > 0 && sbb > 0 ? sab / std::sqrt(saa * sbb) : NAN;
  }
  return {{"avalanches", rec_.size()}, {"continuum_predicts_failure", predicted}, {"paired_events", a.size()},
          {"mean_predicted_failure_depth_d", a.empty() ? NAN : mean_a}, {"mean_dem_depth_d", b.empty() ? NAN : mean_b},
          {"depth_correlation", corr}, {"mu", mu_}, {"kappa_samples", kap_.size()},
          {"kappa_final", kap_.empty() ? NAN : kap_.back().kappa_running}, {"kappa_default", kappa_default_}};
}

void Alongside::write(H5Writer& w) const {
  auto col = [&](const char* name, auto get, const char* units, const char* doc) {
    std::vector<double> v;
    for (const auto& r : rec_) v.push_back(get(r));
    w.dataset(std::string("/alongside/") + name, v, units, doc);
  };
  col("t_start", [](const AlongsideRecord& r) { return r.t_start; }, "s", "DEM avalanche start");
  col("alpha_start", [](const AlongsideRecord& r) { return r.alpha_start_deg; }, "deg", "DEM surface angle at the start");
  col("H", [](const AlongsideRecord& r) { return r.H; }, "m", "DEM pile height at the profile column then");
  col("phi", [](const AlongsideRecord& r) { return r.phi; }, "1", "solid fraction of the column then");
  col("cont_alpha_max", [](const AlongsideRecord& r) { return r.cont_alpha_max_deg; }, "deg", "continuum maximum stable angle of that column");
  col("cont_predicts_failure", [](const AlongsideRecord& r) { return r.cont_predicts_failure ? 1.0 : 0.0; }, "1", "1 if the column yields at the DEM's angle");
  col("cont_failure_depth", [](const AlongsideRecord& r) { return r.cont_failure_depth_d; }, "d", "continuum depth of first failure (at the DEM's angle, else at alpha_max)");
  col("cont_flow_depth", [](const AlongsideRecord& r) { return r.cont_flow_depth_d; }, "d", "depth where the continuum's steady flow falls to 0.1 v(0)");
  col("t_stop", [](const AlongsideRecord& r) { return r.t_stop; }, "s", "DEM avalanche stop (NaN: still running at the end)");
  col("dem_alpha_after", [](const AlongsideRecord& r) { return r.dem_alpha_after_deg; }, "deg", "DEM surface angle after");
  col("dem_depth", [](const AlongsideRecord& r) { return r.dem_depth_d; }, "d", "deepest grain the DEM avalanche moved");
  col("dem_mass", [](const AlongsideRecord& r) { return r.dem_mass_kg; }, "kg", "mass the DEM avalanche moved");
  col("kappa", [](const AlongsideRecord& r) { return r.kappa; }, "1", "cancellation factor the column used (DEM's running F_net/F_v)");
  col("kappa_measured", [](const AlongsideRecord& r) { return r.kappa_measured ? 1.0 : 0.0; }, "1",
      "1 if kappa came from the DEM, 0 if continuum.kappa (no magnetic sample yet, or R = 0)");
  auto kcol = [&](const char* name, auto get, const char* doc) {
    std::vector<double> v;
    for (const auto& s : kap_) v.push_back(get(s));
    w.dataset(std::string("/alongside/kappa_series/") + name, v, name[0] == 't' ? "s" : "1", doc);
  };
  kcol("t", [](const KappaSample& s) { return s.t; }, "time of the DEM event at which F_net/F_v was sampled");
  kcol("kappa_last", [](const KappaSample& s) { return s.kappa_last; }, "bulk -F_net/F_v of that sample alone (positive: attraction)");
  kcol("kappa_running", [](const KappaSample& s) { return s.kappa_running; }, "bulk -F_net/F_v of all samples so far (what the column uses)");
  w.dataset("/alongside/kappa_series/F_net", probe_.bin_means(), "F_v", "running mean F_net per height bin at the end");
  w.dataset("/alongside/kappa_series/height_norm", probe_.bin_centres(), "1", "normalised height, bin centres");
  w.attr("/alongside", "summary_json", summary().dump());
}

}  // namespace magpile::coupling
