// The [compare] slopes of an ensemble table (studies/ensemble_table.hpp): an observable against the study's
// x across its sweep points, weighted by the realisation sems, with chi^2/dof, the realisations' own slopes
// beside it and the three-valued verdict against the thesis (slipmodel/ensemble.hpp).
//
// group = "<swept key>" fits one slope per value of that key instead (thesis Fig 4.16: d alpha_r/dR for
// each container length; Figs 4.19-4.21: for each wall model's p or beta), and then says how the slopes
// change with the key:
//   trend = "decreasing" | "increasing": the weighted line through the slopes against the key (the
//     difference quotient for two values); agrees when its whole 2 sigma interval has the claimed sign,
//     differs when it has the other, inconclusive otherwise;
//   law = "inverse": slope = A / key (the continuum's 1/H law, tan a = mu + c / (phi rho g H cos a), with
//     H proportional to L at a common angle) and, against it, a constant slope, both as weighted one-
//     parameter fits with their chi^2 p values: agrees when the 1/key law fits (p >= 0.05) and a constant
//     does not, differs when the law does not fit, inconclusive when both fit (the slopes' errors are too
//     wide to tell the law from no change).
#pragma once
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "slipmodel/ensemble.hpp"
#include "studies/study_spec.hpp"

namespace magpile::studies {

struct SlopePoint {
  double x = slip::kNaN;    // the point's value of the study's x
  nlohmann::json swept;     // its swept values (the group key's among them)
  slip::EnsembleStat stat;  // the compared observable over the point's realisations
};

// The values of swept key `key` among the points, in order (numbers by value, others by their text).
std::vector<nlohmann::json> group_values(const std::vector<SlopePoint>& pts, const std::string& key);

// One [compare] slope of observable `obs` against `xkey`: a single fit, or with cmp.group one per group
// value. records: the study's ledger records (for the realisations' own slopes).
nlohmann::json slope_comparison(const Comparison& cmp, const std::string& obs, const std::string& xkey,
                                const std::vector<SlopePoint>& pts, const std::vector<nlohmann::json>& records);

// The markdown rows of one grouped slope comparison (a table of its own).
std::string group_slope_markdown(const nlohmann::json& fit);

}  // namespace magpile::studies
