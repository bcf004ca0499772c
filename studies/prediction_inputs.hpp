// The continuum prediction's DEM side from the results ledger (coupling/predict.hpp): per sweep point of a
// 2D R sweep, the realisation means and sems of alpha_r, lambda and the failure depth, the mean pile height
// and solid fraction, and the mean profiles the continuum takes as inputs (kappa(z) = |F_net(z)| / F_v per
// normalised height) and is calibrated against (the speed at x = L/4). A profile bin's error is the
// realisations' sem, never below what the runs' own sems give (slip::ensemble).
#pragma once
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "coupling/predict.hpp"
#include "studies/study_spec.hpp"

namespace magpile::studies {

// records: a study's current ledger records, one ensemble point per sweep point, sorted by R (labels: the
// points' names). The base piles are left out: the sweep's own R = 0 point is the calibration. 3D records
// give the side walls' gap, friction (walls.mu) and F_a / F_v. InputError if there is no sweep point, a
// record lacks magnet.R, or the grains differ.
std::vector<coupling::EnsemblePoint> prediction_points(const std::vector<nlohmann::json>& records, coupling::Grains& grains,
                                                       std::vector<std::string>* labels = nullptr);

// A record's profile `key` (NaN for a null bin; empty if the record has none).
std::vector<double> record_profile(const nlohmann::json& record, const char* key);
// A 3D width profile's two wall bins (the first and last) averaged, and its inner bins averaged; NaN with fewer
// than three bins.
std::pair<double, double> wall_and_centre(const std::vector<double>& across_width);

// A grown base pile's record (point "base", or a protocol naming the realisation it is the base of).
bool is_base_record(const nlohmann::json& record);

// The records of one R sweep per value of the study's other swept keys (label "key = value, ..."; empty
// when only magnet.R is swept), base piles left out.
std::vector<std::pair<std::string, std::vector<nlohmann::json>>> prediction_groups(const std::vector<nlohmann::json>& records);

// predict + ablation + the markdown of both, for the results document and `magpile results predict`.
// zero_field_records: the records of a study of R = 0 piles at other feed rates (e.g. feed_r0), or empty.
// A study that sweeps more than magnet.R (3D: container.width, walls.mu) gives {"groups": [...]}: one
// report per prediction_groups group, or {"error": why} for a group that cannot be predicted yet.
nlohmann::json prediction_report(const StudySpec& spec, const std::vector<nlohmann::json>& records,
                                 const coupling::PredictOptions& opts, const std::string& zero_field_study = "",
                                 const std::vector<nlohmann::json>& zero_field_records = {});
std::string prediction_report_markdown(const nlohmann::json& report);

// Run files that are not in a ledger (`couple paired`, a study's paired part) in the ledger's form: each
// file's summary (coupling::summarize_dem_run), its parameters, and the point "R=<R>", so that each file is
// one realisation of its R. InputError for a file that is not a DEM pile run.
std::vector<nlohmann::json> records_of_runs(const std::vector<std::string>& files);

// The continuum's forecast from run files: coupling::to_json(predict(...)) with "markdown"; where the runs
// cannot be predicted (no R = 0 run, a 3D run, a profile too short) {"error": why}, which is not a failure of
// the comparison the caller makes.
nlohmann::json forecast_of_runs(const std::vector<std::string>& files, const coupling::PredictOptions& opts = {});

}  // namespace magpile::studies
