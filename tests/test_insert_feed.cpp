// The feed of a pile (§2.5.4: one grain per insert.interval). A fast-fed zero-field pile blocks its
// release point with the previous, still falling grain, and loses insertions; with insert.catch_up the
// delayed ones are made up, so the pile is fed at the nominal rate (a study's piles at every R alike).
#include <catch2/catch.hpp>

#include "particles/dem.hpp"
#include "test_dem_util.hpp"

using namespace magpile::dem;
using namespace magpile::dem::testing;

namespace {
std::int64_t inserted_after(const std::vector<std::string>& sets, std::int64_t steps) {
  Simulation sim(config(sets));
  sim.insert_grain();
  sim.refresh();
  while (sim.steps() < steps) sim.step();
  return sim.inserted();
}
}  // namespace

TEST_CASE("insert.catch_up feeds a fast-fed pile at exactly one grain per interval", "[dem]") {
  const std::vector<std::string> fast{"container.length=8e-3", "insert.interval=400", "magnet.R=0"};
  const std::int64_t steps = 60000, nominal = steps / 400 + 1;  // + the grain at t = 0
  auto with = fast;
  with.push_back("insert.catch_up=true");
  const auto lossy = inserted_after(fast, steps), caught = inserted_after(with, steps);
  // Released 0.1 d above the pile every 2 ms, a grain has fallen only ~0.02 d when the next is due.
  CHECK(lossy < nominal - 20);
  CHECK(caught >= nominal - 2);  // at most the ones still owed at the end
  CHECK(caught <= nominal);
}
