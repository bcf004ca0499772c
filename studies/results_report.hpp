// What is built from the results ledger (docs/results.md): the validation of the continued-pile protocol
// against the thesis's own, the regression check of a new campaign against stored references, and the
// generated results document itself.
#pragma once
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "studies/ledger.hpp"
#include "studies/study_runner.hpp"
#include "studies/study_spec.hpp"

namespace magpile::studies {

// The continued-pile protocol (`continued`: a study with [base]) against the thesis's protocol (`grown`:
// each R grown from empty; at R = 0 the continued study's base piles are grown piles themselves), for
// each R both have: the two ensembles of alpha_r, their difference in units of the combined sem, Welch's
// p, the three-valued verdict of the difference against the equivalence margin, and the CPU time per
// realisation of each protocol (the continued one with its share of the base pile).
nlohmann::json protocol_comparison(const StudySpec& continued, const std::vector<nlohmann::json>& continued_records,
                                   const StudySpec& grown, const std::vector<nlohmann::json>& grown_records, double margin_deg);
std::string protocol_markdown(const nlohmann::json& cmp);

// Regression check: for every point and observable both have, a two-sample t test of the candidate's
// realisations against the reference's (pooled spread; one candidate run is tested against the
// references' spread alone). Passes when every p value is at least family_alpha / m (Bonferroni over the
// m comparisons: an unchanged model fails the whole check with probability <= family_alpha).
// Observables: alpha_r_deg, lambda_d, roughness_d unless given.
nlohmann::json regression_check(const StudySpec& spec, const std::vector<nlohmann::json>& candidate,
                                const std::vector<nlohmann::json>& reference, double family_alpha,
                                const std::vector<std::string>& observables = {});
std::string regression_markdown(const nlohmann::json& check);

// docs/results.md from its template: each line "@@study NAME@@" becomes that study's ensemble table and
// fits, "@@protocol CONTINUED GROWN@@" the protocol comparison, "@@predict NAME@@" the continuum's prediction
// of that study's R sweep with its ablation (studies/prediction_inputs.hpp), "@@definition CAMPAIGN PAIRED@@" the
// campaign's slope under the thesis's definition of the surface line (studies/definition_report.hpp),
// "@@ledger@@" the ledger's inventory, "@@figures STUDY ...@@" the index of every comparison those studies
// make with the thesis (studies/figure_index.hpp), "@@figure STUDY PATH@@" the image at PATH where the study
// has records and PATH exists (a line saying which is missing otherwise).
// Studies are read from studies_dir/<NAME>.toml.
// resolve: as RunnerOptions::resolve (the records are matched to each study's current parameter sets).
// doc_dir: the folder figure paths are relative to (the template's; "" the working directory).
std::string results_document(const std::string& template_text, const std::string& ledger_dir, const std::string& studies_dir,
                             const RunnerOptions& opts, const std::string& doc_dir = "");

}  // namespace magpile::studies
