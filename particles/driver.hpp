// Drivers of whole DEM runs (used by `magpile dem ...` and by the tests):
//  * run_pile: the thesis's pile protocol (§2.5.4, §4.2.4): grains inserted one by one at the
//    left, observables sampled, periodic atomic checkpoints, resume, progress on stderr;
//  * settle_block: a fast mode for tests and benchmarks: a block of grains released against the
//    left wall collapses and settles into a heap (no insertion).
#pragma once
#include <cstdint>
#include <functional>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "core/params.hpp"

namespace magpile::dem {

class Simulation;
class Observer;

struct RunOptions {
  std::string output;                  // final HDF5 file (kind dem.run); empty: none
  std::string checkpoint;              // checkpoint path (written every checkpoint.every steps)
  std::optional<std::string> resume;   // continue from this checkpoint
  std::optional<std::string> initial;  // start from the /final configuration of this file
  bool progress = true;
  std::int64_t max_steps = -1;         // stop after this many steps of this invocation (tests)
  // Called for every event the observer records (insertions, avalanche start/stop), with its index
  // into Observer::events(), as soon as it is recorded: the hook through which a
  // model running alongside the DEM (coupling/alongside.hpp) sees the pile as it evolves.
  std::function<void(const Simulation&, const Observer&, std::size_t)> on_event;
};

nlohmann::json run_pile(const Params& p, const RunOptions& o);
nlohmann::json settle_block(const Params& p, const std::string& output, bool progress);

}  // namespace magpile::dem
