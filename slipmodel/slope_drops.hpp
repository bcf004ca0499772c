// Avalanches read off the slope angle itself: the drops of alpha(t), as the thesis counted them in its
// rotating drum (§7.2.4: the maxima and minima of the slope angle, each drop alpha_max - alpha_min, drops under
// 0.2 deg excluded). The DEM's kinetic-energy events (coupling/avalanche_stats.hpp) mark when grains move, which
// in a fed heap is most of the time; a drop of the angle is what an avalanche does to the slope.
//
// Algorithm: alpha(t) smoothed by a centred running mean over `smooth_s`; then the turning points with
// hysteresis (a maximum is confirmed once the angle has fallen `threshold_deg` below it, a minimum once it
// has risen `threshold_deg` above it), so that wiggles smaller than the threshold are neither drops nor end
// one. Each drop: from a confirmed maximum to the minimum after it.
#pragma once
#include <cstddef>
#include <vector>

#include <nlohmann/json.hpp>

namespace magpile::slip {

struct SlopeDropOptions {
  double smooth_s = 0.05;      // [s], (0, 10]: the running mean's width (the angle's sampling noise)
  double threshold_deg = 0.5;  // [deg], (0, 45]: the smallest drop (and rise) that counts
};

struct SlopeDrop {
  double t_max = 0, t_min = 0;          // s
  double alpha_max = 0, alpha_min = 0;  // deg (smoothed)
};

struct SlopeDropStats {
  std::vector<SlopeDrop> drops;  // those whose maximum lies in the window
  double window_s = 0;
  double rate_hz = 0, rate_err_hz = 0;           // drops per second, sqrt(n) / T
  double drop_deg = 0, drop_err_deg = 0;         // mean alpha_max - alpha_min, its sem
  double duration_s = 0, duration_err_s = 0;     // mean t_min - t_max, its sem
  double rise_rate_deg_s = 0;                    // mean (alpha_max - previous alpha_min) / (t_max - previous t_min)
};

// InputError naming the option and its value for options out of range, or time and alpha of unequal
// lengths; NaN samples are skipped. The window is [t_from, t_end).
SlopeDropStats slope_drops(const std::vector<double>& t, const std::vector<double>& alpha_deg, double t_from, double t_end,
                           const SlopeDropOptions& o = {});

// The ledger's observables: slope_drop_count, slope_drop_rate_hz (+ _err_hz), slope_drop_deg (+ _err_deg),
// slope_drop_duration_s (+ _err_s), slope_drop_rise_deg_s, and the options (slope_drop_smooth_s,
// slope_drop_threshold_deg); the means are null below two drops.
nlohmann::json slope_drop_observables(const SlopeDropStats& s, const SlopeDropOptions& o);

}  // namespace magpile::slip
