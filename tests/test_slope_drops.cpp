// Avalanches as drops of the slope angle (slipmodel/slope_drops.hpp) on constructed series with known answers.
#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

#include "core/errors.hpp"
#include "slipmodel/slope_drops.hpp"

using namespace magpile;

namespace {

// A sawtooth sampled every ms: alpha rises from 18 to 20 deg over `rise` s, falls back over `fall` s, repeated;
// plus a wiggle of amplitude `wiggle` deg and period 20 ms (below the running mean's 50 ms and the threshold).
void sawtooth(double T, double rise, double fall, double wiggle, std::vector<double>& t, std::vector<double>& a) {
  const double period = rise + fall;
  for (double s = 0; s < T; s += 1e-3) {
    const double p = std::fmod(s, period);
    const double base = p < rise ? 18 + 2 * p / rise : 20 - 2 * (p - rise) / fall;
    t.push_back(s);
    a.push_back(base + wiggle * std::sin(2 * M_PI * s / 0.02));
  }
}

}  // namespace

TEST_CASE("slope drops: a sawtooth's rate, drop, duration and rise rate", "[slope_drops]") {
  std::vector<double> t, a;
  sawtooth(21.0, 0.9, 0.1, 0.0, t, a);
  const auto s = slip::slope_drops(t, a, 1.0, 21.0);
  // Maxima at 0.9 + k s: those at 1.9 ... 19.9 lie in [1, 21) and are followed by a confirmed minimum (the one at
  // 20.9 is not: the series ends before the angle rises 0.5 deg again).
  CHECK(s.drops.size() == 19);
  CHECK(s.rate_hz == Approx(19.0 / 20.0));
  // The running mean rounds the corners: the drop is 2 deg less the rounding, the duration 0.1 s widened by at most
  // the running mean's width (50 ms).
  CHECK(s.drop_deg == Approx(2.0).margin(0.12));
  CHECK(s.duration_s >= 0.1);
  CHECK(s.duration_s <= 0.15);
  CHECK(s.rise_rate_deg_s == Approx(2.0 / 0.9).epsilon(0.1));
  const auto o = slip::slope_drop_observables(s, {});
  CHECK(o["slope_drop_count"] == 19);
  CHECK(o["slope_drop_threshold_deg"] == 0.5);
}

TEST_CASE("slope drops: wiggles under the threshold are neither drops nor end one", "[slope_drops]") {
  std::vector<double> t, a;
  sawtooth(10.0, 1.9, 0.1, 0.2, t, a);  // wiggles of 0.4 deg peak to peak every 20 ms on a 2 deg sawtooth
  slip::SlopeDropOptions o;
  o.smooth_s = 0.001;  // no smoothing: the threshold alone must ignore them
  const auto s = slip::slope_drops(t, a, 0.0, 10.0, o);
  CHECK(s.drops.size() == 4);  // maxima near 1.9, 3.9, 5.9, 7.9 (9.9 has no minimum after it)
  for (const auto& d : s.drops) CHECK(d.alpha_max - d.alpha_min > 1.9);
  // With a threshold below the wiggles every wiggle counts.
  o.threshold_deg = 0.2;
  CHECK(slip::slope_drops(t, a, 0.0, 10.0, o).drops.size() > 100);
}

TEST_CASE("slope drops: options out of range and unequal series are refused, naming the value", "[slope_drops]") {
  const std::vector<double> t{0, 1, 2}, a{1, 2, 3};
  slip::SlopeDropOptions o;
  o.threshold_deg = -1;
  CHECK_THROWS_WITH(slip::slope_drops(t, a, 0, 2, o), Catch::Contains("threshold_deg = -1"));
  o = {};
  o.smooth_s = 0;
  CHECK_THROWS_WITH(slip::slope_drops(t, a, 0, 2, o), Catch::Contains("smooth_s = 0"));
  CHECK_THROWS_AS(slip::slope_drops(t, {1, 2}, 0, 2), InputError);
  // A flat series has no drops, and no means.
  const auto s = slip::slope_drops(t, {5, 5, 5}, 0, 2);
  CHECK(s.drops.empty());
  CHECK(slip::slope_drop_observables(s, {})["slope_drop_deg"].is_null());
}
