// Avalanche statistics of a run's events (coupling/avalanche_stats.hpp): counts and means over a window,
// from constructed events and from a file written the way the DEM writes /events.
#include <catch2/catch.hpp>

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "core/errors.hpp"
#include "core/h5.hpp"
#include "coupling/avalanche_stats.hpp"

using namespace magpile;

TEST_CASE("avalanche statistics: rate over the window, means over the completed avalanches", "[avalanche]") {
  const double m = 2e-6;  // kg per grain
  // Four stopped avalanches; the one at t = 0.5 lies before the window [1, 5).
  const std::vector<coupling::AvalancheEvent> done{{0.5, 0.2, 20, 19, 9, 100 * m},
                                                   {1.0, 0.1, 21, 20, 8, 100 * m},
                                                   {2.0, 0.2, 20, 21, 10, 200 * m},
                                                   {3.0, 0.3, 22, 20, 12, 300 * m}};
  // Four starts inside the window: the three above and one still running at its end.
  const auto s = coupling::avalanche_stats(done, 4, 1.0, 5.0, m);
  CHECK(s.n == 4);
  CHECK(s.completed == 3);
  CHECK(s.rate_hz == Approx(1.0));
  CHECK(s.rate_err_hz == Approx(0.5));  // sqrt(4) / 4 s
  CHECK(s.duration_s == Approx(0.2));
  CHECK(s.duration_err_s == Approx(0.1 / std::sqrt(3.0)));  // sd 0.1 over three
  CHECK(s.mass_grains == Approx(200));
  CHECK(s.mass_kg == Approx(200 * m));
  CHECK(s.depth_d == Approx(10));
  CHECK(s.drop_deg == Approx((1.0 - 1.0 + 2.0) / 3));
  CHECK(s.drop_positive_fraction == Approx(2.0 / 3));
  const auto o = coupling::avalanche_observables(s);
  CHECK(o["avalanche_count"] == 4);
  CHECK(o["avalanche_mass_grains"].get<double>() == Approx(200));
  // Fewer than two avalanches: a rate, no means.
  const auto one = coupling::avalanche_observables(coupling::avalanche_stats({done[1]}, 1, 1.0, 5.0, m));
  CHECK(one["avalanche_rate_hz"].get<double>() == Approx(0.25));
  CHECK(one["avalanche_duration_s"].is_null());
}

TEST_CASE("avalanche statistics of a run file: the event kinds as the DEM writes them", "[avalanche]") {
  const std::string f = "/tmp/magpile-test-avalanche-" + std::to_string(::getpid()) + ".h5";
  {
    H5Writer w(f, "dem.run", nullptr);
    w.group("/events");
    const std::vector<std::string> kind{"insert", "avalanche_start", "insert", "avalanche_stop", "avalanche_start", "avalanche_stop",
                                        "avalanche_start"};
    w.dataset_strings("/events/kind", kind, "event kind");
    w.dataset("/events/time", {0.1, 1.0, 1.1, 1.3, 2.0, 2.5, 4.9}, "s", "time");
    w.dataset("/events/duration", {0, 0, 0, 0.3, 0, 0.5, 0}, "s", "duration");
    const double nan = NAN;
    w.dataset("/events/data",
              {1, 0, 0, 8e-4, 20, 5, 100, nan, 2, 0, 0, 8e-4, 20, 19, 7, 4e-4, 21, 4, 90, nan, 21, 20, 9, 8e-4, 22, 6, 80, nan},
              {7, 4}, "", "see description");
    w.commit();
  }
  CHECK(H5Reader(f).strings("/events/kind")[3] == "avalanche_stop");
  const auto s = coupling::avalanche_stats_of_run(f, 0.0, 4.0, 4e-4);
  CHECK(s.events == 7);
  CHECK(s.insertions == 2);
  CHECK(s.n == 2);  // the start at 4.9 s lies outside [0, 4)
  CHECK(s.completed == 2);
  CHECK(s.duration_s == Approx(0.4));
  CHECK(s.mass_grains == Approx(1.5));
  CHECK(s.depth_d == Approx(8));
  CHECK(s.drop_deg == Approx(1.0));
  // The avalanche that started at 1.0 s (stopped at 1.3 s, 0.3 s long) is the only one in [0.5, 1.5).
  const auto early = coupling::avalanche_stats_of_run(f, 0.5, 1.5, 4e-4);
  CHECK(early.n == 1);
  CHECK(early.completed == 1);
  CHECK(early.duration_s == Approx(0.3));
  std::remove(f.c_str());
  {
    H5Writer w(f, "dem.run", nullptr);
    w.commit();
  }
  CHECK_THROWS_AS(coupling::avalanche_stats_of_run(f, 0, 1, 1), InputError);
  std::remove(f.c_str());
}
