#include "coupling/avalanche_stats.hpp"

#include <cmath>

#include "core/errors.hpp"
#include "core/json_number.hpp"
#include "core/h5.hpp"
#include "slipmodel/ensemble.hpp"

namespace magpile::coupling {

namespace {

}  // namespace

AvalancheStats avalanche_stats(const std::vector<AvalancheEvent>& completed, std::size_t started, double t_from, double t_end,
                               double grain_mass) {
  AvalancheStats s;
  s.window_s = t_end - t_from;
  s.n = started;
  s.rate_hz = s.window_s > 0 ? double(started) / s.window_s : NAN;
  s.rate_err_hz = s.window_s > 0 ? std::sqrt(double(started)) / s.window_s : NAN;
  std::vector<double> dur, mass, depth, drop;
  for (const auto& e : completed) {
    if (e.t_start < t_from || e.t_start >= t_end) continue;
    dur.push_back(e.duration);
    mass.push_back(e.mass_kg / grain_mass);
    depth.push_back(e.depth_d);
    if (std::isfinite(e.alpha_before) && std::isfinite(e.alpha_after)) drop.push_back(e.alpha_before - e.alpha_after);
  }
  s.completed = dur.size();
  std::size_t positive = 0;
  for (double x : drop) positive += x > 0;
  s.drop_positive_fraction = drop.empty() ? NAN : double(positive) / double(drop.size());
  // Mean and sem over the avalanches (the sd / sqrt(n) of slip::ensemble, which needs no within-run errors).
  const auto a = slip::ensemble(dur), b = slip::ensemble(mass), c = slip::ensemble(depth), d = slip::ensemble(drop);
  s.mass_kg = b.mean * grain_mass;
  s.duration_s = a.mean, s.duration_err_s = a.sem;
  s.mass_grains = b.mean, s.mass_err_grains = b.sem;
  s.depth_d = c.mean, s.depth_err_d = c.sem;
  s.drop_deg = d.mean, s.drop_err_deg = d.sem;
  return s;
}

AvalancheStats avalanche_stats_of_run(const std::string& path, double t_from, double t_end, double grain_mass) {
  const H5Reader r(path);
  if (!r.exists("/events/kind")) throw InputError("file '" + path + "' has no /events/kind: no avalanche events recorded");
  const auto kind = r.strings("/events/kind");
  const auto time = r.doubles("/events/time"), duration = r.doubles("/events/duration");
  std::vector<std::size_t> dims;
  const auto data = r.doubles("/events/data", &dims);
  const std::size_t cols = dims.size() == 2 ? dims[1] : 0;
  if (cols < 4 || time.size() != kind.size() || duration.size() != kind.size() || data.size() != kind.size() * cols)
    throw InputError("file '" + path + "': /events datasets of unequal lengths or /events/data not n x 4");
  // avalanche_stop: data = alpha_before, alpha_after, depth reached (d), mass moved (kg), at the stop time.
  std::vector<AvalancheEvent> done;
  std::size_t started = 0, inserted = 0;
  for (std::size_t i = 0; i < kind.size(); ++i) {
    const bool inside = time[i] >= t_from && time[i] < t_end;
    if (kind[i] == "avalanche_start" && inside) ++started;
    if (kind[i] == "insert" && inside) ++inserted;
    if (kind[i] != "avalanche_stop") continue;
    const double* row = &data[i * cols];
    done.push_back({time[i] - duration[i], duration[i], row[0], row[1], row[2], row[3]});
  }
  auto s = avalanche_stats(done, started, t_from, t_end, grain_mass);
  s.insertions = inserted;
  s.events = kind.size();
  return s;
}

nlohmann::json avalanche_observables(const AvalancheStats& s) {
  const bool means = s.n >= 2;
  auto m = [&](double x) { return means ? json_number(x) : nlohmann::json(nullptr); };
  return {{"avalanche_count", s.n},
          {"avalanche_rate_hz", json_number(s.rate_hz)},
          {"avalanche_rate_err_hz", json_number(s.rate_err_hz)},
          {"avalanche_duration_s", m(s.duration_s)},
          {"avalanche_duration_err_s", m(s.duration_err_s)},
          {"avalanche_mass_grains", m(s.mass_grains)},
          {"avalanche_mass_err_grains", m(s.mass_err_grains)},
          {"avalanche_depth_d", m(s.depth_d)},
          {"avalanche_depth_err_d", m(s.depth_err_d)},
          {"avalanche_drop_deg", m(s.drop_deg)},
          {"avalanche_drop_err_deg", m(s.drop_err_deg)}};
}

}  // namespace magpile::coupling
