// The CPU time a run still to be made will take, estimated from the completed runs in the results ledger
// (`magpile study run --plan`): campaigns are planned from what runs of the same kind cost on the machines
// that made them.
//
// A run's kind: 2D or 3D (container.width > 0), with or without dipoles (magnet.R > 0), its magnet.mts_every
// (with dipoles), and grown from empty or continued from a pile (protocol.kind of its record). Within a kind
// the cost per simulated second grows with the number of grains, which for a heap filling its container is
// ~ L^2 tan(alpha) / 2 per unit width in 2D and that times W in 3D; so a record's rate is
//     cost.cpu_s / (time.duration * L^2 [* W])
// and a run's estimate is the median rate of its kind's records times its own duration and L^2 [* W].
// Records shared from another study are left out (their cost is that study's run). No record of the kind:
// no estimate (NaN), never a guess from another kind.
#pragma once
#include <cstddef>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace magpile::studies {

struct CostEstimate {
  double cpu_s = 0;        // NaN: no completed run of this kind in the ledger
  std::size_t basis = 0;   // records of the kind behind it
  std::string kind;        // e.g. "2D, R > 0, mts_every 20, continued"
};

class RunCost {
 public:
  // records: the ledger's (every study's) completed runs.
  explicit RunCost(const std::vector<nlohmann::json>& records);
  // values: the run's resolved parameter values ({key: value}); continued: it continues a pile.
  CostEstimate estimate(const nlohmann::json& values, bool continued) const;

 private:
  struct Rate {
    std::string kind;
    double rate;  // CPU s per simulated s per m^2 (2D) or m^3 (3D)
  };
  std::vector<Rate> rates_;
};

}  // namespace magpile::studies
