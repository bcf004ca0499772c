// --only selects the points by the value each run has (studies/launch_helpers.hpp): a key that the study's
// [set] sets and a sweep sets again has the sweep's value, as the command line's later --set wins.
#include <catch2/catch.hpp>

#include "studies/launch_helpers.hpp"

using namespace magpile::studies;

TEST_CASE("study run --only selects a point by its last setting of the key, not the study's [set] value", "[study]") {
  RunPoint r;
  r.overrides = {{"magnet.R", "5"}, {"container.width", "0.008"}, {"magnet.R", "1.5"}, {"magnet.mts_every", "1"}};
  RunnerOptions o;
  o.only = {{"magnet.R", {"1.5"}}};
  CHECK(detail::selected(o, r));
  o.only = {{"magnet.R", {"5"}}};
  CHECK_FALSE(detail::selected(o, r));
  o.only = {{"magnet.R", {"0", "1.5"}}, {"container.width", {"8e-3"}}};
  CHECK(detail::selected(o, r));
  o.only = {{"walls.mu", {"0.5"}}};  // a key the run does not set
  CHECK_FALSE(detail::selected(o, r));
  r.is_base = true;  // base piles are selected through the points that continue them
  CHECK(detail::selected(o, r));
}
