// The continuum prediction's DEM side from the results ledger (coupling/predict.hpp): per sweep point of a
// 2D R sweep, the realisation means and sems of alpha_r, lambda and the failure depth, the mean pile height
// and solid fraction, and the mean profiles the continuum takes as inputs (kappa(z) = |F_net(z)| / F_v per
// normalised height) and is calibrated against (the speed at x = L/4). A profile bin's error is the
// realisations' sem, never below what the runs' own sems give (slip::ensemble).
#pragma once
#include <vector>

#include <nlohmann/json.hpp>

#include "coupling/predict.hpp"
#include "studies/study_spec.hpp"

namespace magpile::studies {

// records: a study's current ledger records. The base piles (point "base") are left out: the sweep's own
// R = 0 point is the calibration. InputError if no record sweeps magnet.R or the grains differ between records.
std::vector<coupling::EnsemblePoint> prediction_points(const std::vector<nlohmann::json>& records, coupling::Grains& grains);

// predict + ablation + the markdown of both, for the results document and `magpile results predict`.
nlohmann::json prediction_report(const StudySpec& spec, const std::vector<nlohmann::json>& records,
                                 const coupling::PredictOptions& opts);
std::string prediction_report_markdown(const nlohmann::json& report);

}  // namespace magpile::studies
