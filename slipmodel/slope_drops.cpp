#include "slipmodel/slope_drops.hpp"

#include <cmath>
#include <string>

#include "core/errors.hpp"
#include "core/json_number.hpp"
#include "slipmodel/ensemble.hpp"

namespace magpile::slip {
namespace {

void check(const SlopeDropOptions& o) {
  if (!(o.smooth_s > 0 && o.smooth_s <= 10))
    throw InputError("slope drops: smooth_s = " + std::to_string(o.smooth_s) + " s is outside (0, 10]");
  if (!(o.threshold_deg > 0 && o.threshold_deg <= 45))
    throw InputError("slope drops: threshold_deg = " + std::to_string(o.threshold_deg) + " deg is outside (0, 45]");
}

// The finite samples, then their centred running mean over `width` seconds (the samples within +-width/2).
void smoothed(const std::vector<double>& t, const std::vector<double>& a, double width, std::vector<double>& ts,
              std::vector<double>& as) {
  std::vector<double> tt, aa;
  for (std::size_t i = 0; i < t.size(); ++i)
    if (std::isfinite(t[i]) && std::isfinite(a[i])) tt.push_back(t[i]), aa.push_back(a[i]);
  double sum = 0;
  std::size_t lo = 0, hi = 0;  // the samples [lo, hi) lie within the window around sample i
  for (std::size_t i = 0; i < tt.size(); ++i) {
    while (hi < tt.size() && tt[hi] <= tt[i] + 0.5 * width) sum += aa[hi++];
    while (tt[lo] < tt[i] - 0.5 * width) sum -= aa[lo++];
    ts.push_back(tt[i]);
    as.push_back(sum / static_cast<double>(hi - lo));
  }
}

}  // namespace

SlopeDropStats slope_drops(const std::vector<double>& t, const std::vector<double>& alpha_deg, double t_from, double t_end,
                           const SlopeDropOptions& o) {
  check(o);
  if (t.size() != alpha_deg.size())
    throw InputError("slope drops: " + std::to_string(t.size()) + " times but " + std::to_string(alpha_deg.size()) + " angles");
  std::vector<double> ts, as;
  smoothed(t, alpha_deg, o.smooth_s, ts, as);
  SlopeDropStats s;
  s.window_s = std::max(0.0, t_end - t_from);
  // Turning points with hysteresis: `rising` while looking for a maximum, else for a minimum.
  bool rising = true, have_min = false;
  std::size_t ext = 0, last_min = 0;
  std::vector<double> drop, duration, rise;
  for (std::size_t i = 1; i < as.size(); ++i) {
    if (rising) {
      if (as[i] > as[ext]) ext = i;
      else if (as[i] < as[ext] - o.threshold_deg) {  // the maximum at ext is confirmed
        if (have_min && ts[ext] > ts[last_min]) rise.push_back((as[ext] - as[last_min]) / (ts[ext] - ts[last_min]));
        s.drops.push_back({ts[ext], NAN, as[ext], NAN});
        rising = false;
        ext = i;
      }
    } else {
      if (as[i] < as[ext]) ext = i;
      else if (as[i] > as[ext] + o.threshold_deg) {  // the minimum at ext is confirmed: the drop ends there
        s.drops.back().t_min = ts[ext];
        s.drops.back().alpha_min = as[ext];
        last_min = ext;
        have_min = true;
        rising = true;
        ext = i;
      }
    }
  }
  // Only drops that end (a minimum confirmed) and start inside the window count.
  std::vector<SlopeDrop> kept;
  for (const auto& d : s.drops)
    if (std::isfinite(d.t_min) && d.t_max >= t_from && d.t_max < t_end) {
      kept.push_back(d);
      drop.push_back(d.alpha_max - d.alpha_min);
      duration.push_back(d.t_min - d.t_max);
    }
  s.drops = kept;
  const double n = static_cast<double>(kept.size());
  s.rate_hz = s.window_s > 0 ? n / s.window_s : NAN;
  s.rate_err_hz = s.window_s > 0 ? std::sqrt(n) / s.window_s : NAN;
  // Mean and sem over the drops (slip::ensemble, without within-run errors: sd / sqrt(n)).
  const auto d = ensemble(drop), u = ensemble(duration), r = ensemble(rise);
  s.drop_deg = d.mean, s.drop_err_deg = d.sem_between;
  s.duration_s = u.mean, s.duration_err_s = u.sem_between;
  s.rise_rate_deg_s = r.mean;
  return s;
}

nlohmann::json slope_drop_observables(const SlopeDropStats& s, const SlopeDropOptions& o) {
  const bool means = s.drops.size() >= 2;
  auto m = [&](double x) { return means ? json_number(x) : nlohmann::json(nullptr); };
  return {{"slope_drop_count", s.drops.size()},
          {"slope_drop_rate_hz", json_number(s.rate_hz)},
          {"slope_drop_rate_err_hz", json_number(s.rate_err_hz)},
          {"slope_drop_deg", m(s.drop_deg)},
          {"slope_drop_err_deg", m(s.drop_err_deg)},
          {"slope_drop_duration_s", m(s.duration_s)},
          {"slope_drop_duration_err_s", m(s.duration_err_s)},
          {"slope_drop_rise_deg_s", m(s.rise_rate_deg_s)},
          {"slope_drop_smooth_s", o.smooth_s},
          {"slope_drop_threshold_deg", o.threshold_deg}};
}

}  // namespace magpile::slip
