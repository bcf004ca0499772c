// The fed column against the DEM's avalanches (coupling/fed_avalanches.hpp), its DEM side from the results
// ledger: per sweep point of a 2D pile study whose records carry avalanche statistics, the realisation means
// (and sems) of alpha_r, the height and solid fraction at L/4, the bulk kappa and the avalanches' rate, drop,
// duration and depth, with the pile's geometry and feed; one group per value of the study's other swept keys
// (prediction_groups' labels), each calibrated at its own R = 0.
#pragma once
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/params.hpp"
#include "coupling/fed_avalanches.hpp"
#include "studies/study_spec.hpp"

namespace magpile::studies {

// Points without avalanche statistics are left out. InputError for a 3D record (the fed column is the 2D
// heap's) or one that lacks a parameter the column needs (naming it).
std::vector<coupling::FedPilePoint> fed_pile_points(const std::vector<nlohmann::json>& records);

// The report for `magpile results avalanches` and the results document; InputError when no record has
// avalanche statistics.
nlohmann::json fed_avalanche_study(const StudySpec& spec, const std::vector<nlohmann::json>& records, const Params& base,
                                   const coupling::FedOptions& opts = {});

}  // namespace magpile::studies
