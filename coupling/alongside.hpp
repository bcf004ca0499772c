// Alongside mode: the continuum column at x = L/4 advances with the DEM in the same
// process. At every DEM avalanche start the column is rebuilt from the pile as it is then — its
// slope (the DEM's surface angle), its height H at the profile column and its packing — and it
// predicts where the pile should fail (the static depth of first failure at that slope, or, if the
// column would hold, at its maximum stable angle) and how deep its flow would reach (the steady
// profile just above yield, depth where v falls to 0.1 v(0)). At the matching avalanche stop the DEM's
// answer is recorded next to it: the depth the avalanche reached, the angle after, the mass moved.
// The bulk friction mu is the calibrated one (tan alpha_r(0) of a zero-field run, coupling/calibration.hpp).
// The cancellation factor kappa is the DEM's own, measured as the run goes: at every DEM event (grain
// insertions included) the probe of coupling/kappa_probe.hpp takes F_net/F_v in the profile column, and
// each avalanche's column uses the running bulk value so far (continuum.kappa until the first sample, and
// for R = 0). kappa is recorded per avalanche and per sampled event.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "continuum/flow_model.hpp"
#include "core/params.hpp"
#include "coupling/kappa_probe.hpp"

namespace magpile {
class H5Writer;
}
namespace magpile::dem {
class Simulation;
class Observer;
}  // namespace magpile::dem

namespace magpile::coupling {

struct AlongsideRecord {
  double t_start = 0, alpha_start_deg = 0, H = 0, phi = 0;
  double cont_alpha_max_deg = 0, cont_failure_depth_d = NAN, cont_flow_depth_d = NAN;
  bool cont_predicts_failure = false;  // the column yields at the DEM's slope
  double t_stop = NAN, dem_alpha_after_deg = NAN, dem_depth_d = NAN, dem_mass_kg = NAN;
  double kappa = NAN;         // cancellation factor the column used
  bool kappa_measured = false; // from the DEM (true) or continuum.kappa (false)
};

struct KappaSample {
  double t = 0, kappa_last = NAN, kappa_running = NAN;
};

class Alongside {
 public:
  // p: the DEM run's parameters (shared keys) plus continuum.*; mu: calibrated bulk friction.
  Alongside(const Params& p, double mu);
  void on_event(const dem::Simulation& sim, const dem::Observer& obs, std::size_t k);
  void write(H5Writer& w) const;
  nlohmann::json summary() const;
  const std::vector<AlongsideRecord>& records() const { return rec_; }
  const std::vector<KappaSample>& kappa_series() const { return kap_; }
  const KappaProbe& probe() const { return probe_; }

 private:
  continuum::FlowInputs in_;  // the continuum at the calibrated mu; H, phi and kappa set per avalanche
  double mu_, d_, profile_x_, kappa_default_;
  std::vector<AlongsideRecord> rec_;
  std::vector<KappaSample> kap_;
  KappaProbe probe_;
  std::int64_t last_probe_step_ = -1;
  bool open_ = false;
};

}  // namespace magpile::coupling
