// The ensemble part of a study's aggregate (a study with realisations): the ensemble table over the ledger's
// current records, its fits among the comparisons, a quick study's campaign beside it ([study] campaign), and
// ensemble.json, ensemble.md and the ensemble figure in the study folder. And the one way a study draws a
// figure: the plot script beside the study file, run with the Python found at configure time.
#pragma once
#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "studies/study_runner.hpp"
#include "studies/study_spec.hpp"

namespace magpile::studies {

// Adds ensemble, ensemble_table, campaign_beside/campaign_table, ensemble_json and ensemble_figure to `out`,
// and the ensemble's fits to `verdicts` (then out["comparisons"]).
void ensemble_part(const StudySpec& spec, const RunnerOptions& opts, const std::filesystem::path& dir, nlohmann::json& out,
                   nlohmann::json& verdicts);

// Runs <study folder>/<script> input png; sets out[key] = png, or out[key + "_error"] saying what failed.
// Nothing when the study folder has no such script.
void draw_figure(const StudySpec& spec, const std::string& script, const std::string& input, const std::string& png,
                 const std::string& key, nlohmann::json& out);

}  // namespace magpile::studies
